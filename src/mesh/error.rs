//! Error types: why a face list cannot become a [`Mesh`](super::Mesh), or why
//! an edit was refused.

use super::{FaceId, VertexId};
use thiserror::Error;

/// Why [`Mesh::from_faces`](super::Mesh::from_faces) rejected a face list;
/// each variant names the elements that explain the rejection.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum MeshError {
    /// A face references a vertex id `>= n_vertices`.
    #[error("face {face} references vertex {vertex}, which is out of range")]
    IndexOutOfRange {
        /// Offending face.
        face: FaceId,
        /// Offending vertex id.
        vertex: VertexId,
    },
    /// A face repeats a vertex.
    #[error("face {face} is degenerate (repeated vertex)")]
    DegenerateFace {
        /// Offending face.
        face: FaceId,
    },
    /// Two faces use the same three vertices.
    #[error("faces {first} and {second} use the same vertices")]
    DuplicateFace {
        /// Earlier face.
        first: FaceId,
        /// Later face.
        second: FaceId,
    },
    /// An edge is used by only one face, so the surface is not closed.
    #[error("edge {a}-{b} is a boundary edge (only one face)")]
    BoundaryEdge {
        /// Origin of the unmatched half-edge.
        a: VertexId,
        /// Target of the unmatched half-edge.
        b: VertexId,
    },
    /// An edge is used by more than two faces.
    #[error("edge {a}-{b} is shared by more than two faces")]
    NonManifoldEdge {
        /// One endpoint.
        a: VertexId,
        /// Other endpoint.
        b: VertexId,
    },
    /// Two faces traverse an edge in the same direction.
    #[error("edge {a}->{b} is used twice in the same direction")]
    InconsistentOrientation {
        /// Origin of the repeated half-edge.
        a: VertexId,
        /// Target of the repeated half-edge.
        b: VertexId,
    },
    /// The faces around a vertex form several fans (e.g. two cones touching).
    #[error("vertex {v} is non-manifold (its faces form more than one fan)")]
    NonManifoldVertex {
        /// Offending vertex.
        v: VertexId,
    },
    /// The ids would not fit in `u32` below [`NONE`](super::NONE).
    #[error("{n_vertices} vertices / {n_faces} faces exceed the u32 id space")]
    TooLarge {
        /// Requested vertex count.
        n_vertices: usize,
        /// Requested face count.
        n_faces: usize,
    },
}

/// Why a face or edge split was refused; the mesh is left unchanged.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SplitError {
    /// The inserted vertex already belongs to the surface.
    #[error("vertex {v} is not isolated")]
    VertexNotIsolated {
        /// Offending vertex.
        v: VertexId,
    },
}

/// Why an edge flip was refused; the mesh is left unchanged.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum FlipError {
    /// The new diagonal `c-d` is already an edge, so flipping would create a
    /// duplicate edge (this includes every edge with a degree-3 endpoint).
    #[error("cannot flip: edge {c}-{d} already exists")]
    EdgeExists {
        /// Vertex opposite the flipped half-edge in its face.
        c: VertexId,
        /// Vertex opposite the twin half-edge in its face.
        d: VertexId,
    },
}

/// Why a vertex removal was refused; the mesh is left unchanged.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum RemoveError {
    /// Only vertices of degree 3 can be removed (flip the others down first).
    #[error("vertex {v} has degree {degree}, not 3")]
    NotDegree3 {
        /// Offending vertex.
        v: VertexId,
        /// Its degree (0 when isolated).
        degree: usize,
    },
    /// Removing a vertex of a tetrahedron would leave two faces on the same three vertices.
    #[error("the mesh is a tetrahedron; no vertex can be removed")]
    Tetrahedron,
}
