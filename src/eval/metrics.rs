//! Everything `carcase eval` reports about a reconstructed mesh, and what the benchmark
//! suite records per method and data set (DESIGN.md, "Data and evaluation").
//!
//! Contract: [`evaluate`] accepts any face list (open, non-manifold, self-intersecting,
//! degenerate) and reports on it rather than failing; fields that are undefined for the
//! input are `None` (and serialise as `null`). It is deterministic: the distance sampling
//! uses the fixed seed [`EVAL_SEED`].

use std::collections::HashSet;

use serde::Serialize;

use super::angles::angle_stats;
use super::distance::{surface_distance, SampleCount};
use super::energy::{area, mean_curvature_energy, tight_energy};
use crate::geometry::{IndexedMesh, Point};
use crate::kernel::MeshIndex;
use crate::mesh::analyze;

/// The seed of the surface sampling behind the distance figures.
pub const EVAL_SEED: u64 = 0x00ca_5ca5;

/// The quality report of one mesh.
#[derive(Clone, Debug, Serialize)]
pub struct Evaluation {
    /// Faces, degenerate and duplicate ones included.
    pub faces: usize,
    /// Vertices used by at least one face.
    pub vertices: usize,
    /// Vertices of the vertex array that no face uses.
    pub isolated_vertices: usize,
    /// No border edges.
    pub closed: bool,
    /// No non-manifold edges or vertices.
    pub manifold: bool,
    /// Every edge with two faces is used once in each direction.
    pub oriented: bool,
    /// Edges with more than two faces.
    pub non_manifold_edges: usize,
    /// Vertices whose faces do not form a single fan.
    pub non_manifold_vertices: usize,
    /// Connected face groups.
    pub components: usize,
    /// Total genus, only for closed, manifold, oriented meshes.
    pub genus: Option<i64>,
    /// Edges with exactly one face.
    pub border_edges: usize,
    /// Pairs of faces that meet other than in shared vertices and edges (exact test);
    /// `None` if the kernel could not index the mesh.
    pub self_intersections: Option<usize>,
    /// Share of the input points that are vertices of the mesh (exact coordinates);
    /// `None` without input points.
    pub points_as_vertices: Option<f64>,
    /// Two-sided Hausdorff distance to the ground truth ÷ the truth's bounding-box diagonal.
    pub hausdorff: Option<f64>,
    /// Two-sided mean distance to the ground truth ÷ the truth's bounding-box diagonal.
    pub mean_distance: Option<f64>,
    /// Largest distance from the mesh to the truth ÷ the diagonal (spurious surface).
    pub mesh_to_truth_max: Option<f64>,
    /// Largest distance from the truth to the mesh ÷ the diagonal (missing surface).
    pub truth_to_mesh_max: Option<f64>,
    /// Where on the mesh `mesh_to_truth_max` was found: the spurious surface to look at.
    pub mesh_farthest_point: Option<[f64; 3]>,
    /// Smallest triangle angle, degrees.
    pub min_angle: Option<f64>,
    /// First percentile of the triangle angles, degrees.
    pub angle_p01: Option<f64>,
    /// Median triangle angle, degrees.
    pub median_angle: Option<f64>,
    /// Total absolute mean curvature `Σ_e |β_e|·‖e‖`, for closed oriented manifolds.
    pub mean_energy: Option<f64>,
    /// Total absolute Gaussian curvature (the tight criterion), for closed oriented
    /// manifolds.
    pub tight_energy: Option<f64>,
    /// Total area of the faces.
    pub area: f64,
}

/// Evaluates `mesh`, against the input `points` it should interpolate and the `truth`
/// surface it should approximate when they are given.
///
/// # Panics
/// If a face of `mesh` or `truth` refers to a vertex that does not exist.
pub fn evaluate(
    mesh: &IndexedMesh,
    points: Option<&[Point]>,
    truth: Option<&IndexedMesh>,
) -> Evaluation {
    let (v, f) = (&mesh.vertices, &mesh.faces);
    let topology = analyze(v.len(), f);
    let surface = topology.closed && topology.manifold && topology.oriented;
    let distances = truth.and_then(|truth| {
        let (lo, hi) = truth.bounding_box()?;
        let diagonal = (hi - lo).norm();
        let d = surface_distance(mesh, truth, SampleCount::Auto, EVAL_SEED)?;
        (diagonal > 0.0).then(|| d.scaled(1.0 / diagonal))
    });
    let angles = angle_stats(v, f);
    Evaluation {
        faces: f.len(),
        vertices: topology.vertices,
        isolated_vertices: topology.isolated_vertices,
        closed: topology.closed,
        manifold: topology.manifold,
        oriented: topology.oriented,
        non_manifold_edges: topology.non_manifold_edges,
        non_manifold_vertices: topology.non_manifold_vertices,
        components: topology.components,
        genus: topology.genus,
        border_edges: topology.boundary_edges,
        self_intersections: self_intersections(mesh),
        points_as_vertices: points.and_then(|p| points_as_vertices(mesh, p)),
        hausdorff: distances.map(|d| d.hausdorff),
        mean_distance: distances.map(|d| d.mean),
        mesh_to_truth_max: distances.map(|d| d.a_to_b_max),
        truth_to_mesh_max: distances.map(|d| d.b_to_a_max),
        mesh_farthest_point: distances.map(|d| d.a_to_b_farthest),
        min_angle: angles.map(|a| a.min),
        angle_p01: angles.map(|a| a.p01),
        median_angle: angles.map(|a| a.median),
        mean_energy: surface.then(|| mean_curvature_energy(v, f)),
        tight_energy: surface.then(|| tight_energy(v, f)),
        area: area(v, f),
    }
}

/// The number of improperly meeting face pairs, `None` if the kernel failed.
fn self_intersections(mesh: &IndexedMesh) -> Option<usize> {
    if mesh.faces.is_empty() {
        return Some(0);
    }
    let index = MeshIndex::build(&mesh.vertices, &mesh.faces).ok()?;
    Some(index.self_intersections().len())
}

/// The share of `points` whose coordinates are exactly those of a vertex some face uses;
/// `None` for no points. `-0.0` and `0.0` count as the same coordinate.
pub fn points_as_vertices(mesh: &IndexedMesh, points: &[Point]) -> Option<f64> {
    if points.is_empty() {
        return None;
    }
    let key = |p: &Point| [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
    let vertices: HashSet<[u64; 3]> = mesh
        .faces
        .iter()
        .flatten()
        .map(|&i| key(&mesh.vertices[i as usize]))
        .collect();
    let hits = points.iter().filter(|p| vertices.contains(&key(p))).count();
    Some(hits as f64 / points.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::{blob, cube_grid, random_on_surface, sphere};
    use std::f64::consts::PI;

    fn shifted(mesh: &IndexedMesh, d: f64) -> IndexedMesh {
        let mut m = mesh.clone();
        for p in &mut m.vertices {
            p.x += d;
        }
        m
    }

    fn tetrahedron(offset: [f64; 3]) -> IndexedMesh {
        let o = Point::from(offset);
        IndexedMesh {
            vertices: [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., 1.]]
                .map(|c| o + Point::from(c).coords)
                .to_vec(),
            faces: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        }
    }

    fn union(a: &IndexedMesh, b: &IndexedMesh) -> IndexedMesh {
        let n = a.vertices.len() as u32;
        IndexedMesh {
            vertices: a.vertices.iter().chain(&b.vertices).copied().collect(),
            faces: a
                .faces
                .iter()
                .copied()
                .chain(b.faces.iter().map(|f| f.map(|i| i + n)))
                .collect(),
        }
    }

    #[test]
    fn a_cube_against_itself() {
        let cube = cube_grid(2.0, 1);
        let e = evaluate(&cube, Some(&cube.vertices), Some(&cube));
        assert_eq!((e.faces, e.vertices, e.components), (12, 8, 1));
        assert!(e.closed && e.manifold && e.oriented);
        assert_eq!(e.genus, Some(0));
        assert_eq!(
            (
                e.border_edges,
                e.non_manifold_edges,
                e.non_manifold_vertices
            ),
            (0, 0, 0)
        );
        assert_eq!(e.self_intersections, Some(0));
        assert_eq!(e.points_as_vertices, Some(1.0));
        assert!(e.hausdorff.unwrap() < 1e-15 && e.mean_distance.unwrap() < 1e-15);
        // Right isosceles triangles: angles 45, 45, 90.
        assert!((e.min_angle.unwrap() - 45.0).abs() < 1e-12);
        assert!((e.median_angle.unwrap() - 45.0).abs() < 1e-12);
        // Twelve right-angled edges of length 2; the six diagonals are flat.
        assert!((e.mean_energy.unwrap() - 12.0 * PI / 2.0 * 2.0).abs() < 1e-12);
        assert!((e.tight_energy.unwrap() - 4.0 * PI).abs() < 1e-12);
        assert!((e.area - 24.0).abs() < 1e-12);
    }

    #[test]
    fn a_shifted_cube_is_off_by_the_shift() {
        let cube = cube_grid(1.0, 10);
        let d = 0.1;
        let e = evaluate(&shifted(&cube, d), None, Some(&cube));
        let diagonal = 3f64.sqrt();
        let h = e.hausdorff.unwrap();
        assert!((h * diagonal / d - 1.0).abs() < 0.01, "{h}");
        assert!(e.mean_distance.unwrap() < h);
        assert_eq!(e.points_as_vertices, None);
    }

    #[test]
    fn a_cube_with_a_missing_face() {
        let mut cube = cube_grid(1.0, 1);
        cube.faces.pop();
        let e = evaluate(&cube, None, None);
        assert!(!e.closed && e.manifold);
        assert_eq!(e.border_edges, 3);
        assert_eq!(e.genus, None);
        assert_eq!((e.mean_energy, e.tight_energy), (None, None));
        assert_eq!((e.hausdorff, e.mean_distance), (None, None));
        // Removing both triangles of a square leaves a square hole: four border edges.
        cube.faces.pop();
        assert_eq!(evaluate(&cube, None, None).border_edges, 4);
    }

    #[test]
    fn three_faces_on_an_edge() {
        let v = [
            [0., 0., 0.],
            [1., 0., 0.],
            [0., 1., 0.],
            [0., -1., 0.],
            [0., 0., 1.],
        ];
        let mesh = IndexedMesh {
            vertices: v.map(Point::from).to_vec(),
            faces: vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
        };
        let e = evaluate(&mesh, None, None);
        assert_eq!(e.non_manifold_edges, 1);
        assert!(!e.manifold && !e.closed);
        assert_eq!(e.mean_energy, None);
    }

    #[test]
    fn self_intersections_of_two_tetrahedra() {
        let a = tetrahedron([0.0; 3]);
        let crossing = union(&a, &tetrahedron([0.3, 0.3, 0.3]));
        let e = evaluate(&crossing, None, None);
        assert!(e.self_intersections.unwrap() > 0);
        assert_eq!((e.components, e.genus), (2, Some(0)));
        let apart = union(&a, &tetrahedron([5.0, 0.0, 0.0]));
        assert_eq!(evaluate(&apart, None, None).self_intersections, Some(0));
    }

    #[test]
    fn share_of_points_that_are_vertices() {
        let mesh = sphere(1.0);
        assert_eq!(points_as_vertices(&mesh, &mesh.vertices), Some(1.0));
        let mut points = mesh.vertices[..1000].to_vec();
        points.extend(random_on_surface(&mesh, 1000, 3));
        assert_eq!(points_as_vertices(&mesh, &points), Some(0.5));
        assert_eq!(points_as_vertices(&mesh, &[]), None);
        // Signed zeros match; unused vertices do not.
        let mut cube = cube_grid(2.0, 1);
        let zero = Point::new(0.0, 0.0, 0.0);
        cube.vertices.push(zero);
        let neg = Point::new(-0.0, 1.0, 1.0);
        cube.vertices[7] = Point::new(0.0, 1.0, 1.0);
        assert_eq!(points_as_vertices(&cube, &[neg, zero]), Some(0.5));
    }

    #[test]
    fn empty_mesh() {
        let e = evaluate(
            &IndexedMesh::default(),
            Some(&[Point::origin()]),
            Some(&blob(0)),
        );
        assert_eq!((e.faces, e.vertices, e.self_intersections), (0, 0, Some(0)));
        assert_eq!((e.hausdorff, e.min_angle), (None, None));
        assert_eq!(e.points_as_vertices, Some(0.0));
        assert_eq!(e.area, 0.0);
        // It still serialises, with nulls for what is undefined.
        let json = serde_json::to_value(&e).unwrap();
        assert!(json["hausdorff"].is_null() && json["faces"] == 0);
    }

    #[test]
    fn a_coarse_blob_against_the_fine_one() {
        let truth = blob(2);
        let points = random_on_surface(&truth, 2000, 1);
        let recon = crate::kernel::baseline(crate::kernel::Baseline::Afsr, &points).unwrap();
        let mesh = IndexedMesh {
            vertices: points.clone(),
            faces: recon.faces,
        };
        let e = evaluate(&mesh, Some(&points), Some(&truth));
        let h = e.hausdorff.unwrap();
        let m = e.mean_distance.unwrap();
        assert!(h > 0.0 && h < 0.1 && m > 0.0 && m < h, "{e:?}");
        assert_eq!(e.hausdorff, evaluate(&mesh, None, Some(&truth)).hausdorff);
    }
}
