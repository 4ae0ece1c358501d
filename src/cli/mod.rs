//! The command line: clap subcommands that read input, call the library and print. No
//! algorithms live here.

pub mod baseline;
pub mod batch;
pub mod bench;
pub mod convert;
pub mod enumerate;
pub mod eval;
pub mod global_opt;
pub mod info;
pub mod optimize;
pub mod progress;
pub mod recon_args;
pub mod reconstruct;
pub mod sample;
pub mod summary;

use std::path::Path;

use anyhow::{Context, Result};
use carcase::io::{self, Format};

/// Parses a `--format` value.
pub fn parse_format(s: &str) -> Result<Format, String> {
    Format::parse(s).map_err(|e| e.to_string())
}

/// Reads points from any supported file, printing IO warnings to stderr.
pub fn read_points(
    path: &Path,
    format: Option<Format>,
    quiet: bool,
) -> Result<Vec<carcase::geometry::Point>> {
    let set = io::read_points(path, format)
        .with_context(|| format!("reading points from {}", path.display()))?;
    if !quiet {
        for w in &set.warnings {
            eprintln!("warning: {}: {w}", path.display());
        }
    }
    Ok(set.points)
}

/// Reads a mesh, printing IO warnings to stderr.
pub fn read_mesh(
    path: &Path,
    format: Option<Format>,
    quiet: bool,
) -> Result<carcase::geometry::IndexedMesh> {
    let (mesh, warnings) = io::read_mesh(path, format)
        .with_context(|| format!("reading a mesh from {}", path.display()))?;
    if !quiet {
        for w in &warnings {
            eprintln!("warning: {}: {w}", path.display());
        }
    }
    Ok(mesh)
}

/// Peak resident memory of this process in bytes (Linux), for the summaries.
pub fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Writes `value` as pretty JSON to `path`, atomically.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    io::write_bytes_atomically(path, text.as_bytes())
        .with_context(|| format!("writing {}", path.display()))
}
