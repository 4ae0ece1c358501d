//! A static kd-tree over points for nearest-vertex queries. Built by median splits on the
//! widest axis, so it stays balanced on slice data where thousands of points share one
//! coordinate (which trips bucket-based trees).

use super::Point;

const LEAF: usize = 8;

/// Nearest-neighbour search over a fixed set of points, each with a `u32` payload.
pub struct KdTree {
    items: Vec<(Point, u32)>,
    nodes: Vec<Node>,
}

#[derive(Clone, Copy)]
struct Node {
    lo: Point,
    hi: Point,
    start: u32,
    end: u32,
    /// Children, or `u32::MAX` for a leaf.
    left: u32,
    right: u32,
}

impl KdTree {
    /// Builds the tree over `points`, each known by its index.
    pub fn over(points: &[Point]) -> Self {
        KdTree::new(
            points
                .iter()
                .enumerate()
                .map(|(i, p)| (*p, i as u32))
                .collect(),
        )
    }

    /// Builds the tree over `items`.
    pub fn new(items: Vec<(Point, u32)>) -> Self {
        let mut t = KdTree {
            items,
            nodes: Vec::new(),
        };
        if !t.items.is_empty() {
            let n = t.items.len();
            t.build(0, n);
        }
        t
    }

    fn build(&mut self, start: usize, end: usize) -> u32 {
        let slice = &mut self.items[start..end];
        let (mut lo, mut hi) = (slice[0].0, slice[0].0);
        for (p, _) in slice.iter() {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let id = self.nodes.len() as u32;
        self.nodes.push(Node {
            lo,
            hi,
            start: start as u32,
            end: end as u32,
            left: u32::MAX,
            right: u32::MAX,
        });
        if end - start > LEAF {
            let axis = (hi - lo).imax();
            let mid = (end - start) / 2;
            slice.select_nth_unstable_by(mid, |a, b| a.0[axis].total_cmp(&b.0[axis]));
            let l = self.build(start, start + mid);
            let r = self.build(start + mid, end);
            self.nodes[id as usize].left = l;
            self.nodes[id as usize].right = r;
        }
        id
    }

    fn box_dist2(n: &Node, q: &Point) -> f64 {
        (0..3)
            .map(|k| {
                let d = (n.lo[k] - q[k]).max(0.0).max(q[k] - n.hi[k]);
                d * d
            })
            .sum()
    }

    /// The `k` nearest items to `q` as (squared distance, payload), nearest first, ties by
    /// the smaller payload: the answer depends on the items only, never on the tree's shape,
    /// so the answers of two trees merge into exactly the one tree's over both.
    pub fn nearest(&self, q: &Point, k: usize) -> Vec<(f64, u32)> {
        let mut best: Vec<(f64, u32)> = Vec::with_capacity(k + 1);
        if self.nodes.is_empty() || k == 0 {
            return best;
        }
        let mut stack = vec![0u32];
        while let Some(id) = stack.pop() {
            let n = self.nodes[id as usize];
            let worst = if best.len() == k {
                best[k - 1].0
            } else {
                f64::INFINITY
            };
            if Self::box_dist2(&n, q) > worst {
                continue;
            }
            if n.left == u32::MAX {
                for &(p, v) in &self.items[n.start as usize..n.end as usize] {
                    let item = ((p - q).norm_squared(), v);
                    if best.len() < k || nearer(item, best[best.len() - 1]) {
                        let at = best.partition_point(|&b| nearer(b, item));
                        best.insert(at, item);
                        best.truncate(k);
                    }
                }
            } else {
                let (l, r) = (self.nodes[n.left as usize], self.nodes[n.right as usize]);
                // Visit the nearer child first (pushed last).
                if Self::box_dist2(&l, q) < Self::box_dist2(&r, q) {
                    stack.push(n.right);
                    stack.push(n.left);
                } else {
                    stack.push(n.left);
                    stack.push(n.right);
                }
            }
        }
        best
    }

    /// The payloads of all items within distance `r` of `q` (inclusive), in no order.
    pub fn within(&self, q: &Point, r: f64) -> Vec<u32> {
        let mut out = Vec::new();
        if self.nodes.is_empty() {
            return out;
        }
        let r2 = r * r;
        let mut stack = vec![0u32];
        while let Some(id) = stack.pop() {
            let n = self.nodes[id as usize];
            if Self::box_dist2(&n, q) > r2 {
                continue;
            }
            if n.left == u32::MAX {
                out.extend(
                    self.items[n.start as usize..n.end as usize]
                        .iter()
                        .filter(|(p, _)| (p - q).norm_squared() <= r2)
                        .map(|(_, v)| *v),
                );
            } else {
                stack.push(n.left);
                stack.push(n.right);
            }
        }
        out
    }
}

/// Whether `a` comes before `b` among nearest items: nearer, or as near with a smaller payload.
pub fn nearer(a: (f64, u32), b: (f64, u32)) -> bool {
    a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).is_lt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn brute_nearest(pts: &[Point], q: &Point, k: usize) -> Vec<(f64, u32)> {
        let mut all: Vec<(f64, u32)> = (0..pts.len() as u32)
            .map(|i| ((pts[i as usize] - q).norm_squared(), i))
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        all.truncate(k);
        all
    }

    #[test]
    fn matches_brute_force_including_flat_data() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let pts: Vec<Point> = (0..2000)
            .map(|i| {
                Point::new(
                    rng.gen(),
                    rng.gen(),
                    if i % 2 == 0 { 0.5 } else { rng.gen() },
                )
            })
            .collect();
        let tree = KdTree::over(&pts);
        for _ in 0..200 {
            let q = Point::new(rng.gen(), rng.gen(), rng.gen());
            assert_eq!(tree.nearest(&q, 5), brute_nearest(&pts, &q, 5));
            let r = 0.05;
            let mut near = tree.within(&q, r);
            near.sort_unstable();
            let brute: Vec<u32> = (0..pts.len() as u32)
                .filter(|&i| (pts[i as usize] - q).norm() <= r)
                .collect();
            assert_eq!(near, brute);
        }
    }

    #[test]
    fn ties_go_to_the_smaller_payload_whatever_the_tree() {
        // A grid queried at cell centres: eight points at every distance.
        let grid: Vec<Point> = (0..1000)
            .map(|i| {
                Point::new(
                    f64::from(i % 10),
                    f64::from(i / 10 % 10),
                    f64::from(i / 100),
                )
            })
            .collect();
        // The same items in another order make another tree.
        let mut shuffled: Vec<(Point, u32)> = grid.iter().copied().zip(0..).collect();
        shuffled.reverse();
        let (tree, other) = (KdTree::over(&grid), KdTree::new(shuffled));
        for i in 0..100 {
            let q = grid[i * 7 % 1000] + nalgebra::Vector3::repeat(0.5);
            let want = brute_nearest(&grid, &q, 6);
            assert_eq!(tree.nearest(&q, 6), want);
            assert_eq!(other.nearest(&q, 6), want);
        }
    }
}
