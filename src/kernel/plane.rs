//! An oriented plane through three points, for classifying many points against it: each
//! side is the exact orientation, as CGAL gives it, but the clear cases are settled in floats
//! here without crossing into C++, and what depends only on the plane is computed once.
//!
//! The float test is the first stage of Shewchuk's orient3d ("Adaptive precision
//! floating-point arithmetic and fast robust geometric predicates", 1997): the determinant
//! `det(b − a, c − a, d − a)`, evaluated as three rounded differences times 2×2 minors of
//! rounded differences, is within `(7 + 56ε)ε · permanent` of the exact one, where the
//! permanent is the same sum with every product made absolute. Expanding along `d − a`
//! rather than along z has the same shape, so the same bound holds. A zero or a close call
//! goes to CGAL, whose filter would have taken the same first step.

use super::ffi::bridge;
use super::p3;
use super::predicates::Orientation;
use crate::geometry::Point;

/// Half the unit roundoff of doubles, Shewchuk's ε.
pub(super) const EPS: f64 = f64::EPSILON / 2.0;

/// Below this a permanent's products may have lost digits to underflow, so the bounds do not
/// hold; such input goes to CGAL.
pub(super) const TINY: f64 = 1e-200;

/// The plane through `a, b, c`, oriented as CGAL orients it.
#[derive(Clone, Copy, Debug)]
pub struct Plane {
    a: Point,
    b: Point,
    c: Point,
    /// The 2×2 minors of `(b − a, c − a)` that multiply the x, y and z of `d − a`.
    minors: [f64; 3],
    /// The same minors with both products made absolute and added.
    permanents: [f64; 3],
}

impl Plane {
    /// The plane through `a, b, c` (which may lie on one line: then every point is in it).
    pub fn through(a: &Point, b: &Point, c: &Point) -> Self {
        let (u, w) = (b - a, c - a);
        let minor = |i: usize, j: usize| {
            let (l, r) = (u[i] * w[j], u[j] * w[i]);
            (l - r, l.abs() + r.abs())
        };
        let [(mx, px), (my, py), (mz, pz)] = [minor(1, 2), minor(2, 0), minor(0, 1)];
        Plane {
            a: *a,
            b: *b,
            c: *c,
            minors: [mx, my, mz],
            permanents: [px, py, pz],
        }
    }

    /// The exact orientation of `a b c d`: on which side of the plane `d` lies.
    pub fn side(&self, d: &Point) -> Orientation {
        if let Some(o) = self.side_by_floats(d) {
            return o;
        }
        match bridge::orient3d(&p3(&self.a), &p3(&self.b), &p3(&self.c), &p3(d)) {
            x if x > 0 => Orientation::Positive,
            0 => Orientation::Coplanar,
            _ => Orientation::Negative,
        }
    }

    /// The side when the float determinant is farther from 0 than its rounding error can
    /// reach; `None` leaves it to CGAL.
    fn side_by_floats(&self, d: &Point) -> Option<Orientation> {
        let t = d - self.a;
        let det = t.x * self.minors[0] + t.y * self.minors[1] + t.z * self.minors[2];
        let permanent = t.x.abs() * self.permanents[0]
            + t.y.abs() * self.permanents[1]
            + t.z.abs() * self.permanents[2];
        let bound = (7.0 + 56.0 * EPS) * EPS * permanent;
        if !(permanent.is_finite() && permanent > TINY) {
            None
        } else if det > bound {
            Some(Orientation::Positive)
        } else if -det > bound {
            Some(Orientation::Negative)
        } else {
            None
        }
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    fn p(x: f64, y: f64, z: f64) -> Point {
        Point::new(x, y, z)
    }

    fn exact(q: &[Point]) -> Orientation {
        match bridge::orient3d(&p3(&q[0]), &p3(&q[1]), &p3(&q[2]), &p3(&q[3])) {
            x if x > 0 => Orientation::Positive,
            0 => Orientation::Coplanar,
            _ => Orientation::Negative,
        }
    }

    /// Points of a small lattice, scaled and shifted, x moved by `ulps` units in the last
    /// place: zeros and close calls, where a wrong float filter would show, are most cases.
    pub(in crate::kernel) fn nudged_lattice(
        cells: &[(i32, i32, i32, i32)],
        scale: f64,
    ) -> Vec<Point> {
        cells
            .iter()
            .map(|&(x, y, z, ulps)| {
                let nudge = |t: f64| t + t * ulps as f64 * f64::EPSILON;
                p(
                    nudge(x as f64 * scale + 0.5),
                    y as f64 * scale,
                    z as f64 * scale,
                )
            })
            .collect()
    }

    #[test]
    fn sides_of_the_xy_plane() {
        let plane = Plane::through(&p(0., 0., 0.), &p(1., 0., 0.), &p(0., 1., 0.));
        assert_eq!(plane.side(&p(0.3, 0.4, 1.0)), Orientation::Positive);
        assert_eq!(plane.side(&p(0.3, 0.4, -1e-300)), Orientation::Negative);
        assert_eq!(plane.side(&p(3., 7., 0.)), Orientation::Coplanar);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(4000))]

        #[test]
        fn the_float_filter_agrees_with_cgal(
            cells in proptest::collection::vec((-3i32..=3, -3i32..=3, -3i32..=3, -2i32..=2), 4),
            scale in proptest::sample::select(vec![1.0, 0.1, 1e-7, 3e5]),
        ) {
            let q = nudged_lattice(&cells, scale);
            let plane = Plane::through(&q[0], &q[1], &q[2]);
            proptest::prop_assert_eq!(plane.side(&q[3]), exact(&q));
            if let Some(o) = plane.side_by_floats(&q[3]) {
                proptest::prop_assert_eq!(o, exact(&q));
            }
        }
    }
}
