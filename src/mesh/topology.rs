//! Topological summary of arbitrary triangle soups, for `carcase info` and
//! for evaluating reconstructions whose output may not be a valid [`Mesh`].

use super::union_find::UnionFind;
use super::{Mesh, VertexId, NONE};
use rustc_hash::FxHashMap;

/// Counts and flags describing the topology of a face list; every field is
/// defined for any input, so broken outputs can still be reported.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopologyReport {
    /// Vertices referenced by at least one face.
    pub vertices: usize,
    /// Vertex ids in range but referenced by no face.
    pub isolated_vertices: usize,
    /// Faces, including degenerate and duplicate ones.
    pub faces: usize,
    /// Distinct undirected edges (pairs of distinct vertices).
    pub edges: usize,
    /// Edges used by exactly one face.
    pub boundary_edges: usize,
    /// Edges used by more than two faces.
    pub non_manifold_edges: usize,
    /// Vertices whose faces do not form one edge-connected fan, plus repeated
    /// corners of degenerate faces. Fans are joined across any edge at the
    /// vertex, non-manifold edges included, so a vertex is flagged for being
    /// pinched, not for merely touching a non-manifold edge.
    pub non_manifold_vertices: usize,
    /// Every edge with exactly two faces is used once in each direction.
    pub oriented: bool,
    /// Face groups connected through shared vertices (isolated vertices are
    /// not components).
    pub components: usize,
    /// `vertices - edges + faces`.
    pub euler: i64,
    /// No boundary edges.
    pub closed: bool,
    /// No non-manifold edges or vertices.
    pub manifold: bool,
    /// Total genus (summed over components); only when closed, manifold and
    /// oriented, where it equals `(2 * components - euler) / 2`.
    pub genus: Option<i64>,
}

impl TopologyReport {
    /// The target of the reconstruction: one closed, oriented, manifold
    /// sphere.
    pub fn is_closed_genus0_manifold(&self) -> bool {
        self.closed
            && self.manifold
            && self.oriented
            && self.components == 1
            && self.genus == Some(0)
    }
}

impl Mesh {
    /// Report computed independently of the half-edge structure, from the
    /// face list, so it doubles as a cross-check of the mesh.
    pub fn topology(&self) -> TopologyReport {
        analyze(self.n_vertices(), &self.faces())
    }
}

/// Incidences of one undirected edge `(lo, hi)`.
#[derive(Debug, Clone, Copy)]
struct EdgeUse {
    /// Faces using the edge, degenerate ones included.
    uses: u32,
    /// Uses in direction `lo -> hi`.
    forward: u32,
    /// First non-degenerate face on the edge, [`NONE`] if none yet.
    first: u32,
}

/// Analyses any face list (open, non-manifold, badly oriented, duplicated or
/// degenerate faces, out-of-range ids) in `O(F)` expected time. Vertex ids
/// range over `0..max(n_vertices, largest id + 1)`.
///
/// # Panics
/// If `3 * faces.len()` does not fit in `u32`.
pub fn analyze(n_vertices: usize, faces: &[[VertexId; 3]]) -> TopologyReport {
    let n = faces
        .iter()
        .flatten()
        .map(|&v| v as usize + 1)
        .max()
        .unwrap_or(0)
        .max(n_vertices);
    let mut first_face_at = vec![NONE; n];
    let mut pinched = vec![false; n];
    let mut components = UnionFind::new(faces.len());
    let mut corners = UnionFind::new(3 * faces.len());
    let mut edges: FxHashMap<(VertexId, VertexId), EdgeUse> =
        FxHashMap::with_capacity_and_hasher(2 * faces.len(), Default::default());

    for (f, face) in faces.iter().enumerate() {
        let f = f as u32;
        for &v in face {
            match first_face_at[v as usize] {
                NONE => first_face_at[v as usize] = f,
                g => components.union(f, g),
            }
        }
        let degenerate = face[0] == face[1] || face[1] == face[2] || face[2] == face[0];
        if degenerate {
            let repeated = if face[1] == face[2] { face[1] } else { face[0] };
            pinched[repeated as usize] = true;
        }
        for i in 0..3 {
            let (a, b) = (face[i], face[(i + 1) % 3]);
            if a == b {
                continue;
            }
            let e = edges.entry((a.min(b), a.max(b))).or_insert(EdgeUse {
                uses: 0,
                forward: 0,
                first: NONE,
            });
            e.uses += 1;
            e.forward += u32::from(a < b);
            if degenerate {
                continue;
            }
            match e.first {
                NONE => e.first = f,
                g => {
                    corners.union(corner(faces, f, a), corner(faces, g, a));
                    corners.union(corner(faces, f, b), corner(faces, g, b));
                }
            }
        }
    }

    let mut fan_at = vec![NONE; n];
    for (f, face) in faces.iter().enumerate() {
        if face[0] == face[1] || face[1] == face[2] || face[2] == face[0] {
            continue;
        }
        for (i, &v) in face.iter().enumerate() {
            let root = corners.find(3 * f as u32 + i as u32);
            match fan_at[v as usize] {
                NONE => fan_at[v as usize] = root,
                r if r != root => pinched[v as usize] = true,
                _ => {}
            }
        }
    }

    let vertices = first_face_at.iter().filter(|&&f| f != NONE).count();
    let n_components = (0..faces.len() as u32)
        .filter(|&f| components.find(f) == f)
        .count();
    let boundary_edges = edges.values().filter(|e| e.uses == 1).count();
    let non_manifold_edges = edges.values().filter(|e| e.uses > 2).count();
    let oriented = edges.values().all(|e| e.uses != 2 || e.forward == 1);
    let non_manifold_vertices = pinched.iter().filter(|&&p| p).count();
    let euler = vertices as i64 - edges.len() as i64 + faces.len() as i64;
    let closed = boundary_edges == 0;
    let manifold = non_manifold_edges == 0 && non_manifold_vertices == 0;
    let genus = (closed && manifold && oriented).then(|| (2 * n_components as i64 - euler) / 2);
    TopologyReport {
        vertices,
        isolated_vertices: n - vertices,
        faces: faces.len(),
        edges: edges.len(),
        boundary_edges,
        non_manifold_edges,
        non_manifold_vertices,
        oriented,
        components: n_components,
        euler,
        closed,
        manifold,
        genus,
    }
}

/// Corner id (`3f + i`) of vertex `v` in non-degenerate face `f`.
fn corner(faces: &[[VertexId; 3]], f: u32, v: VertexId) -> u32 {
    let i = faces[f as usize].iter().position(|&w| w == v).unwrap_or(0);
    3 * f + i as u32
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{torus_3x3, CUBE, OCTAHEDRON, TETRAHEDRON};
    use super::*;

    #[test]
    fn closed_solids_are_spheres() {
        for (n, faces) in [(4, &TETRAHEDRON[..]), (6, &OCTAHEDRON[..]), (8, &CUBE[..])] {
            let r = analyze(n, faces);
            assert!(r.is_closed_genus0_manifold(), "{r:?}");
            assert_eq!((r.vertices, r.euler, r.non_manifold_vertices), (n, 2, 0));
            assert_eq!(Mesh::from_faces(n, faces).unwrap().topology(), r);
        }
    }

    #[test]
    fn cube_with_a_hole() {
        let r = analyze(8, &CUBE[1..]);
        let expected = TopologyReport {
            vertices: 8,
            isolated_vertices: 0,
            faces: 11,
            edges: 18,
            boundary_edges: 3,
            non_manifold_edges: 0,
            non_manifold_vertices: 0,
            oriented: true,
            components: 1,
            euler: 1,
            closed: false,
            manifold: true,
            genus: None,
        };
        assert_eq!(r, expected);
    }

    #[test]
    fn two_disjoint_tetrahedra() {
        let mut faces = TETRAHEDRON.to_vec();
        faces.extend(TETRAHEDRON.iter().map(|f| f.map(|v| v + 4)));
        let r = analyze(10, &faces);
        assert_eq!((r.components, r.euler, r.genus), (2, 4, Some(0)));
        assert_eq!((r.vertices, r.isolated_vertices), (8, 2));
        assert!(!r.is_closed_genus0_manifold());
    }

    #[test]
    fn torus_has_genus_one() {
        let faces = torus_3x3();
        let r = analyze(9, &faces);
        assert_eq!((r.vertices, r.edges, r.faces, r.euler), (9, 27, 18, 0));
        assert_eq!(r.genus, Some(1));
        assert!(r.closed && r.manifold && r.oriented);
        assert_eq!(Mesh::from_faces(9, &faces).unwrap().topology(), r);
    }

    #[test]
    fn three_faces_on_an_edge() {
        let r = analyze(5, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
        assert_eq!((r.edges, r.non_manifold_edges, r.boundary_edges), (7, 1, 6));
        assert_eq!(r.non_manifold_vertices, 0);
        assert!(!r.manifold && !r.closed && r.genus.is_none());
    }

    #[test]
    fn cones_touching_at_a_vertex() {
        let mut faces = TETRAHEDRON.to_vec();
        faces.extend(
            TETRAHEDRON
                .iter()
                .map(|f| f.map(|v| if v == 0 { 0 } else { v + 3 })),
        );
        let r = analyze(7, &faces);
        assert_eq!((r.non_manifold_vertices, r.non_manifold_edges), (1, 0));
        assert_eq!((r.components, r.closed, r.manifold), (1, true, false));
        assert_eq!(r.genus, None);
    }

    #[test]
    fn flipped_and_duplicate_faces_break_orientation() {
        let mut faces = TETRAHEDRON.to_vec();
        faces[3] = [1, 3, 2];
        let r = analyze(4, &faces);
        assert!(!r.oriented && r.closed && r.manifold);
        assert_eq!(r.genus, None);

        let r = analyze(3, &[[0, 1, 2], [0, 1, 2]]);
        assert!(!r.oriented && r.closed);
    }

    #[test]
    fn degenerate_and_out_of_range_faces() {
        let r = analyze(2, &[[0, 0, 1], [3, 3, 3]]);
        assert_eq!((r.vertices, r.isolated_vertices, r.faces), (3, 1, 2));
        assert_eq!((r.edges, r.non_manifold_vertices), (1, 2));
        assert!(!r.manifold);
    }

    #[test]
    fn empty_soup() {
        let r = analyze(3, &[]);
        assert_eq!((r.vertices, r.isolated_vertices, r.components), (0, 3, 0));
        assert_eq!(r.genus, Some(0));
        assert!(!r.is_closed_genus0_manifold());
    }
}
