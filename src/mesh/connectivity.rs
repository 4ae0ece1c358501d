//! The [`Mesh`] type and its constant-time navigation.

use super::{FaceId, HalfEdgeId, VertexId, NONE};

/// Closed, consistently oriented 2-manifold triangle mesh with implicit
/// half-edges, kept valid by every edit so the reconstruction can navigate
/// it without re-checking.
///
/// Only connectivity is stored: three `u32` per half-edge-and-vertex, no
/// coordinates. Vertices not yet inserted into the surface are *isolated*.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Mesh {
    /// Origin vertex of each half-edge.
    pub(super) origin: Vec<VertexId>,
    /// Opposite half-edge of each half-edge.
    pub(super) twin: Vec<HalfEdgeId>,
    /// One outgoing half-edge per vertex, [`NONE`] when isolated.
    pub(super) out: Vec<HalfEdgeId>,
}

/// Converts a count to the next free id, panicking if the id space is exhausted.
pub(super) fn next_id(len: usize) -> u32 {
    match u32::try_from(len) {
        Ok(id) if id < NONE => id,
        _ => panic!("mesh id space exhausted ({len} elements)"),
    }
}

impl Mesh {
    /// Vertex ids range over `0..n_vertices()`, including isolated ones.
    #[inline]
    pub fn n_vertices(&self) -> usize {
        self.out.len()
    }

    /// Face ids range over `0..n_faces()`.
    #[inline]
    pub fn n_faces(&self) -> usize {
        self.origin.len() / 3
    }

    /// Number of undirected edges (each has exactly two half-edges).
    #[inline]
    pub fn n_edges(&self) -> usize {
        self.origin.len() / 2
    }

    /// Half-edge ids range over `0..n_halfedges()`.
    #[inline]
    pub fn n_halfedges(&self) -> usize {
        self.origin.len()
    }

    /// Tells whether `v` still awaits insertion into the surface.
    #[inline]
    pub fn is_isolated(&self, v: VertexId) -> bool {
        self.out[v as usize] == NONE
    }

    /// Reserves a new vertex id for a later split.
    ///
    /// # Panics
    /// If the `u32` id space is exhausted.
    pub fn add_vertex(&mut self) -> VertexId {
        let v = next_id(self.out.len());
        self.out.push(NONE);
        v
    }

    /// Corners of `f` in counter-clockwise order (a rotation may differ from
    /// the input face after edits).
    #[inline]
    pub fn face(&self, f: FaceId) -> [VertexId; 3] {
        let b = 3 * f as usize;
        [self.origin[b], self.origin[b + 1], self.origin[b + 2]]
    }

    /// All faces, indexed by face id, for export and analysis.
    pub fn faces(&self) -> Vec<[VertexId; 3]> {
        self.origin
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect()
    }

    /// Vertex `h` leaves.
    #[inline]
    pub fn origin(&self, h: HalfEdgeId) -> VertexId {
        self.origin[h as usize]
    }

    /// Vertex `h` points to.
    #[inline]
    pub fn target(&self, h: HalfEdgeId) -> VertexId {
        self.origin[self.next(h) as usize]
    }

    /// Vertex of `h`'s face that is not on `h` (the apex seen from `h`).
    #[inline]
    pub fn opposite(&self, h: HalfEdgeId) -> VertexId {
        self.origin[self.prev(h) as usize]
    }

    /// Following half-edge counter-clockwise inside the same face.
    #[inline]
    pub fn next(&self, h: HalfEdgeId) -> HalfEdgeId {
        if h % 3 == 2 {
            h - 2
        } else {
            h + 1
        }
    }

    /// Preceding half-edge inside the same face.
    #[inline]
    pub fn prev(&self, h: HalfEdgeId) -> HalfEdgeId {
        if h.is_multiple_of(3) {
            h + 2
        } else {
            h - 1
        }
    }

    /// Same edge seen from the neighbouring face (always exists: closed mesh).
    #[inline]
    pub fn twin(&self, h: HalfEdgeId) -> HalfEdgeId {
        self.twin[h as usize]
    }

    /// Face containing `h`.
    #[inline]
    pub fn face_of(&self, h: HalfEdgeId) -> FaceId {
        h / 3
    }

    /// Entry point into `v`'s star; `None` for an isolated vertex.
    #[inline]
    pub fn out_halfedge(&self, v: VertexId) -> Option<HalfEdgeId> {
        let h = self.out[v as usize];
        (h != NONE).then_some(h)
    }

    /// Half-edge `a -> b`, found by walking both stars in step, so the cost is twice the
    /// smaller degree: the carcase's v* has thousands of neighbours, and every flip near it
    /// asks.
    pub fn halfedge(&self, a: VertexId, b: VertexId) -> Option<HalfEdgeId> {
        let (mut sa, mut sb) = (self.outgoing(a), self.outgoing(b));
        loop {
            match (sa.next(), sb.next()) {
                (Some(h), _) if self.target(h) == b => return Some(h),
                (_, Some(h)) if self.target(h) == a => return Some(self.twin(h)),
                (Some(_), Some(_)) => {}
                _ => return None,
            }
        }
    }

    /// Whether `a-b` is an edge.
    pub fn has_edge(&self, a: VertexId, b: VertexId) -> bool {
        self.halfedge(a, b).is_some()
    }

    /// Number of edges (equivalently faces) around `v`; 0 when isolated.
    pub fn degree(&self, v: VertexId) -> usize {
        self.outgoing(v).count()
    }

    /// Writes the corners of `f` (half-edge `3f + i` leaves `corners[i]`).
    #[inline]
    pub(super) fn set_face(&mut self, f: FaceId, corners: [VertexId; 3]) {
        let b = 3 * f as usize;
        self.origin[b..b + 3].copy_from_slice(&corners);
    }

    /// Appends a face with unset twins and returns its id.
    pub(super) fn push_face(&mut self, corners: [VertexId; 3]) -> FaceId {
        let f = next_id(self.n_faces());
        next_id(self.origin.len() + 3);
        self.origin.extend_from_slice(&corners);
        self.twin.extend_from_slice(&[NONE; 3]);
        f
    }

    /// Makes `h` and `g` twins of each other.
    #[inline]
    pub(super) fn pair(&mut self, h: HalfEdgeId, g: HalfEdgeId) {
        self.twin[h as usize] = g;
        self.twin[g as usize] = h;
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{tetrahedron, TETRAHEDRON};
    use super::*;

    #[test]
    fn navigation_follows_the_implicit_layout() {
        let m = tetrahedron();
        for h in 0..m.n_halfedges() as u32 {
            assert_eq!(m.face_of(h), h / 3);
            assert_eq!(m.next(m.prev(h)), h);
            assert_eq!(m.next(m.next(m.next(h))), h);
            assert_eq!(m.face_of(m.next(h)), m.face_of(h));
            let f = m.face(m.face_of(h));
            assert_eq!(m.origin(h), f[(h % 3) as usize]);
            assert_eq!(m.target(h), f[((h + 1) % 3) as usize]);
            assert_eq!(m.opposite(h), f[((h + 2) % 3) as usize]);
        }
        assert_eq!(m.faces(), TETRAHEDRON.to_vec());
    }

    #[test]
    fn counts_and_isolated_vertices() {
        let mut m = Mesh::from_faces(5, &TETRAHEDRON).unwrap();
        assert_eq!((m.n_vertices(), m.n_faces()), (5, 4));
        assert_eq!((m.n_edges(), m.n_halfedges()), (6, 12));
        assert!(m.is_isolated(4) && !m.is_isolated(0));
        assert_eq!(m.out_halfedge(4), None);
        assert_eq!(m.degree(4), 0);
        assert_eq!(m.add_vertex(), 5);
        assert!(m.is_isolated(5));
        assert_eq!(m.halfedge(4, 0), None);
        assert!(m.check().is_ok());
    }

    #[test]
    fn halfedge_lookup() {
        let m = tetrahedron();
        for h in 0..m.n_halfedges() as u32 {
            assert_eq!(m.halfedge(m.origin(h), m.target(h)), Some(h));
            assert_eq!(m.degree(m.origin(h)), 3);
        }
        assert_eq!(m.halfedge(0, 0), None);
    }
}
