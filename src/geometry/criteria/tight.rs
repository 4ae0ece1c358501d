//! The tight criterion (thesis §7.2, Alboul & van Damme): total absolute Gaussian curvature
//! Σ_v K̂(v), with K(v) = 2π − Σ angles at v, K⁺(v) the curvature of the cone spanned by the
//! star of v (the convex hull's cone at v) when v is extreme in it and 0 otherwise,
//! K⁻ = K⁺ − K and K̂ = K⁺ + K⁻ = 2K⁺ − K. Convex data give the convex hull as optimum.
//!
//! A flip of a b (faces a b c, b a d) changes only the stars of a, b, c, d: a and b lose a
//! neighbour, c and d gain one, and the angle sums change by the angles of the four faces.

use std::f64::consts::PI;

use super::cone::cone_curvature;
use super::{angle_between, FlipCriterion};
use crate::geometry::Point;
use crate::mesh::{HalfEdgeId, Mesh};

/// Total absolute Gaussian curvature.
pub struct TightCurvature;

fn angle_at(p: &Point, q: &Point, r: &Point) -> f64 {
    angle_between(&(q - p), &(r - p))
}

fn k_hat(v: &Point, neighbours: &[Point], angle_sum: f64) -> f64 {
    let k = 2.0 * PI - angle_sum;
    2.0 * cone_curvature(v, neighbours) - k
}

fn vertex_k_hat(mesh: &Mesh, pos: &[Point], v: u32) -> f64 {
    let p = pos[v as usize];
    let nbrs: Vec<Point> = mesh.link(v).map(|w| pos[w as usize]).collect();
    let sum: f64 = mesh
        .outgoing(v)
        .map(|h| {
            let (b, c) = (mesh.target(h), mesh.opposite(h));
            angle_at(&p, &pos[b as usize], &pos[c as usize])
        })
        .sum();
    k_hat(&p, &nbrs, sum)
}

impl FlipCriterion for TightCurvature {
    fn name(&self) -> &'static str {
        "tight"
    }

    fn energy(&self, mesh: &Mesh, pos: &[Point]) -> f64 {
        (0..mesh.n_vertices() as u32)
            .filter(|&v| !mesh.is_isolated(v))
            .map(|v| vertex_k_hat(mesh, pos, v))
            .sum()
    }

    fn flip_delta(&self, mesh: &Mesh, pos: &[Point], h: HalfEdgeId) -> f64 {
        let t = mesh.twin(h);
        let (a, b, c, d) = (
            mesh.origin(h),
            mesh.target(h),
            mesh.opposite(h),
            mesh.opposite(t),
        );
        let p = |x: u32| pos[x as usize];
        let mut delta = 0.0;
        // (vertex, neighbour removed or added, angle-sum change)
        let changes = [
            (
                a,
                Some(b),
                None,
                angle_at(&p(a), &p(d), &p(c))
                    - angle_at(&p(a), &p(b), &p(c))
                    - angle_at(&p(a), &p(d), &p(b)),
            ),
            (
                b,
                Some(a),
                None,
                angle_at(&p(b), &p(c), &p(d))
                    - angle_at(&p(b), &p(c), &p(a))
                    - angle_at(&p(b), &p(a), &p(d)),
            ),
            (
                c,
                None,
                Some(d),
                angle_at(&p(c), &p(d), &p(b)) + angle_at(&p(c), &p(a), &p(d))
                    - angle_at(&p(c), &p(a), &p(b)),
            ),
            (
                d,
                None,
                Some(c),
                angle_at(&p(d), &p(b), &p(c)) + angle_at(&p(d), &p(c), &p(a))
                    - angle_at(&p(d), &p(b), &p(a)),
            ),
        ];
        for (v, removed, added, d_angle) in changes {
            let pv = p(v);
            let old_nbrs: Vec<Point> = mesh.link(v).map(p).collect();
            let mut new_nbrs: Vec<Point> = mesh
                .link(v)
                .filter(|&w| Some(w) != removed)
                .map(p)
                .collect();
            if let Some(w) = added {
                new_nbrs.push(p(w));
            }
            let old_sum: f64 = mesh
                .outgoing(v)
                .map(|e| angle_at(&pv, &p(mesh.target(e)), &p(mesh.opposite(e))))
                .sum();
            delta += k_hat(&pv, &new_nbrs, old_sum + d_angle) - k_hat(&pv, &old_nbrs, old_sum);
        }
        delta
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::delta_matches_energy;
    use super::*;

    #[test]
    fn local_delta_equals_global_change() {
        delta_matches_energy(&TightCurvature);
    }

    #[test]
    fn convex_polyhedron_has_tight_energy_4pi() {
        // Any convex closed surface: K̂ = K everywhere, Σ K = 4π (Gauss–Bonnet).
        let (pos, faces) = super::super::test_support::octahedron();
        let octa = Mesh::from_faces(6, &faces).unwrap();
        assert!((TightCurvature.energy(&octa, &pos) - 4.0 * PI).abs() < 1e-9);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

        /// Σ K = 4π on any closed genus-0 surface, and Σ K⁺ ≥ 4π because each hull vertex's
        /// star spans a cone inside the hull's, so Σ K̂ = 2ΣK⁺ − ΣK ≥ 4π, folded or not.
        /// Flips taken blindly on a grid cube make slivers of three points of one lattice
        /// line and fans of many points in one plane: the cases a cone test gets wrong.
        #[test]
        fn no_closed_surface_has_less_than_4pi(picks in proptest::collection::vec(0u32..u32::MAX, 0..300)) {
            let cube = crate::data::cube_grid(1.0, 3);
            let mut mesh = Mesh::from_faces(cube.vertices.len(), &cube.faces).unwrap();
            for pick in picks {
                let h = pick % mesh.n_halfedges() as u32;
                if mesh.can_flip(h) {
                    mesh.flip(h).unwrap();
                }
            }
            let energy = TightCurvature.energy(&mesh, &cube.vertices);
            proptest::prop_assert!(energy >= 4.0 * PI - 1e-9, "{energy}");
        }
    }
}
