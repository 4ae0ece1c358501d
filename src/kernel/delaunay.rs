//! CGAL's Delaunay tetrahedralisation of a point set, the solid the sculpted carcase carves
//! (src/recon/sculpt.rs). CGAL's predicates are exact, so the cells form a proper simplicial
//! complex: any subset of them is bounded by triangles that meet only in shared vertices and
//! edges.

use super::ffi::bridge;
use super::{p3, KernelError};
use crate::geometry::Point;

/// A neighbour id meaning "outside the convex hull".
pub const OUTSIDE: u32 = u32::MAX;

/// The finite cells of a Delaunay tetrahedralisation.
#[derive(Clone, Debug, Default)]
pub struct Tetrahedralization {
    /// Each cell's four point ids, positively oriented ([`super::orientation`] of the four
    /// is `Positive`).
    pub cells: Vec<[u32; 4]>,
    /// For each cell and each `i`, the cell across the facet opposite vertex `i`, or
    /// [`OUTSIDE`].
    pub neighbors: Vec<[u32; 4]>,
}

/// The Delaunay tetrahedralisation of `points` (exactly equal points are one vertex, the
/// first); an error when they are all coplanar.
pub fn delaunay(points: &[Point]) -> Result<Tetrahedralization, KernelError> {
    tetrahedralize(points, bridge::delaunay_cells)
}

/// The cells from `build`, one of the bridge's Delaunay constructions.
fn tetrahedralize(
    points: &[Point],
    build: fn(&[bridge::P3]) -> Result<bridge::CellsOut, cxx::Exception>,
) -> Result<Tetrahedralization, KernelError> {
    let raw: Vec<bridge::P3> = points.iter().map(p3).collect();
    let out = build(&raw).map_err(|e| KernelError::Delaunay(e.what().into()))?;
    let quads = |v: &[u32]| {
        v.chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect()
    };
    Ok(Tetrahedralization {
        cells: quads(&out.cells),
        neighbors: quads(&out.neighbors),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{orientation, Orientation};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The in-sphere sign of five points in the Delaunay's fixed-width integers (2: they do
    /// not fit) and from Epick.
    fn in_sphere(p: &[Point; 5]) -> (i32, i32) {
        let [a, b, c, d, e] = p.map(|x| p3(&x));
        (
            bridge::side_of_sphere_fixed(&a, &b, &c, &d, &e),
            bridge::side_of_sphere_epick(&a, &b, &c, &d, &e),
        )
    }

    /// Integer points of the sphere of radius 65 about the origin (65² is a sum of three
    /// squares in many ways).
    fn lattice_sphere() -> Vec<[i64; 3]> {
        let r2 = 65 * 65;
        let mut out = Vec::new();
        for x in -65i64..=65 {
            for y in -65i64..=65 {
                let z2 = r2 - x * x - y * y;
                let z = (z2.max(0) as f64).sqrt() as i64;
                if z2 >= 0 && z * z == z2 {
                    out.push([x, y, z]);
                    out.push([x, y, -z]);
                }
            }
        }
        out
    }

    #[test]
    fn cells_are_epicks_in_epicks_order() {
        // The in-sphere test is exact either way, and CGAL's walk must be the one it takes for
        // Epick: the same cells, numbered alike, or the sculpted start may differ.
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let pts: Vec<Point> = (0..20_000)
            .map(|_| {
                let v: nalgebra::Vector3<f64> =
                    nalgebra::Vector3::from_fn(|_, _| rng.gen_range(-1.0..1.0));
                Point::from(v.normalize())
            })
            .collect();
        let ours = delaunay(&pts).unwrap();
        let epick = tetrahedralize(&pts, bridge::delaunay_cells_epick).unwrap();
        assert!(ours.cells.len() > 3 * pts.len());
        assert_eq!(ours.cells, epick.cells);
        assert_eq!(ours.neighbors, epick.neighbors);
    }

    #[test]
    fn fixed_width_in_sphere_answers_for_a_dense_sample() {
        // A jittered 300 x 300 grid of spacing 1e-3 on a unit sphere, each point with its
        // grid neighbours: where Epick's filters fail, the integers must nearly always answer.
        let side = 300;
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut jitter = || rng.gen_range(0.0..4e-4);
        let pts: Vec<Point> = (0..side * side)
            .map(|i| {
                let (u, v) = ((i % side) as f64 * 1e-3, (i / side) as f64 * 1e-3);
                let q = nalgebra::Vector3::new(1.0, u + jitter(), v + jitter()).normalize();
                Point::from(q)
            })
            .collect();
        let (mut tried, mut answered, mut zero) = (0, 0, 0);
        for i in 0..pts.len() - side - 2 {
            let p = [i, i + 1, i + side, i + side + 1, i + 2].map(|k| pts[k]);
            let (fixed, epick) = in_sphere(&p);
            assert!(fixed == 2 || fixed == epick, "{fixed} {epick} {p:?}");
            tried += 1;
            answered += usize::from(fixed != 2);
            zero += usize::from(epick == 0);
        }
        assert!(
            answered * 100 > 99 * tried,
            "{answered} of {tried} answered"
        );
        assert!(zero * 100 < tried, "{zero} of {tried} exactly cospherical");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(4000))]

        /// Exactly cospherical points (the determinant is 0), the same points one ulp off,
        /// and points near each other on a unit sphere as a dense scan has them, each
        /// scaled and moved: the integers answer as Epick does, or (a coordinate near 0
        /// beside larger ones) not at all.
        #[test]
        fn fixed_width_in_sphere_is_epicks(
            picks in proptest::collection::vec(proptest::sample::select(lattice_sphere()), 5),
            scale in -70i32..70,
            shift in proptest::collection::vec(-1000i64..1000, 3),
            nudge in proptest::collection::vec(0usize..3, 5),
            dirs in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), 5),
            spread in proptest::sample::select(vec![1e-2, 1e-4, 1e-7]),
        ) {
            let unit = 2f64.powi(scale);
            let moved = |v: [f64; 3]| {
                Point::new(v[0] * unit + shift[0] as f64 * unit,
                           v[1] * unit + shift[1] as f64 * unit,
                           v[2] * unit + shift[2] as f64 * unit)
            };
            let exact: [Point; 5] = std::array::from_fn(|i| moved(picks[i].map(|c| c as f64)));
            let off: [Point; 5] = std::array::from_fn(|i| {
                let mut q = exact[i];
                q[nudge[i]] = q[nudge[i]].next_up();
                q
            });
            let vector = |(x, y, z): (f64, f64, f64)| nalgebra::Vector3::new(x, y, z);
            let centre = (vector(dirs[0]) + nalgebra::Vector3::z() * 2.0).normalize();
            let near: [Point; 5] = std::array::from_fn(|i| {
                let q = (centre + spread * vector(dirs[i])).normalize();
                moved([q.x, q.y, q.z])
            });
            let (fixed, epick) = in_sphere(&exact);
            proptest::prop_assert_eq!((fixed, epick), (0, 0));
            for p in [off, near] {
                let (fixed, epick) = in_sphere(&p);
                proptest::prop_assert!(fixed == 2 || fixed == epick, "{} {} {:?}", fixed, epick, p);
            }
        }

        /// Coordinates of any size: the integers answer as Epick does, or not at all.
        #[test]
        fn fixed_width_in_sphere_never_answers_otherwise(
            coords in proptest::collection::vec(
                proptest::num::f64::NORMAL | proptest::num::f64::ZERO | proptest::num::f64::SUBNORMAL,
                15,
            ),
        ) {
            let p: [Point; 5] = std::array::from_fn(|i| {
                Point::new(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2])
            });
            let (fixed, epick) = in_sphere(&p);
            proptest::prop_assert!(fixed == 2 || fixed == epick, "{} {} {:?}", fixed, epick, p);
        }
    }

    #[test]
    fn cells_are_positive_and_neighbours_mutual() {
        // A cube's corners and its centre: degenerate (cospherical), so CGAL's symbolic
        // perturbation decides, and the complex must still be consistent.
        let mut pts: Vec<Point> = (0..8)
            .map(|i| Point::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64))
            .collect();
        pts.push(Point::new(0.5, 0.5, 0.5));
        let t = delaunay(&pts).unwrap();
        assert!(!t.cells.is_empty());
        let mut hull_facets = 0;
        let mut volume = 0.0;
        for (c, cell) in t.cells.iter().enumerate() {
            let p = cell.map(|v| pts[v as usize]);
            assert_eq!(
                orientation(&p[0], &p[1], &p[2], &p[3]),
                Orientation::Positive
            );
            volume += (p[1] - p[0])
                .cross(&(p[2] - p[0]))
                .dot(&(p[3] - p[0]))
                .abs()
                / 6.0;
            for i in 0..4 {
                let n = t.neighbors[c][i];
                if n == OUTSIDE {
                    hull_facets += 1;
                    continue;
                }
                // The neighbour holds the facet's three vertices and points back.
                let back = t.neighbors[n as usize].iter().position(|&m| m == c as u32);
                let j = back.expect("neighbours are mutual");
                let mut ours: Vec<u32> = (0..4).filter(|&k| k != i).map(|k| cell[k]).collect();
                let mut theirs: Vec<u32> = (0..4)
                    .filter(|&k| k != j)
                    .map(|k| t.cells[n as usize][k])
                    .collect();
                ours.sort();
                theirs.sort();
                assert_eq!(ours, theirs);
            }
        }
        assert_eq!(hull_facets, 12, "a cube's hull is 12 triangles");
        assert!((volume - 1.0).abs() < 1e-12);
    }

    #[test]
    fn coplanar_points_are_an_error() {
        let pts: Vec<Point> = (0..5)
            .map(|i| Point::new(i as f64, (i * i) as f64, 0.0))
            .collect();
        assert!(matches!(delaunay(&pts), Err(KernelError::Delaunay(_))));
    }
}
