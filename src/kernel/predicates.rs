//! Exact predicates from CGAL's Epick kernel: never wrong on double input, so they have the
//! final word on every validity decision (visibility, legal flip, self-intersection).

use super::ffi::bridge;
use super::p3;
use super::plane::{Plane, EPS, TINY};
use super::separation::Separation;
use crate::geometry::Point;

/// The sign of the orientation of four points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientation {
    /// `d` lies on the negative side of the plane through `a, b, c` (CGAL's convention).
    Negative,
    /// The four points are coplanar.
    Coplanar,
    /// `d` lies on the positive side: `a, b, c, d` is a positively oriented tetrahedron.
    Positive,
}

/// The exact orientation of the tetrahedron `a b c d`.
pub fn orientation(a: &Point, b: &Point, c: &Point, d: &Point) -> Orientation {
    Plane::through(a, b, c).side(d)
}

/// Whether three points lie on one line (exactly).
pub fn collinear(a: &Point, b: &Point, c: &Point) -> bool {
    !certainly_not_collinear(a, b, c) && bridge::collinear3(&p3(a), &p3(b), &p3(c))
}

/// Whether a component of `(b − a) × (c − a)` is certainly not 0 (Shewchuk's first-stage bound
/// for a 2×2 determinant of differences, per component); `false` settles nothing.
fn certainly_not_collinear(a: &Point, b: &Point, c: &Point) -> bool {
    let (u, v) = (b - a, c - a);
    [(1, 2), (2, 0), (0, 1)].into_iter().any(|(i, j)| {
        let (l, r) = (u[i] * v[j], u[j] * v[i]);
        let permanent = l.abs() + r.abs();
        permanent.is_finite()
            && permanent > TINY
            && (l - r).abs() > (3.0 + 16.0 * EPS) * EPS * permanent
    })
}

/// For `s` in the plane of `p, q, r`: on which side of the line `p q` it lies, exactly.
/// `Positive`: on `r`'s side; `Coplanar`: on the line; `Negative`: across. `p, q, r` must not
/// lie on one line, and `s` must be in their plane (CGAL's `coplanar_orientation`).
pub fn coplanar_side(p: &Point, q: &Point, r: &Point, s: &Point) -> Orientation {
    debug_assert!(!collinear(p, q, r) && orientation(p, q, r, s) == Orientation::Coplanar);
    match bridge::coplanar_side(&p3(p), &p3(q), &p3(r), &p3(s)) {
        x if x > 0 => Orientation::Positive,
        0 => Orientation::Coplanar,
        _ => Orientation::Negative,
    }
}

/// A triangle of a mesh: its corner positions and the vertex ids that say which contacts with
/// another triangle of the same mesh are allowed.
#[derive(Clone, Copy, Debug)]
pub struct Triangle {
    /// Corner positions.
    pub corners: [Point; 3],
    /// Mesh vertex ids of the corners.
    pub ids: [u32; 3],
}

impl Triangle {
    /// The triangle with corners `ids` taken from `positions`.
    pub fn from_ids(positions: &[Point], ids: [u32; 3]) -> Self {
        Triangle {
            corners: ids.map(|i| positions[i as usize]),
            ids,
        }
    }

    /// The component-wise bounding box of the corners.
    pub fn bounding_box(&self) -> (Point, Point) {
        let [a, b, c] = &self.corners;
        (a.inf(b).inf(c), a.sup(b).sup(c))
    }

    pub(super) fn raw(&self) -> bridge::Tri {
        let [a, b, c] = &self.corners;
        bridge::Tri {
            a: p3(a),
            b: p3(b),
            c: p3(c),
            ia: self.ids[0],
            ib: self.ids[1],
            ic: self.ids[2],
        }
    }
}

/// Whether the closed segment `a b` touches the closed triangle `t` anywhere.
/// A CGAL failure (it has none on valid doubles) counts as contact: the safe answer.
pub fn segment_meets_triangle(a: &Point, b: &Point, t: &Triangle) -> bool {
    bridge::segment_meets_triangle(&p3(a), &p3(b), &t.raw()).unwrap_or(true)
}

/// Whether `t` and `f` meet anywhere except the vertices and edge they share by id. A
/// degenerate (collinear) triangle always counts as meeting: it is never a valid face.
pub fn triangles_meet_improperly(t: &Triangle, f: &Triangle) -> bool {
    meets_improperly_with(&Separation::for_triangle(t), t, f)
}

/// [`triangles_meet_improperly`] with `t`'s float filter set up once by a caller that tests
/// `t` against many triangles.
pub(super) fn meets_improperly_with(separation: &Separation, t: &Triangle, f: &Triangle) -> bool {
    !separation.plainly_proper(t, f) && exact_meet_improperly(t, f)
}

/// [`triangles_meet_improperly`] by CGAL alone, without the float filter.
pub(super) fn exact_meet_improperly(t: &Triangle, f: &Triangle) -> bool {
    bridge::triangles_meet_improperly(&t.raw(), &f.raw()).unwrap_or(true)
}

/// The index of the first of `candidates` that `t` meets improperly. The candidates that
/// plainly meet `t` properly are set aside in floats; the rest go to CGAL in one FFI call.
pub fn first_improper_contact(t: &Triangle, candidates: &[Triangle]) -> Option<usize> {
    let separation = Separation::for_triangle(t);
    let (index, raw): (Vec<usize>, Vec<bridge::Tri>) = candidates
        .iter()
        .enumerate()
        .filter(|(_, f)| !separation.plainly_proper(t, f))
        .map(|(i, f)| (i, f.raw()))
        .unzip();
    if raw.is_empty() {
        return None;
    }
    match bridge::first_improper_contact(&t.raw(), &raw) {
        Ok(i) if i >= 0 => Some(index[i as usize]),
        Ok(_) => None,
        Err(_) => Some(index[0]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64, z: f64) -> Point {
        Point::new(x, y, z)
    }

    fn tri(c: [Point; 3], ids: [u32; 3]) -> Triangle {
        Triangle { corners: c, ids }
    }

    #[test]
    fn orientation_signs_and_coplanar() {
        let (o, x, y, z) = (p(0., 0., 0.), p(1., 0., 0.), p(0., 1., 0.), p(0., 0., 1.));
        assert_eq!(orientation(&o, &x, &y, &z), Orientation::Positive);
        assert_eq!(orientation(&o, &y, &x, &z), Orientation::Negative);
        assert_eq!(
            orientation(&o, &x, &y, &p(3., 7., 0.)),
            Orientation::Coplanar
        );
        // A perturbation far below float resolution of the inputs' sum is still seen.
        let tiny = p(0.1, 0.2, f64::MIN_POSITIVE);
        assert_eq!(orientation(&o, &x, &y, &tiny), Orientation::Positive);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]

        #[test]
        fn the_collinearity_filter_agrees_with_cgal(
            cells in proptest::collection::vec((-3i32..=3, -3i32..=3, -3i32..=3, -2i32..=2), 2),
            scale in proptest::sample::select(vec![1.0, 0.1, 1e-7, 3e5]),
            far in proptest::sample::select(vec![3.0, -0.5, 1.0 / 3.0]),
        ) {
            let q = super::super::plane::tests::nudged_lattice(&cells, scale);
            // Three points of one line, up to the rounding of the third.
            let third = q[0] + (q[1] - q[0]) * far;
            let line = bridge::collinear3(&p3(&q[0]), &p3(&q[1]), &p3(&third));
            proptest::prop_assert_eq!(collinear(&q[0], &q[1], &third), line);
        }
    }

    #[test]
    fn coplanar_side_of_a_line() {
        let (o, x, y) = (p(0., 0., 0.), p(1., 0., 0.), p(1., 1., 0.));
        let side = |s: Point| coplanar_side(&o, &x, &y, &s);
        assert_eq!(side(p(-5., 1e-300, 0.)), Orientation::Positive);
        assert_eq!(side(p(7., 0., 0.)), Orientation::Coplanar);
        assert_eq!(side(p(0., -1., 0.)), Orientation::Negative);
    }

    #[test]
    fn collinear_is_exact() {
        assert!(collinear(&p(0., 0., 0.), &p(1., 1., 1.), &p(3., 3., 3.)));
        assert!(!collinear(
            &p(0., 0., 0.),
            &p(1., 1., 1.),
            &p(3., 3., 3.000000000000001)
        ));
    }

    // Table of (description, t, f, expected improper contact).
    #[test]
    fn contact_rule_fixtures() {
        let a = p(0., 0., 0.);
        let b = p(1., 0., 0.);
        let c = p(0., 1., 0.);
        let cases: Vec<(&str, Triangle, Triangle, bool)> = vec![
            (
                "disjoint",
                tri([a, b, c], [0, 1, 2]),
                tri([p(0., 0., 1.), p(1., 0., 1.), p(0., 1., 1.)], [3, 4, 5]),
                false,
            ),
            (
                "touching at a point without shared id",
                tri([a, b, c], [0, 1, 2]),
                tri([p(0.2, 0.2, 0.), p(1., 0., 1.), p(0., 1., 1.)], [3, 4, 5]),
                true,
            ),
            (
                "shared vertex only, apart elsewhere",
                tri([a, b, c], [0, 1, 2]),
                tri([a, p(-1., 0., 1.), p(0., -1., 1.)], [0, 4, 5]),
                false,
            ),
            (
                "shared vertex, opposite edge pierces",
                tri([a, b, c], [0, 1, 2]),
                tri([a, p(0.2, 0.2, -1.), p(0.2, 0.2, 1.)], [0, 4, 5]),
                true,
            ),
            (
                "shared vertex, coplanar and overlapping angles",
                tri([a, b, c], [0, 1, 2]),
                tri([a, p(1., 1., 0.), p(2., 0.5, 0.)], [0, 4, 5]),
                true,
            ),
            (
                "shared vertex, coplanar, edge along an edge",
                tri([a, b, c], [0, 1, 2]),
                tri([a, p(2., 0., 0.), p(1., -1., 0.)], [0, 4, 5]),
                true,
            ),
            (
                "shared vertex, coplanar, opposite angles",
                tri([a, b, c], [0, 1, 2]),
                tri([a, p(-1., 0., 0.), p(0., -1., 0.)], [0, 4, 5]),
                false,
            ),
            (
                "shared edge, folded",
                tri([a, b, c], [0, 1, 2]),
                tri([b, a, p(0.5, -0.5, 1.)], [1, 0, 4]),
                false,
            ),
            (
                "shared edge, coplanar opposite sides",
                tri([a, b, c], [0, 1, 2]),
                tri([b, a, p(0.5, -1., 0.)], [1, 0, 4]),
                false,
            ),
            (
                "shared edge, coplanar same side",
                tri([a, b, c], [0, 1, 2]),
                tri([b, a, p(0.5, 0.2, 0.)], [1, 0, 4]),
                true,
            ),
            (
                "shared vertex, nearly coplanar, opposite edge pierces (bunny00)",
                tri(
                    [
                        p(-0.283879, -0.488218, 0.147095),
                        p(-0.29139, -0.484629, 0.147386),
                        p(-0.272697, -0.490222, 0.136861),
                    ],
                    [11622, 17741, 2470],
                ),
                tri(
                    [
                        p(-0.269487, -0.490763, 0.130334),
                        p(-0.287088, -0.487534, 0.152203),
                        p(-0.283879, -0.488218, 0.147095),
                    ],
                    [6849, 10631, 11622],
                ),
                true,
            ),
            (
                "collinear triangle",
                tri([a, b, p(2., 0., 0.)], [0, 1, 2]),
                tri([p(0., 0., 5.), p(1., 0., 5.), p(0., 1., 5.)], [3, 4, 5]),
                true,
            ),
            (
                "same ids twice",
                tri([a, b, c], [0, 1, 2]),
                tri([a, c, b], [0, 2, 1]),
                true,
            ),
        ];
        for (what, t, f, expected) in cases {
            assert_eq!(triangles_meet_improperly(&t, &f), expected, "{what}");
            assert_eq!(
                triangles_meet_improperly(&f, &t),
                expected,
                "{what} (swapped)"
            );
        }
    }

    #[test]
    fn segment_contacts() {
        let t = tri([p(0., 0., 0.), p(1., 0., 0.), p(0., 1., 0.)], [0, 1, 2]);
        assert!(segment_meets_triangle(
            &p(0.2, 0.2, -1.),
            &p(0.2, 0.2, 1.),
            &t
        ));
        assert!(segment_meets_triangle(
            &p(0.5, 0.5, -1.),
            &p(0.5, 0.5, 1.),
            &t
        ));
        assert!(segment_meets_triangle(
            &p(0.2, 0.2, 0.),
            &p(0.2, 0.2, 1.),
            &t
        ));
        assert!(!segment_meets_triangle(
            &p(0.6, 0.6, -1.),
            &p(0.6, 0.6, 1.),
            &t
        ));
        assert!(!segment_meets_triangle(
            &p(0.2, 0.2, 1e-300),
            &p(0.2, 0.2, 1.),
            &t
        ));
    }

    #[test]
    fn first_contact_in_batch() {
        let t = tri([p(0., 0., 0.), p(1., 0., 0.), p(0., 1., 0.)], [0, 1, 2]);
        let far = tri([p(5., 5., 5.), p(6., 5., 5.), p(5., 6., 5.)], [3, 4, 5]);
        let hit = tri(
            [p(0.2, 0.2, -1.), p(0.2, 0.2, 1.), p(3., 3., 0.)],
            [6, 7, 8],
        );
        assert_eq!(first_improper_contact(&t, &[far, far, hit, far]), Some(2));
        assert_eq!(first_improper_contact(&t, &[far]), None);
        assert_eq!(first_improper_contact(&t, &[]), None);
    }
}
