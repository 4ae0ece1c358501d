//! Shared bookkeeping for criteria that sum a term over edges, the term depending on the
//! edge and the normals of its two faces (mean curvature, angle between normals).

use super::{normal, DeltaMemo, FlipCriterion};
use crate::geometry::Point;
use crate::mesh::{HalfEdgeId, Mesh};
use nalgebra::Vector3;

/// An edge term: `(a, b, normal left, normal right) -> energy`.
pub type EdgeTerm = fn(&Point, &Point, &Vector3<f64>, &Vector3<f64>) -> f64;

fn face_normal(mesh: &Mesh, pos: &[Point], f: u32) -> Vector3<f64> {
    let [a, b, c] = mesh.face(f).map(|v| pos[v as usize]);
    normal(&a, &b, &c)
}

/// Σ over all edges of `term`. Repair compares whole energies after every pass, so the
/// normals (each face's once, not once per edge) and the terms are computed in parallel;
/// the terms are summed in edge order, so the total has the bits a sequential sum has.
pub fn edge_energy(mesh: &Mesh, pos: &[Point], term: EdgeTerm) -> f64 {
    use rayon::prelude::*;
    let normals: Vec<Vector3<f64>> = (0..mesh.n_faces() as u32)
        .into_par_iter()
        .with_min_len(4096)
        .map(|f| face_normal(mesh, pos, f))
        .collect();
    let edges: Vec<HalfEdgeId> = mesh.edges().collect();
    let terms: Vec<f64> = edges
        .par_iter()
        .with_min_len(4096)
        .map(|&h| {
            let (a, b) = (mesh.origin(h), mesh.target(h));
            let n1 = &normals[mesh.face_of(h) as usize];
            let n2 = &normals[mesh.face_of(mesh.twin(h)) as usize];
            term(&pos[a as usize], &pos[b as usize], n1, n2)
        })
        .collect();
    terms.iter().sum()
}

/// Where a flip delta takes the normals and terms of the mesh as it is: computed afresh or
/// remembered. Both give the same bits, so the choice changes no decision.
trait Current {
    fn normal(&mut self, mesh: &Mesh, pos: &[Point], f: u32) -> Vector3<f64>;
    fn term(&mut self, mesh: &Mesh, pos: &[Point], h: HalfEdgeId, term: EdgeTerm) -> f64;
    /// What flipping `h` would make: the new faces' normals and the new terms.
    fn would_make(&mut self, _: &Mesh, _: HalfEdgeId, _: [Vector3<f64>; 2], _: [f64; 5]) {}
}

struct Fresh;

impl Current for Fresh {
    fn normal(&mut self, mesh: &Mesh, pos: &[Point], f: u32) -> Vector3<f64> {
        face_normal(mesh, pos, f)
    }
    fn term(&mut self, mesh: &Mesh, pos: &[Point], h: HalfEdgeId, term: EdgeTerm) -> f64 {
        let (a, b) = (mesh.origin(h), mesh.target(h));
        let n1 = face_normal(mesh, pos, mesh.face_of(h));
        let n2 = face_normal(mesh, pos, mesh.face_of(mesh.twin(h)));
        term(&pos[a as usize], &pos[b as usize], &n1, &n2)
    }
}

impl Current for DeltaMemo {
    fn normal(&mut self, mesh: &Mesh, pos: &[Point], f: u32) -> Vector3<f64> {
        DeltaMemo::normal(self, mesh, pos, f)
    }
    fn term(&mut self, mesh: &Mesh, pos: &[Point], h: HalfEdgeId, term: EdgeTerm) -> f64 {
        DeltaMemo::term(self, mesh, pos, h, term)
    }
    fn would_make(&mut self, mesh: &Mesh, h: HalfEdgeId, n: [Vector3<f64>; 2], t: [f64; 5]) {
        DeltaMemo::would_make(self, mesh, h, n, t)
    }
}

/// The normal face `face_of(h)` will have once `h` is flipped, its corners in the order the
/// mesh will store them, so the value is the one `energy` will compute.
fn normal_after_flip(mesh: &Mesh, pos: &[Point], h: HalfEdgeId, corners: [u32; 3]) -> Vector3<f64> {
    let [a, b, c] = stored_after_flip(mesh, h, corners).map(|v| pos[v as usize]);
    normal(&a, &b, &c)
}

/// The corners `face_of(h)` will be stored with once `h` is flipped, given them from `h`'s
/// slot on (half-edge `3f + i` leaves corner `i`).
pub(super) fn stored_after_flip(mesh: &Mesh, h: HalfEdgeId, corners: [u32; 3]) -> [u32; 3] {
    let mut stored = [0; 3];
    for (slot, v) in [h, mesh.next(h), mesh.prev(h)].into_iter().zip(corners) {
        stored[slot as usize % 3] = v;
    }
    stored
}

/// The change of Σ `term` when the edge of `h` is flipped: the edge itself and the four edges
/// of its quadrilateral change, nothing else. Returns the new faces' normals and the terms
/// the flip would make too.
fn evaluate_flip(
    mesh: &Mesh,
    pos: &[Point],
    h: HalfEdgeId,
    term: EdgeTerm,
    now: &mut impl Current,
) -> (f64, [Vector3<f64>; 2], [f64; 5]) {
    let ([c, d], [n_cdb, n_dca], quad) = flipped_quad(mesh, pos, h);
    let p = |v: u32| pos[v as usize];
    let mut made = [term(&p(c), &p(d), &n_cdb, &n_dca), 0.0, 0.0, 0.0, 0.0];
    let mut delta = made[0] - now.term(mesh, pos, h, term);
    for (i, (e, new)) in quad.into_iter().enumerate() {
        let (u, v) = (p(mesh.origin(e)), p(mesh.target(e)));
        let other = now.normal(mesh, pos, mesh.face_of(mesh.twin(e)));
        made[i + 1] = term(&u, &v, &new, &other);
        delta += made[i + 1] - now.term(mesh, pos, e, term);
    }
    (delta, [n_cdb, n_dca], made)
}

/// What flipping `h` makes: the new edge's ends and the normals of the faces `c d b` and
/// `d c a`, and the quadrilateral's edges (from `next(h)` on), each with the normal of the
/// new face it will be in.
#[allow(clippy::type_complexity)]
fn flipped_quad(
    mesh: &Mesh,
    pos: &[Point],
    h: HalfEdgeId,
) -> ([u32; 2], [Vector3<f64>; 2], [(HalfEdgeId, Vector3<f64>); 4]) {
    let t = mesh.twin(h);
    let ([c, d, b], [_, _, a]) = mesh.flip_result(h);
    let n_cdb = normal_after_flip(mesh, pos, h, [c, d, b]);
    let n_dca = normal_after_flip(mesh, pos, t, [d, c, a]);
    let quad = [
        (mesh.next(h), n_cdb),
        (mesh.prev(h), n_dca),
        (mesh.next(t), n_dca),
        (mesh.prev(t), n_cdb),
    ];
    ([c, d], [n_cdb, n_dca], quad)
}

/// A lower bound of the change of Σ `term` when the edge of `h` is flipped: the made terms
/// at `at_least`'s lower bounds, the current ones as they are (`current`, their sum in any
/// order, or from `memo`), less an allowance far above the rounding of either sum (ten
/// terms, a few ulps each). No term is negative, so a partial sum of the made terms gives a
/// bound too: the sum stops once the bound reaches `enough`.
fn delta_at_least(
    mesh: &Mesh,
    pos: &[Point],
    h: HalfEdgeId,
    (term, at_least): (EdgeTerm, EdgeTerm),
    memo: &mut DeltaMemo,
    (enough, current): (f64, Option<f64>),
) -> f64 {
    let t = mesh.twin(h);
    let current = current.unwrap_or_else(|| {
        let quad = [h, mesh.next(h), mesh.prev(h), mesh.next(t), mesh.prev(t)];
        quad.iter().map(|&e| memo.term(mesh, pos, e, term)).sum()
    });
    let bound = |made: f64| made - current - 1e-12 * (made + current);
    let ([c, d], [n_cdb, n_dca], quad) = flipped_quad(mesh, pos, h);
    let p = |v: u32| pos[v as usize];
    let mut made = at_least(&p(c), &p(d), &n_cdb, &n_dca);
    for (e, new) in quad {
        if bound(made) >= enough {
            break;
        }
        let (u, v) = (p(mesh.origin(e)), p(mesh.target(e)));
        let other = memo.normal(mesh, pos, mesh.face_of(mesh.twin(e)));
        made += at_least(&u, &v, &new, &other);
    }
    bound(made)
}

/// The change of Σ `term` when the edge of `h` is flipped.
fn flip_delta_from(
    mesh: &Mesh,
    pos: &[Point],
    h: HalfEdgeId,
    term: EdgeTerm,
    now: &mut impl Current,
) -> f64 {
    let (delta, normals, made) = evaluate_flip(mesh, pos, h, term, now);
    now.would_make(mesh, h, normals, made);
    delta
}

/// The change of Σ `term` when the edge of `h` is flipped.
pub fn edge_flip_delta(mesh: &Mesh, pos: &[Point], h: HalfEdgeId, term: EdgeTerm) -> f64 {
    flip_delta_from(mesh, pos, h, term, &mut Fresh)
}

/// A criterion that is a sum of one term over edges; it gets `FlipCriterion` for free, so such
/// a criterion is its name and its term.
pub trait EdgeSum: Sync + Send {
    /// The name used on the command line and in reports.
    const NAME: &'static str;
    /// The energy of one edge `a b` with the normals of its two faces; never negative.
    fn term(a: &Point, b: &Point, n1: &Vector3<f64>, n2: &Vector3<f64>) -> f64;
    /// A lower bound of `term` that is cheaper to compute.
    fn term_at_least(a: &Point, b: &Point, n1: &Vector3<f64>, n2: &Vector3<f64>) -> f64;
}

impl<T: EdgeSum> FlipCriterion for T {
    fn name(&self) -> &'static str {
        T::NAME
    }
    fn energy(&self, mesh: &Mesh, pos: &[Point]) -> f64 {
        edge_energy(mesh, pos, T::term)
    }
    fn flip_delta(&self, mesh: &Mesh, pos: &[Point], h: HalfEdgeId) -> f64 {
        edge_flip_delta(mesh, pos, h, T::term)
    }
    fn flip_delta_memo(
        &self,
        mesh: &Mesh,
        pos: &[Point],
        h: HalfEdgeId,
        memo: &mut DeltaMemo,
    ) -> f64 {
        flip_delta_from(mesh, pos, h, T::term, memo)
    }
    /// The memo is not told what the flip would make, since these are not the values.
    fn flip_delta_at_least(
        &self,
        mesh: &Mesh,
        pos: &[Point],
        h: HalfEdgeId,
        memo: &mut DeltaMemo,
        enough: f64,
        gain: Option<f64>,
    ) -> Option<f64> {
        // The gain bound is the sum of the current terms.
        let terms = (T::term as EdgeTerm, T::term_at_least as EdgeTerm);
        Some(delta_at_least(mesh, pos, h, terms, memo, (enough, gain)))
    }
    /// A flip only changes the terms of its five edges, and no term is negative, so it
    /// cannot lower the energy by more than their sum.
    fn flip_gain_bound(
        &self,
        mesh: &Mesh,
        pos: &[Point],
        h: HalfEdgeId,
        memo: &mut DeltaMemo,
    ) -> Option<f64> {
        let t = mesh.twin(h);
        let quad = [h, mesh.next(h), mesh.prev(h), mesh.next(t), mesh.prev(t)];
        Some(quad.iter().map(|&e| memo.term(mesh, pos, e, T::term)).sum())
    }
    /// After the flip, each quadrilateral edge's five terms are the flip's own (the new
    /// edge's and two quadrilateral edges', the values the delta computed) and the two
    /// other edges of the face across it, which the flip leaves as they are.
    fn gain_bounds_after_flip(
        &self,
        mesh: &Mesh,
        pos: &[Point],
        h: HalfEdgeId,
        memo: &mut DeltaMemo,
    ) -> Option<[f64; 4]> {
        // `made`: the new edge, then b→c, c→a, a→d, d→b (the quadrilateral from next(h)).
        let made = memo.made_terms(h)?;
        let t = mesh.twin(h);
        let quad = [mesh.next(h), mesh.prev(h), mesh.next(t), mesh.prev(t)];
        let mut across = |i: usize| {
            let out = mesh.twin(quad[i]);
            [mesh.next(out), mesh.prev(out)].map(|e| memo.term(mesh, pos, e, T::term))
        };
        // The flipped mesh's faces are c→d→b and d→c→a; each edge's bound in the order
        // `flip_gain_bound` sums it: the edge, its next and prev, the two across.
        let sum = |terms: [f64; 5]| terms.iter().sum();
        let ([x1, y1], [x2, y2], [x3, y3], [x4, y4]) = (across(0), across(1), across(2), across(3));
        Some([
            sum([made[4], made[1], made[0], x4, y4]), // d→b
            sum([made[1], made[0], made[4], x1, y1]), // b→c
            sum([made[2], made[3], made[0], x2, y2]), // c→a
            sum([made[3], made[0], made[2], x3, y3]), // a→d
        ])
    }
}
