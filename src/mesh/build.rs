//! Construction of a [`Mesh`] from an indexed face list.

use super::{FaceId, HalfEdgeId, Mesh, MeshError, VertexId, NONE};
use rustc_hash::FxHashMap;

impl Mesh {
    /// Builds half-edge connectivity for a closed, oriented, 2-manifold
    /// triangle list in `O(F)`, rejecting anything else with the first
    /// problem found. Vertices in `0..n_vertices` that no face uses are
    /// isolated, ready for later insertion.
    pub fn from_faces(n_vertices: usize, faces: &[[VertexId; 3]]) -> Result<Mesh, MeshError> {
        if n_vertices >= NONE as usize || faces.len() >= (NONE / 3) as usize {
            return Err(MeshError::TooLarge {
                n_vertices,
                n_faces: faces.len(),
            });
        }
        validate_faces(n_vertices, faces)?;

        let mut mesh = Mesh {
            origin: faces.iter().flatten().copied().collect(),
            twin: vec![NONE; 3 * faces.len()],
            out: vec![NONE; n_vertices],
        };
        // Fx hashing: the standard hasher was most of the time of building a 2M-face mesh.
        let mut directed: FxHashMap<(VertexId, VertexId), HalfEdgeId> =
            FxHashMap::with_capacity_and_hasher(mesh.origin.len(), Default::default());
        for h in 0..mesh.n_halfedges() as HalfEdgeId {
            let key = (mesh.origin(h), mesh.target(h));
            if let Some(&first) = directed.get(&key) {
                return Err(classify_repeat(faces, key, first / 3, h / 3));
            }
            directed.insert(key, h);
        }
        for h in 0..mesh.n_halfedges() as HalfEdgeId {
            let (a, b) = (mesh.origin(h), mesh.target(h));
            match directed.get(&(b, a)) {
                Some(&t) => mesh.twin[h as usize] = t,
                None => return Err(MeshError::BoundaryEdge { a, b }),
            }
            mesh.out[a as usize] = h;
        }
        mesh.reject_pillows()?;
        mesh.reject_pinched_vertices()?;
        Ok(mesh)
    }

    /// Two faces on the same vertices with opposite orientation are twins on
    /// all three edges: a closed two-face "pillow" that breaks edge flips.
    fn reject_pillows(&self) -> Result<(), MeshError> {
        for f in 0..self.n_faces() as FaceId {
            let g = self.face_of(self.twin(3 * f));
            if (1..3).all(|i| self.face_of(self.twin(3 * f + i)) == g) {
                return Err(MeshError::DuplicateFace {
                    first: f.min(g),
                    second: f.max(g),
                });
            }
        }
        Ok(())
    }

    /// Every vertex star must be one cycle covering all its half-edges.
    fn reject_pinched_vertices(&self) -> Result<(), MeshError> {
        let mut count = vec![0u32; self.n_vertices()];
        for &v in &self.origin {
            count[v as usize] += 1;
        }
        for v in 0..self.n_vertices() as VertexId {
            if self.degree(v) != count[v as usize] as usize {
                return Err(MeshError::NonManifoldVertex { v });
            }
        }
        Ok(())
    }
}

/// Per-face checks: indices in range and three distinct corners.
fn validate_faces(n_vertices: usize, faces: &[[VertexId; 3]]) -> Result<(), MeshError> {
    for (f, &[a, b, c]) in faces.iter().enumerate() {
        let face = f as FaceId;
        if let Some(&vertex) = [a, b, c].iter().find(|&&v| v as usize >= n_vertices) {
            return Err(MeshError::IndexOutOfRange { face, vertex });
        }
        if a == b || b == c || c == a {
            return Err(MeshError::DegenerateFace { face });
        }
    }
    Ok(())
}

/// Explains why directed edge `a -> b` occurs in both faces `first` and `second`.
fn classify_repeat(
    faces: &[[VertexId; 3]],
    (a, b): (VertexId, VertexId),
    first: FaceId,
    second: FaceId,
) -> MeshError {
    let sorted = |f: FaceId| {
        let mut s = faces[f as usize];
        s.sort_unstable();
        s
    };
    if sorted(first) == sorted(second) {
        return MeshError::DuplicateFace { first, second };
    }
    let on_edge = faces
        .iter()
        .filter(|f| f.contains(&a) && f.contains(&b))
        .count();
    if on_edge > 2 {
        MeshError::NonManifoldEdge { a, b }
    } else {
        MeshError::InconsistentOrientation { a, b }
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{torus_3x3, CUBE, OCTAHEDRON, TETRAHEDRON};
    use super::*;

    fn build(n: usize, faces: &[[u32; 3]]) -> Result<Mesh, MeshError> {
        Mesh::from_faces(n, faces)
    }

    #[test]
    fn closed_solids_build_and_check() {
        for (n, faces, e) in [
            (4, TETRAHEDRON.to_vec(), 6),
            (6, OCTAHEDRON.to_vec(), 12),
            (8, CUBE.to_vec(), 18),
            (9, torus_3x3(), 27),
        ] {
            let m = build(n, &faces).unwrap();
            m.check().unwrap();
            assert_eq!(
                (m.n_vertices(), m.n_faces(), m.n_edges()),
                (n, faces.len(), e)
            );
            assert_eq!(m.faces(), faces);
        }
    }

    #[test]
    fn empty_face_list_gives_isolated_vertices() {
        let m = build(3, &[]).unwrap();
        assert!((0..3).all(|v| m.is_isolated(v)));
        m.check().unwrap();
    }

    #[test]
    fn open_mesh_is_rejected() {
        let err = build(4, &TETRAHEDRON[..3]).unwrap_err();
        assert!(matches!(err, MeshError::BoundaryEdge { .. }), "{err}");
    }

    #[test]
    fn three_faces_on_an_edge_are_rejected() {
        let mut faces = TETRAHEDRON.to_vec();
        faces.push([0, 2, 4]);
        faces.push([4, 2, 0]);
        let err = build(5, &faces).unwrap_err();
        let ok = matches!(err, MeshError::NonManifoldEdge { a, b } if [a, b] == [0, 2] || [a, b] == [2, 0]);
        assert!(ok, "{err}");
    }

    #[test]
    fn cones_touching_at_a_vertex_are_rejected() {
        let mut faces = TETRAHEDRON.to_vec();
        faces.extend(
            TETRAHEDRON
                .iter()
                .map(|f| f.map(|v| if v == 0 { 0 } else { v + 3 })),
        );
        assert_eq!(build(7, &faces), Err(MeshError::NonManifoldVertex { v: 0 }));
    }

    #[test]
    fn flipped_face_is_rejected() {
        let mut faces = TETRAHEDRON.to_vec();
        faces[3] = [1, 3, 2];
        let err = build(4, &faces).unwrap_err();
        assert!(
            matches!(err, MeshError::InconsistentOrientation { .. }),
            "{err}"
        );
    }

    #[test]
    fn out_of_range_and_degenerate_faces_are_rejected() {
        assert_eq!(
            build(3, &TETRAHEDRON),
            Err(MeshError::IndexOutOfRange { face: 1, vertex: 3 })
        );
        let mut faces = TETRAHEDRON.to_vec();
        faces[2] = [0, 3, 0];
        assert_eq!(build(4, &faces), Err(MeshError::DegenerateFace { face: 2 }));
    }

    #[test]
    fn duplicate_faces_are_rejected() {
        let mut faces = TETRAHEDRON.to_vec();
        faces.push([2, 1, 0]);
        assert_eq!(
            build(4, &faces),
            Err(MeshError::DuplicateFace {
                first: 0,
                second: 4
            })
        );
        assert_eq!(
            build(3, &[[0, 1, 2], [0, 2, 1]]),
            Err(MeshError::DuplicateFace {
                first: 0,
                second: 1
            })
        );
    }

    #[test]
    fn too_many_vertices_is_rejected() {
        let err = build(NONE as usize, &[]).unwrap_err();
        assert!(matches!(err, MeshError::TooLarge { .. }));
    }
}
