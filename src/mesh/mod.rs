//! Topology-only triangle mesh with implicit half-edge connectivity.
//!
//! The reconstruction grows a closed genus-0 surface by inserting points
//! into faces and edges, then improves it by edge flips; everything it asks
//! of the connectivity lives here, free of coordinates so it can be tested
//! (and trusted) independently of geometry.
//!
//! Layout: face `f` owns half-edges `3f`, `3f + 1`, `3f + 2`; half-edge
//! `3f + i` runs from corner `i` to corner `(i + 1) % 3` of `f`. A [`Mesh`]
//! is always closed, 2-manifold and consistently oriented; isolated vertices
//! (ids not yet used by any face) are allowed.
//!
//! Like slice indexing, every method taking an id panics when that id is out
//! of range; semantic preconditions are reported through `Result`s instead.

mod build;
mod check;
mod connectivity;
mod diff;
mod error;
mod flip;
mod iter;
mod remove;
mod split;
pub mod topology;
mod union_find;

#[cfg(test)]
mod fixtures;
#[cfg(test)]
mod proptests;

pub use connectivity::Mesh;
pub use error::{FlipError, MeshError, RemoveError, SplitError};
pub use flip::FlipUndo;
pub use iter::{Edges, Link, Outgoing, StarFaces};
pub use topology::{analyze, TopologyReport};

/// Index of a vertex (a point id of the input cloud).
pub type VertexId = u32;
/// Index of a triangle; its half-edges are `3f..3f + 3`.
pub type FaceId = u32;
/// Index of a directed edge inside a face (`3 * face + corner`).
pub type HalfEdgeId = u32;

/// Sentinel for "no element", e.g. the outgoing half-edge of an isolated vertex.
pub const NONE: u32 = u32::MAX;
