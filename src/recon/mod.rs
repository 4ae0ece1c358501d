//! Reconstruction (thesis Part II, ch. 7–8): points → closed, embedded, genus-0 triangle mesh
//! through exactly those points, optimised by edge flips under a curvature criterion.

mod carcase;
mod completion;
mod error;
mod far_faces;
mod flat_delaunay;
mod insert;
mod long_edges;
pub mod merge;
mod mesh_vertices;
mod misfit;
pub mod optimize;
pub mod oracle;
mod overlay;
mod pieces;
mod pipeline;
pub mod progress;
mod renumber;
pub mod reorder;
mod repair;
mod sculpt;
pub mod starts;
pub mod tetrahedron;
pub mod visibility;

pub use error::ReconError;
pub use optimize::{FlipStats, Optimizer};
pub use pipeline::{
    optimize_mesh, reconstruct, Batch, OptimizeError, OptimizeReport, Ranking, ReconOptions,
    ReconReport, Reconstruction, StageReport,
};
pub use progress::{Progress, Silent};
pub use reorder::Order;
pub use starts::Starts;

use crate::kernel::KernelError;
