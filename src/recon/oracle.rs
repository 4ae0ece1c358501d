//! The contact oracle of the reconstruction: "does this new triangle meet the current mesh
//! anywhere but where it shares vertices with it?", answered exactly while the mesh changes.
//!
//! It holds an Embree snapshot of the faces as they were at the last `refresh`, and an
//! overlay hash grid of the faces changed since (face ids are reused by flips and splits, so
//! a changed id's snapshot entry is stale and skipped). Queries read both; edits only touch
//! the overlay; `refresh` rebuilds the snapshot once per round, never per operation.

use std::collections::HashMap;

use crate::geometry::Point;
use crate::kernel::{first_improper_contact, KernelError, MeshIndex, Triangle};
use crate::mesh::{FaceId, Mesh};

/// A face spanning more grid cells than this goes to the always-checked list.
const MAX_CELLS_PER_FACE: i64 = 64;

/// Exact "is this triangle free" queries against a mesh under edit.
pub struct ContactOracle {
    snapshot: MeshIndex,
    changed: Vec<bool>,
    overlay: Overlay,
}

impl ContactOracle {
    /// Indexes the faces of `mesh` over `pos`.
    pub fn new(mesh: &Mesh, pos: &[Point]) -> Result<Self, KernelError> {
        let faces = mesh.faces();
        Ok(ContactOracle {
            snapshot: MeshIndex::build(pos, &faces)?,
            changed: vec![false; faces.len()],
            overlay: Overlay::new(cell_size(mesh, pos)),
        })
    }

    /// Rebuilds the snapshot from the current mesh and empties the overlay.
    pub fn refresh(&mut self, mesh: &Mesh, pos: &[Point]) -> Result<(), KernelError> {
        *self = ContactOracle::new(mesh, pos)?;
        Ok(())
    }

    /// How many faces changed since the last refresh.
    pub fn pending(&self) -> usize {
        self.overlay.len()
    }

    /// Records that face `f` of `mesh` was created or rewritten.
    pub fn touch(&mut self, mesh: &Mesh, pos: &[Point], f: FaceId) {
        if let Some(c) = self.changed.get_mut(f as usize) {
            *c = true;
        }
        self.overlay
            .insert(f, Triangle::from_ids(pos, mesh.face(f)));
    }

    /// Records that face id `f` no longer exists (a removal dropped it).
    pub fn forget(&mut self, f: FaceId) {
        if let Some(c) = self.changed.get_mut(f as usize) {
            *c = true;
        }
        self.overlay.remove(f);
    }

    /// Appends the current faces whose boxes may overlap `lo..hi` (snapshot and overlay).
    pub fn faces_near(&self, lo: &Point, hi: &Point, out: &mut Vec<FaceId>) {
        let start = out.len();
        self.snapshot.box_candidates(lo, hi, out);
        let mut keep = start;
        for i in start..out.len() {
            if !self.changed[out[i] as usize] {
                out[keep] = out[i];
                keep += 1;
            }
        }
        out.truncate(keep);
        out.extend(self.overlay.faces.keys());
    }

    /// Whether triangle `tri` (vertex ids into `pos`) meets no face of the mesh except by
    /// shared vertices/edges, disregarding the faces in `ignore` (those being replaced).
    pub fn is_free(&self, pos: &[Point], tri: [u32; 3], ignore: &[FaceId]) -> bool {
        self.is_free_in_snapshot(pos, tri, ignore) && self.is_free_in_overlay(pos, tri, ignore)
    }

    /// `is_free`, looking only at faces unchanged since the last refresh.
    pub fn is_free_in_snapshot(&self, pos: &[Point], tri: [u32; 3], ignore: &[FaceId]) -> bool {
        let t = Triangle::from_ids(pos, tri);
        let (lo, hi) = t.bounding_box();
        let mut cands = Vec::new();
        self.snapshot.box_candidates(&lo, &hi, &mut cands);
        let others: Vec<Triangle> = cands
            .into_iter()
            .filter(|&f| !self.changed[f as usize] && !ignore.contains(&f))
            .map(|f| self.snapshot.triangle(f))
            .collect();
        first_improper_contact(&t, &others).is_none()
    }

    /// `is_free`, looking only at faces changed since the last refresh.
    pub fn is_free_in_overlay(&self, pos: &[Point], tri: [u32; 3], ignore: &[FaceId]) -> bool {
        let t = Triangle::from_ids(pos, tri);
        let others = self.overlay.candidates(&t, ignore);
        first_improper_contact(&t, &others).is_none()
    }
}

/// Twice the mean edge length: cells a typical new triangle spans only a few of.
fn cell_size(mesh: &Mesh, pos: &[Point]) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for h in mesh.edges() {
        sum += (pos[mesh.target(h) as usize] - pos[mesh.origin(h) as usize]).norm();
        n += 1;
    }
    if n == 0 || sum <= 0.0 {
        1.0
    } else {
        2.0 * sum / n as f64
    }
}

/// A hash grid of the current versions of changed faces.
struct Overlay {
    cell: f64,
    cells: HashMap<(i64, i64, i64), Vec<FaceId>>,
    big: Vec<FaceId>,
    faces: HashMap<FaceId, (Triangle, Option<[i64; 6]>)>,
}

impl Overlay {
    fn new(cell: f64) -> Self {
        Overlay {
            cell,
            cells: HashMap::new(),
            big: Vec::new(),
            faces: HashMap::new(),
        }
    }

    fn len(&self) -> usize {
        self.faces.len()
    }

    fn range(&self, t: &Triangle) -> [i64; 6] {
        let (lo, hi) = t.bounding_box();
        let c = |x: f64| (x / self.cell).floor() as i64;
        [c(lo.x), c(lo.y), c(lo.z), c(hi.x), c(hi.y), c(hi.z)]
    }

    fn span(r: &[i64; 6]) -> i64 {
        (r[3] - r[0] + 1) * (r[4] - r[1] + 1) * (r[5] - r[2] + 1)
    }

    fn for_cells(r: &[i64; 6], mut f: impl FnMut((i64, i64, i64))) {
        for x in r[0]..=r[3] {
            for y in r[1]..=r[4] {
                for z in r[2]..=r[5] {
                    f((x, y, z));
                }
            }
        }
    }

    fn remove(&mut self, id: FaceId) {
        if let Some((_, old)) = self.faces.remove(&id) {
            match old {
                Some(r) => Self::for_cells(&r, |k| {
                    if let Some(v) = self.cells.get_mut(&k) {
                        v.retain(|&f| f != id);
                    }
                }),
                None => self.big.retain(|&f| f != id),
            }
        }
    }

    fn insert(&mut self, id: FaceId, t: Triangle) {
        self.remove(id);
        let r = self.range(&t);
        if Self::span(&r) > MAX_CELLS_PER_FACE {
            self.big.push(id);
            self.faces.insert(id, (t, None));
        } else {
            Self::for_cells(&r, |k| self.cells.entry(k).or_default().push(id));
            self.faces.insert(id, (t, Some(r)));
        }
    }

    fn candidates(&self, t: &Triangle, ignore: &[FaceId]) -> Vec<Triangle> {
        let mut ids: Vec<FaceId> = self.big.clone();
        let r = self.range(t);
        if Self::span(&r) > MAX_CELLS_PER_FACE {
            ids.extend(self.faces.keys());
        } else {
            Self::for_cells(&r, |k| {
                if let Some(v) = self.cells.get(&k) {
                    ids.extend(v);
                }
            });
        }
        ids.sort_unstable();
        ids.dedup();
        let (lo, hi) = t.bounding_box();
        ids.into_iter()
            .filter(|f| !ignore.contains(f))
            .map(|f| self.faces[&f].0)
            .filter(|o| {
                let (olo, ohi) = o.bounding_box();
                (0..3).all(|k| olo[k] <= hi[k] && ohi[k] >= lo[k])
            })
            .collect()
    }
}

/// Whether `CARCASE_PARANOID` is set (extra from-scratch checks, for hunting bugs).
pub fn paranoid() -> bool {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("CARCASE_PARANOID").is_some())
}

/// With `CARCASE_PARANOID=1` set, checks the whole mesh for self-intersections from scratch
/// and panics naming `stage` if there is one: for hunting a bug in the incremental checks.
pub fn paranoid_check(mesh: &Mesh, pos: &[Point], stage: &str) {
    if !paranoid() {
        return;
    }
    let faces = mesh.faces();
    let index = MeshIndex::build(pos, &faces).expect("valid faces");
    let pairs = index.self_intersections();
    assert!(
        pairs.is_empty(),
        "{stage}: self-intersections {:?}",
        &pairs[..pairs.len().min(4)]
            .iter()
            .map(|&(f, g)| (f, faces[f as usize], g, faces[g as usize]))
            .collect::<Vec<_>>()
    );
}
