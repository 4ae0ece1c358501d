//! The error type of every reader and writer, and the place in a file it points at.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in a file (or in an in-memory mesh being written) a problem was found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// A 1-based line number of a text file.
    Line(usize),
    /// A 0-based element index, e.g. `vertex 57` of a binary PLY or `triangle 3` of a binary STL.
    Element {
        /// The element kind as the format names it (`vertex`, `face`, `triangle`, ...).
        kind: String,
        /// The 0-based index of the element.
        index: usize,
    },
}

impl Location {
    /// A location naming the 0-based `index`-th element of kind `kind`.
    pub fn element(kind: &str, index: usize) -> Self {
        Location::Element {
            kind: kind.to_owned(),
            index,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(line) => write!(f, "line {line}"),
            Location::Element { kind, index } => write!(f, "{kind} {index}"),
        }
    }
}

/// Why reading or writing a point set or mesh failed; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The file holds no points or vertices at all.
    #[error("{}: no points found: the file is empty or holds only comments and headers", .path.display())]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// The text or header could not be understood (bad token, wrong number of values, ...).
    #[error("{}: {location}: {message}", .path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// Where the problem is.
        location: Location,
        /// What is wrong, quoting the offending token.
        message: String,
    },
    /// A coordinate is NaN or infinite.
    #[error("{}: {location}: coordinate {value} is not a finite number; fix or remove this point", .path.display())]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// The line (text) or vertex index (binary, in-memory).
        location: Location,
        /// The offending value.
        value: f64,
    },
    /// The data ends before everything the header declares has been read.
    #[error("{}: {location}: file ends early: {message}; the file is truncated or its header is wrong", .path.display())]
    Truncated {
        /// The file.
        path: PathBuf,
        /// The element (binary) or last line (text) at which the data ran out.
        location: Location,
        /// What was expected and what was found.
        message: String,
    },
    /// A face refers to a vertex that does not exist.
    #[error("{}: {location}: face vertex index {index} is out of range for {n_vertices} vertices", .path.display())]
    FaceIndex {
        /// The file.
        path: PathBuf,
        /// The line (text) or face index (binary, in-memory).
        location: Location,
        /// The index as written in the file (1-based or negative for OBJ, 0-based elsewhere).
        index: i64,
        /// How many vertices there are.
        n_vertices: usize,
    },
    /// The file extension does not name a known format.
    #[error("{}: unknown file format: use one of the extensions .xyz .txt .pts .csv (points), .ply, .obj, .off, .stl, or name the format explicitly", .path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The format or one of its variants cannot do what was asked.
    #[error("{}: {message}", .path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// What is unsupported and what to do instead.
        message: String,
    },
    /// The operating system failed to read or write the file.
    // The OS error is in the message and deliberately not a `source`: reporters that print
    // the chain (`{:#}`) would say it twice.
    #[error("{}: {error}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        error: std::io::Error,
    },
}

impl IoError {
    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            IoError::Empty { path }
            | IoError::Parse { path, .. }
            | IoError::NonFinite { path, .. }
            | IoError::Truncated { path, .. }
            | IoError::FaceIndex { path, .. }
            | IoError::UnknownFormat { path }
            | IoError::Unsupported { path, .. }
            | IoError::Io { path, .. } => path,
        }
    }

    /// Where in the file the error is, when it points at a line or element.
    pub fn location(&self) -> Option<&Location> {
        match self {
            IoError::Parse { location, .. }
            | IoError::NonFinite { location, .. }
            | IoError::Truncated { location, .. }
            | IoError::FaceIndex { location, .. } => Some(location),
            _ => None,
        }
    }

    pub(crate) fn parse(path: &Path, location: Location, message: impl Into<String>) -> Self {
        IoError::Parse {
            path: path.to_owned(),
            location,
            message: message.into(),
        }
    }

    pub(crate) fn truncated(path: &Path, location: Location, message: impl Into<String>) -> Self {
        IoError::Truncated {
            path: path.to_owned(),
            location,
            message: message.into(),
        }
    }

    pub(crate) fn unsupported(path: &Path, message: impl Into<String>) -> Self {
        IoError::Unsupported {
            path: path.to_owned(),
            message: message.into(),
        }
    }

    pub(crate) fn io(path: &Path, error: std::io::Error) -> Self {
        IoError::Io {
            path: path.to_owned(),
            error,
        }
    }

    pub(crate) fn empty(path: &Path) -> Self {
        IoError::Empty {
            path: path.to_owned(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_reads_path_location_message() {
        let e = IoError::parse(
            Path::new("bunny.ply"),
            Location::Line(12),
            "non-numeric token \"1.0x\"",
        );
        assert_eq!(
            e.to_string(),
            "bunny.ply: line 12: non-numeric token \"1.0x\""
        );
        assert_eq!(e.path(), Path::new("bunny.ply"));
        assert_eq!(e.location(), Some(&Location::Line(12)));
    }

    #[test]
    fn element_location_display() {
        assert_eq!(Location::element("vertex", 57).to_string(), "vertex 57");
    }
}
