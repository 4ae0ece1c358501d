//! One conversion: read an input (scan file or slice stack), make a mesh with the chosen
//! method, write it atomically, and measure it.
//!
//! Contract: [`convert`] either writes the output mesh (creating its folder) and returns the
//! facts of the mesh written — counted from the mesh itself; for carcase the
//! self-intersection count is that of the pipeline's own final exact check, for baselines it
//! is computed exactly here — or returns a [`JobError`] whose message names the file (and
//! line or element) that was at fault, leaving any previous output untouched. The settings
//! that shape the mesh are [`Settings`]; [`Settings::json`] is what the fingerprint hashes.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::json;

use super::discover::{Input, InputKind};
use super::record::Facts;
use crate::geometry::{IndexedMesh, Point};
use crate::io::{self, Format, IoError};
use crate::kernel::{baseline, Baseline, KernelError, MeshIndex};
use crate::mesh::analyze;
use crate::recon::{reconstruct, Progress, ReconError, ReconOptions};

/// How the mesh is made.
#[derive(Clone, Copy, Debug)]
pub enum Method {
    /// carcase: reorder → carcase → completion → EFA/MEFA, with these options.
    Carcase(ReconOptions),
    /// One of CGAL's methods.
    Baseline(Baseline),
}

impl Method {
    /// The method's name in reports (`carcase`, `afsr`, `alpha`, `hull`).
    pub fn name(&self) -> &'static str {
        match self {
            Method::Carcase(_) => "carcase",
            Method::Baseline(b) => b.name(),
        }
    }
}

/// Everything that shapes the output of a conversion.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// The method.
    pub method: Method,
    /// Output format (PLY, OBJ, OFF or STL).
    pub format: Format,
    /// Text PLY/STL instead of binary.
    pub ascii: bool,
    /// `z = slice index × spacing` for 2-column slice stacks.
    pub slice_spacing: Option<f64>,
}

impl Settings {
    /// The settings as canonical JSON for an input of `kind` (the slice spacing only
    /// matters for stacks): what the fingerprint hashes.
    pub fn json(&self, kind: InputKind) -> serde_json::Value {
        let mut v = json!({
            "method": self.method.name(),
            "format": self.format.name(),
            "ascii": self.ascii,
        });
        if let Method::Carcase(opts) = &self.method {
            v["options"] = serde_json::to_value(opts).expect("options serialise");
        }
        if kind == InputKind::SliceStack {
            v["slice_spacing"] = json!(self.slice_spacing);
        }
        v
    }
}

/// Why one input could not be converted.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// The input could not be read (names the file, and line or element).
    #[error("{0}")]
    Read(#[source] IoError),
    /// The reconstruction failed.
    #[error("reconstruction failed: {0}")]
    Reconstruct(#[source] ReconError),
    /// A baseline or the exact check failed inside the kernel.
    #[error("{0}")]
    Kernel(#[source] KernelError),
    /// The output folder could not be made.
    #[error("{}: cannot create the output folder: {source}", .path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The mesh could not be written.
    #[error("writing the mesh: {0}")]
    Write(#[source] IoError),
}

/// What a successful conversion produced.
#[derive(Clone, Debug)]
pub struct Converted {
    /// Facts of the written mesh.
    pub facts: Facts,
    /// Reader warnings.
    pub warnings: Vec<String>,
}

/// Converts `input` into the mesh file `output` with `settings`.
pub fn convert(
    input: &Input,
    output: &Path,
    settings: &Settings,
    progress: &dyn Progress,
) -> Result<Converted, JobError> {
    let start = Instant::now();
    let (points, slices, warnings) = read_input(input, settings.slice_spacing)?;
    let n_points = points.len();
    // A reconstruction's final check has the facts already, on the very faces written.
    let (mesh, self_intersections, t) = match &settings.method {
        Method::Carcase(opts) => {
            let rec = reconstruct(&points, opts, progress).map_err(JobError::Reconstruct)?;
            (rec.mesh, rec.report.self_intersections, rec.topology)
        }
        Method::Baseline(method) => {
            let out = baseline(*method, &points).map_err(JobError::Kernel)?;
            let mesh = IndexedMesh {
                vertices: points,
                faces: out.faces,
            };
            let count = if mesh.faces.is_empty() {
                0
            } else {
                MeshIndex::build(&mesh.vertices, &mesh.faces)
                    .map_err(JobError::Kernel)?
                    .self_intersections()
                    .len()
            };
            let t = analyze(mesh.vertices.len(), &mesh.faces);
            (mesh, count, t)
        }
    };
    if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| JobError::Folder {
            path: dir.to_owned(),
            source,
        })?;
    }
    io::write_mesh(output, &mesh, Some(settings.format), settings.ascii)
        .map_err(JobError::Write)?;
    Ok(Converted {
        facts: Facts {
            points: n_points,
            vertices: t.vertices,
            isolated_vertices: t.isolated_vertices,
            faces: t.faces,
            genus: t.genus,
            closed: t.closed,
            manifold: t.manifold,
            components: t.components,
            self_intersections,
            seconds: start.elapsed().as_secs_f64(),
            slices,
        },
        warnings,
    })
}

/// Points of a scan file or slice stack, the stack's slice statistics, and warnings.
type Read = (Vec<Point>, Option<io::SliceStats>, Vec<String>);

fn read_input(input: &Input, spacing: Option<f64>) -> Result<Read, JobError> {
    match input.kind {
        InputKind::File => {
            let set = io::read_points(&input.path, None).map_err(JobError::Read)?;
            Ok((set.points, None, set.warnings))
        }
        InputKind::SliceStack => {
            let stack = io::read_slice_stack(&input.path, spacing).map_err(JobError::Read)?;
            let stats = stack.stats();
            Ok((stack.points, Some(stats), stack.warnings))
        }
    }
}
