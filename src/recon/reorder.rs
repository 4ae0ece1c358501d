//! Reordering the points before insertion (thesis alg. 8.2.4): v* is the point whose
//! farthest neighbour is farthest (an end of the diameter); the rest follow by decreasing
//! distance to v*. Input order and a seeded shuffle are offered for comparison.
//!
//! The diameter is found by iterated farthest points (start anywhere, jump to the farthest
//! point until the distance stops growing): exact on the data we meet (it always ends at a
//! pair that are each other's farthest point) and O(n) per step instead of O(n²).

use rand::seq::SliceRandom;
use rand::SeedableRng;
use rayon::prelude::*;

use crate::geometry::Point;

/// The insertion order.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Order {
    /// Thesis alg. 8.2.4: v* first, then by decreasing distance from v*.
    #[default]
    Thesis,
    /// As given (the first point is v*).
    Input,
    /// Seeded shuffle (the first point is v*).
    Random,
    /// Coarse to fine: levels of an octree over the bounding box, one point per cell and
    /// level, so every prefix of the order covers the whole object evenly.
    Coarse,
    /// No insertion path: the carcase is carved out of the Delaunay tetrahedralisation
    /// (`super::sculpt`), and the points it leaves inside go in coarse to fine.
    Sculpt,
}

impl Order {
    /// Whether the seed changes this order (for the sculpted carcase, the order of the points
    /// it leaves inside).
    pub fn takes_seed(self) -> bool {
        matches!(self, Order::Random | Order::Coarse | Order::Sculpt)
    }
}

/// The points grouped coarse to fine: group `l` holds one not yet chosen point per occupied
/// cell of side diagonal / 2^l (the first in a seeded shuffle), the last group the rest.
/// Inserted group by group, every intermediate mesh approximates the whole surface and each
/// point lands in a face close to it — unlike a sweep away from v*, which grows a fan of long
/// triangles the flips then have to undo. O(n) per level, O(n log n) in all.
pub fn coarse_levels(points: &[Point], seed: u64) -> Vec<Vec<u32>> {
    let Some((lo, hi)) = crate::geometry::bounding_box(points) else {
        return Vec::new();
    };
    let diag = (hi - lo).norm().max(f64::MIN_POSITIVE);
    let mut order: Vec<u32> = (0..points.len() as u32).collect();
    order.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
    // The points left, in shuffled order, each with its cell at the finest level, from which
    // a coarser level's cell is a shift: each level scans this list in order and keeps the
    // points it does not take. (Scanning the points themselves in shuffled order missed the
    // cache on every point: 1.4 s of a 1M-point run.)
    let mut left: Vec<(u32, [i64; 3])> = order
        .into_iter()
        .map(|i| (i, finest_cell(&(points[i as usize] - lo), diag)))
        .collect();
    let mut levels = Vec::new();
    for l in 0..LEVELS {
        if left.is_empty() {
            break;
        }
        let shift = LEVELS - 1 - l;
        let mut seen = rustc_hash::FxHashSet::default();
        let mut level = Vec::new();
        // Cells also hold points chosen at coarser levels; a level only adds new ones.
        left.retain(|&(i, cell)| {
            let taken = seen.insert(cell.map(|c| c >> shift));
            if taken {
                level.push(i);
            }
            !taken
        });
        levels.push(level);
    }
    if !left.is_empty() {
        levels.push(left.into_iter().map(|(i, _)| i).collect());
    }
    levels
}

/// Levels of [`coarse_levels`] before the rest of the points go in one group.
const LEVELS: u32 = 40;

/// The cell of offset `d` (from the box's low corner) at the finest level, of side
/// `diag / 2^(LEVELS − 1)`. The cell at level `l` is this shifted right by `LEVELS − 1 − l`:
/// `d / diag` scaled by a power of two is exact, so its floor at level `l`, ⌊x·2^l⌋, is
/// ⌊⌊x·2^(LEVELS−1)⌋ / 2^(LEVELS−1−l)⌋, and `d / (diag / 2^l)` rounds as `(d / diag)·2^l`.
fn finest_cell(d: &nalgebra::Vector3<f64>, diag: f64) -> [i64; 3] {
    let scale = f64::powi(2.0, LEVELS as i32 - 1);
    [d.x, d.y, d.z].map(|c| ((c / diag) * scale).floor() as i64)
}

fn farthest_from(points: &[Point], from: &Point) -> (usize, f64) {
    points
        .par_iter()
        .enumerate()
        .map(|(i, p)| (i, (p - from).norm_squared()))
        .reduce(|| (0, -1.0), |a, b| if b.1 > a.1 { b } else { a })
}

/// The index of v*: an end of the diameter.
pub fn outlying_point(points: &[Point]) -> usize {
    let (mut cur, mut best) = farthest_from(points, &points[0]);
    for _ in 0..32 {
        let (next, d) = farthest_from(points, &points[cur]);
        if d <= best {
            break;
        }
        best = d;
        cur = next;
    }
    cur
}

/// The order in which points are inserted, v* first.
pub fn insertion_order(points: &[Point], order: Order, seed: u64) -> Vec<u32> {
    let n = points.len() as u32;
    match order {
        Order::Input => (0..n).collect(),
        Order::Coarse | Order::Sculpt => coarse_levels(points, seed).concat(),
        Order::Random => {
            let mut v: Vec<u32> = (0..n).collect();
            v.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
            v
        }
        Order::Thesis => {
            let star = outlying_point(points);
            let p = points[star];
            let mut rest: Vec<(f64, u32)> = (0..n)
                .filter(|&i| i as usize != star)
                .map(|i| ((points[i as usize] - p).norm_squared(), i))
                .collect();
            rest.par_sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            std::iter::once(star as u32)
                .chain(rest.into_iter().map(|(_, i)| i))
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_order_starts_at_a_diameter_end_and_decreases() {
        let pts: Vec<Point> = (0..50)
            .map(|i| {
                let t = i as f64 * 0.7;
                Point::new(t.cos() * (1.0 + 0.01 * i as f64), t.sin(), 0.1 * t)
            })
            .collect();
        let order = insertion_order(&pts, Order::Thesis, 0);
        let star = pts[order[0] as usize];
        let far = |q: &Point| pts.iter().map(|p| (p - q).norm()).fold(0.0, f64::max);
        let best = pts.iter().map(far).fold(0.0, f64::max);
        assert!((far(&star) - best).abs() < 1e-12);
        let d: Vec<f64> = order[1..]
            .iter()
            .map(|&i| (pts[i as usize] - star).norm())
            .collect();
        assert!(d.windows(2).all(|w| w[0] >= w[1]));
        let mut sorted = order.clone();
        sorted.sort();
        assert_eq!(sorted, (0..50).collect::<Vec<_>>());
    }

    /// Levels as first written: every level scans the shuffled points and floors their
    /// offsets over its own cell size.
    fn coarse_levels_by_floors(points: &[Point], seed: u64) -> Vec<Vec<u32>> {
        let (lo, hi) = crate::geometry::bounding_box(points).unwrap();
        let diag = (hi - lo).norm().max(f64::MIN_POSITIVE);
        let mut order: Vec<u32> = (0..points.len() as u32).collect();
        order.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
        let mut taken = vec![false; points.len()];
        let mut levels = Vec::new();
        for l in 0..LEVELS as i32 {
            if taken.iter().all(|&t| t) {
                break;
            }
            let cell = diag / f64::powi(2.0, l);
            let mut seen = std::collections::HashSet::new();
            let mut level = Vec::new();
            for &i in &order {
                if taken[i as usize] {
                    continue;
                }
                let p = points[i as usize] - lo;
                if seen.insert([p.x, p.y, p.z].map(|c| (c / cell).floor() as i64)) {
                    taken[i as usize] = true;
                    level.push(i);
                }
            }
            levels.push(level);
        }
        let rest: Vec<u32> = order.into_iter().filter(|&i| !taken[i as usize]).collect();
        if !rest.is_empty() {
            levels.push(rest);
        }
        levels
    }

    proptest::proptest! {
        /// The shifted finest cells are the floors of every level: on lattice clouds of any
        /// scale and offset, with repeated points, and on a slab thinner than the finest
        /// cells.
        #[test]
        fn coarse_levels_are_the_floors_of_every_level(
            raw in proptest::collection::vec((0u32..64, 0u32..64, 0u32..64), 1..300),
            scale_exp in -30i32..30,
            offset in -1e6f64..1e6,
            jitter in 0u32..3,
            seed in 0u64..4,
        ) {
            let scale = f64::powi(2.0, scale_exp);
            let pts: Vec<Point> = raw
                .iter()
                .map(|&(x, y, z)| {
                    let f = |c: u32| offset + scale * (c as f64 + jitter as f64 * 0.1);
                    Point::new(f(x), f(y), if jitter == 2 { 1e-300 * z as f64 } else { f(z) })
                })
                .collect();
            proptest::prop_assert_eq!(coarse_levels(&pts, seed), coarse_levels_by_floors(&pts, seed));
        }
    }

    #[test]
    fn coarse_levels_partition_the_points_coarse_to_fine() {
        let pts: Vec<Point> = (0..3000)
            .map(|i| {
                let t = i as f64 * 0.618;
                Point::new(
                    t.sin() * (1.0 + (i % 7) as f64 * 0.01),
                    t.cos(),
                    (i as f64 / 3000.0) - 0.5,
                )
            })
            .collect();
        let levels = coarse_levels(&pts, 1);
        assert_eq!(
            levels[0].len(),
            1,
            "one cell holds the whole box at level 0"
        );
        let mut all: Vec<u32> = levels.concat();
        all.sort();
        assert_eq!(all, (0..3000).collect::<Vec<_>>());
        let sizes: Vec<usize> = levels.iter().map(Vec::len).collect();
        assert!(sizes.windows(2).take(4).all(|w| w[0] <= w[1]), "{sizes:?}");
        assert_eq!(insertion_order(&pts, Order::Coarse, 1), levels.concat());
    }
}
