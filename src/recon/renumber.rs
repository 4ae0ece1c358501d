//! The points numbered in space order for the run, and back for the output.
//!
//! Every stage reads the positions, the mesh's arrays and the flip search's memo by vertex,
//! face and half-edge id, while it works its way through space. With the ids in input order
//! (a scanner's, or random), neighbours in space lie megabytes apart in memory; numbered
//! along a Morton curve they share cache lines. On 1M points of a sphere given in random
//! order, renumbering the points and then the faces took a run from 71.6 s to 48.2 s
//! (optimisation 43.5 → 25.8 s), with the same energy to 13 digits.
//!
//! Every stage works on run ids, so the mesh depends on the point set, not on the order
//! a file lists it in (only `--order input` follows the file, and of points closer than
//! `--merge-tol` the first listed stands for the rest); the mesh written has the merged
//! points' numbering, in the file's order.

use crate::geometry::morton::space_order;
use crate::geometry::{IndexedMesh, Point};

/// A bijection between the merged points' ids and the run's.
pub struct Renumbering {
    /// `run id -> merged id`.
    merged: Vec<u32>,
    /// `merged id -> run id`.
    run: Vec<u32>,
}

impl Renumbering {
    /// The run ids of `points`: their ranks along a Morton curve through their bounding box,
    /// points in one cell of the curve by their coordinates, so that the ranks depend on
    /// the points alone (`points` are distinct).
    pub fn in_space_order(points: &[Point]) -> Renumbering {
        use rayon::prelude::*;
        // `space_order` keeps ties in the order given: give them by coordinates.
        let bits = |i: &u32| {
            let p = points[*i as usize];
            [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits())
        };
        let mut by_coordinates: Vec<u32> = (0..points.len() as u32).collect();
        by_coordinates.par_sort_unstable_by_key(bits);
        let merged: Vec<u32> = space_order(points, by_coordinates.iter().copied())
            .into_iter()
            .map(|k| by_coordinates[k])
            .collect();
        let mut run = vec![0; merged.len()];
        for (r, &m) in merged.iter().enumerate() {
            run[m as usize] = r as u32;
        }
        Renumbering { merged, run }
    }

    /// The points by run id.
    pub fn points(&self, merged: &[Point]) -> Vec<Point> {
        self.merged.iter().map(|&m| merged[m as usize]).collect()
    }

    /// The run id of merged point `m`.
    pub fn run_id(&self, m: u32) -> u32 {
        self.run[m as usize]
    }

    /// The merged id of run point `r`.
    pub fn merged_id(&self, r: u32) -> u32 {
        self.merged[r as usize]
    }

    /// A mesh over the run's points as the same mesh over the merged points `merged`.
    pub fn mesh_to_merged(&self, mesh: IndexedMesh, merged: Vec<Point>) -> IndexedMesh {
        let faces = mesh
            .faces
            .into_iter()
            .map(|f| f.map(|r| self.merged_id(r)))
            .collect();
        IndexedMesh {
            vertices: merged,
            faces,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scattered(n: usize) -> Vec<Point> {
        // A multiplicative sequence: neighbours in the list are far apart in space.
        (0..n)
            .map(|i| {
                let t = i as f64 * 0.618_033_988_749_895;
                Point::new(t.fract(), (t * 7.3).fract(), (t * 13.1).fract())
            })
            .collect()
    }

    #[test]
    fn ids_go_there_and_back() {
        let pts = scattered(500);
        let r = Renumbering::in_space_order(&pts);
        let run = r.points(&pts);
        for m in 0..pts.len() as u32 {
            let id = r.run_id(m);
            assert_eq!(r.merged_id(id), m);
            assert_eq!(run[id as usize], pts[m as usize]);
        }
    }

    #[test]
    fn run_ids_do_not_depend_on_the_order_of_the_points() {
        // Points in one cell of the curve (1e-9 apart in a unit box: 2²¹ cells per axis).
        let mut pts = scattered(300);
        let base = pts[0];
        for k in 1..6 {
            pts.push(base + nalgebra::Vector3::new(1e-9 * k as f64, 0.0, -1e-9 * k as f64));
        }
        let mut reversed = pts.clone();
        reversed.reverse();
        let (a, b) = (
            Renumbering::in_space_order(&pts),
            Renumbering::in_space_order(&reversed),
        );
        assert_eq!(a.points(&pts), b.points(&reversed));
    }

    #[test]
    fn run_neighbours_are_near_in_space() {
        let pts = scattered(4096);
        let step = |p: &[Point]| -> f64 { p.windows(2).map(|w| (w[1] - w[0]).norm()).sum() };
        let run = Renumbering::in_space_order(&pts).points(&pts);
        // A Morton walk through 4096 points of the unit cube is a few times their spacing
        // per step; the input's order jumps half the cube.
        assert!(
            step(&run) * 5.0 < step(&pts),
            "{} vs {}",
            step(&run),
            step(&pts)
        );
    }

    #[test]
    fn a_mesh_comes_back_over_the_merged_points() {
        let pts = scattered(4);
        let r = Renumbering::in_space_order(&pts);
        let run = r.points(&pts);
        let faces = vec![[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0]];
        let back = r.mesh_to_merged(
            IndexedMesh {
                vertices: run.clone(),
                faces: faces.clone(),
            },
            pts.clone(),
        );
        assert_eq!(back.vertices, pts);
        for (f, g) in faces.iter().zip(&back.faces) {
            assert_eq!(f.map(|v| run[v as usize]), g.map(|v| pts[v as usize]));
        }
    }
}
