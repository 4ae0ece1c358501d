//! Vertex removal, the inverse of a 1→3 face split: a degree-3 vertex and its three faces
//! become one face over its link. Lets the reconstruction take a badly placed point out and
//! insert it again somewhere better; higher degrees are first brought down by flips, which
//! need geometry and so are the caller's business.
//!
//! Faces stay contiguous: the two freed ids are filled by the last faces, so callers that
//! key data by face id learn which ids moved.

use super::{FaceId, HalfEdgeId, Mesh, RemoveError, VertexId, NONE};

/// What a removal did to face ids.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Removal {
    /// The id of the face over the link, after the moves below.
    pub face: FaceId,
    /// `(old, new)`: faces moved to fill the freed ids (at most two).
    pub moved: Vec<(FaceId, FaceId)>,
    /// Ids that no longer exist (`>= n_faces()` after the removal).
    pub dropped: [FaceId; 2],
}

impl Mesh {
    /// Removes degree-3 vertex `v` (it becomes isolated): its faces `(v, a, b)`,
    /// `(v, b, c)`, `(v, c, a)` become `(a, b, c)`.
    pub fn remove_vertex(&mut self, v: VertexId) -> Result<Removal, RemoveError> {
        let out: Vec<HalfEdgeId> = self.outgoing(v).collect();
        if out.len() != 3 {
            return Err(RemoveError::NotDegree3 {
                v,
                degree: out.len(),
            });
        }
        if self.n_faces() <= 4 {
            return Err(RemoveError::Tetrahedron);
        }
        // The link edges, each with its outside twin, in the star's order.
        let rim: Vec<(VertexId, HalfEdgeId)> = out
            .iter()
            .map(|&h| {
                let e = self.next(h);
                (self.origin(e), self.twin(e))
            })
            .collect();
        let keep = self.face_of(out[0]);
        let corners = [rim[0].0, rim[1].0, rim[2].0];
        // `outgoing` runs clockwise or counter-clockwise; the rim edges `e_i = x_i -> x_{i+1}`
        // must follow each other as in a face, which they do when `target(e_0) == x_1`.
        let e0 = self.next(out[0]);
        let corners = if self.target(e0) == corners[1] {
            corners
        } else {
            [corners[0], corners[2], corners[1]]
        };
        let twin_of = |x: VertexId| rim.iter().find(|r| r.0 == x).expect("on the rim").1;
        let twins = corners.map(twin_of);
        self.set_face(keep, corners);
        for (i, t) in twins.into_iter().enumerate() {
            self.pair(3 * keep + i as u32, t);
            self.out[corners[i] as usize] = 3 * keep + i as u32;
        }
        self.out[v as usize] = NONE;
        let mut gone = [self.face_of(out[1]), self.face_of(out[2])];
        gone.sort_unstable();
        let mut moved = Vec::new();
        let mut face = keep;
        for &g in gone.iter().rev() {
            if let Some(from) = self.drop_face(g) {
                // A face moved into the first freed slot may move again into the second.
                match moved
                    .iter_mut()
                    .find(|m: &&mut (FaceId, FaceId)| m.1 == from)
                {
                    Some(m) => m.1 = g,
                    None => moved.push((from, g)),
                }
                if from == face {
                    face = g;
                }
            }
        }
        let n = self.n_faces() as FaceId;
        Ok(Removal {
            face,
            moved,
            dropped: [n, n + 1],
        })
    }

    /// Deletes face `g`, whose half-edges nothing refers to any more, by moving the last face
    /// into its slot; returns the moved face's old id, if one moved.
    fn drop_face(&mut self, g: FaceId) -> Option<FaceId> {
        let last = self.n_faces() as FaceId - 1;
        let moved = (g != last).then(|| {
            for i in 0..3 {
                let (from, to) = (3 * last + i, 3 * g + i);
                self.origin[to as usize] = self.origin[from as usize];
                let t = self.twin[from as usize];
                self.pair(to, t);
                let o = self.origin[to as usize] as usize;
                if self.out[o] == from {
                    self.out[o] = to;
                }
            }
            last
        });
        let n = 3 * last as usize;
        self.origin.truncate(n);
        self.twin.truncate(n);
        moved
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{all_fixtures, canonical_faces, same_cycle, tetrahedron};
    use super::*;

    #[test]
    fn removal_undoes_a_face_split() {
        for base in all_fixtures() {
            for f in 0..base.n_faces() as FaceId {
                let mut m = base.clone();
                let v = m.add_vertex();
                m.split_face(f, v).unwrap();
                m.check().unwrap();
                let r = m.remove_vertex(v).unwrap();
                m.check().unwrap();
                assert!(m.is_isolated(v));
                assert_eq!(m.n_faces(), base.n_faces());
                assert_eq!(
                    r.dropped,
                    [base.n_faces() as u32, base.n_faces() as u32 + 1]
                );
                assert!(same_cycle(m.face(r.face), base.face(f)));
                let mut old = canonical_faces(&base);
                let mut new = canonical_faces(&m);
                old.sort_unstable();
                new.sort_unstable();
                assert_eq!(old, new);
            }
        }
    }

    #[test]
    fn moved_ids_say_where_faces_went() {
        // Every split position and every later split, so the kept face and the moved ones
        // fall on all combinations of freed and last ids.
        for base in all_fixtures() {
            for f in 0..base.n_faces() as FaceId {
                for g in 0..base.n_faces() as FaceId + 2 {
                    let mut m = base.clone();
                    let (v, w) = (m.add_vertex(), m.add_vertex());
                    m.split_face(f, v).unwrap();
                    m.split_face(g, w).unwrap();
                    if m.degree(v) != 3 {
                        continue; // w went into v's star
                    }
                    let before = m.clone();
                    let r = m.remove_vertex(v).unwrap();
                    m.check().unwrap();
                    for &(old, new) in &r.moved {
                        assert!((new as usize) < m.n_faces());
                        assert!(same_cycle(m.face(new), before.face(old)));
                    }
                    let untouched = (0..m.n_faces() as FaceId)
                        .filter(|&k| k != r.face && !r.moved.iter().any(|x| x.1 == k));
                    for k in untouched {
                        assert_eq!(m.face(k), before.face(k));
                    }
                }
            }
        }
    }

    #[test]
    fn only_degree_three_and_never_a_tetrahedron() {
        let mut m = super::super::fixtures::octahedron();
        assert_eq!(
            m.remove_vertex(0),
            Err(RemoveError::NotDegree3 { v: 0, degree: 4 })
        );
        let mut t = tetrahedron();
        assert_eq!(t.remove_vertex(0), Err(RemoveError::Tetrahedron));
        let v = m.add_vertex();
        assert_eq!(
            m.remove_vertex(v),
            Err(RemoveError::NotDegree3 { v, degree: 0 })
        );
    }
}
