//! Turning a data-set spec into points and a ground truth: read files, generate shapes,
//! sample, add noise.
//!
//! Contract: [`Dataset::materialize`] is deterministic (same spec, same bits) and resolves
//! paths relative to the suite file's directory; `cgal:` names resolve against
//! [`cgal_data_root`]. A missing file is an error naming the data set, the path tried and,
//! for CGAL data, how to fetch it.

use std::path::{Path, PathBuf};

use super::spec::{DatasetSpec, MeshRef, Sample, Shape, Source};
use crate::data;
use crate::geometry::{IndexedMesh, Point};
use crate::io;

/// A data set that could not be built.
#[derive(Debug, thiserror::Error)]
#[error("data set {dataset}: {message}")]
pub struct DatasetError {
    /// The data set's name.
    pub dataset: String,
    /// What went wrong.
    pub message: String,
}

/// The points of a data set and the surface they were taken from, ready to run.
#[derive(Clone, Debug)]
pub struct Dataset {
    /// Unique name from the suite.
    pub name: String,
    /// `vertices`, `random`, `slices` or `file`.
    pub kind: &'static str,
    /// The input points.
    pub points: Vec<Point>,
    /// The ground-truth surface, when known.
    pub truth: Option<IndexedMesh>,
}

/// Where CGAL's example data lives: `$CARCASE_CGAL_DATA`, else the first `.cache/cgal/data`
/// found in `start` or one of its ancestors, else `.cache/cgal/data` under the current
/// directory.
pub fn cgal_data_root(start: &Path) -> PathBuf {
    if let Some(root) = std::env::var_os("CARCASE_CGAL_DATA") {
        return PathBuf::from(root);
    }
    let start = std::fs::canonicalize(start).unwrap_or_else(|_| start.to_path_buf());
    for dir in start.ancestors() {
        let candidate = dir.join(".cache/cgal/data");
        if candidate.is_dir() {
            return candidate;
        }
    }
    PathBuf::from(".cache/cgal/data")
}

/// The semi-axes of the ellipsoid shape.
const ELLIPSOID: [f64; 3] = [1.0, 0.7, 0.5];

/// The generated mesh of a shape.
pub fn shape_mesh(shape: Shape) -> IndexedMesh {
    match shape {
        Shape::Sphere => data::sphere(1.0),
        Shape::Ellipsoid => data::ellipsoid(ELLIPSOID[0], ELLIPSOID[1], ELLIPSOID[2]),
        Shape::Cube => data::cube(2.0),
        Shape::TiltedCube => data::tilted_cube(2.0),
        Shape::Dumbbell => data::dumbbell(),
        Shape::Blob => data::blob(0),
    }
}

/// Moves the points of a random sample from the shape's mesh onto the surface it stands
/// for, where that is a formula. From 100k points on, several points of a sample of the
/// 50k-face sphere share one flat facet, which no scan of a round object has: the growth
/// suite then measured how the optimiser undoes folds on flat facets (564k flips of 1M
/// points), not what a sphere costs. Slices stay on the mesh: they must stay in their planes.
fn onto_true_surface(shape: Shape, points: &mut [Point]) {
    let axes = match shape {
        Shape::Sphere => [1.0; 3],
        Shape::Ellipsoid => ELLIPSOID,
        _ => return,
    };
    for p in points {
        let q: f64 = (0..3).map(|k| (p[k] / axes[k]).powi(2)).sum();
        *p = Point::from(p.coords / q.sqrt());
    }
}

impl Dataset {
    /// Builds the data set described by `spec`, resolving paths against `base` (the suite
    /// file's directory).
    pub fn materialize(spec: &DatasetSpec, base: &Path) -> Result<Dataset, DatasetError> {
        let fail = |message: String| DatasetError {
            dataset: spec.name.clone(),
            message,
        };
        let (kind, mut points, truth) = match &spec.source {
            Source::File { points, truth } => {
                let path = resolve(points, base);
                let p = io::read_points(&path, None).map_err(|e| fail(explain(&path, e)))?;
                let truth = truth
                    .as_ref()
                    .map(|t| load_mesh(t, base))
                    .transpose()
                    .map_err(fail)?;
                ("file", p.points, truth)
            }
            Source::Recipe {
                mesh: mesh_ref,
                sample,
            } => {
                let mesh = load_mesh(mesh_ref, base).map_err(fail)?;
                let points = match *sample {
                    Sample::Vertices => data::vertices(&mesh),
                    Sample::Random { n, seed } => {
                        let mut points = data::random_on_surface(&mesh, n, seed);
                        if let MeshRef::Shape(shape) = mesh_ref {
                            onto_true_surface(*shape, &mut points);
                        }
                        points
                    }
                    Sample::Slices { k, axis, spacing } => data::slices(&mesh, k, axis, spacing),
                };
                (sample.kind(), points, Some(mesh))
            }
        };
        if spec.noise > 0.0 {
            let seed = match &spec.source {
                Source::Recipe {
                    sample: Sample::Random { seed, .. },
                    ..
                } => seed.wrapping_add(1),
                _ => 1,
            };
            points = data::add_noise(&points, spec.noise, seed);
        }
        Ok(Dataset {
            name: spec.name.clone(),
            kind,
            points,
            truth,
        })
    }
}

fn resolve(r: &MeshRef, base: &Path) -> PathBuf {
    match r {
        MeshRef::Path(p) => base.join(p),
        MeshRef::Cgal(name) => {
            let root = cgal_data_root(base);
            if name.contains('/') {
                root.join(name)
            } else {
                root.join("meshes").join(name)
            }
        }
        MeshRef::Shape(_) => PathBuf::new(),
    }
}

fn explain(path: &Path, e: io::IoError) -> String {
    if !path.exists() && path.to_string_lossy().contains("cgal") {
        format!(
            "{} not found; run scripts/fetch-cgal-data.sh or set CARCASE_CGAL_DATA",
            path.display()
        )
    } else {
        e.to_string()
    }
}

fn load_mesh(r: &MeshRef, base: &Path) -> Result<IndexedMesh, String> {
    if let MeshRef::Shape(s) = r {
        return Ok(shape_mesh(*s));
    }
    let path = resolve(r, base);
    io::read_mesh(&path, None)
        .map(|(m, _)| m)
        .map_err(|e| explain(&path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_samples_of_round_shapes_lie_on_the_true_surface() {
        for (shape, axes) in [(Shape::Sphere, [1.0; 3]), (Shape::Ellipsoid, ELLIPSOID)] {
            let mesh = shape_mesh(shape);
            let on_mesh = data::random_on_surface(&mesh, 2000, 3);
            let mut points = on_mesh.clone();
            onto_true_surface(shape, &mut points);
            let mut moved = 0.0f64;
            for (p, q) in points.iter().zip(&on_mesh) {
                let level: f64 = (0..3).map(|k| (p[k] / axes[k]).powi(2)).sum();
                assert!((level - 1.0).abs() < 1e-12, "{shape:?}: {level}");
                moved = moved.max((p - q).norm());
            }
            // The 50k facets' sagitta: the sample is the mesh's, only lifted onto the surface.
            assert!(moved > 0.0 && moved < 1e-3, "{shape:?}: moved {moved}");
        }
        let cube = data::random_on_surface(&shape_mesh(Shape::Cube), 100, 3);
        let mut points = cube.clone();
        onto_true_surface(Shape::Cube, &mut points);
        assert_eq!(points, cube);
    }
}
