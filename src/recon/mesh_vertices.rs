//! The nearest mesh vertices of a point while points go in, at a cost per round that follows
//! the round's own points, not the mesh: a tree over the vertices there were when it was
//! built, and a small one over those added since, rebuilt each round. A repair pass puts a
//! few thousand points back into a mesh of 300k in some twenty rounds, and rebuilding one
//! tree over every vertex each round was most of repair's time there.

use crate::geometry::kdtree::{nearer, KdTree};
use crate::geometry::Point;
use crate::mesh::Mesh;

/// Nearest-vertex queries over the non-isolated vertices of a growing mesh.
pub struct MeshVertices {
    base: KdTree,
    base_items: Vec<(Point, u32)>,
    added: Vec<(Point, u32)>,
    fresh: KdTree,
}

impl MeshVertices {
    /// The vertices of `mesh` now.
    pub fn new(mesh: &Mesh, pos: &[Point]) -> Self {
        MeshVertices::over(
            (0..mesh.n_vertices() as u32)
                .filter(|&v| !mesh.is_isolated(v))
                .map(|v| (pos[v as usize], v))
                .collect(),
        )
    }

    fn over(items: Vec<(Point, u32)>) -> Self {
        MeshVertices {
            base: KdTree::new(items.clone()),
            base_items: items,
            added: Vec::new(),
            fresh: KdTree::new(Vec::new()),
        }
    }

    /// Records that the points `placed` became vertices. Each call rebuilds only the tree of
    /// the vertices added since the base was built, and the base once those outnumber it:
    /// never more than one tree over the whole mesh, and in a large mesh taking back a few
    /// points (repair), a tree over those few.
    pub fn add(&mut self, pos: &[Point], placed: &[u32]) {
        self.added
            .extend(placed.iter().map(|&v| (pos[v as usize], v)));
        if self.added.len() > self.base_items.len() {
            let mut all = std::mem::take(&mut self.base_items);
            all.append(&mut self.added);
            *self = MeshVertices::over(all);
        } else {
            self.fresh = KdTree::new(self.added.clone());
        }
    }

    /// The `k` nearest vertices to `q` as (squared distance, vertex), exactly as one tree
    /// over all of them would give them ([`KdTree::nearest`]).
    pub fn nearest(&self, q: &Point, k: usize) -> Vec<(f64, u32)> {
        let (a, b) = (self.base.nearest(q, k), self.fresh.nearest(q, k));
        let (mut i, mut j) = (0, 0);
        let mut out = Vec::with_capacity(k);
        while out.len() < k && (i < a.len() || j < b.len()) {
            if j == b.len() || (i < a.len() && nearer(a[i], b[j])) {
                out.push(a[i]);
                i += 1;
            } else {
                out.push(b[j]);
                j += 1;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answers_as_one_tree_over_the_vertices_while_they_are_added() {
        // Half on a grid, for ties, half scattered.
        let pos: Vec<Point> = (0..2000u32)
            .map(|i| {
                let t = f64::from(i);
                if i % 2 == 0 {
                    Point::new(t % 10.0, (t / 10.0).floor() % 10.0, (t / 100.0).floor())
                } else {
                    Point::new(
                        (t * 0.618).fract(),
                        (t * 0.414).fract(),
                        (t * 0.732).fract(),
                    ) * 10.0
                }
            })
            .collect();
        let mut index = MeshVertices::over((0..4).map(|v| (pos[v as usize], v)).collect());
        let (mut next, mut round) = (4u32, 1u32);
        while next < pos.len() as u32 {
            let placed: Vec<u32> = (next..(next + round).min(pos.len() as u32)).collect();
            next += placed.len() as u32;
            round += 7;
            index.add(&pos, &placed);
            let one = KdTree::new((0..next).map(|v| (pos[v as usize], v)).collect());
            for q in pos.iter().step_by(37) {
                let q = q + nalgebra::Vector3::repeat(0.5);
                assert_eq!(index.nearest(&q, 6), one.nearest(&q, 6), "after {next}");
            }
        }
    }
}
