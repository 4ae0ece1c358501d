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

/// Overlay entries a query may scan for the cost of rebuilding the snapshot for one face
/// (an Embree build and the overlay's grid sizing, against a pass over packed boxes).
const SCANS_PER_REBUILT_FACE: u64 = 16;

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

    /// Makes the oracle answer for `now` instead of `was`, the mesh it answered for, by
    /// the face slots that differ between them: putting back a mesh saved before a refused
    /// repair pass costs what the pass changed, where a rebuild cost a snapshot of the
    /// whole mesh (a 2M-face Embree build) every time.
    pub fn switch(&mut self, was: &Mesh, now: &Mesh, pos: &[Point]) -> Result<(), KernelError> {
        for f in now.changed_faces(was) {
            if (f as usize) < now.n_faces() {
                self.touch(now, pos, f);
            } else {
                self.forget(f);
            }
        }
        self.refresh_if_stale(now, pos)
    }

    /// Refreshes once the overlay has cost the queries about what a rebuild costs, or holds
    /// a quarter of the faces. A rebuild costs O(F) for F faces; between rebuilds, a query
    /// whose box is too big for the overlay's grid (the carcase's needles from v*) scans
    /// every changed face, and every query checks the changed faces too big for the grid.
    /// Rebuilding when that scanning reaches the rebuild's cost (ski rental) spends at most
    /// twice the better of the two. Local work, as in the coarse order and in repair, scans
    /// almost nothing, so it rebuilds only when the snapshot is a quarter stale; a fixed
    /// allowance of √(F log F) changed faces had rebuilt a 300k sphere's 600k faces
    /// every 5k changes, a quarter of its run.
    pub fn refresh_if_stale(&mut self, mesh: &Mesh, pos: &[Point]) -> Result<(), KernelError> {
        let f = mesh.n_faces() as u64;
        if self.overlay.scanned() > SCANS_PER_REBUILT_FACE * f || self.overlay.len() as u64 > f / 4
        {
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
        self.overlay.ids_in(lo, hi, out);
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
        let (mut ids, mut others) = (Vec::new(), Vec::new());
        self.overlay.candidates(&t, ignore, &mut ids, &mut others);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recon::long_edges::tests::plain_blob;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_switched_oracle_answers_as_one_built_for_the_mesh_it_switched_to() {
        let (base, pos) = plain_blob(400);
        // Flips (faces changed in place) and removals (faces dropped and moved to other
        // slots); whether they keep the mesh embedded does not matter to the oracle.
        let mut edited = base.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for i in 0..200 {
            let degree_3 = (0..pos.len() as u32).find(|&v| edited.degree(v) == 3);
            match degree_3 {
                Some(v) if i % 4 == 0 => drop(edited.remove_vertex(v)),
                _ => drop(edited.flip(rng.gen_range(0..edited.n_halfedges() as u32))),
            }
        }
        assert!(edited.n_faces() < base.n_faces());
        // Every face of both meshes and every flip's triangles.
        let probes: Vec<[u32; 3]> = [&base, &edited]
            .into_iter()
            .flat_map(|m| {
                let flips = m.edges().flat_map(|h| {
                    let (a, b) = m.flip_result(h);
                    [a, b]
                });
                m.faces().into_iter().chain(flips.collect::<Vec<_>>())
            })
            .collect();
        let answers = |o: &ContactOracle| -> Vec<bool> {
            probes.iter().map(|&t| o.is_free(&pos, t, &[])).collect()
        };
        let fresh = |m: &Mesh| answers(&ContactOracle::new(m, &pos).unwrap());
        let (for_base, for_edited) = (fresh(&base), fresh(&edited));
        assert_ne!(for_base, for_edited, "the probes tell the meshes apart");
        for (was, now, want) in [(&base, &edited, &for_edited), (&edited, &base, &for_base)] {
            let mut oracle = ContactOracle::new(was, &pos).unwrap();
            oracle.switch(was, now, &pos).unwrap();
            assert_eq!(&answers(&oracle), want);
        }
    }
}
