//! The contact oracle of the reconstruction: "does this new triangle meet the current mesh
//! anywhere but where it shares vertices with it?", answered exactly while the mesh changes.
//!
//! It holds an Embree snapshot of the faces as they were at the last `refresh`, and an
//! overlay hash grid of the faces changed since (face ids are reused by flips and splits, so
//! a changed id's snapshot entry is stale and skipped). Queries read both; edits only touch
//! the overlay; `refresh` rebuilds the snapshot once per round, never per operation.

use crate::geometry::Point;
use crate::kernel::{first_improper_contact, KernelError, MeshIndex, Triangle};
use crate::mesh::{FaceId, Mesh};

use super::overlay::Overlay;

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
            overlay: Overlay::for_mesh(mesh, pos),
        })
    }

    /// Rebuilds the snapshot from the current mesh and empties the overlay.
    pub fn refresh(&mut self, mesh: &Mesh, pos: &[Point]) -> Result<(), KernelError> {
        *self = ContactOracle::new(mesh, pos)?;
        Ok(())
    }

    /// Refreshes once the overlay holds more than about √(F log F) of the F faces (at
    /// least 1,024). A rebuild costs O(F log F); between rebuilds, a query with a large box
    /// (the carcase's needles from v*) scans every changed face. With T changed faces
    /// allowed, each change pays F log F / T for rebuilds and about T / 2 per large query,
    /// and the sum is least for T ∝ √(F log F). Measured on a 100k sphere, the carcase
    /// took 44 s with T = F/8, 36 s with T = F/64, and 41 s with T = F/256.
    pub fn refresh_if_stale(&mut self, mesh: &Mesh, pos: &[Point]) -> Result<(), KernelError> {
        let f = mesh.n_faces().max(2) as f64;
        let allowed = (1.5 * (f * f.log2()).sqrt()).max(1024.0);
        if self.overlay.len() as f64 > allowed {
            self.refresh(mesh, pos)?;
        }
        Ok(())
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
        out.extend(self.overlay.ids());
    }

    /// Whether triangle `tri` (vertex ids into `pos`) meets no face of the mesh except by
    /// shared vertices/edges, disregarding the faces in `ignore` (those being replaced).
    pub fn is_free(&self, pos: &[Point], tri: [u32; 3], ignore: &[FaceId]) -> bool {
        self.blocker(pos, tri, ignore).is_none()
    }

    /// A face that `tri` meets other than by shared vertices/edges (`ignore` aside), if any.
    pub fn blocker(&self, pos: &[Point], tri: [u32; 3], ignore: &[FaceId]) -> Option<Blocker> {
        self.snapshot_blocker(pos, tri, ignore)
            .or_else(|| self.overlay_blocker(pos, tri, ignore))
    }

    /// `is_free`, looking only at faces unchanged since the last refresh.
    pub fn is_free_in_snapshot(&self, pos: &[Point], tri: [u32; 3], ignore: &[FaceId]) -> bool {
        self.snapshot_blocker(pos, tri, ignore).is_none()
    }

    /// `is_free`, looking only at faces changed since the last refresh.
    pub fn is_free_in_overlay(&self, pos: &[Point], tri: [u32; 3], ignore: &[FaceId]) -> bool {
        self.overlay_blocker(pos, tri, ignore).is_none()
    }

    fn snapshot_blocker(&self, pos: &[Point], tri: [u32; 3], ignore: &[FaceId]) -> Option<Blocker> {
        let t = Triangle::from_ids(pos, tri);
        let (lo, hi) = t.bounding_box();
        let mut cands = Vec::new();
        self.snapshot.box_candidates(&lo, &hi, &mut cands);
        cands.retain(|&f| !self.changed[f as usize] && !ignore.contains(&f));
        let others: Vec<Triangle> = cands.iter().map(|&f| self.snapshot.triangle(f)).collect();
        first_improper_contact(&t, &others).map(|i| (cands[i], others[i]))
    }

    fn overlay_blocker(&self, pos: &[Point], tri: [u32; 3], ignore: &[FaceId]) -> Option<Blocker> {
        let t = Triangle::from_ids(pos, tri);
        let (ids, others): (Vec<FaceId>, Vec<Triangle>) =
            self.overlay.candidates(&t, ignore).into_iter().unzip();
        first_improper_contact(&t, &others).map(|i| (ids[i], others[i]))
    }
}

/// A face of the current mesh, by id and corners, that a new triangle would meet improperly.
pub type Blocker = (FaceId, Triangle);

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
