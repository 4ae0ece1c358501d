//! Flips and splits inside one plane, which an embedded mesh decides without a search of it
//! (exact).
//!
//! A flip or a point's insertion is legal when its new triangles meet the rest of the mesh
//! only in shared vertices and edges, which takes a search of the mesh and an exact test of
//! each triangle it finds. Where all the points involved lie in one plane, the mesh already
//! answers, one way or the other.
//!
//! *Retiling* is legal. When the new triangles cover exactly the old ones, the old ones met
//! every other face F only in vertices or edges they shared with it, all of them on the
//! region's boundary (its inner edges have no other face), and the boundary's vertices and
//! edges are still vertices and edges of the new triangles. So F meets the new triangles
//! only where they share a vertex or an edge, and the new triangles meet one another only in
//! their shared edges and corners. Three changes retile:
//!
//! - the flip of an edge a b whose quadrilateral a c b d lies in one plane and is strictly
//!   convex: the new diagonal c d runs inside it;
//! - the split of a face a b c at a point strictly inside it, in its plane (and the
//!   removal of such a point of degree 3, the reverse);
//! - the split of an edge at a point strictly inside it (exactly on its line): each of the
//!   edge's two faces is cut in two within itself, whatever the angle between them, so it
//!   needs no test at all.
//!
//! *Folding* is illegal: two new triangles in one plane that share an edge and have their
//! third corners strictly on one side of it overlap near its middle. A flat quadrilateral
//! whose corners a and b lie on one side of c d makes two such triangles. So does a split
//! at a point p of the face's plane strictly beyond the line of its edge b c: with signed
//! areas in the plane, A(a b p) + A(b c p) + A(c a p) = A(a b c) > 0 and A(b c p) < 0, so
//! A(a b p) or A(c a p) is positive, and then a b p or c a p folds onto b c p across their
//! shared edge b p or c p.
//!
//! Points on planes are common (slice stacks whose slices each share one z, synthetic grids,
//! CAD), and there every contact test is exact arithmetic: on a 5,400-point grid of a cube,
//! taking points out of the mesh flip by flip spent half of a reconstruction's time in such
//! tests, and a point in the plane tests many sites that fold before one that is free. Off a
//! plane the orientation is settled by CGAL's float filter and the test ends there.

use super::ffi::bridge;
use super::p3;
use crate::geometry::Point;

/// What a change inside one plane does to an embedded mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InPlane {
    /// It tiles the region it replaces again: legal.
    Retiles,
    /// Two of its triangles overlap: illegal.
    Folds,
    /// The points are not in one plane, or a degenerate case: search the mesh.
    Neither,
}

impl InPlane {
    /// Legal or not: the verdict where there is one, else what `search` says.
    pub fn or_search(self, search: impl FnOnce() -> bool) -> bool {
        match self {
            InPlane::Retiles => true,
            InPlane::Folds => false,
            InPlane::Neither => search(),
        }
    }
}

fn in_plane(sign: i32) -> InPlane {
    match sign {
        1 => InPlane::Retiles,
        -1 => InPlane::Folds,
        _ => InPlane::Neither,
    }
}

/// The flip of the edge `a b` whose faces have the opposite corners `c` and `d`: `Retiles`
/// when the four lie in one plane and the quadrilateral is strictly convex, `Folds` when
/// they lie in one plane with `c` and `d` strictly on either side of `a b` and `a`, `b`
/// strictly on one side of `c d`.
pub fn flip_in_plane(a: &Point, b: &Point, c: &Point, d: &Point) -> InPlane {
    in_plane(bridge::flip_in_plane(&p3(a), &p3(b), &p3(c), &p3(d)))
}

/// The split of the triangle `a b c` at `p`: `Retiles` when `p` lies in its plane strictly
/// inside it, `Folds` when it lies in its plane strictly beyond the line of one of its edges.
pub fn split_in_plane(a: &Point, b: &Point, c: &Point, p: &Point) -> InPlane {
    in_plane(bridge::split_in_plane(&p3(a), &p3(b), &p3(c), &p3(p)))
}

/// Whether the flip of the edge `a b` (opposite corners `c`, `d`) is one of Lawson's in a
/// plane: the quadrilateral is flat and strictly convex, so the flip retiles, and `d` lies
/// strictly inside the circle through `a b c`, so the flip raises the smallest of the six
/// angles. Such flips end, in any order, with every flat region's edges locally Delaunay.
pub fn flat_flip_is_lawson(a: &Point, b: &Point, c: &Point, d: &Point) -> bool {
    bridge::flat_flip_is_lawson(&p3(a), &p3(b), &p3(c), &p3(d))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64, y: f64, z: f64) -> Point {
        Point::new(x, y, z)
    }

    #[test]
    fn a_flat_quad_retiles_when_strictly_convex_and_folds_when_reflex() {
        // The square with diagonal a b, in the tilted plane x + y + z = 1 (every
        // coordinate below is exact in binary, so the points are exactly on it).
        let on = |u: f64, v: f64| pt(u, v, 1.0 - u - v);
        let (a, b) = (on(0.0, 0.0), on(1.0, 1.0));
        let (c, d) = (on(1.0, 0.0), on(0.0, 1.0));
        assert_eq!(flip_in_plane(&a, &b, &c, &d), InPlane::Retiles);
        assert_eq!(flip_in_plane(&b, &a, &d, &c), InPlane::Retiles);
        // Reflex at a: c d passes outside the quadrilateral.
        let (c2, d2) = (on(0.125, -0.375), on(-0.375, 0.125));
        assert_eq!(flip_in_plane(&a, &b, &c2, &d2), InPlane::Folds);
        // a on the line c d: a flat triangle, left to the search.
        assert_eq!(flip_in_plane(&on(0.5, 0.5), &b, &c, &d), InPlane::Neither);
        // c and d on one side of a b: not two faces of an embedded mesh.
        assert_eq!(flip_in_plane(&a, &b, &c, &on(0.75, 0.25)), InPlane::Neither);
        // d lifted off the plane by the smallest step there is.
        let off = pt(0.0, 1.0, f64::from_bits(1));
        assert_eq!(flip_in_plane(&a, &b, &c, &off), InPlane::Neither);
    }

    #[test]
    fn a_flat_flip_is_lawson_when_the_far_corner_is_inside_the_circle() {
        // In the plane z = 2 (the circle is a 3D one: a tilted plane's (u, v) would not
        // keep distances).
        let on = |u: f64, v: f64| pt(u, v, 2.0);
        // A long thin diagonal a b across a rhombus: d is inside the circle of a b c.
        let (a, b) = (on(0.0, 0.0), on(4.0, 0.0));
        let (c, d) = (on(2.0, -0.5), on(2.0, 0.5));
        assert!(flat_flip_is_lawson(&a, &b, &c, &d));
        // The short diagonal is already Delaunay, and a square's is on the circle: no flip.
        assert!(!flat_flip_is_lawson(&c, &d, &b, &a));
        let (s, t) = (on(1.0, 0.0), on(0.0, 1.0));
        assert!(!flat_flip_is_lawson(&on(0.0, 0.0), &on(1.0, 1.0), &s, &t));
        // Reflex at a (a and b on one side of c d), or off the plane: never.
        assert!(!flat_flip_is_lawson(&a, &b, &c, &on(-1.0, 0.125)));
        assert!(!flat_flip_is_lawson(&a, &b, &c, &pt(2.0, 0.5, 2.0 + 1e-9)));
    }

    #[test]
    fn a_split_in_the_plane_retiles_inside_and_folds_beyond_an_edge() {
        let (a, b, c) = (pt(0.0, 0.0, 2.0), pt(3.0, 0.0, 2.0), pt(0.0, 3.0, 2.0));
        let inside = pt(1.0, 1.0, 2.0);
        assert_eq!(split_in_plane(&a, &b, &c, &inside), InPlane::Retiles);
        assert_eq!(split_in_plane(&a, &c, &b, &inside), InPlane::Retiles);
        assert_eq!(
            split_in_plane(&a, &b, &c, &pt(3.0, 3.0, 2.0)),
            InPlane::Folds
        );
        assert_eq!(
            split_in_plane(&a, &b, &c, &pt(-1.0, 1.0, 2.0)),
            InPlane::Folds
        );
        // On an edge (an edge site) or on an edge's line beyond a corner (then beyond
        // another edge's line too, and folding).
        assert_eq!(
            split_in_plane(&a, &b, &c, &pt(1.5, 0.0, 2.0)),
            InPlane::Neither
        );
        assert_eq!(
            split_in_plane(&a, &b, &c, &pt(4.0, 0.0, 2.0)),
            InPlane::Folds
        );
        let above = pt(1.0, 1.0, 2.0 + 1e-15);
        assert_eq!(split_in_plane(&a, &b, &c, &above), InPlane::Neither);
        let flat = pt(6.0, 0.0, 2.0);
        assert_eq!(
            split_in_plane(&a, &b, &flat, &pt(1.0, 1.0, 2.0)),
            InPlane::Neither
        );
    }
}
