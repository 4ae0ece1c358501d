//! Edge flips: the only edit the optimisation phase performs.
//!
//! Flipping `h = a -> b`, with faces `(a, b, c)` and `(b, a, d)`, replaces
//! diagonal `a-b` of quad `a d b c` by `c-d`, giving `(c, d, b)` and
//! `(d, c, a)`. Both face ids and all six half-edge ids are reused: the new
//! edge `c -> d` takes slot `h` and `d -> c` takes slot `twin(h)`.

use super::{FlipError, HalfEdgeId, Mesh, VertexId};

/// What [`Mesh::unflip`] needs: the six half-edge slots of the quadrilateral with their
/// origins and twins, and the star anchors of its four vertices, as before the flip.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FlipUndo {
    slots: [HalfEdgeId; 6],
    origins: [VertexId; 6],
    twins: [HalfEdgeId; 6],
    outs: [(VertexId, HalfEdgeId); 4],
}

impl Mesh {
    /// Whether [`flip`](Self::flip) would succeed, i.e. `c-d` is not yet an edge.
    pub fn can_flip(&self, h: HalfEdgeId) -> bool {
        self.flip_check(h).is_ok()
    }

    /// Triangles the flip of `h` would create, `(c, d, b)` for `face_of(h)`
    /// and `(d, c, a)` for `face_of(twin(h))`, each starting with the new
    /// edge and oriented like the mesh, so geometry can be judged before
    /// committing. Nothing is changed and no validity check is made.
    pub fn flip_result(&self, h: HalfEdgeId) -> ([VertexId; 3], [VertexId; 3]) {
        let t = self.twin(h);
        let (a, b) = (self.origin(h), self.origin(t));
        let (c, d) = (self.opposite(h), self.opposite(t));
        ([c, d, b], [d, c, a])
    }

    /// Flips the edge of `h` and returns the new half-edge `c -> d`, which
    /// is `h` itself (its face is still `face_of(h)`); `twin(h)` becomes
    /// `d -> c`. Refused, leaving the mesh unchanged, when `c-d` exists.
    pub fn flip(&mut self, h: HalfEdgeId) -> Result<HalfEdgeId, FlipError> {
        self.flip_check(h)?;
        self.rewire(h);
        Ok(h)
    }

    /// The flip itself, once `flip_check` has passed.
    fn rewire(&mut self, h: HalfEdgeId) {
        let t = self.twin(h);
        let (hn, hp, tn, tp) = (self.next(h), self.prev(h), self.next(t), self.prev(t));
        let (a, b, c, d) = (
            self.origin(h),
            self.origin(t),
            self.origin(hp),
            self.origin(tp),
        );
        let (x_bc, x_ca) = (self.twin(hn), self.twin(hp));
        let (y_ad, y_db) = (self.twin(tn), self.twin(tp));
        for (slot, v) in [(h, c), (hn, d), (hp, b), (t, d), (tn, c), (tp, a)] {
            self.origin[slot as usize] = v;
        }
        self.pair(hn, y_db); // d->b
        self.pair(hp, x_bc); // b->c
        self.pair(tn, x_ca); // c->a
        self.pair(tp, y_ad); // a->d
        self.set_out([(a, tp), (b, hp), (c, h), (d, t)]);
    }

    /// Flips like [`flip`](Self::flip) and returns what [`unflip`](Self::unflip) needs to
    /// restore the mesh exactly, ids included (a second flip restores the triangles but swaps
    /// the two face ids, which searches holding half-edge ids cannot afford).
    pub fn flip_undoable(&mut self, h: HalfEdgeId) -> Result<FlipUndo, FlipError> {
        self.flip_check(h)?;
        Ok(self.flip_undoable_unchecked(h))
    }

    /// [`flip_undoable`](Self::flip_undoable) for a caller that has just seen
    /// [`can_flip`](Self::can_flip) hold: the edge-existence walk is the costly part of a
    /// trial flip, and the flip search would otherwise walk twice (3 % of a 100k sphere's
    /// optimisation). Flipping where the new edge exists would break the mesh; debug builds
    /// check.
    pub fn flip_undoable_unchecked(&mut self, h: HalfEdgeId) -> FlipUndo {
        debug_assert!(self.flip_check(h).is_ok(), "flip of {h} refused");
        let t = self.twin(h);
        let slots = [h, self.next(h), self.prev(h), t, self.next(t), self.prev(t)];
        let mut undo = FlipUndo {
            slots,
            origins: slots.map(|e| self.origin[e as usize]),
            twins: slots.map(|e| self.twin[e as usize]),
            outs: [(0, 0); 4],
        };
        undo.outs = [slots[0], slots[1], slots[2], slots[5]].map(|e| {
            let v = self.origin[e as usize];
            (v, self.out[v as usize])
        });
        self.rewire(h);
        undo
    }

    /// Restores the mesh as it was before the flip `undo` came from; flips made after it
    /// must have been undone first.
    pub fn unflip(&mut self, undo: &FlipUndo) {
        for i in 0..6 {
            let e = undo.slots[i] as usize;
            self.origin[e] = undo.origins[i];
        }
        for i in 0..6 {
            self.pair(undo.slots[i], undo.twins[i]);
        }
        for (v, o) in undo.outs {
            self.out[v as usize] = o;
        }
    }

    fn flip_check(&self, h: HalfEdgeId) -> Result<(), FlipError> {
        let (c, d) = (self.opposite(h), self.opposite(self.twin(h)));
        if c == d || self.has_edge(c, d) {
            Err(FlipError::EdgeExists { c, d })
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{
        all_fixtures, canonical_faces, octahedron, same_cycle, tetrahedron,
    };
    use super::*;

    #[test]
    fn tetrahedron_refuses_every_flip() {
        let mut m = tetrahedron();
        let before = m.clone();
        for h in 0..m.n_halfedges() as HalfEdgeId {
            assert!(!m.can_flip(h));
            let (c, d) = (m.opposite(h), m.opposite(m.twin(h)));
            assert_eq!(m.flip(h), Err(FlipError::EdgeExists { c, d }));
            assert_eq!(m, before);
        }
    }

    #[test]
    fn octahedron_flip_moves_degrees() {
        let mut m = octahedron();
        let h = m.halfedge(0, 2).unwrap();
        let (c, d) = (m.opposite(h), m.opposite(m.twin(h)));
        assert_eq!((c, d), (4, 5));
        let (fh, ft) = (m.face_of(h), m.face_of(m.twin(h)));
        let predicted = m.flip_result(h);
        assert!(m.can_flip(h));
        assert_eq!(m.flip(h), Ok(h));
        m.check().unwrap();
        assert_eq!((m.origin(h), m.target(h)), (4, 5));
        assert_eq!((m.face_of(h), m.face_of(m.twin(h))), (fh, ft));
        assert!(same_cycle(m.face(fh), predicted.0));
        assert!(same_cycle(m.face(ft), predicted.1));
        assert_eq!(m.halfedge(0, 2), None);
        let degrees: Vec<_> = (0..6).map(|v| m.degree(v)).collect();
        assert_eq!(degrees, [3, 4, 3, 4, 5, 5]);
    }

    #[test]
    fn flip_twice_restores_the_surface() {
        for base in all_fixtures() {
            for h in 0..base.n_halfedges() as HalfEdgeId {
                let mut m = base.clone();
                let Ok(g) = m.flip(h) else { continue };
                m.check().unwrap();
                assert_eq!(m.flip(g), Ok(g));
                m.check().unwrap();
                assert_eq!(canonical_faces(&m), canonical_faces(&base));
            }
        }
    }

    #[test]
    fn unflip_restores_everything_including_ids() {
        for base in all_fixtures() {
            for h in 0..base.n_halfedges() as HalfEdgeId {
                let mut m = base.clone();
                let Ok(u) = m.flip_undoable(h) else { continue };
                m.check().unwrap();
                // A second, nested flip undone first.
                let inner = (0..m.n_halfedges() as HalfEdgeId)
                    .find_map(|g| m.clone().flip_undoable(g).ok().map(|_| g));
                if let Some(g) = inner {
                    let w = m.flip_undoable(g).unwrap();
                    m.unflip(&w);
                }
                m.unflip(&u);
                assert_eq!(m, base);
            }
        }
    }

    #[test]
    fn flip_result_predicts_flip() {
        for base in all_fixtures() {
            for h in 0..base.n_halfedges() as HalfEdgeId {
                let mut m = base.clone();
                let (p, q) = m.flip_result(h);
                if m.flip(h).is_ok() {
                    assert!(same_cycle(m.face(m.face_of(h)), p));
                    assert!(same_cycle(m.face(m.face_of(m.twin(h))), q));
                }
            }
        }
    }
}
