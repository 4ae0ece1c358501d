//! The geometry kernel: exact predicates and the Delaunay tetrahedralisation (CGAL), candidate
//! search (Embree), OpenMesh IO and the CGAL baselines, behind safe Rust types. The only
//! module with FFI or `unsafe`.

mod allocator;
mod baselines;
mod delaunay;
mod ffi;
mod index;
mod openmesh;
mod plane;
mod predicates;
mod retiling;
mod separation;

pub use allocator::return_freed_memory;
pub use baselines::{baseline, Baseline, BaselineOutput};
pub use delaunay::{delaunay, Tetrahedralization, OUTSIDE};
pub use index::MeshIndex;
pub use openmesh::{openmesh_read, openmesh_write, OpenMeshView};
pub use plane::Plane;
pub use predicates::{
    collinear, coplanar_side, first_improper_contact, orientation, segment_meets_triangle,
    triangles_meet_improperly, Orientation, Triangle,
};
pub use retiling::{flat_flip_is_lawson, flip_in_plane, split_in_plane, InPlane};

/// What can go wrong inside the C++ kernel, with CGAL's/Embree's/OpenMesh's own message.
#[derive(Debug, thiserror::Error)]
pub enum KernelError {
    /// Embree could not build its BVH (out of memory, bad index).
    #[error("building the Embree index failed: {0}")]
    Index(String),
    /// OpenMesh could not read or write a file.
    #[error("OpenMesh: {0}")]
    OpenMesh(String),
    /// CGAL's Delaunay tetrahedralisation failed (all points coplanar).
    #[error("CGAL Delaunay: {0}")]
    Delaunay(String),
    /// A CGAL baseline failed (degenerate input, precondition).
    #[error("CGAL {method}: {message}")]
    Baseline {
        /// The baseline method that failed.
        method: &'static str,
        /// CGAL's message.
        message: String,
    },
}

fn p3(p: &crate::geometry::Point) -> ffi::bridge::P3 {
    ffi::bridge::P3 {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

fn point(p: &ffi::bridge::P3) -> crate::geometry::Point {
    crate::geometry::Point::new(p.x, p.y, p.z)
}
