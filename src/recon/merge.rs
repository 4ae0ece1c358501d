//! Merging duplicate input points (exactly equal, or closer than a tolerance) before
//! reconstruction: a mesh cannot have two vertices at one place, and the report counts them.

use rustc_hash::FxHashMap;

use crate::geometry::Point;

/// Distinct points and, for every input point, the index of the distinct point it became.
pub struct Merged {
    /// The distinct points, in order of first appearance.
    pub points: Vec<Point>,
    /// `input index -> distinct index`.
    pub map: Vec<u32>,
    /// For every distinct point, the first input index that produced it.
    pub first_input: Vec<usize>,
}

/// Merges points closer than `tol` (absolute; 0 merges exact duplicates only). Points are
/// hashed to cells of size `tol`; each is compared with the distinct points in the 27
/// neighbouring cells, so the cost is O(n) for any sensible tolerance.
pub fn merge_points(points: &[Point], tol: f64) -> Merged {
    let mut out = Merged {
        points: Vec::with_capacity(points.len()),
        map: Vec::with_capacity(points.len()),
        first_input: Vec::new(),
    };
    if tol <= 0.0 {
        let mut seen: FxHashMap<[u64; 3], u32> =
            FxHashMap::with_capacity_and_hasher(points.len(), Default::default());
        for (i, p) in points.iter().enumerate() {
            let key = [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
            let id = *seen.entry(key).or_insert_with(|| {
                out.points.push(*p);
                out.first_input.push(i);
                (out.points.len() - 1) as u32
            });
            out.map.push(id);
        }
        return out;
    }
    let cell = |p: &Point| [p.x, p.y, p.z].map(|c| (c / tol).floor() as i64);
    let mut grid: FxHashMap<[i64; 3], Vec<u32>> =
        FxHashMap::with_capacity_and_hasher(points.len(), Default::default());
    for (i, p) in points.iter().enumerate() {
        let c = cell(p);
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(ids) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                        if let Some(&id) = ids
                            .iter()
                            .find(|&&id| (out.points[id as usize] - p).norm() <= tol)
                        {
                            found = Some(id);
                            break 'search;
                        }
                    }
                }
            }
        }
        let id = found.unwrap_or_else(|| {
            out.points.push(*p);
            out.first_input.push(i);
            let id = (out.points.len() - 1) as u32;
            grid.entry(c).or_default().push(id);
            id
        });
        out.map.push(id);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_and_near_duplicates() {
        let p = |x| Point::new(x, 0.0, 0.0);
        let pts = [p(0.0), p(1.0), p(0.0), p(-0.0), p(1.0 + 1e-12), p(2.0)];
        let exact = merge_points(&pts, 0.0);
        assert_eq!(exact.points.len(), 4);
        assert_eq!(exact.map, vec![0, 1, 0, 0, 2, 3]);
        let near = merge_points(&pts, 1e-9);
        assert_eq!(near.points.len(), 3);
        assert_eq!(near.map, vec![0, 1, 0, 0, 1, 2]);
        assert_eq!(near.first_input, vec![0, 1, 5]);
    }
}
