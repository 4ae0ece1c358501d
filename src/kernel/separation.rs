//! A float filter in front of the exact contact test. When one triangle's plane has the
//! corners of the other that are not shared with it strictly on one side, the other meets
//! that plane only in the shared vertices (or edge), so the two meet nowhere else: the
//! contact is proper.
//!
//! The contact oracle's candidates are faces whose boxes meet a new triangle's box: for the
//! carcase's needles from v* across the surface thousands of faces, nearly all of them
//! plainly apart from the needle, and for a local triangle its neighbours, which on a smooth
//! surface lie on one side of it. Each went through CGAL's triangle tests (filtered
//! orientations and collinearity tests, over FFI); here one plane per triangle and a few dot
//! products settle most of them. The filter only ever answers when the signs are certain,
//! so the exact test keeps the last word on the rest: every decision is unchanged.

use crate::geometry::Point;
use nalgebra::Vector3;

use super::Triangle;

/// A bound, relative to ‖u‖·‖v‖·‖w‖, on the rounding error of the orientation determinant
/// (u × v) · w computed in doubles from the corner coordinates: the true bound is about
/// 10 ε (differences, a cross product and a dot product, each rounded once per operation),
/// this is 450 ε.
const ROUNDING: f64 = 1e-13;

/// The plane of a triangle known not to be degenerate.
struct Plane {
    origin: Point,
    normal: Vector3<f64>,
    /// ‖u‖·‖v‖ of the two edges the normal was crossed from.
    scale: f64,
}

impl Plane {
    /// The plane of `t`, or `None` unless its corners are certainly not collinear.
    fn of(t: &Triangle) -> Option<Plane> {
        let [a, b, c] = &t.corners;
        let (u, v) = (b - a, c - a);
        let normal = u.cross(&v);
        let scale = u.norm() * v.norm();
        // Each component of the computed cross product is within a few ε·‖u‖·‖v‖ of the
        // exact one, so one above the bound makes the exact cross product non-zero.
        (normal.amax() > ROUNDING * scale).then_some(Plane {
            origin: *a,
            normal,
            scale,
        })
    }

    /// The sign of `p`'s side (1 or -1), or 0 when it is not certain.
    fn side(&self, p: &Point) -> i8 {
        let w = p - self.origin;
        let s = self.normal.dot(&w);
        let bound = ROUNDING * self.scale * w.norm();
        if s > bound {
            1
        } else if s < -bound {
            -1
        } else {
            0
        }
    }

    /// Whether at least one of `corners` is kept by `keep` and all those lie certainly and
    /// strictly on one side.
    fn has_on_one_side(&self, corners: &[Point; 3], keep: [bool; 3]) -> bool {
        let mut sides = corners
            .iter()
            .zip(keep)
            .filter(|k| k.1)
            .map(|(p, _)| self.side(p));
        let Some(first) = sides.next() else {
            return false;
        };
        first != 0 && sides.all(|s| s == first)
    }
}

/// Precomputed for one triangle tested against many.
pub(super) struct Separation {
    plane: Option<Plane>,
}

impl Separation {
    /// The filter for triangle `t`; without effect when `t` may be degenerate (a degenerate
    /// triangle meets everything, by the contact rule, so only the exact test may say so).
    pub(super) fn for_triangle(t: &Triangle) -> Separation {
        Separation {
            plane: Plane::of(t),
        }
    }

    /// Whether `t` and `f` (mesh triangles: a shared id is a shared position) certainly
    /// meet at most where they share vertices: neither is degenerate, and one's plane has the
    /// other's unshared corners strictly on one side. Then, by the contact rule, they do not
    /// meet improperly. Triangles sharing all three corners are never plainly proper.
    pub(super) fn plainly_proper(&self, t: &Triangle, f: &Triangle) -> bool {
        let Some(tp) = &self.plane else {
            return false;
        };
        let Some(fp) = Plane::of(f) else {
            return false;
        };
        let unshared = |of: &Triangle, with: &Triangle| of.ids.map(|i| !with.ids.contains(&i));
        tp.has_on_one_side(&f.corners, unshared(f, t))
            || fp.has_on_one_side(&t.corners, unshared(t, f))
    }
}

#[cfg(test)]
mod tests {
    use super::super::predicates::exact_meet_improperly;
    use super::*;
    use proptest::prelude::*;

    fn tri(c: [Point; 3], ids: [u32; 3]) -> Triangle {
        Triangle { corners: c, ids }
    }

    fn p(x: f64, y: f64, z: f64) -> Point {
        Point::new(x, y, z)
    }

    #[test]
    fn parallel_triangles_are_apart_and_touching_ones_are_not() {
        let t = tri([p(0., 0., 0.), p(1., 0., 0.), p(0., 1., 0.)], [0, 1, 2]);
        let s = Separation::for_triangle(&t);
        let above = tri([p(0., 0., 1.), p(1., 0., 1.), p(0., 1., 1.)], [3, 4, 5]);
        assert!(s.plainly_proper(&t, &above));
        // A corner on t's plane and t's corners on both sides of its own plane: unsure.
        let touching = tri([p(0.2, 0.2, 0.), p(1., 0., 1.), p(0., 1., 1.)], [3, 4, 5]);
        assert!(!s.plainly_proper(&t, &touching));
        // A shared vertex with the other corners above, and a shared edge with the third
        // corner above: proper; the same edge with the third corner in t's plane is not
        // settled (it overlaps t), nor is the same face twice.
        let sharing = tri([p(0., 0., 0.), p(1., 0., 1.), p(0., 1., 1.)], [0, 4, 5]);
        assert!(s.plainly_proper(&t, &sharing));
        let hinge = tri([p(1., 0., 0.), p(0., 0., 0.), p(0., 0., 1.)], [1, 0, 5]);
        assert!(s.plainly_proper(&t, &hinge));
        let folded = tri([p(1., 0., 0.), p(0., 0., 0.), p(0.2, 0.2, 0.)], [1, 0, 5]);
        assert!(!s.plainly_proper(&t, &folded));
        assert!(exact_meet_improperly(&t, &folded));
        assert!(!s.plainly_proper(&t, &t));
        // Above t's plane by a hair, but certainly: the bound is relative to the distance.
        let hair = tri([p(0., 0., 1e-30), p(1., 0., 1.), p(0., 1., 1.)], [3, 4, 5]);
        assert!(s.plainly_proper(&t, &hair));
        // Above it by less than the rounding bound: left to the exact test, though apart.
        let near = tri(
            [p(0.3, 0.3, 1e-14), p(1., 0., 1.), p(0., 1., 1.)],
            [3, 4, 5],
        );
        assert!(!s.plainly_proper(&t, &near));
        assert!(!exact_meet_improperly(&t, &near));
    }

    #[test]
    fn degenerate_triangles_are_never_settled() {
        let t = tri([p(0., 0., 0.), p(1., 0., 0.), p(0., 1., 0.)], [0, 1, 2]);
        let line = tri([p(0., 0., 5.), p(1., 1., 5.), p(2., 2., 5.)], [3, 4, 5]);
        assert!(!Separation::for_triangle(&t).plainly_proper(&t, &line));
        assert!(!Separation::for_triangle(&line).plainly_proper(&line, &t));
    }

    fn coordinate() -> impl Strategy<Value = f64> {
        // Few distinct values, so shared planes, lines and corners are common.
        prop_oneof![
            (-3i32..=3).prop_map(f64::from),
            (-3i32..=3).prop_map(|k| f64::from(k) * (1.0 + 1e-15)),
            -3.0..3.0f64,
        ]
    }

    fn corner() -> impl Strategy<Value = Point> {
        (coordinate(), coordinate(), coordinate()).prop_map(|(x, y, z)| p(x, y, z))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4000))]

        /// Whenever the filter settles a pair, the exact test agrees.
        #[test]
        fn plainly_proper_implies_no_improper_contact(
            t in [corner(), corner(), corner()],
            f in [corner(), corner(), corner()],
            share in 0usize..3,
            offset in prop_oneof![Just(0.0), -1e-9..1e-9f64, -2.0..2.0f64],
            centroid in prop_oneof![Just(None), (-2i32..=2).prop_map(Some)],
        ) {
            let t = tri(t, [0, 1, 2]);
            // A corner at t's centroid as rounded, a few ulps off: the plane's sign there is
            // rounding noise, which only the bound keeps from deciding.
            let mut f = f;
            if let Some(ulps) = centroid {
                let [a, b, c] = t.corners;
                let m = Point::from((a.coords + b.coords + c.coords) / 3.0);
                f[2] = m + Vector3::repeat(f64::from(ulps) * f64::EPSILON * (1.0 + m.coords.amax()));
            }
            // Share `share` corners, the rest moved off by `offset` along z.
            let mut corners = f;
            let mut ids = [3, 4, 5];
            corners[..share].copy_from_slice(&t.corners[..share]);
            ids[..share].copy_from_slice(&t.ids[..share]);
            for c in corners.iter_mut().skip(share) {
                c.z += offset;
            }
            let f = tri(corners, ids);
            if Separation::for_triangle(&t).plainly_proper(&t, &f) {
                prop_assert!(!exact_meet_improperly(&t, &f));
            }
        }
    }
}
