//! The angle-between-normals criterion: Σ_e |β_e|, the mean criterion without edge lengths.

use super::edge_terms::EdgeSum;
use super::{angle_between, sine_between};
use crate::geometry::Point;
use nalgebra::Vector3;

/// Sum of the angles between the normals at each edge.
pub struct AngleBetweenNormals;

impl EdgeSum for AngleBetweenNormals {
    const NAME: &'static str = "abn";
    fn term(_: &Point, _: &Point, n1: &Vector3<f64>, n2: &Vector3<f64>) -> f64 {
        angle_between(n1, n2)
    }
    fn term_at_least(_: &Point, _: &Point, n1: &Vector3<f64>, n2: &Vector3<f64>) -> f64 {
        sine_between(n1, n2)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::delta_matches_energy;
    use super::*;

    #[test]
    fn local_delta_equals_global_change() {
        delta_matches_energy(&AngleBetweenNormals);
    }

    #[test]
    fn the_cheap_bound_of_a_delta_is_below_it_and_close_on_smooth_meshes() {
        let gap = super::super::test_support::delta_at_least_is_a_bound(&AngleBetweenNormals);
        assert!(gap < 0.02, "{gap}");
    }
}
