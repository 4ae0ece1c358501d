//! How far triangles lie from the input points: repair's measure of whether a pass brought
//! the surface closer to them (beyond the thesis).
//!
//! Every point is a vertex, so the distance from the mesh to the true surface is made
//! inside the faces: a membrane over a concavity or a bridge across a gap lies far from
//! every point, a face of a good surface within about a spacing of its corners. The
//! squared distance to the nearest point, integrated over the faces a pass replaced and
//! over those it made, compares the two triangulations of its region directly; it measures
//! the mean distance to the points and, through the square, is dominated by the worst faces,
//! as the Hausdorff distance is. Long edges, which find the regions, were a poorer judge of
//! the passes: on a slice stack most of them span the gaps between slices and are the
//! rule, not a defect (*The repair stage* in the README).

use rayon::prelude::*;

use crate::geometry::kdtree::KdTree;
use crate::geometry::Point;
use crate::mesh::VertexId;

/// ∫ d² dA over `triangles`, d the distance to the nearest point of `tree` (over `pos`):
/// the area times the mean of d² at the centroid and the three edge midpoints, where a long
/// face is farthest from its corners (the corners are points: d = 0 there).
pub(super) fn misfit(pos: &[Point], tree: &KdTree, triangles: &[[VertexId; 3]]) -> f64 {
    let d2 = |q: Point| tree.nearest(&q, 1).first().map_or(0.0, |n| n.0);
    let each: Vec<f64> = triangles
        .par_iter()
        .with_min_len(256)
        .map(|t| {
            let [a, b, c] = t.map(|v| pos[v as usize].coords);
            let area = 0.5 * (b - a).cross(&(c - a)).norm();
            let probes = [
                (a + b + c) / 3.0,
                (a + b) / 2.0,
                (b + c) / 2.0,
                (c + a) / 2.0,
            ];
            area * probes.into_iter().map(|p| d2(Point::from(p))).sum::<f64>() / 4.0
        })
        .collect();
    // Summed in order, so the total does not depend on how rayon split the work.
    each.iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square grid of `k`×`k` points, `step` apart, in the plane z = `z(x)`.
    fn grid(k: usize, step: f64, z: impl Fn(f64) -> f64) -> Vec<Point> {
        let mut out = Vec::new();
        for i in 0..k {
            for j in 0..k {
                let (x, y) = (i as f64 * step, j as f64 * step);
                out.push(Point::new(x, y, z(x)));
            }
        }
        out
    }

    #[test]
    fn a_triangle_lifted_off_the_points_misfits_by_its_area_times_the_height_squared() {
        let mut pos = grid(41, 0.025, |_| 0.0);
        let corners = [
            Point::new(0.2, 0.2, 0.1),
            Point::new(0.8, 0.2, 0.1),
            Point::new(0.5, 0.8, 0.1),
        ];
        pos.extend(corners);
        let n = pos.len() as u32;
        // The tree over the grid only: the corners are not points of the sampling here.
        let tree = KdTree::over(&pos[..pos.len() - 3]);
        let m = misfit(&pos, &tree, &[[n - 3, n - 2, n - 1]]);
        let area = 0.5 * 0.6 * 0.6;
        // Every probe is 0.1 above the grid and at most half a grid step beside a point.
        let (low, high) = (area * 0.01, area * (0.01 + 2.0 * 0.0125f64.powi(2)));
        assert!(low <= m && m <= high, "{m} not in [{low}, {high}]");
        assert_eq!(misfit(&pos, &tree, &[]), 0.0);
    }

    #[test]
    fn a_membrane_over_a_valley_misfits_more_than_the_faces_down_into_it() {
        // Points on a V-shaped valley along y; its two rims and its floor are lines of points.
        let pos = grid(21, 0.05, |x| (x - 0.5).abs());
        let tree = KdTree::over(&pos);
        let id = |i: usize, j: usize| (i * 21 + j) as u32;
        // Across the valley from rim to rim, at two rows: the membrane.
        let membrane = [
            [id(0, 0), id(20, 0), id(20, 4)],
            [id(0, 0), id(20, 4), id(0, 4)],
        ];
        // Down to the floor and up again: the surface.
        let floor = [
            [id(0, 0), id(10, 0), id(10, 4)],
            [id(0, 0), id(10, 4), id(0, 4)],
            [id(10, 0), id(20, 0), id(20, 4)],
            [id(10, 0), id(20, 4), id(10, 4)],
        ];
        let (over, down) = (misfit(&pos, &tree, &membrane), misfit(&pos, &tree, &floor));
        assert!(over > 10.0 * down, "membrane {over}, floor {down}");
    }
}
