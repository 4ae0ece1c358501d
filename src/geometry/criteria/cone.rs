//! The curvature of the convex cone a vertex's star spans: the K⁺ of the tight criterion
//! (thesis §7.2). It is the area of the cone's polar, 2π less the angles of its facets, and 0
//! when the cone holds a line.
//!
//! Which pairs of rays bound a facet is decided by exact predicates. Tolerances cannot do it:
//! a sliver's two neighbours on one ray from v have a cross product of 0, or of 1e-17 after
//! rounding, and a test that drops such pairs counts the facet beside them twice. On a grid
//! cube whose lattice lines carried slivers, that made Σ K̂ read π, below the 4π every closed
//! surface has, and the optimiser minimised the artefact. Only the facet angles are floats.

use std::f64::consts::PI;

use super::angle_between;
use crate::geometry::Point;
use crate::kernel::{collinear, coplanar_side, Orientation, Plane};

/// The curvature 2π − Σ(facet angles) of the convex cone at `v` spanned by the rays to
/// `neighbours`: 0 when that cone holds a line (v is not extreme in the hull of its star).
/// A cone in one plane has two facets, its wedge seen from either side.
pub fn cone_curvature(v: &Point, neighbours: &[Point]) -> f64 {
    let Some(rays) = distinct_rays(v, neighbours) else {
        return 0.0; // two opposite rays: the cone holds their line
    };
    if rays.len() < 2 {
        return if rays.is_empty() { 0.0 } else { 2.0 * PI };
    }
    let first = Plane::through(v, &rays[0], &rays[1]);
    if rays[2..]
        .iter()
        .all(|k| first.side(k) == Orientation::Coplanar)
    {
        return match outermost(v, &rays) {
            Some((a, b)) => (2.0 * PI - 2.0 * angle(v, &rays[a], &rays[b])).max(0.0),
            None => 0.0,
        };
    }
    let n = rays.len();
    // Pairs of rays already seen in a facet's plane: each facet is measured once.
    let mut seen = vec![false; n * n];
    let mut in_plane = Vec::with_capacity(n);
    let (mut facet_angles, mut supported) = (0.0, false);
    for i in 0..n {
        for j in i + 1..n {
            if seen[i * n + j] || !supporting_plane(v, i, j, &rays, &mut in_plane) {
                continue;
            }
            supported = true;
            if in_plane.len() == 2 {
                facet_angles += angle(v, &rays[i], &rays[j]);
                continue;
            }
            for &k in &in_plane {
                for &l in &in_plane {
                    seen[k * n + l] = true;
                }
            }
            let facet: Vec<Point> = in_plane.iter().map(|&k| rays[k]).collect();
            match outermost(v, &facet) {
                Some((a, b)) => facet_angles += angle(v, &facet[a], &facet[b]),
                None => return 0.0, // the facet is a plane: the cone holds its lines
            }
        }
    }
    if supported {
        (2.0 * PI - facet_angles).max(0.0)
    } else {
        0.0 // no supporting plane: the cone is all of space
    }
}

fn angle(v: &Point, a: &Point, b: &Point) -> f64 {
    angle_between(&(a - v), &(b - v))
}

/// Whether the plane through `v` and rays `i`, `j` has every ray on one side of it or in it;
/// `in_plane` is left holding the indices of the rays in it.
fn supporting_plane(
    v: &Point,
    i: usize,
    j: usize,
    rays: &[Point],
    in_plane: &mut Vec<usize>,
) -> bool {
    in_plane.clear();
    in_plane.extend([i, j]);
    let plane = Plane::through(v, &rays[i], &rays[j]);
    let (mut pos, mut neg) = (false, false);
    for (k, r) in rays.iter().enumerate() {
        if k == i || k == j {
            continue; // a zero, and an expensive one: the float filter cannot settle it
        }
        match plane.side(r) {
            Orientation::Positive => pos = true,
            Orientation::Negative => neg = true,
            Orientation::Coplanar => in_plane.push(k),
        }
        if pos && neg {
            return false;
        }
    }
    true
}

/// For at least two rays in one plane through `v`, no two on one line: the two outermost,
/// when all lie strictly within a half-plane; `None` when they surround `v`. The first ray
/// splits the others into its two sides; the farthest of each side is found by one scan.
fn outermost(v: &Point, rays: &[Point]) -> Option<(usize, usize)> {
    let (a, reference) = (&rays[0], &rays[1]);
    // Within a side, r lies beyond the extreme so far when it is across that one's line from a.
    let beyond =
        |extreme: usize, r: &Point| coplanar_side(v, &rays[extreme], a, r) == Orientation::Negative;
    let (mut left, mut right) = (1, None::<usize>);
    for (k, r) in rays.iter().enumerate().skip(2) {
        if coplanar_side(v, a, reference, r) == Orientation::Positive {
            if beyond(left, r) {
                left = k;
            }
        } else if right.is_none_or(|x| beyond(x, r)) {
            right = Some(k);
        }
    }
    let Some(right) = right else {
        return Some((0, left));
    };
    // The rays fill the wedge from right through a to left: less than a half-plane when a
    // is strictly inside the convex wedge of the two.
    let (l, r) = (&rays[left], &rays[right]);
    let inside = coplanar_side(v, l, r, a) == Orientation::Positive
        && coplanar_side(v, r, l, a) == Orientation::Positive;
    inside.then_some((right, left))
}

/// One neighbour per ray from `v` (the first), or `None` when two neighbours lie on opposite
/// rays. Neighbours equal to `v` span no ray and are left out.
fn distinct_rays(v: &Point, neighbours: &[Point]) -> Option<Vec<Point>> {
    let mut rays: Vec<Point> = Vec::with_capacity(neighbours.len());
    for n in neighbours.iter().filter(|n| *n != v) {
        match rays.iter().find_map(|r| same_ray(v, r, n)) {
            Some(true) => {}
            Some(false) => return None,
            None => rays.push(*n),
        }
    }
    Some(rays)
}

/// For `n` on the line through `v` and `r`: whether it is on the ray from `v` through `r`
/// (`None` off that line). On the line, the sides of `v` are told apart by one coordinate in
/// which `r` differs from `v`; comparing doubles is exact.
fn same_ray(v: &Point, r: &Point, n: &Point) -> Option<bool> {
    if !collinear(v, r, n) {
        return None;
    }
    let axis = (0..3).find(|&i| r[i] != v[i])?;
    Some((r[axis] > v[axis]) == (n[axis] > v[axis]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64, z: f64) -> Point {
        Point::new(x, y, z)
    }

    fn corner() -> Vec<Point> {
        vec![p(1., 0., 0.), p(0., 1., 0.), p(0., 0., 1.)]
    }

    #[test]
    fn a_cube_corner_is_a_quarter_of_pi() {
        assert!((cone_curvature(&Point::origin(), &corner()) - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_second_neighbour_on_a_ray_changes_nothing() {
        // The sliver case: o, x and 2x are one line. Counting the facets beside x for both
        // made the curvature 0.
        let mut n = corner();
        n.push(p(2., 0., 0.));
        n.push(p(0., 3., 3.)); // inside the facet between y and z
        assert!((cone_curvature(&Point::origin(), &n) - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn opposite_rays_or_a_surrounded_vertex_give_0() {
        let o = Point::origin();
        let mut n = corner();
        n.push(p(-1e-300, 0., 0.));
        assert_eq!(cone_curvature(&o, &n), 0.0);
        let tetrahedron = [
            p(1., 1., 1.),
            p(1., -1., -1.),
            p(-1., 1., -1.),
            p(-1., -1., 1.),
        ];
        assert_eq!(cone_curvature(&o, &tetrahedron), 0.0);
        // A saddle: neighbours alternately above and below; v is inside their hull.
        let saddle: Vec<Point> = (0..4)
            .map(|i| {
                let t = i as f64 * PI / 2.0;
                p(t.cos(), t.sin(), if i % 2 == 0 { 0.5 } else { -0.5 })
            })
            .collect();
        assert_eq!(cone_curvature(&o, &saddle), 0.0);
    }

    #[test]
    fn a_flat_vertex_is_0_and_a_flat_wedge_counts_both_sides() {
        let o = Point::origin();
        let around: Vec<Point> = (0..6)
            .map(|i| {
                let t = i as f64 * PI / 3.0;
                p(t.cos(), t.sin(), 0.0)
            })
            .collect();
        assert_eq!(cone_curvature(&o, &around), 0.0);
        let wedge = [p(1., 0., 0.), p(1., 1., 0.), p(0., 1., 0.)];
        assert!((cone_curvature(&o, &wedge) - PI).abs() < 1e-12);
    }

    #[test]
    fn a_vertex_on_a_face_of_its_hull_is_0() {
        let mut n: Vec<Point> = (0..5)
            .map(|i| {
                let t = i as f64 * 2.0 * PI / 5.0;
                p(t.cos(), t.sin(), 0.0)
            })
            .collect();
        n.push(p(0., 0., 1.));
        assert!(cone_curvature(&Point::origin(), &n) < 1e-12);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(512))]

        /// Against the reference that clips the polar cone (`eval::energy`), which has no
        /// facets to get wrong, on small lattices: rays repeat, lie opposite and share
        /// planes far more often than on a scan.
        #[test]
        fn equals_the_area_of_the_polar_cone(
            cells in proptest::collection::vec((-2i32..=2, -2i32..=2, 0i32..=2), 1..9)
        ) {
            let n: Vec<Point> = cells
                .into_iter()
                .map(|(x, y, z)| p(x as f64, y as f64, z as f64))
                .collect();
            let o = Point::origin();
            let reference = crate::eval::energy::positive_curvature(&o, &n);
            let k = cone_curvature(&o, &n);
            proptest::prop_assert!((k - reference).abs() < 1e-9, "{k} ≠ {reference} for {n:?}");
        }
    }
}
