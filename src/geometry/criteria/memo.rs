//! Remembered face normals and edge terms for the flip search of an edge-sum criterion.
//!
//! MEFA's depth-first search evaluates dozens of flips around one edge, and neighbouring
//! searches overlap, so the same normals and edge terms were computed over and over: they
//! were most of the optimisation's time. Entries are indexed by face and half-edge slot and
//! carry the vertex ids they were computed from, so an entry made stale by a flip, a split
//! or a vertex removal is recognised and recomputed: nobody has to tell the memo what
//! changed, and a hit returns exactly the value a fresh computation would (same formula,
//! same order of operations), so using it changes no decision.
//!
//! A memo is only valid for the one `pos` array it was filled with.

use super::normal;
use crate::geometry::Point;
use crate::mesh::{HalfEdgeId, Mesh};
use nalgebra::Vector3;

use super::edge_terms::EdgeTerm;

/// No face or edge has a repeated vertex, so an all-zero key is never current.
const EMPTY_FACE: [u32; 3] = [0; 3];
const EMPTY_EDGE: [u32; 4] = [0; 4];

/// Two entries per slot, the latest first: a search flips an edge and back again, so each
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

/// Face normals by face id and edge terms by half-edge id, each with its key.
#[derive(Clone, Default)]
pub struct DeltaMemo {
    normals: Vec<Ways<[u32; 3], Vector3<f64>>>,
    terms: Vec<Ways<[u32; 4], f64>>,
}

impl DeltaMemo {
    /// An empty memo; it grows to the mesh's size on first use.
    pub fn new() -> DeltaMemo {
        DeltaMemo::default()
    }

    /// The normal of face `f` (as [`normal`] of its corners).
    pub fn normal(&mut self, mesh: &Mesh, pos: &[Point], f: u32) -> Vector3<f64> {
        let key = mesh.face(f);
        if self.normals.len() <= f as usize {
            let n = mesh.n_faces().max(f as usize + 1);
            self.normals.resize(n, [(EMPTY_FACE, Vector3::zeros()); 2]);
        }
        let ways = &mut self.normals[f as usize];
        if let Some(n) = find(ways, &key) {
            return n;
        }
        let [a, b, c] = key.map(|v| pos[v as usize]);
        remember(ways, key, normal(&a, &b, &c))
    }

    /// `term` of the edge of `h` with the normals of its two faces, as the edge is now.
    pub fn term(&mut self, mesh: &Mesh, pos: &[Point], h: HalfEdgeId, term: EdgeTerm) -> f64 {
        let t = mesh.twin(h);
        let key = [
            mesh.origin(h),
            mesh.target(h),
            mesh.opposite(h),
            mesh.opposite(t),
        ];
        if self.terms.len() <= h as usize {
            let n = mesh.n_halfedges().max(h as usize + 1);
            self.terms.resize(n, [(EMPTY_EDGE, 0.0); 2]);
        }
        if let Some(v) = find(&mut self.terms[h as usize], &key) {
            return v;
        }
        let n1 = self.normal(mesh, pos, mesh.face_of(h));
        let n2 = self.normal(mesh, pos, mesh.face_of(t));
        let value = term(&pos[key[0] as usize], &pos[key[1] as usize], &n1, &n2);
        remember(&mut self.terms[h as usize], key, value)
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
        for c in [&MeanCurvature as &dyn FlipCriterion, &AngleBetweenNormals] {
            let (mut mesh, pos) = bumpy_mesh();
            let mut memo = DeltaMemo::new();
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
                } else if let Ok(u) = mesh.flip_undoable(h) {
                    undos.push(u);
                }
            }
        }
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
