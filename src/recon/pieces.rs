//! The pieces a closed mesh falls into when the faces at some edges are cut away.
//!
//! On a sphere every closed curve separates, so a bridge that is a thin tube between two
//! parts of the surface cuts the mesh in two. The smaller piece hangs on the tube: attached
//! where it should not be, and sealed where it should be attached. On CGAL's man, one leg
//! hangs on a tube of six 0.32-long triangles from heel to heel (its hip sealed by a cap),
//! and the tube is the whole Hausdorff distance, 140 ‰; camel, dino, bull and armadillo
//! have such pieces too. Taking out the points round the tube's ends only moves its ends;
//! the repair takes the hanging piece out whole instead.

use crate::mesh::{FaceId, HalfEdgeId, Mesh, VertexId};

/// The faces of a mesh grouped into the pieces joined across uncut edges.
pub struct Pieces {
    /// The piece of each face; `CUT` for a face at a cut edge.
    of_face: Vec<u32>,
    /// Faces per piece.
    sizes: Vec<usize>,
}

const CUT: u32 = u32::MAX;
const UNSEEN: u32 = u32::MAX - 1;

impl Pieces {
    /// Cuts away the two faces at each edge of `edges` and groups the other faces.
    pub fn cut(mesh: &Mesh, edges: impl IntoIterator<Item = HalfEdgeId>) -> Pieces {
        let mut of_face = vec![UNSEEN; mesh.n_faces()];
        for h in edges {
            of_face[mesh.face_of(h) as usize] = CUT;
            of_face[mesh.face_of(mesh.twin(h)) as usize] = CUT;
        }
        let mut sizes = Vec::new();
        let mut stack: Vec<FaceId> = Vec::new();
        for start in 0..of_face.len() {
            if of_face[start] != UNSEEN {
                continue;
            }
            let piece = sizes.len() as u32;
            of_face[start] = piece;
            stack.push(start as FaceId);
            let mut size = 0;
            while let Some(f) = stack.pop() {
                size += 1;
                for h in 3 * f..3 * f + 3 {
                    let g = mesh.face_of(mesh.twin(h));
                    if of_face[g as usize] == UNSEEN {
                        of_face[g as usize] = piece;
                        stack.push(g);
                    }
                }
            }
            sizes.push(size);
        }
        Pieces { of_face, sizes }
    }

    /// The pieces with a face at `v`, by id.
    fn at(&self, mesh: &Mesh, v: VertexId) -> Vec<u32> {
        let mut out: Vec<u32> = mesh
            .star_faces(v)
            .map(|f| self.of_face[f as usize])
            .filter(|&p| p != CUT)
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The piece hanging on the edge of `h`: when no piece reaches both its ends, the
    /// smaller of the largest pieces at each end (the first of two of one size). `None` when
    /// a piece has a face at both ends (the edge separates nothing) or an end has none.
    pub fn hanging(&self, mesh: &Mesh, h: HalfEdgeId) -> Option<u32> {
        let (a, b) = (self.at(mesh, mesh.origin(h)), self.at(mesh, mesh.target(h)));
        if a.iter().any(|p| b.contains(p)) {
            return None;
        }
        let largest = |ps: &[u32]| ps.iter().copied().max_by_key(|&p| self.sizes[p as usize]);
        let (pa, pb) = (largest(&a)?, largest(&b)?);
        // Of two pieces of one size, the first, so that every edge of a tube picks the same.
        let key = |p: u32| (self.sizes[p as usize], p);
        Some(if key(pa) <= key(pb) { pa } else { pb })
    }

    /// The vertices of the faces of `piece`, each once, in order of first face.
    pub fn vertices(&self, mesh: &Mesh, piece: u32) -> Vec<VertexId> {
        let mut seen = vec![false; mesh.n_vertices()];
        let mut out = Vec::new();
        for (f, &p) in self.of_face.iter().enumerate() {
            if p != piece {
                continue;
            }
            for v in mesh.face(f as FaceId) {
                if !std::mem::replace(&mut seen[v as usize], true) {
                    out.push(v);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A triangular tube of `rings` rings of three vertices, capped at both ends: ring `i`
    /// is vertices `3i..3i+3`.
    fn capped_tube(rings: u32) -> Mesh {
        let mut faces = vec![[0, 2, 1]];
        for i in 0..rings - 1 {
            for k in 0..3 {
                let (a, b) = (3 * i + k, 3 * i + (k + 1) % 3);
                let (c, d) = (a + 3, b + 3);
                faces.push([a, b, d]);
                faces.push([a, d, c]);
            }
        }
        let l = 3 * (rings - 1);
        faces.push([l, l + 1, l + 2]);
        Mesh::from_faces(3 * rings as usize, &faces).unwrap()
    }

    #[test]
    fn cutting_a_tube_round_its_waist_leaves_two_pieces_and_the_smaller_hangs() {
        let mesh = capped_tube(6);
        // The edges from ring 1 to ring 2: cutting their faces parts rings 0-1 from 2-5.
        let waist: Vec<HalfEdgeId> = mesh
            .edges()
            .filter(|&h| {
                let (a, b) = (mesh.origin(h) / 3, mesh.target(h) / 3);
                a.min(b) == 1 && a.max(b) == 2
            })
            .collect();
        assert!(!waist.is_empty());
        let pieces = Pieces::cut(&mesh, waist.iter().copied());
        assert_eq!(pieces.sizes.len(), 2);
        let small = pieces
            .hanging(&mesh, waist[0])
            .expect("the waist separates");
        let mut verts = pieces.vertices(&mesh, small);
        verts.sort_unstable();
        assert_eq!(verts, vec![0, 1, 2, 3, 4, 5]);
        // Every waist edge has the same piece hanging on it.
        assert!(waist
            .iter()
            .all(|&h| pieces.hanging(&mesh, h) == Some(small)));
    }

    #[test]
    fn an_edge_whose_ends_share_a_piece_separates_nothing() {
        let mesh = capped_tube(6);
        // One edge alone: the faces round it are cut, but the rest stays one piece.
        let h = mesh.halfedge(6, 9).unwrap();
        let pieces = Pieces::cut(&mesh, [h]);
        assert_eq!(pieces.sizes.len(), 1);
        assert_eq!(pieces.hanging(&mesh, h), None);
    }
}
