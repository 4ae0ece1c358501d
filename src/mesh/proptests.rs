//! Property tests: random edit sequences keep a valid genus-0 sphere.

use super::fixtures::{canonical_faces, same_cycle, TETRAHEDRON};
use super::{FlipError, HalfEdgeId, Mesh};
use proptest::prelude::*;

#[derive(Debug, Clone)]
enum Op {
    SplitFace(u32),
    SplitEdge(u32),
    Flip(u32),
    FlipAndBack(u32),
    Remove(u32),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        2 => any::<u32>().prop_map(Op::SplitFace),
        2 => any::<u32>().prop_map(Op::SplitEdge),
        4 => any::<u32>().prop_map(Op::Flip),
        1 => any::<u32>().prop_map(Op::FlipAndBack),
        2 => any::<u32>().prop_map(Op::Remove),
    ]
}

/// Applies `op`, checking the local contract of each edit.
fn apply(m: &mut Mesh, op: &Op) -> Result<(), TestCaseError> {
    match *op {
        Op::SplitFace(s) => {
            let f = s % m.n_faces() as u32;
            let v = m.add_vertex();
            let ids = m.split_face(f, v).unwrap();
            prop_assert_eq!(ids[0], f);
            prop_assert_eq!(m.degree(v), 3);
        }
        Op::SplitEdge(s) => {
            let h = s % m.n_halfedges() as HalfEdgeId;
            let v = m.add_vertex();
            m.split_edge(h, v).unwrap();
            prop_assert_eq!(m.degree(v), 4);
        }
        Op::Flip(s) => {
            let h = s % m.n_halfedges() as HalfEdgeId;
            let (p, q) = m.flip_result(h);
            let before = m.clone();
            let can = m.can_flip(h);
            match m.flip(h) {
                Ok(g) => {
                    prop_assert!(can);
                    prop_assert_eq!(g, h);
                    prop_assert_eq!((m.origin(g), m.target(g)), (p[0], p[1]));
                    prop_assert!(same_cycle(m.face(m.face_of(g)), p));
                    prop_assert!(same_cycle(m.face(m.face_of(m.twin(g))), q));
                }
                Err(FlipError::EdgeExists { c, d }) => {
                    prop_assert!(!can);
                    prop_assert!(before.halfedge(c, d).is_some());
                    prop_assert_eq!(&*m, &before);
                }
            }
        }
        Op::FlipAndBack(s) => {
            let h = s % m.n_halfedges() as HalfEdgeId;
            let before = canonical_faces(m);
            if let Ok(g) = m.flip(h) {
                m.check().map_err(TestCaseError::fail)?;
                prop_assert!(m.flip(g).is_ok());
                prop_assert_eq!(canonical_faces(m), before);
            }
        }
        Op::Remove(s) => {
            let v = s % m.n_vertices() as u32;
            let (faces, degree) = (m.n_faces(), m.degree(v));
            match m.remove_vertex(v) {
                Ok(r) => {
                    prop_assert_eq!(degree, 3);
                    prop_assert!(m.is_isolated(v));
                    prop_assert_eq!(m.n_faces(), faces - 2);
                    prop_assert!(r.moved.iter().all(|&(_, new)| (new as usize) < m.n_faces()));
                }
                Err(_) => prop_assert!(degree != 3 || faces == 4),
            }
        }
    }
    Ok(())
}

/// Global invariants that every edit must preserve.
fn assert_sphere(m: &Mesh) -> Result<(), TestCaseError> {
    m.check().map_err(TestCaseError::fail)?;
    let r = m.topology();
    prop_assert!(r.is_closed_genus0_manifold(), "{:?}", r);
    let n = r.vertices;
    prop_assert_eq!(n + r.isolated_vertices, m.n_vertices());
    prop_assert_eq!(r.edges, 3 * (n - 2));
    prop_assert_eq!(r.faces, 2 * (n - 2));
    prop_assert_eq!((m.n_edges(), m.n_faces()), (r.edges, r.faces));
    for h in 0..m.n_halfedges() as HalfEdgeId {
        prop_assert_eq!(m.halfedge(m.origin(h), m.target(h)), Some(h));
    }
    let n = m.n_vertices() as u32;
    for a in 0..n.min(12) {
        for b in 0..n {
            prop_assert_eq!(m.has_edge(a, b), m.halfedge(a, b).is_some(), "{}-{}", a, b);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn random_edits_keep_a_genus0_sphere(ops in prop::collection::vec(op(), 0..200)) {
        // Extra isolated ids from the start, as in the reconstruction.
        let mut m = Mesh::from_faces(6, &TETRAHEDRON).unwrap();
        assert_sphere(&m)?;
        for op in &ops {
            apply(&mut m, op)?;
            assert_sphere(&m)?;
        }
    }
}
