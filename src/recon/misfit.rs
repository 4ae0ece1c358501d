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
//!
//! The same measure, with the energy, decides which of several starts is kept
//! ([`Judgement::prevails`]), and whether the draws of one start go on ([`Judgement::settled`]).

use rayon::prelude::*;

use crate::geometry::kdtree::KdTree;
use crate::geometry::Point;
use crate::mesh::{Mesh, VertexId};

/// A triangulation whose faces lie this much closer to the points than another's (their
/// misfit below this fraction of the faces it replaces) replaces it even at a higher energy:
/// the energy is there to refuse folds, and a fold lies on its points, so it cannot make its
/// region that much closer. On camel's vertices two hanging pieces regrown front by front
/// came 18× and 47× closer at 17 % and 11 % more energy, and were refused by repair (131 ‰
/// from the truth; kept, 32.6 ‰). Of the 52 rows of the dense and the three CGAL suites
/// this changed no other.
pub(super) const FAR_CLOSER: f64 = 0.5;

/// A triangulation of the run's points with its criterion energy, to be judged against
/// another of the same points.
pub(super) struct Fit<'a> {
    pub mesh: &'a Mesh,
    pub energy: f64,
}

impl<'a> Fit<'a> {
    pub fn of(mesh: &'a Mesh, energy: f64) -> Self {
        Fit { mesh, energy }
    }

    /// This triangulation judged against `other` where they differ: only the faces that
    /// differ are compared, so a small change is judged by what it changed, not drowned in
    /// the rest of the surface.
    pub fn against(&self, other: &Fit, pos: &[Point], tree: &KdTree) -> Judgement {
        let (gone, made) = self.mesh.replaced_triangles(other.mesh);
        Judgement {
            now: misfit(pos, tree, &made),
            was: misfit(pos, tree, &gone),
            energies: (self.energy, other.energy),
            same: gone.is_empty() && made.is_empty(),
        }
    }
}

/// How one triangulation fits the points against another, where they differ.
#[derive(Clone, Copy, Debug)]
pub(super) struct Judgement {
    /// Misfit of the faces only the one has.
    now: f64,
    /// Misfit of the faces only the other has.
    was: f64,
    /// The one's energy and the other's.
    energies: (f64, f64),
    /// Whether they have the same triangles.
    same: bool,
}

impl Judgement {
    /// The two have the same triangles: whatever made them, it made no other.
    pub fn same(&self) -> bool {
        self.same
    }

    /// Whether a repair pass is kept: its faces lie closer to the points than those they
    /// replace, and its energy is not higher, unless they lie [`FAR_CLOSER`].
    pub fn replaces(&self) -> bool {
        let no_higher = self.energies.0 <= self.energies.1;
        self.now < self.was && (no_higher || self.now < FAR_CLOSER * self.was)
    }

    /// Whether the one of two starts is kept over the other: the one whose faces lie
    /// [`FAR_CLOSER`] to the points where they differ, if either is (a membrane or a bridge
    /// the other has not), else the lower energy. The energy picked the starts (README,
    /// "Four starts"), but on dense scans a draw with a bridge the other has not can have
    /// the lower energy: triceratops' 50k points, 614.7 against 623.0 at 82.2 ‰ against
    /// 28.2, its faces 4.5× farther from the points. Closeness alone is no better a judge
    /// on sparse inputs, where every face lies far from the points: it kept a thesis start
    /// over the sculpted one of lower energy on fandisk's and dino's vertices (6.01 and
    /// 14.42 ‰ against 0.62 and 7.90).
    pub fn prevails(&self) -> bool {
        if self.now < FAR_CLOSER * self.was {
            true
        } else if self.was < FAR_CLOSER * self.now {
            false
        } else {
            self.energies.0 < self.energies.1
        }
    }

    /// Neither lies [`FAR_CLOSER`] than the other where they differ: no membrane or bridge
    /// that one has and the other has not, so whatever made them differ decided little.
    pub fn settled(&self) -> bool {
        self.now >= FAR_CLOSER * self.was && self.was >= FAR_CLOSER * self.now
    }
}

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

    /// Points on the triangle `t` of `pos`, `k` steps along each side.
    fn on_triangle(pos: &[Point], t: [u32; 3], k: usize) -> Vec<Point> {
        let [a, b, c] = t.map(|v| pos[v as usize].coords);
        let mut out = Vec::new();
        for i in 0..=k {
            for j in 0..=k - i {
                let (u, v) = (i as f64 / k as f64, j as f64 / k as f64);
                out.push(Point::from(a + (b - a) * u + (c - a) * v));
            }
        }
        out
    }

    /// `a` (a mesh and its energy) judged against `b`.
    fn judge(a: (&Mesh, f64), b: (&Mesh, f64), pos: &[Point], tree: &KdTree) -> Judgement {
        Fit::of(a.0, a.1).against(&Fit::of(b.0, b.1), pos, tree)
    }

    #[test]
    fn triangulations_are_judged_by_how_close_they_lie_to_the_points_where_they_differ() {
        let (pos, faces) = crate::geometry::criteria::test_support::octahedron();
        let surface = Mesh::from_faces(6, &faces).unwrap();
        // One edge flipped: its two new triangles cut through the solid.
        let mut cut = surface.clone();
        cut.flip(0).expect("an octahedron's edges flip");
        let (gone, made) = cut.replaced_triangles(&surface);
        assert_eq!((gone.len(), made.len()), (2, 2));
        // The true surface sampled finely: the octahedron far closer than the cut one.
        let fine: Vec<Point> = faces
            .iter()
            .flat_map(|&t| on_triangle(&pos, t, 40))
            .collect();
        let tree = KdTree::over(&fine);
        assert!(judge((&surface, 2.0), (&cut, 1.0), &pos, &tree).replaces());
        assert!(!judge((&cut, 1.0), (&surface, 2.0), &pos, &tree).replaces());
        assert!(!judge((&cut, 1.0), (&surface, 2.0), &pos, &tree).settled());
        assert!(!judge((&surface, 1.0), (&surface, 2.0), &pos, &tree).replaces());
        // Only the same triangles are the same, whatever the energies.
        assert!(judge((&surface, 1.0), (&surface, 2.0), &pos, &tree).same());
        assert!(!judge((&cut, 1.0), (&surface, 1.0), &pos, &tree).same());
        // Among starts too the far closer one prevails at a higher energy, and the other
        // does not at a lower one.
        assert!(judge((&surface, 2.0), (&cut, 1.0), &pos, &tree).prevails());
        assert!(!judge((&cut, 1.0), (&surface, 2.0), &pos, &tree).prevails());
        // Points on both: the replaced faces sampled more finely than the cut's, so the
        // octahedron is closer, but not far closer, and then only at no more energy.
        let mut both: Vec<Point> = gone
            .iter()
            .flat_map(|&t| on_triangle(&pos, t, 13))
            .collect();
        both.extend(made.iter().flat_map(|&t| on_triangle(&pos, t, 11)));
        let tree = KdTree::over(&both);
        let (was, now) = (misfit(&pos, &tree, &made), misfit(&pos, &tree, &gone));
        assert!(FAR_CLOSER * was < now && now < was, "{now} vs {was}");
        assert!(judge((&surface, 1.0), (&cut, 1.0), &pos, &tree).replaces());
        assert!(!judge((&surface, 1.5), (&cut, 1.0), &pos, &tree).replaces());
        // Among starts the far closer one prevails whatever the energies, and where neither
        // is far closer the lower energy does.
        assert!(!judge((&surface, 1.5), (&cut, 1.0), &pos, &tree).prevails());
        assert!(judge((&cut, 1.0), (&surface, 1.5), &pos, &tree).prevails());
        assert!(!judge((&cut, 1.0), (&surface, 1.0), &pos, &tree).prevails());
        // Neither far closer: the two are settled, whichever is judged against which.
        assert!(judge((&surface, 1.5), (&cut, 1.0), &pos, &tree).settled());
        assert!(judge((&cut, 1.0), (&surface, 1.5), &pos, &tree).settled());
    }
}
