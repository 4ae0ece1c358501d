//! CGAL's Delaunay tetrahedralisation of a point set, the solid the sculpted carcase carves
//! (src/recon/sculpt.rs). CGAL's predicates are exact, so the cells form a proper simplicial
//! complex: any subset of them is bounded by triangles that meet only in shared vertices and
//! edges.

use super::ffi::bridge;
use super::{p3, KernelError};
use crate::geometry::Point;

/// A neighbour id meaning "outside the convex hull".
pub const OUTSIDE: u32 = u32::MAX;

/// The finite cells of a Delaunay tetrahedralisation.
#[derive(Clone, Debug, Default)]
pub struct Tetrahedralization {
    /// Each cell's four point ids, positively oriented ([`super::orientation`] of the four
    /// is `Positive`).
    pub cells: Vec<[u32; 4]>,
    /// For each cell and each `i`, the cell across the facet opposite vertex `i`, or
    /// [`OUTSIDE`].
    pub neighbors: Vec<[u32; 4]>,
}

/// The Delaunay tetrahedralisation of `points` (exactly equal points are one vertex, the
/// first); an error when they are all coplanar.
pub fn delaunay(points: &[Point]) -> Result<Tetrahedralization, KernelError> {
    let raw: Vec<bridge::P3> = points.iter().map(p3).collect();
    let out = bridge::delaunay_cells(&raw).map_err(|e| KernelError::Delaunay(e.what().into()))?;
    let quads = |v: &[u32]| {
        v.chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect()
    };
    Ok(Tetrahedralization {
        cells: quads(&out.cells),
        neighbors: quads(&out.neighbors),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{orientation, Orientation};

    #[test]
    fn cells_are_positive_and_neighbours_mutual() {
        // A cube's corners and its centre: degenerate (cospherical), so CGAL's symbolic
        // perturbation decides, and the complex must still be consistent.
        let mut pts: Vec<Point> = (0..8)
            .map(|i| Point::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64))
            .collect();
        pts.push(Point::new(0.5, 0.5, 0.5));
        let t = delaunay(&pts).unwrap();
        assert!(!t.cells.is_empty());
        let mut hull_facets = 0;
        let mut volume = 0.0;
        for (c, cell) in t.cells.iter().enumerate() {
            let p = cell.map(|v| pts[v as usize]);
            assert_eq!(
                orientation(&p[0], &p[1], &p[2], &p[3]),
                Orientation::Positive
            );
            volume += (p[1] - p[0])
                .cross(&(p[2] - p[0]))
                .dot(&(p[3] - p[0]))
                .abs()
                / 6.0;
            for i in 0..4 {
                let n = t.neighbors[c][i];
                if n == OUTSIDE {
                    hull_facets += 1;
                    continue;
                }
                // The neighbour holds the facet's three vertices and points back.
                let back = t.neighbors[n as usize].iter().position(|&m| m == c as u32);
                let j = back.expect("neighbours are mutual");
                let mut ours: Vec<u32> = (0..4).filter(|&k| k != i).map(|k| cell[k]).collect();
                let mut theirs: Vec<u32> = (0..4)
                    .filter(|&k| k != j)
                    .map(|k| t.cells[n as usize][k])
                    .collect();
                ours.sort();
                theirs.sort();
                assert_eq!(ours, theirs);
            }
        }
        assert_eq!(hull_facets, 12, "a cube's hull is 12 triangles");
        assert!((volume - 1.0).abs() < 1e-12);
    }

    #[test]
    fn coplanar_points_are_an_error() {
        let pts: Vec<Point> = (0..5)
            .map(|i| Point::new(i as f64, (i * i) as f64, 0.0))
            .collect();
        assert!(matches!(delaunay(&pts), Err(KernelError::Delaunay(_))));
    }
}
