//! Positions, the plain indexed triangle list shared by IO, the kernel and evaluation,
//! and the geometric quantities (curvature criteria) that work on a mesh plus positions.

/// A point in space; every coordinate in carcase is an `f64`.
pub type Point = nalgebra::Point3<f64>;

/// A triangle mesh as a vertex array and a face list, with no connectivity: what files hold,
/// what other tools produce (possibly open, non-manifold or self-intersecting), and what the
/// kernel indexes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct IndexedMesh {
    /// Vertex positions.
    pub vertices: Vec<Point>,
    /// Triangles as indices into `vertices`, counter-clockwise seen from outside.
    pub faces: Vec<[u32; 3]>,
}

impl IndexedMesh {
    /// The axis-aligned bounding box of the vertices, `None` when there are none.
    pub fn bounding_box(&self) -> Option<(Point, Point)> {
        bounding_box(&self.vertices)
    }
}

/// The axis-aligned bounding box of `points`, `None` when empty.
pub fn bounding_box(points: &[Point]) -> Option<(Point, Point)> {
    let first = *points.first()?;
    Some(
        points
            .iter()
            .fold((first, first), |(lo, hi), p| (lo.inf(p), hi.sup(p))),
    )
}

pub mod criteria;
pub mod kdtree;
pub mod morton;
