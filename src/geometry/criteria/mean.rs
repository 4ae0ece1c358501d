//! The mean criterion (thesis §7.2–7.3): Σ_e |β_e|·‖e‖, β_e the angle between the normals of
//! the two faces at e. The thesis' default and the best at recovering smooth surfaces.

use super::edge_terms::EdgeSum;
use super::{angle_between, sine_between};
use crate::geometry::Point;
use nalgebra::Vector3;

/// Discrete total absolute mean curvature.
pub struct MeanCurvature;

impl EdgeSum for MeanCurvature {
    const NAME: &'static str = "mean";
    fn term(a: &Point, b: &Point, n1: &Vector3<f64>, n2: &Vector3<f64>) -> f64 {
        angle_between(n1, n2) * (b - a).norm()
    }
    fn term_at_least(a: &Point, b: &Point, n1: &Vector3<f64>, n2: &Vector3<f64>) -> f64 {
        sine_between(n1, n2) * (b - a).norm()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::delta_matches_energy;
    use super::super::FlipCriterion;
    use super::*;
    use crate::mesh::Mesh;

    #[test]
    fn local_delta_equals_global_change() {
        delta_matches_energy(&MeanCurvature);
    }

    #[test]
    fn the_cheap_bound_of_a_delta_is_below_it_and_close_on_smooth_meshes() {
        let gap = super::super::test_support::delta_at_least_is_a_bound(&MeanCurvature);
        assert!(gap < 0.02, "{gap}");
    }

    #[test]
    fn regular_octahedron_energy() {
        let (pos, faces) = super::super::test_support::octahedron();
        let mesh = Mesh::from_faces(6, &faces).unwrap();
        // 12 edges of length √2, exterior dihedral angle π − acos(−1/3).
        let beta = std::f64::consts::PI - (-1.0f64 / 3.0).acos();
        let expected = 12.0 * 2f64.sqrt() * beta;
        assert!((MeanCurvature.energy(&mesh, &pos) - expected).abs() < 1e-12);
    }

    #[test]
    fn energy_does_not_depend_on_which_corner_a_face_lists_first() {
        // A slice-like configuration: a flat fan of nearly collinear points on one circle.
        let (mesh, mut pos) = super::super::test_support::bumpy_mesh();
        pos[6] = Point::new(1.0, 1e-9, 0.0) + (pos[0] - Point::origin()) * 1e-7;
        let faces = mesh.faces();
        for rot in 1..3 {
            let rotated: Vec<[u32; 3]> = faces
                .iter()
                .map(|f| {
                    let mut g = *f;
                    g.rotate_left(rot);
                    g
                })
                .collect();
            let other = Mesh::from_faces(mesh.n_vertices(), &rotated).unwrap();
            let (e0, e1) = (
                MeanCurvature.energy(&mesh, &pos),
                MeanCurvature.energy(&other, &pos),
            );
            assert!((e0 - e1).abs() <= 1e-12 * e0, "{e0} vs {e1}");
        }
    }

    #[test]
    fn face_normals_are_the_same_for_every_rotation_of_a_sliver() {
        for k in 0..50 {
            let t = 1e-8 * (1.0 + k as f64);
            let p = |s: f64| Point::new(10.0 * (s * t).cos(), 10.0 * (s * t).sin(), 0.25);
            let (a, b, c) = (p(0.0), p(1.0), p(2.0 + 0.01 * k as f64));
            let n = super::super::normal(&a, &b, &c);
            assert_eq!(n, super::super::normal(&b, &c, &a));
            assert_eq!(n, super::super::normal(&c, &a, &b));
        }
    }
}
