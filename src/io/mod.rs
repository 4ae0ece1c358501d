//! Reading and writing point sets and triangle meshes: XYZ text, PLY, OBJ, OFF and STL; and
//! reading slice stacks, folders of per-slice XYZ files ([`read_slice_stack`]).
//!
//! Readers load the whole file and report problems as [`IoError`]s that name the file and the
//! line or element; harmless oddities (ignored columns, fan-triangulated polygons, ...) come
//! back as warning strings instead. Writers validate first and replace the destination
//! atomically, so a failed write never leaves a partial or temporary file behind. Text formats
//! print every coordinate with the shortest digits that parse back to the same `f64`, so text
//! round trips are bit-exact; binary PLY stores doubles, binary STL 32-bit floats.

mod atomic;
mod error;
mod faces;
mod format;
mod obj;
mod off;
mod ply;
mod slices;
mod stl;
#[cfg(test)]
mod tests;
mod text;
mod validate;
mod xyz;

pub use atomic::{write_atomically, write_bytes_atomically};
pub use error::{IoError, Location};
pub use format::{Format, UnknownFormatName};
pub use slices::{natural_cmp, read_slice_stack, slice_files, SliceInfo, SliceStack, SliceStats};

use std::path::Path;

use crate::geometry::{IndexedMesh, Point};

/// Points read from a file, with warnings about anything that was ignored or skipped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointSet {
    /// The points, in file order.
    pub points: Vec<Point>,
    /// Human-readable notes (each naming the file) about data that was ignored or skipped.
    pub warnings: Vec<String>,
}

/// Reads the points of `path`: an XYZ text file, or the vertices of a PLY, OBJ, OFF or STL
/// mesh. `format` overrides detection by extension.
pub fn read_points(path: &Path, format: Option<Format>) -> Result<PointSet, IoError> {
    let format = resolve(path, format)?;
    let data = load(path)?;
    let (mesh, warnings) = match format {
        Format::Xyz => return xyz::read(path, &data),
        Format::Ply => ply::read(path, &data, false)?,
        Format::Obj => obj::read(path, &data, false)?,
        Format::Off => off::read(path, &data, false)?,
        Format::Stl => stl::read(path, &data, false)?,
    };
    Ok(PointSet {
        points: mesh.vertices,
        warnings,
    })
}

/// Reads a triangle mesh from a PLY, OBJ, OFF or STL file, fan-triangulating larger polygons;
/// returns the mesh and warnings. `format` overrides detection by extension.
pub fn read_mesh(
    path: &Path,
    format: Option<Format>,
) -> Result<(IndexedMesh, Vec<String>), IoError> {
    let format = resolve(path, format)?;
    if format == Format::Xyz {
        return Err(xyz_has_no_faces(path));
    }
    let data = load(path)?;
    match format {
        Format::Ply => ply::read(path, &data, true),
        Format::Obj => obj::read(path, &data, true),
        Format::Off => off::read(path, &data, true),
        Format::Stl => stl::read(path, &data, true),
        Format::Xyz => Err(xyz_has_no_faces(path)),
    }
}

/// Writes `mesh` atomically as PLY (binary little-endian, or ASCII when `ascii`), OBJ, OFF or
/// STL (binary, or ASCII when `ascii`). `format` overrides detection by extension.
pub fn write_mesh(
    path: &Path,
    mesh: &IndexedMesh,
    format: Option<Format>,
    ascii: bool,
) -> Result<(), IoError> {
    let format = resolve(path, format)?;
    if format == Format::Xyz {
        return Err(xyz_has_no_faces(path));
    }
    validate::mesh(path, mesh)?;
    atomic::write_atomic(path, |out| match format {
        Format::Ply => ply::write(out, path, &mesh.vertices, Some(&mesh.faces), ascii),
        Format::Obj => obj::write(out, path, &mesh.vertices, &mesh.faces),
        Format::Off => off::write(out, path, &mesh.vertices, &mesh.faces),
        Format::Stl => stl::write(out, path, mesh, ascii),
        Format::Xyz => Err(xyz_has_no_faces(path)),
    })
}

/// Writes `points` atomically as XYZ, PLY (vertices only; binary little-endian, or ASCII when
/// `ascii`), OBJ (`v` lines) or OFF (no faces). `format` overrides detection by extension.
pub fn write_points(
    path: &Path,
    points: &[Point],
    format: Option<Format>,
    ascii: bool,
) -> Result<(), IoError> {
    let format = resolve(path, format)?;
    if format == Format::Stl {
        return Err(stl_needs_faces(path));
    }
    validate::finite_points(path, points)?;
    atomic::write_atomic(path, |out| match format {
        Format::Xyz => xyz::write(out, path, points),
        Format::Ply => ply::write(out, path, points, None, ascii),
        Format::Obj => obj::write(out, path, points, &[]),
        Format::Off => off::write(out, path, points, &[]),
        Format::Stl => Err(stl_needs_faces(path)),
    })
}

fn xyz_has_no_faces(path: &Path) -> IoError {
    IoError::unsupported(
        path,
        "the XYZ format holds points only, no faces; use .ply, .obj, .off or .stl for meshes",
    )
}

fn stl_needs_faces(path: &Path) -> IoError {
    IoError::unsupported(
        path,
        "STL stores triangles only; write points as .xyz, .ply, .obj or .off",
    )
}

fn resolve(path: &Path, format: Option<Format>) -> Result<Format, IoError> {
    format.map_or_else(|| Format::from_path(path), Ok)
}

/// The whole file; an empty file is [`IoError::Empty`].
fn load(path: &Path) -> Result<Vec<u8>, IoError> {
    let data = std::fs::read(path).map_err(|e| IoError::io(path, e))?;
    if data.is_empty() {
        return Err(IoError::empty(path));
    }
    Ok(data)
}
