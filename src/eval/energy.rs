//! The curvature energies of the thesis (ch. 7) evaluated on a whole mesh, from positions
//! and faces: the reference values the reconstruction's O(1) flip deltas are tested
//! against, and the numbers `carcase eval` reports.
//!
//! - mean: `Σ_e |β_e|·‖e‖`, β_e the angle between the normals of the two faces at `e`;
//! - tight (total absolute Gaussian curvature, §7.4): `Σ_v K̂(v)` with `K(v) = 2π − Σα`,
//!   `K⁺(v)` the curvature of the cone of the convex hull of star(v) at `v` (0 when no
//!   plane supports star(v) at `v` alone), `K⁻ = K⁺ − K` and `K̂ = K⁺ + K⁻ = 2K⁺ − K`;
//! - area: `Σ_f A_f`.
//!
//! Contract: the energies are meant for closed, oriented 2-manifolds. On other input they
//! still return a number without panicking (edges without exactly two faces add nothing
//! to the mean energy, vertices without faces nothing to the tight one), but it has no
//! geometric meaning. Sums run in a fixed order, so results are deterministic.

use std::f64::consts::TAU;

use rayon::prelude::*;

use crate::geometry::criteria::angle_between;
use crate::geometry::Point;

type Vector = nalgebra::Vector3<f64>;

/// The non-normalised normal of face `f`, independent of which corner it lists first.
fn face_normal(positions: &[Point], f: &[u32; 3]) -> Vector {
    let [a, b, c] = f.map(|i| positions[i as usize]);
    crate::geometry::criteria::normal(&a, &b, &c)
}

/// For every edge with exactly two faces, in a fixed order: the angle between its faces'
/// normals (0 flat, π folded back) and its length.
///
/// # Panics
/// If a face refers to a vertex that does not exist.
pub fn edge_bends(positions: &[Point], faces: &[[u32; 3]]) -> Vec<(f64, f64)> {
    // Every side of every face, keyed by its undirected edge; sorting groups an edge's
    // faces together in a deterministic order.
    let mut sides: Vec<(u32, u32, u32)> = faces
        .iter()
        .enumerate()
        .flat_map(|(f, face)| {
            (0..3).map(move |i| {
                let (a, b) = (face[i], face[(i + 1) % 3]);
                (a.min(b), a.max(b), f as u32)
            })
        })
        .filter(|(a, b, _)| a != b)
        .collect();
    sides.par_sort_unstable();
    sides
        .chunk_by(|x, y| (x.0, x.1) == (y.0, y.1))
        .filter_map(|group| match group {
            [(a, b, f), (_, _, g)] => {
                let n1 = face_normal(positions, &faces[*f as usize]);
                let n2 = face_normal(positions, &faces[*g as usize]);
                let length = (positions[*b as usize] - positions[*a as usize]).norm();
                Some((angle_between(&n1, &n2), length))
            }
            _ => None,
        })
        .collect()
}

/// The total absolute mean curvature `Σ_e |β_e|·‖e‖` over edges with exactly two faces.
///
/// # Panics
/// If a face refers to a vertex that does not exist.
pub fn mean_curvature_energy(positions: &[Point], faces: &[[u32; 3]]) -> f64 {
    edge_bends(positions, faces)
        .iter()
        .fold(0.0, |total, (angle, length)| total + angle * length)
}

/// The total absolute Gaussian curvature `Σ_v (2K⁺(v) − K(v))` over vertices with faces.
///
/// # Panics
/// If a face refers to a vertex that does not exist.
pub fn tight_energy(positions: &[Point], faces: &[[u32; 3]]) -> f64 {
    let stars = Stars::new(positions.len(), faces);
    let per_vertex: Vec<f64> = (0..positions.len())
        .into_par_iter()
        .map(|v| {
            let star = stars.of(v);
            if star.is_empty() {
                return 0.0;
            }
            let apex = positions[v];
            let mut angle_sum = 0.0;
            let mut link: Vec<u32> = Vec::with_capacity(2 * star.len());
            for &(b, c) in star {
                let (pb, pc) = (positions[b as usize], positions[c as usize]);
                angle_sum += angle_between(&(pb - apex), &(pc - apex));
                link.extend([b, c]);
            }
            link.sort_unstable();
            link.dedup();
            let link: Vec<Point> = link.iter().map(|&w| positions[w as usize]).collect();
            let k = TAU - angle_sum;
            2.0 * positive_curvature(&apex, &link) - k
        })
        .collect();
    per_vertex.iter().sum()
}

/// The total area `Σ_f A_f`.
///
/// # Panics
/// If a face refers to a vertex that does not exist.
pub fn area(positions: &[Point], faces: &[[u32; 3]]) -> f64 {
    faces
        .iter()
        .map(|f| 0.5 * face_normal(positions, f).norm())
        .sum()
}

/// `K⁺` of a vertex at `apex` whose star has the link vertices `link`: the curvature of
/// the cone of the convex hull of the star at the apex, which is the solid angle of its
/// normal cone `{m : m·(p − apex) ≤ 0 for every p in link}` (the Gauss image of the
/// hull's corner). Zero when no plane touches the hull at the apex alone (a flat, edge or
/// saddle vertex), and continuous as a vertex becomes one.
pub fn positive_curvature(apex: &Point, link: &[Point]) -> f64 {
    let directions: Vec<Vector> = link
        .iter()
        .map(|p| p - apex)
        .filter(|d| d.norm_squared() > 0.0)
        .map(|d| d.normalize())
        .collect();
    if directions.is_empty() {
        return 0.0;
    }
    // Clip each octant (a spherical triangle, convex and well inside a hemisphere) by the
    // hemispheres m·d ≤ 0 and add up the areas of what is left.
    let mut total = 0.0;
    for octant in 0..8 {
        let s = |bit: u32| if octant & bit == 0 { 1.0 } else { -1.0 };
        let (x, y, z) = (Vector::x() * s(1), Vector::y() * s(2), Vector::z() * s(4));
        // Counter-clockwise seen from outside.
        let mut polygon = if s(1) * s(2) * s(4) > 0.0 {
            vec![x, y, z]
        } else {
            vec![x, z, y]
        };
        for d in &directions {
            polygon = clip(&polygon, d);
            if polygon.len() < 3 {
                break;
            }
        }
        if polygon.len() >= 3 {
            total += spherical_polygon_area(&polygon);
        }
    }
    total
}

/// The part of a convex spherical polygon (unit vertices, arcs shorter than π) where
/// `m·d ≤ 0` (Sutherland–Hodgman on great circles).
fn clip(polygon: &[Vector], d: &Vector) -> Vec<Vector> {
    let mut out = Vec::with_capacity(polygon.len() + 1);
    for (i, p) in polygon.iter().enumerate() {
        let q = &polygon[(i + 1) % polygon.len()];
        let (fp, fq) = (p.dot(d), q.dot(d));
        if fp <= 0.0 {
            out.push(*p);
        }
        if (fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0) {
            // The chord point on the plane m·d = 0, pushed back onto the sphere.
            let t = fp / (fp - fq);
            let m = p + (q - p) * t;
            out.push(m.normalize());
        }
    }
    out
}

/// The area of a convex spherical polygon with unit, counter-clockwise vertices: a fan of
/// triangles, each by Van Oosterom and Strackee's formula.
fn spherical_polygon_area(polygon: &[Vector]) -> f64 {
    let a = &polygon[0];
    let area: f64 = polygon[1..]
        .windows(2)
        .map(|w| {
            let (b, c) = (&w[0], &w[1]);
            let det = a.dot(&b.cross(c));
            2.0 * det.atan2(1.0 + a.dot(b) + b.dot(c) + c.dot(a))
        })
        .sum();
    area.max(0.0)
}

/// For every vertex, the pairs `(b, c)` of the faces `(v, b, c)` around it, in CSR form.
struct Stars {
    start: Vec<usize>,
    pairs: Vec<(u32, u32)>,
}

impl Stars {
    fn new(n: usize, faces: &[[u32; 3]]) -> Self {
        let mut start = vec![0usize; n + 1];
        for &v in faces.iter().flatten() {
            start[v as usize + 1] += 1;
        }
        for v in 0..n {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut pairs = vec![(0, 0); start[n]];
        for f in faces {
            for i in 0..3 {
                let v = f[i] as usize;
                pairs[fill[v]] = (f[(i + 1) % 3], f[(i + 2) % 3]);
                fill[v] += 1;
            }
        }
        Stars { start, pairs }
    }

    fn of(&self, v: usize) -> &[(u32, u32)] {
        &self.pairs[self.start[v]..self.start[v + 1]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::{blob, cube_grid, dumbbell, ellipsoid, sphere};
    use std::f64::consts::PI;

    const FOUR_PI: f64 = 4.0 * PI;

    fn octahedron() -> (Vec<Point>, Vec<[u32; 3]>) {
        let v = vec![
            Point::new(1., 0., 0.),
            Point::new(-1., 0., 0.),
            Point::new(0., 1., 0.),
            Point::new(0., -1., 0.),
            Point::new(0., 0., 1.),
            Point::new(0., 0., -1.),
        ];
        let f = vec![
            [0, 2, 4],
            [1, 4, 2],
            [0, 4, 3],
            [0, 5, 2],
            [1, 3, 4],
            [1, 2, 5],
            [0, 3, 5],
            [1, 5, 3],
        ];
        (v, f)
    }

    #[test]
    fn cube_energies() {
        for (side, cells) in [(1.0, 1), (2.5, 1), (2.0, 7)] {
            let cube = cube_grid(side, cells);
            let (v, f) = (&cube.vertices, &cube.faces);
            // Twelve right-angled edges; flat edges (diagonals, grid lines) add nothing.
            let mean = mean_curvature_energy(v, f);
            assert!((mean - 12.0 * PI / 2.0 * side).abs() < 1e-9, "{mean}");
            // Convex: each corner is a right-angled cone of curvature π/2, all else flat.
            assert!((tight_energy(v, f) - FOUR_PI).abs() < 1e-9);
            assert!((area(v, f) - 6.0 * side * side).abs() < 1e-9);
        }
    }

    #[test]
    fn octahedron_energies() {
        let (v, f) = octahedron();
        // Twelve edges of length √2, normals at π − the dihedral angle arccos(−1/3).
        let beta = PI - (-1.0f64 / 3.0).acos();
        let mean = mean_curvature_energy(&v, &f);
        assert!((mean - 12.0 * 2f64.sqrt() * beta).abs() < 1e-12);
        for (i, p) in v.iter().enumerate() {
            let link: Vec<Point> = v
                .iter()
                .copied()
                .filter(|q| q != p && (q - p).norm() < 1.9)
                .collect();
            assert_eq!(link.len(), 4, "{i}");
            // K⁺ = K = 2π − 4·60°.
            assert!((positive_curvature(p, &link) - 2.0 * PI / 3.0).abs() < 1e-12);
        }
        assert!((tight_energy(&v, &f) - FOUR_PI).abs() < 1e-12);
    }

    #[test]
    fn convex_surfaces_have_tight_energy_4pi() {
        for mesh in [sphere(1.0), ellipsoid(1.0, 2.0, 4.0)] {
            let t = tight_energy(&mesh.vertices, &mesh.faces);
            assert!((t - FOUR_PI).abs() < 1e-8, "{t}");
        }
        // By Steiner's formula Σ β‖e‖ of a convex polyhedron is 4π × its mean width, and
        // the mean width of a fine inscribed sphere tends to the diameter: 8π.
        let s = sphere(1.0);
        let mean = mean_curvature_energy(&s.vertices, &s.faces);
        assert!((mean / (2.0 * FOUR_PI) - 1.0).abs() < 1e-3, "{mean}");
    }

    #[test]
    fn non_convex_surfaces_pay_for_saddles() {
        for mesh in [blob(0), blob(3), dumbbell()] {
            let t = tight_energy(&mesh.vertices, &mesh.faces);
            assert!(t > FOUR_PI + 0.5, "{t}");
            // Gauss–Bonnet: the plain curvatures still sum to 4π.
            let stars = Stars::new(mesh.vertices.len(), &mesh.faces);
            let k: f64 = (0..mesh.vertices.len())
                .map(|v| {
                    let p = mesh.vertices[v];
                    TAU - stars
                        .of(v)
                        .iter()
                        .map(|&(b, c)| {
                            angle_between(
                                &(mesh.vertices[b as usize] - p),
                                &(mesh.vertices[c as usize] - p),
                            )
                        })
                        .sum::<f64>()
                })
                .sum();
            assert!((k - FOUR_PI).abs() < 1e-8);
        }
    }

    #[test]
    fn positive_curvature_of_cones() {
        let apex = Point::origin();
        let ring = |n: usize, z: f64| -> Vec<Point> {
            (0..n)
                .map(|i| {
                    let a = TAU * i as f64 / n as f64;
                    Point::new(a.cos(), a.sin(), z)
                })
                .collect()
        };
        // A circular cone of half-angle θ has curvature 2π(1 − sin θ); a pyramid over a
        // regular 400-gon is close to it.
        let link = ring(400, -1.0);
        let theta = PI / 4.0;
        let k = positive_curvature(&apex, &link);
        assert!((k - TAU * (1.0 - theta.sin())).abs() < 1e-3, "{k}");
        // Flat and saddle vertices have no supporting plane touching only the apex.
        assert!(positive_curvature(&apex, &ring(6, 0.0)) < 1e-12);
        let saddle: Vec<Point> = (0..6)
            .map(|i| {
                let a = TAU * i as f64 / 6.0;
                Point::new(a.cos(), a.sin(), if i % 2 == 0 { 0.3 } else { -0.3 })
            })
            .collect();
        assert!(positive_curvature(&apex, &saddle) < 1e-12);
        // A wedge (the apex on a hull edge) has none either; a tiny tilt makes a little.
        let wedge = [
            Point::new(1., 0., 0.),
            Point::new(-1., 0., 0.),
            Point::new(0., 1., -1.),
            Point::new(0., -1., -1.),
        ];
        assert!(positive_curvature(&apex, &wedge) < 1e-12);
        let tilted = [
            Point::new(1., 0., -1e-6),
            Point::new(-1., 0., -1e-6),
            wedge[2],
            wedge[3],
        ];
        let small = positive_curvature(&apex, &tilted);
        assert!(small > 0.0 && small < 1e-5, "{small}");
        // An isolated or collapsed vertex: nothing.
        assert_eq!(positive_curvature(&apex, &[]), 0.0);
        assert_eq!(positive_curvature(&apex, &[apex]), 0.0);
    }

    #[test]
    fn agrees_with_the_flip_criteria() {
        // The reconstruction's criteria compute the same energies independently (K⁺ from
        // the cone's facets rather than by clipping its normal cone).
        use crate::geometry::criteria::{FlipCriterion, MeanCurvature, TightCurvature};
        for m in [blob(2), dumbbell(), cube_grid(1.0, 3)] {
            let mesh = crate::mesh::Mesh::from_faces(m.vertices.len(), &m.faces).unwrap();
            let (v, f) = (&m.vertices, &m.faces);
            let tight = TightCurvature.energy(&mesh, v);
            assert!((tight_energy(v, f) - tight).abs() < 1e-9 * tight);
            let mean = MeanCurvature.energy(&mesh, v);
            assert!((mean_curvature_energy(v, f) - mean).abs() < 1e-9 * mean);
        }
    }

    #[test]
    fn open_and_non_manifold_input_does_not_panic() {
        let (v, mut f) = octahedron();
        f.pop();
        assert!(mean_curvature_energy(&v, &f).is_finite());
        f.push([0, 2, 4]);
        f.push([0, 2, 4]);
        assert!(mean_curvature_energy(&v, &f).is_finite());
        assert!(tight_energy(&v, &f).is_finite());
        assert_eq!(mean_curvature_energy(&[], &[]), 0.0);
        assert_eq!(tight_energy(&[], &[]), 0.0);
    }
}
