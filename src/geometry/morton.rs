//! Z-order (Morton) keys: sorting by them puts points near in space near in the order, so
//! work done in that order reads memory (mesh, positions, caches) that is already warm.

use rayon::prelude::*;

use super::Point;

/// Bits per axis: 3 × 21 fit a `u64`.
const BITS: u32 = 21;

/// Morton keys of points within one box.
pub struct MortonKeys {
    lo: Point,
    /// Cells per unit length, per axis.
    scale: [f64; 3],
}

impl MortonKeys {
    /// Keys for points inside the box `lo..hi` (points outside are clamped onto it).
    pub fn new(lo: Point, hi: Point) -> MortonKeys {
        let cells = f64::from((1u32 << BITS) - 1);
        let scale = [0, 1, 2].map(|k| {
            let extent = hi[k] - lo[k];
            if extent > 0.0 {
                cells / extent
            } else {
                0.0
            }
        });
        MortonKeys { lo, scale }
    }

    /// The key of `p`: its cell's coordinates, bits interleaved.
    pub fn key(&self, p: &Point) -> u64 {
        let max = f64::from((1u32 << BITS) - 1);
        let cell = |k: usize| ((p[k] - self.lo[k]) * self.scale[k]).clamp(0.0, max) as u64;
        spread(cell(0)) | spread(cell(1)) << 1 | spread(cell(2)) << 2
    }
}

/// The permutation that sorts `ids` by the Morton keys of their points `pos[id]` within
/// the points' bounding box (ties by position in `ids`).
///
/// Reads the points where they are: a copy of 1M of them was a 24 MB block freed just
/// before the Delaunay tetrahedralisation, which led glibc to keep the tetrahedralisation's
/// freed memory too (the 1M run's peak 0.97 → 1.39 GB).
pub fn space_order(pos: &[Point], ids: impl Iterator<Item = u32>) -> Vec<usize> {
    let ids: Vec<u32> = ids.collect();
    let at = |i: &u32| &pos[*i as usize];
    let Some(first) = ids.first().map(at) else {
        return Vec::new();
    };
    let (lo, hi) = ids
        .iter()
        .map(at)
        .fold((*first, *first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let keys = MortonKeys::new(lo, hi);
    // In parallel: the optimiser sorts every edge of a 1M-point mesh this way once per pass.
    let mut keyed: Vec<(u64, u32)> = ids
        .par_iter()
        .enumerate()
        .map(|(k, i)| (keys.key(at(i)), k as u32))
        .collect();
    keyed.par_sort_unstable();
    keyed.into_iter().map(|(_, k)| k as usize).collect()
}

/// The low 21 bits of `x`, two zero bits after each.
fn spread(x: u64) -> u64 {
    let mut x = x & 0x1f_ffff;
    x = (x | x << 32) & 0x1f_0000_0000_ffff;
    x = (x | x << 16) & 0x1f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_puts_each_bit_three_apart() {
        for bit in 0..BITS {
            assert_eq!(spread(1 << bit), 1 << (3 * bit));
        }
        assert_eq!(spread(u64::MAX), 0x1249_2492_4924_9249);
    }

    #[test]
    fn space_order_sorts_by_key() {
        let pos: Vec<Point> = (0..50)
            .map(|i| Point::new(f64::from(i * 37 % 50), f64::from(i * 11 % 7), 0.5))
            .collect();
        let ids = [7u32, 3, 44, 12, 3, 29, 0];
        let order = space_order(&pos, ids.iter().copied());
        // The box of the points of `ids`: x from 0 to 44, y from 0 to 6.
        let keys = MortonKeys::new(Point::new(0.0, 0.0, 0.5), Point::new(44.0, 6.0, 0.5));
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..ids.len()).collect::<Vec<_>>());
        for w in order.windows(2) {
            let key = |i: usize| keys.key(&pos[ids[i] as usize]);
            assert!((key(w[0]), w[0]) < (key(w[1]), w[1]));
        }
        assert!(space_order(&pos, std::iter::empty()).is_empty());
    }

    #[test]
    fn keys_follow_the_octants() {
        let keys = MortonKeys::new(Point::origin(), Point::new(1.0, 1.0, 1.0));
        // Octant (x, y, z) halves give the top three bits z y x.
        let octant = |x: f64, y: f64, z: f64| keys.key(&Point::new(x, y, z)) >> (3 * BITS - 3);
        assert_eq!(octant(0.2, 0.2, 0.2), 0b000);
        assert_eq!(octant(0.7, 0.2, 0.2), 0b001);
        assert_eq!(octant(0.2, 0.7, 0.2), 0b010);
        assert_eq!(octant(0.2, 0.2, 0.7), 0b100);
        assert_eq!(octant(0.7, 0.7, 0.7), 0b111);
        // Clamped outside, and a flat box does not divide by zero.
        assert_eq!(keys.key(&Point::new(-5.0, -5.0, -5.0)), 0);
        let flat = MortonKeys::new(Point::origin(), Point::new(1.0, 1.0, 0.0));
        assert_eq!(flat.key(&Point::new(0.0, 0.0, 3.0)), 0);
    }
}
