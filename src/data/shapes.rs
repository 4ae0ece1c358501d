//! Closed genus-0 reference meshes that stand in for "the true surface" in tests and
//! benchmarks: a geodesic sphere, an ellipsoid, a finely gridded cube and a non-convex
//! star-shaped blob (surfaces of revolution live in `revolution.rs`).
//!
//! Contract: every mesh is closed, 2-manifold, one component of genus 0, oriented
//! counter-clockwise seen from outside (positive volume), free of degenerate faces and
//! self-intersections, and every vertex is used by a face. The default resolutions give
//! 30k–50k faces, fine enough that sampling the mesh is sampling the surface.

use std::collections::HashMap;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::geometry::{IndexedMesh, Point};

type Vector = nalgebra::Vector3<f64>;

/// Subdivision frequency of the default spheres: `20 * 50²` = 50,000 faces.
const SPHERE_FREQUENCY: u32 = 50;
/// Grid cells per cube edge of the default cube: `12 * 50²` = 30,000 faces.
const CUBE_CELLS: u32 = 50;

/// The sphere of `radius` about the origin, 50,000 near-equilateral faces; every vertex
/// lies on the sphere to rounding.
pub fn sphere(radius: f64) -> IndexedMesh {
    geodesic_sphere(radius, SPHERE_FREQUENCY)
}

/// The ellipsoid `x²/a² + y²/b² + z²/c² = 1` (the default sphere scaled per axis).
pub fn ellipsoid(a: f64, b: f64, c: f64) -> IndexedMesh {
    let mut mesh = geodesic_sphere(1.0, SPHERE_FREQUENCY);
    for p in &mut mesh.vertices {
        *p = Point::new(a * p.x, b * p.y, c * p.z);
    }
    mesh
}

/// The axis-aligned cube of edge `side` centred at the origin, each square face cut into a
/// 50 × 50 grid (30,000 faces) so that slices through it are finely sampled.
pub fn cube(side: f64) -> IndexedMesh {
    cube_grid(side, CUBE_CELLS)
}

/// The default cube turned by a fixed rotation about an axis in no coordinate plane, so that
/// each face is flat only to rounding: points sampled on it are coplanar to 1e-16, not
/// exactly, as on a scan of a flat wall or a mesh from CAD. The axis-aligned cube's faces are
/// exactly planar, which exact predicates treat as the easy case.
pub fn tilted_cube(side: f64) -> IndexedMesh {
    let mut mesh = cube(side);
    for p in &mut mesh.vertices {
        *p = tilt(*p);
    }
    mesh
}

/// The tilted cube's rotation: about (1, 2, 3) by 0.7 rad, so that a plane through the
/// origin parallel to two axes becomes flat only to rounding.
pub fn tilt(p: Point) -> Point {
    nalgebra::Rotation3::from_axis_angle(
        &nalgebra::Unit::new_normalize(Vector::new(1.0, 2.0, 3.0)),
        0.7,
    ) * p
}

/// The cube of edge `side` centred at the origin with each face a `cells` × `cells` grid of
/// squares split into two triangles; `cells = 1` is the 12-triangle cube.
///
/// # Panics
/// If `cells` is 0.
pub fn cube_grid(side: f64, cells: u32) -> IndexedMesh {
    assert!(cells > 0, "a cube needs at least one cell per edge");
    let n = cells;
    let mut ids: HashMap<[u32; 3], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let mut id = |grid: [u32; 3]| {
        *ids.entry(grid).or_insert_with(|| {
            vertices.push(Point::from(
                grid.map(|i| (f64::from(i) / f64::from(n) - 0.5) * side),
            ));
            vertices.len() as u32 - 1
        })
    };
    let mut faces = Vec::with_capacity(12 * (n * n) as usize);
    for axis in 0..3 {
        let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
        for level in [0, n] {
            for u in 0..n {
                for v in 0..n {
                    let at = |du: u32, dv: u32| {
                        let mut g = [0; 3];
                        g[axis] = level;
                        g[b] = u + du;
                        g[c] = v + dv;
                        g
                    };
                    let q = [at(0, 0), at(1, 0), at(1, 1), at(0, 1)].map(&mut id);
                    // (e_b, e_c) is counter-clockwise seen from +e_a: keep it on the far
                    // side, reverse it on the near one.
                    if level == n {
                        faces.push([q[0], q[1], q[2]]);
                        faces.push([q[0], q[2], q[3]]);
                    } else {
                        faces.push([q[0], q[2], q[1]]);
                        faces.push([q[0], q[3], q[2]]);
                    }
                }
            }
        }
    }
    IndexedMesh { vertices, faces }
}

/// A star-shaped, non-convex blob: the unit sphere with its radius modulated by five
/// low-frequency waves whose directions, frequencies, phases and amplitudes come from
/// `seed`. The radius stays within `[0.5, 1.5]` and its slope is small enough that every
/// face faces away from the origin, so the mesh is embedded.
pub fn blob(seed: u64) -> IndexedMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let waves: Vec<(Vector, f64, f64, f64)> = (0..5)
        .map(|_| {
            let direction = random_direction(&mut rng);
            let frequency = rng.gen_range(2.0..4.0);
            let phase = rng.gen_range(0.0..std::f64::consts::TAU);
            let amplitude = rng.gen_range(0.5..1.0);
            (direction, frequency, phase, amplitude)
        })
        .collect();
    // Amplitudes sum to 0.5: radius in [0.5, 1.5], slope at most 0.5 * 4 = 2.
    let scale = 0.5 / waves.iter().map(|w| w.3).sum::<f64>();
    let mut mesh = geodesic_sphere(1.0, SPHERE_FREQUENCY);
    for p in &mut mesh.vertices {
        let u = p.coords;
        let r = 1.0
            + waves
                .iter()
                .map(|(d, f, phase, a)| scale * a * (f * u.dot(d) + phase).sin())
                .sum::<f64>();
        *p = Point::from(u * r);
    }
    mesh
}

/// A geodesic sphere of `radius`: the icosahedron with each face cut into `frequency²`
/// triangles, projected onto the sphere (`20 * frequency²` faces).
///
/// # Panics
/// If `frequency` is 0.
pub fn geodesic_sphere(radius: f64, frequency: u32) -> IndexedMesh {
    assert!(frequency > 0, "the subdivision frequency must be positive");
    let (corners, coarse) = icosahedron();
    let n = frequency;
    // A lattice point is named by its barycentric weights on icosahedron corners, sorted
    // by corner id, so faces sharing an edge agree on the points along it.
    let mut ids: HashMap<[(u32, u32); 3], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let mut faces = Vec::with_capacity(coarse.len() * (n * n) as usize);
    for tri in coarse {
        let mut grid = vec![vec![0u32; (n + 1) as usize]; (n + 1) as usize];
        for i in 0..=n {
            for j in 0..=n - i {
                let mut key = [(u32::MAX, 0); 3];
                for (slot, (id, w)) in
                    key.iter_mut()
                        .zip([(tri[0], n - i - j), (tri[1], i), (tri[2], j)])
                {
                    if w > 0 {
                        *slot = (id, w);
                    }
                }
                key.sort_unstable();
                grid[i as usize][j as usize] = *ids.entry(key).or_insert_with(|| {
                    let sum: Vector = key
                        .iter()
                        .filter(|(id, _)| *id != u32::MAX)
                        .map(|&(id, w)| corners[id as usize] * f64::from(w))
                        .sum();
                    vertices.push(Point::from(sum.normalize() * radius));
                    vertices.len() as u32 - 1
                });
            }
        }
        for i in 0..n as usize {
            for j in 0..n as usize - i {
                faces.push([grid[i][j], grid[i + 1][j], grid[i][j + 1]]);
                if i + j + 1 < n as usize {
                    faces.push([grid[i + 1][j], grid[i + 1][j + 1], grid[i][j + 1]]);
                }
            }
        }
    }
    IndexedMesh { vertices, faces }
}

/// The regular icosahedron's corners (unit length) and its 20 faces, outward oriented.
fn icosahedron() -> ([Vector; 12], Vec<[u32; 3]>) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let raw = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let corners = raw.map(|c| Vector::from(c).normalize());
    let faces = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ]
    .map(|[a, b, c]: [u32; 3]| {
        let (pa, pb, pc) = (
            corners[a as usize],
            corners[b as usize],
            corners[c as usize],
        );
        // Orient from the geometry rather than trusting the table.
        if (pb - pa).cross(&(pc - pa)).dot(&pa) > 0.0 {
            [a, b, c]
        } else {
            [a, c, b]
        }
    });
    (corners, faces.to_vec())
}

/// A uniformly distributed unit vector.
fn random_direction(rng: &mut ChaCha8Rng) -> Vector {
    loop {
        let v = Vector::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        );
        let n2 = v.norm_squared();
        if n2 > 1e-6 && n2 <= 1.0 {
            return v / n2.sqrt();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::checks::{assert_closed_sphere, signed_volume};
    use super::*;

    #[test]
    fn every_shape_is_a_closed_oriented_sphere() {
        for (name, mesh) in [
            ("sphere", sphere(2.0)),
            ("ellipsoid", ellipsoid(1.0, 2.0, 4.0)),
            ("cube", cube(3.0)),
            ("cube1", cube_grid(1.0, 1)),
            ("tilted cube", tilted_cube(2.0)),
            ("blob0", blob(0)),
            ("blob7", blob(7)),
            ("geodesic1", geodesic_sphere(1.0, 1)),
        ] {
            assert_closed_sphere(name, &mesh);
        }
    }

    #[test]
    fn sizes_are_as_documented() {
        assert_eq!(sphere(1.0).faces.len(), 50_000);
        assert_eq!(sphere(1.0).vertices.len(), 25_002);
        assert_eq!(cube(1.0).faces.len(), 30_000);
        assert_eq!(cube(1.0).vertices.len(), 15_002);
        assert_eq!(cube_grid(1.0, 1).faces.len(), 12);
        assert_eq!(geodesic_sphere(1.0, 1).vertices.len(), 12);
    }

    #[test]
    fn vertices_lie_on_their_surfaces() {
        for p in &sphere(2.5).vertices {
            assert!((p.coords.norm() - 2.5).abs() < 1e-12);
        }
        for p in &ellipsoid(1.0, 2.0, 4.0).vertices {
            let q = (p.x / 1.0).powi(2) + (p.y / 2.0).powi(2) + (p.z / 4.0).powi(2);
            assert!((q - 1.0).abs() < 1e-12);
        }
        for p in &cube(2.0).vertices {
            let m = p.x.abs().max(p.y.abs()).max(p.z.abs());
            assert!((m - 1.0).abs() < 1e-15);
        }
        // Volumes approach the smooth ones from below (inscribed polyhedra).
        let v = signed_volume(&sphere(1.0));
        let exact = 4.0 / 3.0 * std::f64::consts::PI;
        assert!(v < exact && v > 0.999 * exact, "{v}");
        assert!((signed_volume(&cube(3.0)) - 27.0).abs() < 1e-9);
    }

    #[test]
    fn blobs_are_embedded_and_not_convex() {
        for seed in 0..8 {
            let mesh = blob(seed);
            let mut concave = 0;
            for f in &mesh.faces {
                let [a, b, c] = f.map(|i| mesh.vertices[i as usize]);
                // Every face looks away from the origin: the radial projection onto the
                // sphere is one-to-one, so the blob is embedded.
                assert!((b - a).cross(&(c - a)).dot(&a.coords) > 0.0, "seed {seed}");
            }
            // A concave edge: the apex of the next face lies above this face's plane.
            let mut apex_of: HashMap<(u32, u32), u32> = HashMap::new();
            for f in &mesh.faces {
                for i in 0..3 {
                    apex_of.insert((f[i], f[(i + 1) % 3]), f[(i + 2) % 3]);
                }
            }
            for f in &mesh.faces {
                let [a, b, c] = f.map(|i| mesh.vertices[i as usize]);
                let d = mesh.vertices[apex_of[&(f[1], f[0])] as usize];
                concave += usize::from((b - a).cross(&(c - a)).dot(&(d - a)) > 0.0);
            }
            assert!(concave > 1000, "seed {seed}: only {concave} concave edges");
            let r = mesh.vertices.iter().map(|p| p.coords.norm());
            assert!(r.clone().fold(f64::INFINITY, f64::min) >= 0.5 - 1e-12);
            assert!(r.fold(0.0, f64::max) <= 1.5 + 1e-12);
        }
    }

    #[test]
    fn shapes_are_deterministic_and_seeds_differ() {
        assert_eq!(blob(3), blob(3));
        assert_ne!(blob(3).vertices, blob(4).vertices);
        assert_eq!(sphere(1.0), sphere(1.0));
    }
}
