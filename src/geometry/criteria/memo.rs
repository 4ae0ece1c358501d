//! Remembered face normals and edge terms for the flip search of an edge-sum criterion.
//!
//! MEFA's depth-first search evaluates dozens of flips around one edge, and neighbouring
//! searches overlap, so the same normals and edge terms were computed over and over: they
//! were most of the optimisation's time. Entries are found by face and half-edge id and
//! carry the vertex ids they were computed from, so an entry made stale by a flip, a split
//! or a vertex removal is recognised and recomputed: nobody has to tell the memo what
//! changed, and a hit returns exactly the value a fresh computation would (same formula,
//! same order of operations), so using it changes no decision.
//!
//! A memo is only valid for the one `pos` array and the one criterion it was filled with.

use super::normal;
use crate::geometry::Point;
use crate::mesh::{HalfEdgeId, Mesh};
use nalgebra::Vector3;

use super::edge_terms::{stored_after_flip, EdgeTerm};

/// No face or edge has a repeated vertex, so an all-zero key is never current.
const EMPTY_FACE: [u32; 3] = [0; 3];
const EMPTY_EDGE: [u32; 4] = [0; 4];

/// Sets of entries, chosen by face or half-edge id modulo their number: a bounded cache, not
/// a table of the mesh, so a memo costs the same few megabytes at any n (one per thread in
/// the parallel search) and its entries stay in cache. The key alone determines the value,
/// so sharing a set between ids only costs misses.
const NORMAL_SETS: usize = 1 << 15;
const TERM_SETS: usize = 1 << 16;

/// Two entries per set, the latest first: a search flips an edge and back again, so each
/// slot alternates between two keys, and one entry would lose the other on every visit.
type Ways<K, V> = [(K, V); 2];

/// The value remembered for `key`, moved to the front; `None` on a miss.
#[inline]
fn find<K: PartialEq, V: Copy>(ways: &mut Ways<K, V>, key: &K) -> Option<V> {
    if ways[0].0 == *key {
        return Some(ways[0].1);
    }
    if ways[1].0 == *key {
        ways.swap(0, 1);
        return Some(ways[0].1);
    }
    None
}

/// Remembers `value` for `key` in front, dropping the older entry.
#[inline]
fn remember<K: Copy, V: Copy>(ways: &mut Ways<K, V>, key: K, value: V) -> V {
    ways[1] = ways[0];
    ways[0] = (key, value);
    value
}

/// What an edge term depends on: the edge's ends and the third corners of its two faces.
fn key_of(mesh: &Mesh, h: HalfEdgeId) -> [u32; 4] {
    let t = mesh.twin(h);
    [
        mesh.origin(h),
        mesh.target(h),
        mesh.opposite(h),
        mesh.opposite(t),
    ]
}

/// Face normals by face id and edge terms by half-edge id, each with its key.
#[derive(Clone)]
pub struct DeltaMemo {
    normals: Vec<Ways<[u32; 3], Vector3<f64>>>,
    terms: Vec<Ways<[u32; 4], f64>>,
    sets: (usize, usize),
    /// What the last flip evaluated would make, with the keys it would have.
    made: Option<Made>,
}

/// The values a flip's delta computed for the mesh after it, keyed as they will be.
#[derive(Clone)]
struct Made {
    h: HalfEdgeId,
    normals: [([u32; 3], Vector3<f64>); 2],
    terms: [([u32; 4], f64); 5],
}

impl Default for DeltaMemo {
    fn default() -> Self {
        DeltaMemo::new()
    }
}

impl DeltaMemo {
    /// An empty memo; its sets are allocated on first use.
    pub fn new() -> DeltaMemo {
        DeltaMemo::with_sets(NORMAL_SETS, TERM_SETS)
    }

    /// Set counts are powers of two, so a set is found by a mask, not a division (the
    /// search looks up hundreds of millions of entries).
    fn with_sets(normals: usize, terms: usize) -> DeltaMemo {
        assert!(normals.is_power_of_two() && terms.is_power_of_two());
        DeltaMemo {
            normals: Vec::new(),
            terms: Vec::new(),
            sets: (normals, terms),
            made: None,
        }
    }

    /// The normal of face `f` (as [`normal`] of its corners).
    pub fn normal(&mut self, mesh: &Mesh, pos: &[Point], f: u32) -> Vector3<f64> {
        let key = mesh.face(f);
        let ways = self.normal_ways(f);
        if let Some(n) = find(ways, &key) {
            return n;
        }
        let [a, b, c] = key.map(|v| pos[v as usize]);
        remember(ways, key, normal(&a, &b, &c))
    }

    /// Notes what flipping `h` would make (`normals`: of `face_of(h)` and `face_of(twin(h))`;
    /// `terms`: of the new edge, then of the quadrilateral's edges from `next(h)` on), for
    /// [`flipped`](Self::flipped) to remember should the flip be made.
    pub(super) fn would_make(
        &mut self,
        mesh: &Mesh,
        h: HalfEdgeId,
        normals: [Vector3<f64>; 2],
        terms: [f64; 5],
    ) {
        let t = mesh.twin(h);
        let [a, b, c, d] = key_of(mesh, h);
        let across = |e: HalfEdgeId| mesh.opposite(mesh.twin(e));
        let after = |f: HalfEdgeId, corners: [u32; 3]| stored_after_flip(mesh, f, corners);
        self.made = Some(Made {
            h,
            normals: [
                (after(h, [c, d, b]), normals[0]),
                (after(t, [d, c, a]), normals[1]),
            ],
            terms: [
                ([c, d, b, a], terms[0]),
                ([b, c, d, across(mesh.next(h))], terms[1]),
                ([c, a, d, across(mesh.prev(h))], terms[2]),
                ([a, d, c, across(mesh.next(t))], terms[3]),
                ([d, b, c, across(mesh.prev(t))], terms[4]),
            ],
        });
    }

    /// Remembers what the flip of `h`, just made, made, if its delta was the last one
    /// evaluated; every value goes in only under the key the mesh now has for its slot.
    pub fn flipped(&mut self, mesh: &Mesh, h: HalfEdgeId) {
        let Some(made) = self.made.take().filter(|m| m.h == h) else {
            return;
        };
        let t = mesh.twin(h);
        for (f, (key, n)) in [mesh.face_of(h), mesh.face_of(t)]
            .into_iter()
            .zip(made.normals)
        {
            let ways = self.normal_ways(f);
            if mesh.face(f) == key && find(ways, &key).is_none() {
                remember(ways, key, n);
            }
        }
        // The new edge from both sides (a term is symmetric), then the quadrilateral's edges
        // in their new slots.
        let slots = [h, mesh.prev(h), mesh.next(t), mesh.prev(t), mesh.next(h)];
        let (new_edge, _) = made.terms[0];
        let twin_key = [new_edge[1], new_edge[0], new_edge[3], new_edge[2]];
        let entries = slots
            .into_iter()
            .zip(made.terms)
            .chain([(t, (twin_key, made.terms[0].1))]);
        for (e, (key, value)) in entries {
            let ways = self.term_ways(e);
            if key_of(mesh, e) == key && find(ways, &key).is_none() {
                remember(ways, key, value);
            }
        }
    }

    /// The terms the last delta evaluated found flipping `h` would make (the new edge's,
    /// then the quadrilateral's from `next(h)` on), if that delta was of `h`.
    pub(super) fn made_terms(&self, h: HalfEdgeId) -> Option<[f64; 5]> {
        let made = self.made.as_ref().filter(|m| m.h == h)?;
        Some(made.terms.map(|(_, v)| v))
    }

    /// `term` of the edge of `h` with the normals of its two faces, as the edge is now.
    pub fn term(&mut self, mesh: &Mesh, pos: &[Point], h: HalfEdgeId, term: EdgeTerm) -> f64 {
        let t = mesh.twin(h);
        let key = key_of(mesh, h);
        if let Some(v) = find(self.term_ways(h), &key) {
            return v;
        }
        let n1 = self.normal(mesh, pos, mesh.face_of(h));
        let n2 = self.normal(mesh, pos, mesh.face_of(t));
        let value = term(&pos[key[0] as usize], &pos[key[1] as usize], &n1, &n2);
        remember(self.term_ways(h), key, value)
    }

    fn normal_ways(&mut self, f: u32) -> &mut Ways<[u32; 3], Vector3<f64>> {
        if self.normals.is_empty() {
            self.normals = vec![[(EMPTY_FACE, Vector3::zeros()); 2]; self.sets.0];
        }
        &mut self.normals[f as usize & (self.sets.0 - 1)]
    }

    fn term_ways(&mut self, h: HalfEdgeId) -> &mut Ways<[u32; 4], f64> {
        if self.terms.is_empty() {
            self.terms = vec![[(EMPTY_EDGE, 0.0); 2]; self.sets.1];
        }
        &mut self.terms[h as usize & (self.sets.1 - 1)]
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::bumpy_mesh;
    use super::super::{AngleBetweenNormals, FlipCriterion, MeanCurvature};
    use super::*;

    /// Every flippable edge's delta through the memo has the bits of a fresh computation.
    fn assert_memo_agrees(c: &dyn FlipCriterion, mesh: &Mesh, pos: &[Point], memo: &mut DeltaMemo) {
        for h in 0..mesh.n_halfedges() as u32 {
            if mesh.can_flip(h) {
                let (fresh, remembered) = (
                    c.flip_delta(mesh, pos, h),
                    c.flip_delta_memo(mesh, pos, h, memo),
                );
                assert_eq!(fresh.to_bits(), remembered.to_bits(), "edge {h}");
            }
        }
    }

    #[test]
    fn stale_entries_are_recomputed_through_flips_and_unflips() {
        let criteria = [&MeanCurvature as &dyn FlipCriterion, &AngleBetweenNormals];
        // Tiny memos too, where faces and half-edges share sets.
        let sizes = [(NORMAL_SETS, TERM_SETS), (4, 8)];
        for (c, sets) in criteria.into_iter().flat_map(|c| sizes.map(|s| (c, s))) {
            let (mut mesh, pos) = bumpy_mesh();
            let mut memo = DeltaMemo::with_sets(sets.0, sets.1);
            let mut undos = Vec::new();
            let mut state = 12345u64;
            for step in 0..300 {
                assert_memo_agrees(c, &mesh, &pos, &mut memo);
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let h = (state >> 33) as u32 % mesh.n_halfedges() as u32;
                if step % 3 == 2 && !undos.is_empty() {
                    mesh.unflip(&undos.pop().unwrap());
                } else if mesh.can_flip(h) {
                    // Half the flips after evaluating them, so their values are remembered.
                    if step % 2 == 0 {
                        c.flip_delta_memo(&mesh, &pos, h, &mut memo);
                    }
                    undos.push(mesh.flip_undoable(h).unwrap());
                    memo.flipped(&mesh, h);
                }
            }
        }
    }

    #[test]
    fn bounds_read_before_a_flip_have_the_bits_of_those_after_it() {
        let criteria = [&MeanCurvature as &dyn FlipCriterion, &AngleBetweenNormals];
        let mut compared = 0;
        for c in criteria {
            let (mut mesh, pos) = bumpy_mesh();
            let mut memo = DeltaMemo::new();
            for h in 0..mesh.n_halfedges() as u32 {
                if !mesh.can_flip(h) {
                    continue;
                }
                c.flip_delta_memo(&mesh, &pos, h, &mut memo);
                let before = c.gain_bounds_after_flip(&mesh, &pos, h, &mut memo).unwrap();
                let undo = mesh.flip_undoable(h).unwrap();
                // A fresh memo, so nothing the delta remembered can make the two agree.
                let mut fresh = DeltaMemo::new();
                let t = mesh.twin(h);
                for (i, e) in [mesh.next(h), mesh.prev(h), mesh.next(t), mesh.prev(t)]
                    .into_iter()
                    .enumerate()
                {
                    let after = c.flip_gain_bound(&mesh, &pos, e, &mut fresh).unwrap();
                    assert_eq!(before[i].to_bits(), after.to_bits(), "edge {h}, {i}");
                    compared += 1;
                }
                mesh.unflip(&undo);
                // Without the delta of `h` just before, there is nothing to read.
                c.flip_delta_memo(&mesh, &pos, mesh.next(h), &mut memo);
                assert!(c
                    .gain_bounds_after_flip(&mesh, &pos, h, &mut memo)
                    .is_none());
            }
        }
        assert!(compared > 100, "{compared}");
    }

    #[test]
    fn gain_bound_is_never_below_a_flips_gain() {
        let (mesh, pos) = bumpy_mesh();
        let mut memo = DeltaMemo::new();
        let mut tested = 0;
        for h in 0..mesh.n_halfedges() as u32 {
            if mesh.can_flip(h) {
                let bound = MeanCurvature
                    .flip_gain_bound(&mesh, &pos, h, &mut memo)
                    .unwrap();
                assert!(
                    -MeanCurvature.flip_delta(&mesh, &pos, h) <= bound,
                    "edge {h}"
                );
                tested += 1;
            }
        }
        assert!(tested > 10);
    }
}
