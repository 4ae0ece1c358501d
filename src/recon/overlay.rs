//! The contact oracle's overlay: the faces changed since the last snapshot, in a hash grid
//! for small faces and queries and in one dense array of boxes for the rest.
//!
//! The carcase is full of needles (v*, a, p) from v* across the whole surface, whose boxes
//! span thousands of cells: such a face is not gridded but checked by every query, and such
//! a query checks every changed face. The overlay counts the faces such scans visit, so the
//! oracle can rebuild its snapshot once they have cost about as much as a rebuild.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::geometry::Point;
use crate::kernel::Triangle;
use crate::mesh::{FaceId, Mesh};

/// A face or query spanning more grid cells than this is not gridded.
const MAX_CELLS: i64 = 64;

type Cell = (i64, i64, i64);

/// A changed face: its triangle, box, and grid cells (`None`: checked by every query).
struct Entry {
    id: FaceId,
    tri: Triangle,
    lo: Point,
    hi: Point,
    cells: Option<[i64; 6]>,
}

impl Entry {
    fn overlaps(&self, lo: &Point, hi: &Point) -> bool {
        (0..3).all(|k| self.lo[k] <= hi[k] && self.hi[k] >= lo[k])
    }
}

/// The changed faces, gridded.
pub(super) struct Overlay {
    cell: f64,
    cells: HashMap<Cell, Vec<FaceId>>,
    entries: Vec<Entry>,
    /// Index into `entries` by face id (`u32::MAX`: not changed).
    slot: Vec<u32>,
    /// Face ids of the entries without cells.
    big: Vec<FaceId>,
    /// Entries visited outside the grid (scans, and the big entries every query checks).
    scanned: AtomicU64,
}

impl Overlay {
    /// An empty grid sized for the faces of `mesh`.
    pub(super) fn for_mesh(mesh: &Mesh, pos: &[Point]) -> Self {
        Self::with_cell(cell_size(mesh, pos))
    }

    fn with_cell(cell: f64) -> Self {
        Overlay {
            cell,
            cells: HashMap::new(),
            entries: Vec::new(),
            slot: Vec::new(),
            big: Vec::new(),
            scanned: AtomicU64::new(0),
        }
    }

    /// Entries the queries so far visited outside the grid: the work a fresh snapshot saves.
    pub(super) fn scanned(&self) -> u64 {
        self.scanned.load(Ordering::Relaxed)
    }

    fn count_scan(&self, entries: usize) {
        if entries > 0 {
            self.scanned.fetch_add(entries as u64, Ordering::Relaxed);
        }
    }

    pub(super) fn len(&self) -> usize {
        self.entries.len()
    }

    fn entry(&self, id: FaceId) -> Option<&Entry> {
        let s = *self.slot.get(id as usize)?;
        self.entries.get(s as usize)
    }

    /// The grid cells of box `lo..hi`, or `None` when it spans more than `MAX_CELLS`.
    fn range(&self, lo: &Point, hi: &Point) -> Option<[i64; 6]> {
        let c = |x: f64| (x / self.cell).floor() as i64;
        let r = [c(lo.x), c(lo.y), c(lo.z), c(hi.x), c(hi.y), c(hi.z)];
        let side = |k: usize| r[k + 3].saturating_sub(r[k]).saturating_add(1);
        let span = side(0).saturating_mul(side(1)).saturating_mul(side(2));
        (span <= MAX_CELLS).then_some(r)
    }

    fn for_cells(r: &[i64; 6], mut f: impl FnMut(Cell)) {
        for x in r[0]..=r[3] {
            for y in r[1]..=r[4] {
                for z in r[2]..=r[5] {
                    f((x, y, z));
                }
            }
        }
    }

    pub(super) fn remove(&mut self, id: FaceId) {
        let Some(&s) = self.slot.get(id as usize) else {
            return;
        };
        if s == u32::MAX {
            return;
        }
        self.slot[id as usize] = u32::MAX;
        let old = self.entries.swap_remove(s as usize);
        if let Some(moved) = self.entries.get(s as usize) {
            self.slot[moved.id as usize] = s;
        }
        match old.cells {
            Some(r) => Self::for_cells(&r, |k| {
                if let Some(v) = self.cells.get_mut(&k) {
                    v.retain(|&f| f != id);
                }
            }),
            None => self.big.retain(|&f| f != id),
        }
    }

    pub(super) fn insert(&mut self, id: FaceId, tri: Triangle) {
        self.remove(id);
        let (lo, hi) = tri.bounding_box();
        let cells = self.range(&lo, &hi);
        match &cells {
            Some(r) => Self::for_cells(r, |k| self.cells.entry(k).or_default().push(id)),
            None => self.big.push(id),
        }
        if self.slot.len() <= id as usize {
            self.slot.resize(id as usize + 1, u32::MAX);
        }
        self.slot[id as usize] = self.entries.len() as u32;
        self.entries.push(Entry {
            id,
            tri,
            lo,
            hi,
            cells,
        });
    }

    /// The changed faces (id, corners) whose boxes overlap that of `t`, except those in
    /// `ignore`.
    pub(super) fn candidates(&self, t: &Triangle, ignore: &[FaceId]) -> Vec<(FaceId, Triangle)> {
        let (lo, hi) = t.bounding_box();
        let mut out = Vec::new();
        self.for_overlapping(&lo, &hi, |e| {
            if !ignore.contains(&e.id) {
                out.push((e.id, e.tri));
            }
        });
        out
    }

    /// Appends the ids of the changed faces whose boxes overlap `lo..hi`.
    pub(super) fn ids_in(&self, lo: &Point, hi: &Point, out: &mut Vec<FaceId>) {
        self.for_overlapping(lo, hi, |e| out.push(e.id));
    }

    /// Calls `f` on each entry whose box overlaps `lo..hi`: those the grid holds in its
    /// cells and those too big for it, or, for a box too big for the grid, all entries.
    fn for_overlapping(&self, lo: &Point, hi: &Point, f: impl FnMut(&Entry)) {
        let Some(r) = self.range(lo, hi) else {
            self.count_scan(self.entries.len());
            self.entries
                .iter()
                .filter(|e| e.overlaps(lo, hi))
                .for_each(f);
            return;
        };
        let mut ids: Vec<FaceId> = Vec::new();
        Self::for_cells(&r, |k| {
            if let Some(v) = self.cells.get(&k) {
                ids.extend(v);
            }
        });
        ids.sort_unstable();
        ids.dedup();
        self.count_scan(self.big.len());
        ids.extend(&self.big);
        ids.into_iter()
            .filter_map(|id| self.entry(id))
            .filter(|e| e.overlaps(lo, hi))
            .for_each(f);
    }
}

/// Twice the median edge length: a typical new triangle spans only a few cells. The
/// median, not the mean, since the carcase's long edges from v* would inflate the mean to
/// the size of the whole object.
fn cell_size(mesh: &Mesh, pos: &[Point]) -> f64 {
    let mut lengths: Vec<f64> = mesh
        .edges()
        .map(|h| (pos[mesh.target(h) as usize] - pos[mesh.origin(h) as usize]).norm())
        .collect();
    if lengths.is_empty() {
        return 1.0;
    }
    let mid = lengths.len() / 2;
    let median = *lengths.select_nth_unstable_by(mid, f64::total_cmp).1;
    if median > 0.0 && median.is_finite() {
        2.0 * median
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// A deterministic stream of numbers in [0, 1).
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn point(&mut self, scale: f64) -> Point {
            Point::new(self.next(), self.next(), self.next()) * scale
        }
        /// Small faces, needles across the box, and faces as big as the box.
        fn triangle(&mut self, id: u32) -> Triangle {
            let a = self.point(1.0);
            let (b, c) = match id % 3 {
                0 => (a + self.point(0.02).coords, a + self.point(0.02).coords),
                1 => {
                    let far = self.point(1.0);
                    (far, far + self.point(0.01).coords)
                }
                _ => (self.point(1.0), self.point(1.0)),
            };
            Triangle {
                corners: [a, b, c],
                ids: [id; 3],
            }
        }
    }

    #[test]
    fn candidates_are_exactly_the_live_faces_whose_boxes_overlap() {
        let mut rng = Lcg(7);
        let mut grid = Overlay::with_cell(0.02);
        let mut live: BTreeMap<u32, Triangle> = BTreeMap::new();
        for step in 0..3000u32 {
            let id = (rng.next() * 400.0) as u32;
            if step % 5 == 4 {
                grid.remove(id);
                live.remove(&id);
            } else {
                let t = rng.triangle(step);
                grid.insert(id, t);
                live.insert(id, t);
            }
            assert_eq!(grid.len(), live.len());
            let q = rng.triangle(step + 1);
            let ignore = [id, id + 1];
            let mut got: Vec<u32> = grid
                .candidates(&q, &ignore)
                .iter()
                .map(|&(f, t)| {
                    assert_eq!(t.ids, live[&f].ids);
                    f
                })
                .collect();
            got.sort_unstable();
            let (lo, hi) = q.bounding_box();
            let mut want: Vec<u32> = live
                .iter()
                .filter(|(f, _)| !ignore.contains(f))
                .filter(|(_, t)| {
                    let (a, b) = t.bounding_box();
                    (0..3).all(|k| a[k] <= hi[k] && b[k] >= lo[k])
                })
                .map(|(&f, _)| f)
                .collect();
            want.sort_unstable();
            assert_eq!(got, want, "step {step}");
            let mut near = Vec::new();
            grid.ids_in(&lo, &hi, &mut near);
            near.retain(|f| !ignore.contains(f));
            near.sort_unstable();
            assert_eq!(near, want, "step {step}");
        }
        let mut ids = Vec::new();
        let all = Point::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
        grid.ids_in(&(-all), &all, &mut ids);
        ids.sort_unstable();
        assert_eq!(ids, live.keys().copied().collect::<Vec<_>>());
    }
}
