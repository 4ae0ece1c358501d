//! Edge-flip optimisation under a criterion (thesis §8.1): EFA (Lawson: flip e → e' iff the
//! energy drops) and MEFA (also try sequences of up to `depth` flips: e, then further edges
//! of the quadrilateral around e', keeping the best of κ, κ', κ'', …).
//!
//! A flip is legal only if the new edge does not exist yet and its two triangles meet the
//! rest of the mesh only in shared vertices/edges (exact, through the contact oracle), so the
//! mesh stays a closed embedded genus-0 2-manifold after every step.
//!
//! EFA works in rounds: energy deltas and the expensive snapshot legality test of every
//! candidate edge run in parallel against the frozen mesh; then, best gain first, each flip
//! is re-checked (its delta, and legality against the faces changed meanwhile) and applied.
//! MEFA runs EFA to convergence first, then searches flip sequences sequentially, so on the
//! same input its energy is never above EFA's.
//!
//! Almost every MEFA search finds nothing (on a 100k sphere, 3,300 sequences from 1.9 M
//! searches of 50-odd trial flips each), so the search is made cheap rather than rare: it
//! reads normals and edge terms through a memo ([`DeltaMemo`]) and skips a last flip whose
//! criterion bound ([`FlipCriterion::flip_gain_bound`]) shows it cannot beat the best so far,
//! or whose delta's cheap lower bound ([`FlipCriterion::flip_delta_at_least`], no arctangent)
//! shows it. All leave the result exactly as the plain search's (a test checks this).

use rayon::prelude::*;

use crate::geometry::criteria::{DeltaMemo, FlipCriterion};
use crate::geometry::morton::space_order;
use crate::geometry::Point;
use crate::kernel::flip_in_plane;
use crate::mesh::{HalfEdgeId, Mesh};

use super::oracle::ContactOracle;
use super::KernelError;

/// Which driver optimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Optimizer {
    /// No optimisation.
    None,
    /// Lawson's edge-flip algorithm.
    Efa,
    /// Multi-edge flips up to a depth.
    Mefa,
}

/// Counters of one or more optimisation runs.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct FlipStats {
    /// Rounds of parallel candidate search.
    pub rounds: u64,
    /// Flip (or sequence) candidates evaluated.
    pub tried: u64,
    /// Flips applied.
    pub applied: u64,
    /// Candidates refused because a new triangle would meet the mesh.
    pub illegal: u64,
}

/// What the optimisation runs of one start carry from one to the next: the counters, and the
/// memo of the criterion's local terms the sequential flip search reuses (valid for one `pos`
/// and one criterion: a session never outlives its start).
#[derive(Default)]
pub struct FlipSession {
    /// Counters so far.
    pub stats: FlipStats,
    memo: DeltaMemo,
}

/// The settings of an optimisation.
#[derive(Clone, Copy)]
pub struct OptimizeSettings<'a> {
    /// The energy.
    pub criterion: &'a dyn FlipCriterion,
    /// The driver.
    pub optimizer: Optimizer,
    /// Longest flip sequence MEFA tries.
    pub depth: usize,
}

/// MEFA passes over fewer edges than this search sequentially on the live mesh.
const PARALLEL_MEFA: usize = 1024;

/// EFA rounds over this many edges or more evaluate them in space order (sorting costs
/// more than it saves on the few edges around one insertion batch).
const SPACE_ORDER: usize = 1024;

/// How many pieces a large parallel pass splits into when each piece sets up state of its
/// own (a memo, a copy of the mesh): two per thread, so a slow piece does not hold up the rest.
fn pieces() -> usize {
    2 * rayon::current_num_threads()
}

/// The two triangles a flip makes.
type FlipTriangles = ([u32; 3], [u32; 3]);

/// A flip improves only if it lowers the energy by more than rounding noise.
fn gain_threshold(mesh: &Mesh, pos: &[Point], h: HalfEdgeId) -> f64 {
    let l = (pos[mesh.target(h) as usize] - pos[mesh.origin(h) as usize]).norm();
    -1e-12 * (1.0 + l)
}

/// Whether the flip of `h` is legal against the snapshot part of the oracle.
fn legal_in_snapshot(mesh: &Mesh, pos: &[Point], oracle: &ContactOracle, h: HalfEdgeId) -> bool {
    let (t1, t2) = mesh.flip_result(h);
    let old = [mesh.face_of(h), mesh.face_of(mesh.twin(h))];
    oracle.is_free_in_snapshot(pos, t1, &old) && oracle.is_free_in_snapshot(pos, t2, &old)
}

fn legal_in_overlay(mesh: &Mesh, pos: &[Point], oracle: &ContactOracle, h: HalfEdgeId) -> bool {
    let (t1, t2) = mesh.flip_result(h);
    let old = [mesh.face_of(h), mesh.face_of(mesh.twin(h))];
    oracle.is_free_in_overlay(pos, t1, &old) && oracle.is_free_in_overlay(pos, t2, &old)
}

/// Whether flipping the edge of `h` keeps the mesh embedded (exact: inside a plane without a
/// search, [`flip_in_plane`]; else snapshot and overlay).
pub(super) fn flip_is_legal(
    mesh: &Mesh,
    pos: &[Point],
    oracle: &ContactOracle,
    h: HalfEdgeId,
) -> bool {
    if !mesh.can_flip(h) {
        return false;
    }
    let p = |v: u32| &pos[v as usize];
    let (c, d) = (mesh.opposite(h), mesh.opposite(mesh.twin(h)));
    flip_in_plane(p(mesh.origin(h)), p(mesh.target(h)), p(c), p(d)).or_search(|| {
        legal_in_snapshot(mesh, pos, oracle, h) && legal_in_overlay(mesh, pos, oracle, h)
    })
}

fn edge_key(mesh: &Mesh, h: HalfEdgeId) -> (u32, u32) {
    let (a, b) = (mesh.origin(h), mesh.target(h));
    (a.min(b), a.max(b))
}

/// The edges around a flipped edge whose deltas the flip changed.
fn neighbourhood(mesh: &Mesh, h: HalfEdgeId, out: &mut Vec<(u32, u32)>) {
    let t = mesh.twin(h);
    for e in [h, mesh.next(h), mesh.prev(h), mesh.next(t), mesh.prev(t)] {
        out.push(edge_key(mesh, e));
    }
}

/// Optimises `mesh` starting from the edges in `seeds` (all edges when `None`), spreading
/// to neighbours of every flip, until no candidate improves. Refreshes the oracle's
/// snapshot when many faces have changed.
pub fn optimize(
    mesh: &mut Mesh,
    pos: &[Point],
    oracle: &mut ContactOracle,
    settings: OptimizeSettings,
    seeds: Option<Vec<(u32, u32)>>,
    flips: &mut FlipSession,
) -> Result<(), KernelError> {
    let FlipSession { stats, memo } = flips;
    if settings.optimizer == Optimizer::None {
        return Ok(());
    }
    let mut todo = seeds.unwrap_or_else(|| mesh.edges().map(|h| edge_key(mesh, h)).collect());
    let mut touched = Vec::new();
    loop {
        efa(
            mesh,
            pos,
            oracle,
            settings.criterion,
            todo,
            &mut touched,
            stats,
            memo,
        )?;
        if settings.optimizer != Optimizer::Mefa || settings.depth < 2 {
            return Ok(());
        }
        todo = mefa_pass(
            mesh,
            pos,
            oracle,
            settings,
            std::mem::take(&mut touched),
            stats,
            memo,
        );
        if todo.is_empty() {
            return Ok(());
        }
    }
}

/// EFA rounds from `todo`; every edge examined is appended to `seen` (MEFA's work list).
#[allow(clippy::too_many_arguments)]
fn efa(
    mesh: &mut Mesh,
    pos: &[Point],
    oracle: &mut ContactOracle,
    criterion: &dyn FlipCriterion,
    mut todo: Vec<(u32, u32)>,
    seen: &mut Vec<(u32, u32)>,
    stats: &mut FlipStats,
    memo: &mut DeltaMemo,
) -> Result<(), KernelError> {
    while !todo.is_empty() {
        todo.sort_unstable();
        todo.dedup();
        seen.extend_from_slice(&todo);
        stats.rounds += 1;
        stats.tried += todo.len() as u64;
        if todo.len() >= SPACE_ORDER {
            // Evaluated in space order for the caches; applied by gain, ties by endpoints.
            in_space_order(&mut todo, pos);
        }
        let frozen: &Mesh = mesh;
        let frozen_oracle: &ContactOracle = oracle;
        // Neighbouring edges' deltas share most of their normals and terms, so they are
        // read through a memo: the session's for a small round, one per piece of a large
        // one (a memo costs a few megabytes to set up).
        let gaining = |memo: &mut DeltaMemo, &(a, b): &(u32, u32)| {
            let h = frozen.halfedge(a, b)?;
            if !frozen.can_flip(h) {
                return None;
            }
            let d = criterion.flip_delta_memo(frozen, pos, h, memo);
            (d < gain_threshold(frozen, pos, h)).then_some((d, h, (a, b)))
        };
        let gains: Vec<(f64, HalfEdgeId, (u32, u32))> = if todo.len() < SPACE_ORDER {
            todo.iter().filter_map(|e| gaining(memo, e)).collect()
        } else {
            todo.par_iter()
                .with_min_len(todo.len().div_ceil(pieces()))
                .map_init(DeltaMemo::new, gaining)
                .flatten()
                .collect()
        };
        let mut cands: Vec<(f64, (u32, u32), FlipTriangles)> = gains
            .into_par_iter()
            .filter(|&(_, h, _)| legal_in_snapshot(frozen, pos, frozen_oracle, h))
            .map(|(d, h, key)| (d, key, frozen.flip_result(h)))
            .collect();
        cands.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        let mut next = Vec::new();
        for (_, (a, b), checked) in cands {
            let Some(h) = mesh.halfedge(a, b) else {
                continue;
            };
            if !mesh.can_flip(h)
                || criterion.flip_delta_memo(mesh, pos, h, memo) >= gain_threshold(mesh, pos, h)
            {
                continue;
            }
            // An earlier flip of this round may have changed the quadrilateral: then the
            // triangles the snapshot approved are not the ones this flip makes.
            let legal = if mesh.flip_result(h) == checked {
                legal_in_overlay(mesh, pos, oracle, h)
            } else {
                legal_in_snapshot(mesh, pos, oracle, h) && legal_in_overlay(mesh, pos, oracle, h)
            };
            if !legal {
                stats.illegal += 1;
                continue;
            }
            let h = mesh.flip(h).expect("can_flip was checked");
            stats.applied += 1;
            oracle.touch(mesh, pos, mesh.face_of(h));
            oracle.touch(mesh, pos, mesh.face_of(mesh.twin(h)));
            neighbourhood(mesh, h, &mut next);
        }
        super::oracle::paranoid_check(mesh, pos, "efa round");
        oracle.refresh_if_stale(mesh, pos)?;
        todo = next;
    }
    Ok(())
}

/// One MEFA pass over `edges`: for each, the best sequence of up to `depth` flips (e, then
/// distinct edges of the quadrilateral around e'), applied if it lowers the energy and its
/// final triangles are all legal. Returns the neighbourhoods of the applied sequences.
///
/// The searches run in parallel, each on its thread's copy of the mesh (a search flips and
/// flips back, so it cannot share the live mesh); the sequences found are then replayed on
/// the live mesh best first, each re-evaluated there, since an earlier one may have changed
/// its neighbourhood, and kept only if it still gains and its triangles are legal.
fn mefa_pass(
    mesh: &mut Mesh,
    pos: &[Point],
    oracle: &mut ContactOracle,
    settings: OptimizeSettings,
    mut edges: Vec<(u32, u32)>,
    stats: &mut FlipStats,
    memo: &mut DeltaMemo,
) -> Vec<(u32, u32)> {
    edges.sort_unstable();
    edges.dedup();
    stats.tried += edges.len() as u64;
    let best_from = |m: &mut Mesh, memo: &mut DeltaMemo, (a, b): (u32, u32)| {
        let h = m.halfedge(a, b)?;
        let bar = gain_threshold(m, pos, h);
        let best = best_sequence(m, pos, settings, memo, h, bar);
        (!best.1.is_empty()).then_some(best)
    };
    // Searched in space order, so neighbouring searches share the memo and the mesh in
    // cache; what is found does not depend on the order (it is sorted below). The small
    // passes after each insertion batch gain too, though their edges are all near the batch
    // (a thesis start on a 100k sphere: 10 % faster, the same mesh).
    in_space_order(&mut edges, pos);
    // A copy costs O(n); the small passes after each insertion batch search in place (the
    // search restores the mesh exactly), so a pass never costs more than its own edges.
    let mut found: Vec<(f64, Vec<(u32, u32)>)> = if edges.len() < PARALLEL_MEFA {
        edges
            .iter()
            .filter_map(|&e| best_from(mesh, memo, e))
            .collect()
    } else {
        let frozen: &Mesh = mesh;
        // Every piece rayon splits off copies the mesh (it made about 12 per pass on a 100k
        // sphere, each an O(n) copy).
        edges
            .par_iter()
            .with_min_len(edges.len().div_ceil(pieces()).max(PARALLEL_MEFA / 4))
            .map_init(
                || (frozen.clone(), DeltaMemo::new()),
                |(copy, memo), &e| best_from(copy, memo, e),
            )
            .flatten()
            .collect()
    };
    found.sort_by(|x, y| x.0.total_cmp(&y.0).then_with(|| x.1.cmp(&y.1)));
    let mut changed = Vec::new();
    for (_, sequence) in found {
        replay(mesh, pos, oracle, settings, &sequence, stats, &mut changed);
    }
    changed
}

/// Sorts `edges` by the Morton keys of their first ends.
fn in_space_order(edges: &mut Vec<(u32, u32)>, pos: &[Point]) {
    let order = space_order(pos, edges.iter().map(|&(a, _)| a));
    *edges = order.into_iter().map(|i| edges[i]).collect();
}

/// Applies `sequence` (edges by endpoints) to the live mesh if it is still flippable, still
/// lowers the energy and makes only legal triangles; otherwise leaves the mesh as it was.
fn replay(
    mesh: &mut Mesh,
    pos: &[Point],
    oracle: &mut ContactOracle,
    settings: OptimizeSettings,
    sequence: &[(u32, u32)],
    stats: &mut FlipStats,
    changed: &mut Vec<(u32, u32)>,
) {
    let paranoid_before = super::oracle::paranoid().then(|| settings.criterion.energy(mesh, pos));
    let mut threshold = None;
    let (mut total, mut undo, mut faces) = (0.0, Vec::new(), Vec::<u32>::new());
    for &(x, y) in sequence {
        let Some(h) = mesh.halfedge(x, y).filter(|&h| mesh.can_flip(h)) else {
            break;
        };
        threshold.get_or_insert_with(|| gain_threshold(mesh, pos, h));
        total += settings.criterion.flip_delta(mesh, pos, h);
        undo.push(mesh.flip_undoable_unchecked(h));
        faces.push(mesh.face_of(h));
        faces.push(mesh.face_of(mesh.twin(h)));
    }
    faces.sort_unstable();
    faces.dedup();
    if let Some(e0) = paranoid_before {
        let e1 = settings.criterion.energy(mesh, pos);
        assert!(
            (e1 - e0 - total).abs() < 1e-7 * (1.0 + e0),
            "MEFA sequence {sequence:?}: predicted {total} but energy changed by {}",
            e1 - e0
        );
    }
    let complete = undo.len() == sequence.len();
    let gains = threshold.is_some_and(|t| total < t);
    if complete && gains && sequence_is_legal(mesh, pos, oracle, &faces) {
        stats.applied += sequence.len() as u64;
        for &f in &faces {
            oracle.touch(mesh, pos, f);
        }
        // The new edges and their quadrilaterals: every edge of the faces the sequence made.
        for &f in &faces {
            for h in 3 * f..3 * f + 3 {
                changed.push(edge_key(mesh, h));
            }
        }
    } else {
        if complete && gains {
            stats.illegal += 1;
        }
        // Exactly as before, ids included, so the oracle has nothing to learn.
        for u in undo.iter().rev() {
            mesh.unflip(u);
        }
    }
    super::oracle::paranoid_check(mesh, pos, "mefa sequence");
}

fn sequence_is_legal(mesh: &Mesh, pos: &[Point], oracle: &ContactOracle, faces: &[u32]) -> bool {
    let tris: Vec<[u32; 3]> = faces.iter().map(|&f| mesh.face(f)).collect();
    if !tris.iter().all(|&t| oracle.is_free(pos, t, faces)) {
        return false;
    }
    use crate::kernel::{triangles_meet_improperly, Triangle};
    for i in 0..tris.len() {
        for j in i + 1..tris.len() {
            let (s, t) = (
                Triangle::from_ids(pos, tris[i]),
                Triangle::from_ids(pos, tris[j]),
            );
            if triangles_meet_improperly(&s, &t) {
                return false;
            }
        }
    }
    true
}

/// The flip sequence (as edge endpoints, in order) starting with the edge of `h` whose total
/// delta is lowest and below `bar`; an empty sequence when none is. Leaves the mesh exactly
/// as it found it.
fn best_sequence(
    mesh: &mut Mesh,
    pos: &[Point],
    settings: OptimizeSettings,
    memo: &mut DeltaMemo,
    h: HalfEdgeId,
    bar: f64,
) -> (f64, Vec<(u32, u32)>) {
    let mut search = Search {
        pos,
        settings,
        memo,
        path: Vec::new(),
        best: (bar, Vec::new()),
    };
    search.visit(mesh, h, 0.0, None);
    search.best
}

/// Whether a last flip that can gain at most `gain` cannot bring `total` below `best`, with a
/// margin, so rounding in the delta's own sum cannot make a cut flip win.
fn cut(total: f64, gain: f64, best: f64) -> bool {
    total - gain > best + 1e-12 * (total.abs() + gain)
}

/// A depth-first search over flip sequences: its inputs, the sequence so far, the best yet.
struct Search<'a> {
    pos: &'a [Point],
    settings: OptimizeSettings<'a>,
    memo: &'a mut DeltaMemo,
    path: Vec<(u32, u32)>,
    best: (f64, Vec<(u32, u32)>),
}

impl Search<'_> {
    /// Extends the sequence by the edge of `h`, `total` being the delta so far (and, for a
    /// last flip, `gain` its gain bound if known). Restores the mesh, ids included, so the
    /// half-edges of the quadrilateral stay valid across the recursion.
    fn visit(&mut self, mesh: &mut Mesh, h: HalfEdgeId, total: f64, gain: Option<f64>) {
        let (pos, criterion) = (self.pos, self.settings.criterion);
        let last = self.path.len() + 1 >= self.settings.depth;
        if last {
            let gain = gain.or_else(|| criterion.flip_gain_bound(mesh, pos, h, self.memo));
            if gain.is_some_and(|g| cut(total, g, self.best.0)) {
                return;
            }
            // Rounding is monotone, so a sum that reaches the best with the lower bound
            // reaches it with the delta too: the bound needs no margin of its own.
            let enough = self.best.0 - total;
            let at_least = criterion.flip_delta_at_least(mesh, pos, h, self.memo, enough, gain);
            if at_least.is_some_and(|d| total + d >= self.best.0) {
                return;
            }
        }
        // A last flip needs the (costly) existence walk only if it would win; its delta is
        // defined, and no use, even when the flip is not possible.
        if !last && !mesh.can_flip(h) {
            return;
        }
        let key = (mesh.origin(h), mesh.target(h));
        let total = total + criterion.flip_delta_memo(mesh, pos, h, self.memo);
        if last && !(total < self.best.0 && mesh.can_flip(h)) {
            return;
        }
        self.path.push(key);
        if total < self.best.0 {
            self.best = (total, self.path.clone());
        }
        // A last flip is judged without making it; nor is a flip made whose last flips after
        // it would all be cut (42 % of the flips before the last on a 100k sphere's thesis
        // start, counted at stop 14).
        if !last {
            let gains = if self.path.len() + 1 == self.settings.depth {
                criterion.gain_bounds_after_flip(mesh, pos, h, self.memo)
            } else {
                None
            };
            let [a, b, c, d] = [
                mesh.origin(h),
                mesh.target(h),
                mesh.opposite(h),
                mesh.opposite(mesh.twin(h)),
            ];
            // The quadrilateral around the edge about to be made, as the loop below meets it.
            let next = [(d, b), (b, c), (c, a), (a, d)];
            let hopeless = gains.is_some_and(|g| {
                (0..4).all(|i| self.in_path(next[i]) || cut(total, g[i], self.best.0))
            });
            if !hopeless {
                // `can_flip` held above, and nothing has flipped since.
                let undo = mesh.flip_undoable_unchecked(h);
                self.memo.flipped(mesh, h);
                // The quadrilateral around the edge just made (for depth 2 these are the
                // thesis' e_i adjacent to e'; deeper sequences continue from the latest edge).
                let t = mesh.twin(h);
                for (i, e) in [mesh.next(h), mesh.prev(h), mesh.next(t), mesh.prev(t)]
                    .into_iter()
                    .enumerate()
                {
                    debug_assert_eq!((mesh.origin(e), mesh.target(e)), next[i]);
                    if !self.in_path(next[i]) {
                        self.visit(mesh, e, total, gains.map(|g| g[i]));
                    }
                }
                mesh.unflip(&undo);
            }
        }
        self.path.pop();
    }

    /// Whether the sequence so far flips the edge `x y`.
    fn in_path(&self, (x, y): (u32, u32)) -> bool {
        self.path
            .iter()
            .any(|&(p, q)| (p, q) == (x, y) || (p, q) == (y, x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::criteria::test_support::bumpy_mesh;

    #[test]
    fn flips_in_a_plane_are_decided_as_the_search_decides_them() {
        let (mesh, pos) = super::super::visibility::tests::wobbly_cube();
        let oracle = ContactOracle::new(&mesh, &pos).unwrap();
        let mut seen = [0; 3];
        for h in mesh.edges().collect::<Vec<_>>() {
            let p = |v: u32| &pos[v as usize];
            let (c, d) = (mesh.opposite(h), mesh.opposite(mesh.twin(h)));
            let verdict = flip_in_plane(p(mesh.origin(h)), p(mesh.target(h)), p(c), p(d));
            let searched = mesh.can_flip(h)
                && legal_in_snapshot(&mesh, &pos, &oracle, h)
                && legal_in_overlay(&mesh, &pos, &oracle, h);
            assert_eq!(flip_is_legal(&mesh, &pos, &oracle, h), searched, "edge {h}");
            seen[verdict as usize] += 1;
        }
        // Convex and reflex flat quadrilaterals, and edges off a plane (the creases).
        assert!(seen.iter().all(|&k| k > 0), "{seen:?}");
    }
    use crate::geometry::criteria::{AngleBetweenNormals, MeanCurvature, TightCurvature};

    /// The plain search: every sequence, fresh deltas, no memo, no bound.
    fn reference(
        mesh: &mut Mesh,
        pos: &[Point],
        (c, depth): (&dyn FlipCriterion, usize),
        h: HalfEdgeId,
        total: f64,
        path: &mut Vec<(u32, u32)>,
        best: &mut (f64, Vec<(u32, u32)>),
    ) {
        if !mesh.can_flip(h) {
            return;
        }
        let total = total + c.flip_delta(mesh, pos, h);
        path.push((mesh.origin(h), mesh.target(h)));
        if total < best.0 {
            *best = (total, path.clone());
        }
        if path.len() < depth {
            let undo = mesh.flip_undoable(h).unwrap();
            let t = mesh.twin(h);
            for e in [mesh.next(h), mesh.prev(h), mesh.next(t), mesh.prev(t)] {
                let (x, y) = (mesh.origin(e), mesh.target(e));
                if !path
                    .iter()
                    .any(|&(p, q)| (p, q) == (x, y) || (p, q) == (y, x))
                {
                    reference(mesh, pos, (c, depth), e, total, path, best);
                }
            }
            mesh.unflip(&undo);
        }
        path.pop();
    }

    #[test]
    fn search_finds_what_trying_every_sequence_finds() {
        let (mut mesh, pos) = bumpy_mesh();
        let criteria: [&dyn FlipCriterion; 3] =
            [&MeanCurvature, &AngleBetweenNormals, &TightCurvature];
        let mut found = 0;
        for criterion in criteria {
            let mut memo = DeltaMemo::new();
            for depth in 1..=4 {
                let settings = OptimizeSettings {
                    criterion,
                    optimizer: Optimizer::Mefa,
                    depth,
                };
                // Bars above zero too, so that many sequences are found and compared, and
                // the bound has something to cut.
                for bar in [0.0, 0.1, 0.3, 1.0] {
                    for h in 0..mesh.n_halfedges() as u32 {
                        let mut want = (bar, Vec::new());
                        let c = (criterion, depth);
                        reference(&mut mesh, &pos, c, h, 0.0, &mut vec![], &mut want);
                        let got = best_sequence(&mut mesh, &pos, settings, &mut memo, h, bar);
                        assert_eq!(want.0.to_bits(), got.0.to_bits(), "depth {depth} edge {h}");
                        assert_eq!(want.1, got.1);
                        found += usize::from(!got.1.is_empty());
                    }
                }
                // Another triangulation of the same points for the next depth.
                for h in (0..mesh.n_halfedges() as u32).step_by(7) {
                    let _ = mesh.flip(h);
                }
            }
        }
        assert!(found > 500, "{found}");
    }
}
