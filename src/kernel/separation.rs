//! A float filter in front of the exact contact test. When one triangle's plane has the
//! corners of the other that are not shared with it strictly on one side, the other meets
//! that plane only in the shared vertices (or edge), so the two meet nowhere else: the
//! contact is proper. Coplanar triangles (flat parts of a model, the caps of a slice stack)
//! lie in each other's planes, so for them the filter also tries the walls standing on each
//! edge, square to the triangle: the other triangle strictly beyond one of them is apart
//! from it but for shared vertices, and two disjoint triangles in one plane always have
//! such a wall between them (the separating axis theorem in the plane).
//!
//! The contact oracle's candidates are faces whose boxes meet a new triangle's box: for the
//! carcase's needles from v* across the surface thousands of faces, nearly all of them
//! plainly apart from the needle, and for a local triangle its neighbours, which on a smooth
//! surface lie on one side of it. Each went through CGAL's triangle tests (filtered
//! orientations and collinearity tests, over FFI); here one plane per triangle and a few dot
//! products settle most of them. Without the walls every pair of coplanar neighbours went to
//! CGAL, whose coplanar orientation of four points on one plane is zero and so is decided in
//! exact arithmetic: about a third of a run on fandisk's 100 z-slices. The filter only ever answers
//! when the signs are certain, so the exact test keeps the last word on the rest: every
//! decision is unchanged.

use crate::geometry::Point;
use nalgebra::Vector3;

use super::Triangle;

/// A bound, relative to the product of the lengths it is computed from, on the rounding
/// error of a side test: about 10 ε for the orientation determinant (u × v) · w from the
/// corner coordinates, about 30 ε for a wall's (two dot products more), this is 450 ε.
const ROUNDING: f64 = 1e-13;

/// A plane through `origin`, and the scale of its `normal`'s rounding error.
struct Plane {
    origin: Point,
    normal: Vector3<f64>,
    /// The product of the edge lengths the normal was computed from: ‖u‖·‖v‖ for a
    /// triangle's plane, ‖e‖²·‖v‖ for a wall.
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

    /// The wall on the edge from corner `i` to the next of a triangle certainly not
    /// degenerate: through the edge, square to the triangle, its positive side away from the
    /// third corner. With e the edge and v the vector to the third corner from the edge's
    /// start, the normal is e × (e × v) = e (e · v) − v (e · e): exactly zero at both ends of
    /// the edge and −‖e × v‖² < 0 at the third corner, so the triangle lies on the closed
    /// negative side and meets the wall in its edge alone, whatever the rounding of the
    /// computed normal (only the side tests of other points use it, within the bound).
    fn wall(t: &Triangle, i: usize) -> Plane {
        let c = &t.corners;
        let (p, q, r) = (c[i], c[(i + 1) % 3], c[(i + 2) % 3]);
        let (e, v) = (q - p, r - p);
        let ee = e.norm_squared();
        Plane {
            origin: p,
            normal: e * e.dot(&v) - v * ee,
            scale: ee * v.norm(),
        }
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

    /// Where `corners` kept by `keep` lie: all certainly and strictly on one side, on both,
    /// or (some of them, or when none is kept) unsure.
    fn sides_of(&self, corners: &[Point; 3], keep: [bool; 3]) -> Sides {
        let mut out = Sides::Unsure;
        for (p, _) in corners.iter().zip(keep).filter(|k| k.1) {
            out = match (self.side(p), out) {
                (0, _) => return Sides::Unsure,
                (s, Sides::Unsure) => Sides::One(s),
                (s, Sides::One(first)) if s != first => Sides::Both,
                (_, kept) => kept,
            };
        }
        out
    }
}

/// Where the corners of one triangle lie about another's plane.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Sides {
    /// All on this side (1 or -1).
    One(i8),
    /// On both sides, each certainly.
    Both,
    /// Too near the plane for the sign to be certain.
    Unsure,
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
    /// meet at most where they share vertices: neither is degenerate, and one's plane, or
    /// a wall on one of its edges, has the other's unshared corners strictly on one side
    /// (beyond the wall). Then, by the contact rule, they do not meet improperly. Triangles
    /// sharing all three corners are never plainly proper.
    pub(super) fn plainly_proper(&self, t: &Triangle, f: &Triangle) -> bool {
        let Some(tp) = &self.plane else {
            return false;
        };
        let Some(fp) = Plane::of(f) else {
            return false;
        };
        let unshared = |of: &Triangle, with: &Triangle| of.ids.map(|i| !with.ids.contains(&i));
        let (f_own, t_own) = (unshared(f, t), unshared(t, f));
        let f_about_t = tp.sides_of(&f.corners, f_own);
        if matches!(f_about_t, Sides::One(_)) {
            return true;
        }
        let t_about_f = fp.sides_of(&t.corners, t_own);
        if matches!(t_about_f, Sides::One(_)) {
            return true;
        }
        // Walls only where a corner is about on the other's plane: coplanar pairs, whose
        // exact test is slow. Pairs across each other's planes go to CGAL at once: its
        // float filter settles them.
        if f_about_t != Sides::Unsure && t_about_f != Sides::Unsure {
            return false;
        }
        apart_by_a_wall(t, t_own, f, f_own)
    }
}

/// Whether a wall on an edge of `t` or `f` has the other's unshared corners (`own` says
/// which are a triangle's own) strictly beyond it. A wall meets its triangle in the edge
/// alone, so the other triangle may share only that edge's ends with it: the corner
/// opposite the edge must be its own. Kept out of line: few pairs get this far.
#[inline(never)]
fn apart_by_a_wall(t: &Triangle, t_own: [bool; 3], f: &Triangle, f_own: [bool; 3]) -> bool {
    let beyond = |of: &Triangle, own: [bool; 3], other: &Triangle, others: [bool; 3]| {
        (0..3).any(|i| {
            own[(i + 2) % 3] && Plane::wall(of, i).sides_of(&other.corners, others) == Sides::One(1)
        })
    };
    beyond(t, t_own, f, f_own) || beyond(f, f_own, t, t_own)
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
    fn coplanar_triangles_apart_are_settled_by_a_wall_and_overlapping_ones_are_not() {
        let t = tri([p(0., 0., 0.), p(1., 0., 0.), p(0., 1., 0.)], [0, 1, 2]);
        let s = Separation::for_triangle(&t);
        // Beyond t's long edge in its plane, alone or sharing that edge or one of its ends.
        let apart = tri([p(1., 1., 0.), p(2., 1., 0.), p(1., 2., 0.)], [3, 4, 5]);
        let across = tri([p(1., 0., 0.), p(1., 1., 0.), p(0., 1., 0.)], [1, 3, 2]);
        let beside = tri([p(1., 0., 0.), p(2., 0., 0.), p(1., 1., 0.)], [1, 3, 4]);
        for f in [apart, across, beside] {
            assert!(!exact_meet_improperly(&t, &f));
            assert!(s.plainly_proper(&t, &f), "{:?}", f.ids);
            assert!(Separation::for_triangle(&f).plainly_proper(&f, &t));
        }
        // Overlapping t, with or without a shared edge: for the exact test.
        let over = tri([p(0.2, 0.2, 0.), p(2., 0.2, 0.), p(0.2, 2., 0.)], [3, 4, 5]);
        let folded = tri([p(1., 0., 0.), p(0., 0., 0.), p(0.3, 0.3, 0.)], [1, 0, 3]);
        for f in [over, folded] {
            assert!(exact_meet_improperly(&t, &f));
            assert!(!s.plainly_proper(&t, &f));
        }
        // Its other corners beyond the long edge, but sharing the corner opposite it: its
        // edges from there cross t, and that wall must not count.
        let round = tri([p(0., 0., 0.), p(1., 1., 0.), p(2., 0.5, 0.)], [0, 3, 4]);
        assert!(exact_meet_improperly(&t, &round));
        assert!(!s.plainly_proper(&t, &round));
        // Beyond the wall by less than the rounding bound: left to the exact test.
        let hair = tri(
            [p(0.5 + 1e-15, 0.5, 0.), p(2., 1., 0.), p(1., 2., 0.)],
            [3, 4, 5],
        );
        assert!(!s.plainly_proper(&t, &hair));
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
            flat in any::<bool>(),
        ) {
            // Both triangles on one plane (exactly, for integer coordinates): the walls'
            // cases, and CGAL's coplanar ones.
            let (mut t, mut f) = (t, f);
            if flat {
                for c in t.iter_mut().chain(f.iter_mut()) {
                    c.z = -(c.x + c.y);
                }
            }
            let t = tri(t, [0, 1, 2]);
            // A corner at t's centroid as rounded, a few ulps off: the plane's sign there is
            // rounding noise, which only the bound keeps from deciding.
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
