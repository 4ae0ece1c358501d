//! The contact oracle's overlay: the faces changed since the last snapshot, in a hash grid
//! for small faces and queries and in one dense array for the rest.
//!
//! The carcase is full of needles (v*, a, p) from v* across the whole surface, whose boxes
//! span thousands of cells: such a face is not gridded but checked by every query, and such
//! a query checks every changed face. The overlay counts the faces such scans visit, so the
//! oracle can rebuild its snapshot once they have cost about as much as a rebuild.

use std::sync::atomic::{AtomicU64, Ordering};

use rustc_hash::FxHashMap;

use crate::geometry::Point;
use crate::kernel::Triangle;
use crate::mesh::{FaceId, Mesh};

/// A face or query spanning more grid cells than this is not gridded.
const MAX_CELLS: i64 = 64;

type Cell = (i64, i64, i64);

/// A changed face and its grid cells (`None`: checked by every query).
struct Entry {
    face: Face,
    cells: Option<[i64; 6]>,
}

/// A changed face as every cell it spans lists it, triangle and all, so a query reads a
/// cell's faces in one run of memory instead of looking each one up (those lookups, a cache
/// miss or two per face, were most of a 100k sphere's overlay queries). Its box is worked
/// out again from the corners, which costs less than the memory to hold it.
#[derive(Clone, Copy)]
struct Face {
    id: FaceId,
    tri: Triangle,
}

impl Face {
    fn bounds(&self) -> Bounds {
        let (lo, hi) = self.tri.bounding_box();
        Bounds::of(&lo, &hi)
    }
}

/// An axis-aligned box.
#[derive(Clone, Copy)]
struct Bounds {
    lo: [f64; 3],
    hi: [f64; 3],
}

impl Bounds {
    fn of(lo: &Point, hi: &Point) -> Self {
        Bounds {
            lo: [lo.x, lo.y, lo.z],
            hi: [hi.x, hi.y, hi.z],
        }
    }

    fn overlaps(&self, q: &Bounds) -> bool {
        (0..3).all(|k| self.lo[k] <= q.hi[k] && self.hi[k] >= q.lo[k])
    }

    /// The low corner of the overlap with `q`: in both boxes, so in exactly one cell that
    /// both span.
    fn meet(&self, q: &Bounds) -> [f64; 3] {
        [0, 1, 2].map(|k| self.lo[k].max(q.lo[k]))
    }
}

/// The changed faces, gridded.
pub(super) struct Overlay {
    cell: f64,
    cells: FxHashMap<Cell, Vec<Face>>,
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
            cells: FxHashMap::default(),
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

    fn face(&self, id: FaceId) -> &Face {
        &self.entries[self.slot[id as usize] as usize].face
    }

    /// The grid cell of coordinate `x` on one axis.
    fn coordinate(&self, x: f64) -> i64 {
        (x / self.cell).floor() as i64
    }

    /// The grid cells of box `b`, or `None` when it spans more than `MAX_CELLS`.
    fn range(&self, b: &Bounds) -> Option<[i64; 6]> {
        let [lx, ly, lz] = b.lo.map(|x| self.coordinate(x));
        let [hx, hy, hz] = b.hi.map(|x| self.coordinate(x));
        let r = [lx, ly, lz, hx, hy, hz];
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
            self.slot[moved.face.id as usize] = s;
        }
        match old.cells {
            Some(r) => Self::for_cells(&r, |k| {
                if let Some(v) = self.cells.get_mut(&k) {
                    v.retain(|f| f.id != id);
                }
            }),
            None => self.big.retain(|&f| f != id),
        }
    }

    pub(super) fn insert(&mut self, id: FaceId, tri: Triangle) {
        self.remove(id);
        let face = Face { id, tri };
        let cells = self.range(&face.bounds());
        match &cells {
            Some(r) => Self::for_cells(r, |k| self.cells.entry(k).or_default().push(face)),
            None => self.big.push(id),
        }
        if self.slot.len() <= id as usize {
            self.slot.resize(id as usize + 1, u32::MAX);
        }
        self.slot[id as usize] = self.entries.len() as u32;
        self.entries.push(Entry { face, cells });
    }

    /// Appends the changed faces whose boxes overlap that of `t`, except those in `ignore`,
    /// to `ids` and their triangles to `tris`.
    pub(super) fn candidates(
        &self,
        t: &Triangle,
        ignore: &[FaceId],
        ids: &mut Vec<FaceId>,
        tris: &mut Vec<Triangle>,
    ) {
        let (lo, hi) = t.bounding_box();
        self.for_overlapping(&lo, &hi, |f| {
            if !ignore.contains(&f.id) {
                ids.push(f.id);
                tris.push(f.tri);
            }
        });
    }

    /// Appends the ids of the changed faces whose boxes overlap `lo..hi`.
    pub(super) fn ids_in(&self, lo: &Point, hi: &Point, out: &mut Vec<FaceId>) {
        self.for_overlapping(lo, hi, |f| out.push(f.id));
    }

    /// Calls `f` once on each entry whose box overlaps `lo..hi`: those the grid holds in its
    /// cells and those too big for it, or, for a box too big for the grid, all entries. A
    /// face in several of the query's cells is taken in the one that holds the low corner of
    /// the two boxes' overlap, which spares collecting and sorting the ids.
    fn for_overlapping(&self, lo: &Point, hi: &Point, mut f: impl FnMut(&Face)) {
        let q = Bounds::of(lo, hi);
        let Some(r) = self.range(&q) else {
            self.count_scan(self.entries.len());
            self.entries
                .iter()
                .map(|e| &e.face)
                .filter(|face| face.bounds().overlaps(&q))
                .for_each(f);
            return;
        };
        Self::for_cells(&r, |k| {
            let Some(listed) = self.cells.get(&k) else {
                return;
            };
            for face in listed {
                let b = face.bounds();
                if b.overlaps(&q) && b.meet(&q).map(|x| self.coordinate(x)) == [k.0, k.1, k.2] {
                    f(face);
                }
            }
        });
        self.count_scan(self.big.len());
        for &id in &self.big {
            let face = self.face(id);
            if face.bounds().overlaps(&q) {
                f(face);
            }
        }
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
            let (mut got, mut tris) = (Vec::new(), Vec::new());
            grid.candidates(&q, &ignore, &mut got, &mut tris);
            for (f, t) in got.iter().zip(&tris) {
                assert_eq!(t.ids, live[f].ids);
            }
            let n = got.len();
            got.sort_unstable();
            got.dedup();
            assert_eq!(got.len(), n, "a face reported twice, step {step}");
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
