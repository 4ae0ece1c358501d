//! What changed between two versions of one mesh, for the callers that redo work only where
//! the mesh changed.

use super::{FaceId, HalfEdgeId, Mesh, VertexId};

impl Mesh {
    /// The corners of face slot `f`, if the mesh has that many faces.
    fn slot(&self, f: FaceId) -> Option<[VertexId; 3]> {
        ((f as usize) < self.n_faces()).then(|| self.face(f))
    }

    /// The face slots whose corners differ between `before` and `self`: faces made,
    /// changed, removed, or moved to another slot (a slot only one of them has counts).
    pub fn changed_faces(&self, before: &Mesh) -> Vec<FaceId> {
        let slots = before.n_faces().max(self.n_faces()) as FaceId;
        (0..slots)
            .filter(|&f| before.slot(f) != self.slot(f))
            .collect()
    }

    /// Marks (by vertex id) the corners of every face slot whose corners differ between
    /// `before` and `self` ([`Mesh::changed_faces`]). A vertex left unmarked has the same
    /// faces in both, at the same slots, so the same half-edge ids around it.
    pub fn changed_vertices(&self, before: &Mesh) -> Vec<bool> {
        let mut changed = vec![false; before.n_vertices().max(self.n_vertices())];
        for f in self.changed_faces(before) {
            for v in before.slot(f).into_iter().chain(self.slot(f)).flatten() {
                changed[v as usize] = true;
            }
        }
        changed
    }

    /// The triangles `before` has and `self` has not, then those `self` has and `before` has
    /// not, each as its sorted corners: what an edit replaced, without the faces it only
    /// moved to another slot (a vertex removal fills the gap it leaves with the last face).
    pub fn replaced_triangles(&self, before: &Mesh) -> (Vec<[VertexId; 3]>, Vec<[VertexId; 3]>) {
        let changed = self.changed_faces(before);
        let corners = |m: &Mesh| {
            let mut out: Vec<[VertexId; 3]> = changed
                .iter()
                .filter_map(|&f| m.slot(f))
                .map(|mut c| {
                    c.sort_unstable();
                    c
                })
                .collect();
            out.sort_unstable();
            out
        };
        let (was, now) = (corners(before), corners(self));
        let only = |x: &[[VertexId; 3]], y: &[[VertexId; 3]]| {
            x.iter()
                .filter(|c| y.binary_search(c).is_err())
                .copied()
                .collect()
        };
        (only(&was, &now), only(&now, &was))
    }

    /// The edges at the vertices marked in `marked`, each once, by its smaller half-edge
    /// (as [`Mesh::edges`] gives it).
    pub fn edges_at(&self, marked: &[bool]) -> Vec<HalfEdgeId> {
        let mut out = Vec::new();
        for v in (0..marked.len() as VertexId).filter(|&v| marked[v as usize]) {
            for h in self.outgoing(v) {
                let w = self.target(h);
                // An edge with both ends marked is listed from its smaller end.
                if !marked[w as usize] || v < w {
                    out.push(h.min(self.twin(h)));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::octahedron;

    #[test]
    fn a_flip_changes_the_four_corners_of_its_quadrilateral() {
        let before = octahedron();
        let mut m = before.clone();
        assert!(m.changed_vertices(&before).iter().all(|&c| !c));
        let h = m.halfedge(0, 2).unwrap();
        let quad = [0, 2, m.opposite(h), m.opposite(m.twin(h))];
        m.flip(h).unwrap();
        let changed = m.changed_vertices(&before);
        for v in 0..6 {
            assert_eq!(changed[v as usize], quad.contains(&v), "vertex {v}");
        }
        // The edges at the four, each once: all but the one between the other two vertices.
        let listed = m.edges_at(&changed);
        let mut want: Vec<u32> = m
            .edges()
            .filter(|&h| changed[m.origin(h) as usize] || changed[m.target(h) as usize])
            .collect();
        let mut got = listed.clone();
        got.sort_unstable();
        want.sort_unstable();
        assert_eq!(got, want);
        assert_eq!(listed.len(), 11);
    }

    /// The octahedron, and it with vertex 0 flipped down to degree 3 and removed, which moves
    /// a face to another slot.
    fn without_vertex_0() -> (super::Mesh, super::Mesh) {
        let before = octahedron();
        let mut m = before.clone();
        let h = m.outgoing(0).next().unwrap();
        m.flip(h).unwrap();
        let r = m.remove_vertex(0).unwrap();
        assert!(!r.moved.is_empty(), "the tests need a face moved");
        (before, m)
    }

    #[test]
    fn a_removed_vertex_and_the_faces_moved_to_other_slots_are_changed() {
        let (before, m) = without_vertex_0();
        let changed = m.changed_vertices(&before);
        assert!(changed[0]);
        assert!(m.is_isolated(0));
        // Every vertex whose faces differ is marked: compare the faces at each vertex.
        for v in 1..6u32 {
            let faces = |mesh: &super::Mesh| {
                let mut f: Vec<[u32; 3]> = (0..mesh.n_faces() as u32)
                    .map(|f| mesh.face(f))
                    .filter(|c| c.contains(&v))
                    .collect();
                f.sort_unstable();
                f
            };
            if faces(&before) != faces(&m) {
                assert!(changed[v as usize], "vertex {v}");
            }
        }
    }

    #[test]
    fn replaced_triangles_leave_out_the_faces_only_moved() {
        let (before, m) = without_vertex_0();
        let (gone, made) = m.replaced_triangles(&before);
        let set = |mesh: &super::Mesh| {
            let mut f: Vec<[u32; 3]> = (0..mesh.n_faces() as u32)
                .map(|f| {
                    let mut c = mesh.face(f);
                    c.sort_unstable();
                    c
                })
                .collect();
            f.sort_unstable();
            f
        };
        let (was, now) = (set(&before), set(&m));
        let want_gone: Vec<[u32; 3]> = was.iter().filter(|c| !now.contains(c)).copied().collect();
        let want_made: Vec<[u32; 3]> = now.iter().filter(|c| !was.contains(c)).copied().collect();
        assert_eq!(gone, want_gone);
        assert_eq!(made, want_made);
        // The four faces at 0 went; the flip made one face without 0, the removal one more.
        assert_eq!((gone.len(), made.len()), (4, 2));
        assert!(gone.iter().all(|c| c.contains(&0)));
        assert!(m.replaced_triangles(&m).0.is_empty());
    }
}
