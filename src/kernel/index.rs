//! An Embree BVH over a fixed triangle mesh that answers "which faces may a segment or a new
//! triangle touch" fast, plus the exact confirmation that turns those float candidates into
//! a decision. Embree is float-only and may over-report (we filter) but never misses: the box
//! query searches an enlarged sphere around the box.
//!
//! The index is a snapshot: faces changed after `build` are not seen. Callers that edit the
//! mesh batch their edits and rebuild (a flip changes the index buffer, so refitting is not
//! enough).

use cxx::UniquePtr;

use super::ffi::bridge;
use super::predicates::{
    first_improper_contact, meets_improperly_with, segment_meets_triangle, Triangle,
};
use super::separation::Separation;
use super::{p3, KernelError};
use crate::geometry::morton::space_order;
use crate::geometry::Point;

/// A BVH over the faces of a mesh as they were when it was built.
pub struct MeshIndex {
    inner: UniquePtr<bridge::MeshIndex>,
    vertices: Vec<Point>,
    faces: Vec<[u32; 3]>,
}

impl MeshIndex {
    /// Indexes `faces` over `vertices`; fails on an out-of-range face index.
    pub fn build(vertices: &[Point], faces: &[[u32; 3]]) -> Result<Self, KernelError> {
        let raw_v: Vec<bridge::P3> = vertices.iter().map(p3).collect();
        let raw_f: Vec<u32> = faces.iter().flatten().copied().collect();
        let inner = bridge::new_mesh_index(&raw_v, &raw_f)
            .map_err(|e| KernelError::Index(e.what().to_string()))?;
        Ok(MeshIndex {
            inner,
            vertices: vertices.to_vec(),
            faces: faces.to_vec(),
        })
    }

    /// The number of indexed faces.
    pub fn face_count(&self) -> usize {
        bridge::index_face_count(&self.inner)
    }

    /// The indexed face `f` as a triangle with ids.
    pub fn triangle(&self, f: u32) -> Triangle {
        Triangle::from_ids(&self.vertices, self.faces[f as usize])
    }

    /// Appends to `out` every face whose bounding box overlaps the box `lo..hi`, and
    /// possibly a few whose boxes miss it by less than the index's float slack (1e-5 of the
    /// mesh's diagonal): the C++ side already cuts Embree's sphere back to the box, by the
    /// faces' float boxes rounded outwards. Never misses one.
    pub fn box_candidates(&self, lo: &Point, hi: &Point, out: &mut Vec<u32>) {
        let start = out.len();
        bridge::index_box_query(&self.inner, &p3(lo), &p3(hi), out);
        debug_assert!(out[start..]
            .iter()
            .all(|&f| (f as usize) < self.faces.len()));
    }

    /// Appends the faces Embree's robust ray traversal finds on the segment `a b` (tnear 0,
    /// tfar 1, every hit, sorted). Float: a grazing contact may be missed, so validity
    /// decisions use [`MeshIndex::segment_is_free`] instead.
    pub fn segment_hits(&self, a: &Point, b: &Point, out: &mut Vec<u32>) {
        bridge::index_segment_query(&self.inner, &p3(a), &p3(b), out);
    }

    /// Whether the closed segment `a b` touches no face except those in `allowed` (exact).
    pub fn segment_is_free(&self, a: &Point, b: &Point, allowed: &[u32]) -> bool {
        let mut cands = Vec::new();
        self.box_candidates(&a.inf(b), &a.sup(b), &mut cands);
        cands
            .into_iter()
            .filter(|f| !allowed.contains(f))
            .all(|f| !segment_meets_triangle(a, b, &self.triangle(f)))
    }

    /// Whether the triangle with vertex ids `tri` meets the indexed faces only where the
    /// contact rule allows (shared vertices and edges), ignoring the faces in `ignore` (e.g.
    /// the ones an insertion or flip removes). Positions of ids come from the indexed
    /// vertices.
    pub fn triangle_is_free(&self, tri: [u32; 3], ignore: &[u32]) -> bool {
        let t = Triangle::from_ids(&self.vertices, tri);
        let (lo, hi) = t.bounding_box();
        let mut cands = Vec::new();
        self.box_candidates(&lo, &hi, &mut cands);
        let others: Vec<Triangle> = cands
            .into_iter()
            .filter(|f| !ignore.contains(f))
            .map(|f| self.triangle(f))
            .collect();
        first_improper_contact(&t, &others).is_none()
    }

    /// Every pair of indexed faces that meets improperly (exact), each pair once, smaller
    /// face id first: the self-intersections of the mesh.
    pub fn self_intersections(&self) -> Vec<(u32, u32)> {
        use rayon::prelude::*;
        // Faces near in space one after the other, so the tree's nodes and the triangles
        // they lead to are in cache (face ids follow insertion, which jumps about).
        let order = space_order(&self.vertices, self.faces.iter().map(|f| f[0]));
        // Each thread fills one candidate buffer and one list of pairs, and each face's float
        // filter is set up once for all its candidates: per-face vectors and filters were a
        // fifth of a 2M-face check.
        let mut pairs: Vec<(u32, u32)> = order
            .into_par_iter()
            .fold(
                || (Vec::new(), Vec::new()),
                |(mut cands, mut pairs): (Vec<u32>, Vec<(u32, u32)>), f| {
                    let f = f as u32;
                    let t = self.triangle(f);
                    let (lo, hi) = t.bounding_box();
                    cands.clear();
                    self.box_candidates(&lo, &hi, &mut cands);
                    let separation = Separation::for_triangle(&t);
                    for &g in cands.iter().filter(|&&g| g > f) {
                        if meets_improperly_with(&separation, &t, &self.triangle(g)) {
                            pairs.push((f, g));
                        }
                    }
                    (cands, pairs)
                },
            )
            .map(|(_, pairs)| pairs)
            .reduce(Vec::new, |mut a, mut b| {
                a.append(&mut b);
                a
            });
        pairs.sort_unstable();
        pairs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::triangles_meet_improperly;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random soup of small triangles in the unit cube, many of them crossing.
    fn soup(seed: u64, n: usize) -> (Vec<Point>, Vec<[u32; 3]>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut v = Vec::new();
        let mut f = Vec::new();
        for i in 0..n as u32 {
            let c = Point::new(rng.gen(), rng.gen(), rng.gen());
            for _ in 0..3 {
                let d = nalgebra::Vector3::new(
                    rng.gen_range(-0.1..0.1),
                    rng.gen_range(-0.1..0.1),
                    rng.gen_range(-0.1..0.1),
                );
                v.push(c + d);
            }
            // Every fourth triangle reuses a vertex of the previous one: shared contacts.
            if i % 4 == 3 {
                f.push([3 * i - 1, 3 * i + 1, 3 * i + 2]);
            } else {
                f.push([3 * i, 3 * i + 1, 3 * i + 2]);
            }
        }
        (v, f)
    }

    #[test]
    fn box_query_never_misses_a_candidate() {
        let (v, f) = soup(7, 400);
        let index = MeshIndex::build(&v, &f).unwrap();
        assert_eq!(index.face_count(), 400);
        for q in 0..400u32 {
            let (lo, hi) = index.triangle(q).bounding_box();
            let mut got = Vec::new();
            index.box_candidates(&lo, &hi, &mut got);
            for g in 0..400u32 {
                let (glo, ghi) = index.triangle(g).bounding_box();
                let overlap = (0..3).all(|k| glo[k] <= hi[k] && ghi[k] >= lo[k]);
                if overlap {
                    assert!(got.contains(&g), "query {q} missed face {g}");
                }
            }
        }
    }

    #[test]
    fn triangle_is_free_matches_brute_force() {
        for seed in 0..4 {
            let (v, f) = soup(seed, 300);
            let index = MeshIndex::build(&v, &f).unwrap();
            for (q, &tri) in f.iter().enumerate() {
                let t = Triangle::from_ids(&v, tri);
                let brute = f.iter().enumerate().all(|(g, &other)| {
                    g == q || !triangles_meet_improperly(&t, &Triangle::from_ids(&v, other))
                });
                assert_eq!(
                    index.triangle_is_free(tri, &[q as u32]),
                    brute,
                    "seed {seed} face {q}"
                );
            }
            let pairs = index.self_intersections();
            let mut brute = 0;
            for a in 0..f.len() {
                for b in a + 1..f.len() {
                    let (ta, tb) = (Triangle::from_ids(&v, f[a]), Triangle::from_ids(&v, f[b]));
                    brute += triangles_meet_improperly(&ta, &tb) as usize;
                }
            }
            assert_eq!(pairs.len(), brute);
            assert!(brute > 0, "the soup is meant to self-intersect");
        }
    }

    #[test]
    fn segment_queries_agree_with_exact_tests() {
        let (v, f) = soup(11, 300);
        let index = MeshIndex::build(&v, &f).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (mut total, mut missed) = (0, 0);
        for _ in 0..200 {
            let a = Point::new(rng.gen(), rng.gen(), rng.gen());
            let b = Point::new(rng.gen(), rng.gen(), rng.gen());
            let brute: Vec<u32> = (0..f.len() as u32)
                .filter(|&g| segment_meets_triangle(&a, &b, &index.triangle(g)))
                .collect();
            assert_eq!(index.segment_is_free(&a, &b, &[]), brute.is_empty());
            let mut hits = Vec::new();
            index.segment_hits(&a, &b, &mut hits);
            // Embree's float hits are a subset of the exact ones up to grazing contacts.
            for h in &hits {
                let t = index.triangle(*h);
                let near = brute.contains(h) || {
                    let (lo, hi) = t.bounding_box();
                    (0..3).all(|k| lo[k] <= a[k].max(b[k]) + 1e-6 && hi[k] >= a[k].min(b[k]) - 1e-6)
                };
                assert!(near, "Embree reported a face far from the segment");
            }
            total += brute.len();
            missed += brute.iter().filter(|g| !hits.contains(g)).count();
        }
        // Embree may miss a grazing hit (the exact path above never does), but not many.
        assert!(total > 50, "the random segments should hit faces");
        assert!(
            missed * 50 <= total,
            "Embree missed {missed} of {total} hits"
        );
    }
}
