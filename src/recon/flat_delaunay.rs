//! Flat regions made Delaunay, last: Lawson's flips inside each plane of the final mesh.
//!
//! Where the points lie in one plane (a CAD model's faces, a synthetic grid, a slice
//! stack's flat caps) every criterion is indifferent to how the region is triangulated: a
//! flip inside it changes no face normal, so no dihedral angle, no area and no energy. The
//! carcase and the completion leave slivers there that nothing removes: on a cube's
//! 31 × 31 face grids, 9,249 of the 10,800 faces had an angle under 10°, and 1,824 were
//! lattice points on one line, rounding alone keeping them off it. Downstream tools take
//! normals of such faces, and the final check tests each against every face its long box
//! meets.
//!
//! Every flip here retiles a flat, strictly convex quadrilateral, so it is legal without a
//! search ([`crate::kernel::flip_in_plane`]), and has its fourth corner strictly inside the
//! circle of the other three, so it raises the smallest of its six angles: the mesh's sorted
//! angles rise with each flip, and the flips end. It runs once, on the kept start's mesh,
//! so the choice of start, which weighs closeness to the points, is not changed by it.

use crate::geometry::Point;
use crate::kernel::flat_flip_is_lawson;
use crate::mesh::{HalfEdgeId, Mesh};

/// Flips edges inside planes until each flat region's edges are locally Delaunay; returns
/// the flips made.
pub(super) fn delaunay_in_planes(mesh: &mut Mesh, pos: &[Point]) -> u64 {
    let p = |v: u32| &pos[v as usize];
    let lawson = |mesh: &Mesh, h: HalfEdgeId| {
        let (c, d) = (mesh.opposite(h), mesh.opposite(mesh.twin(h)));
        mesh.can_flip(h) && flat_flip_is_lawson(p(mesh.origin(h)), p(mesh.target(h)), p(c), p(d))
    };
    // Each edge by its smaller half-edge, queued at most once at a time.
    let edge = |mesh: &Mesh, h: HalfEdgeId| h.min(mesh.twin(h));
    let mut queue: Vec<HalfEdgeId> = mesh.edges().collect();
    let mut queued = vec![false; mesh.n_halfedges()];
    for &h in &queue {
        queued[h as usize] = true;
    }
    let mut flips = 0;
    while let Some(h) = queue.pop() {
        queued[h as usize] = false;
        if !lawson(mesh, h) {
            continue;
        }
        let h = mesh
            .flip(h)
            .expect("a retiling flip's new diagonal is not an edge yet");
        flips += 1;
        let t = mesh.twin(h);
        for g in [mesh.next(h), mesh.prev(h), mesh.next(t), mesh.prev(t)] {
            let e = edge(mesh, g);
            if !std::mem::replace(&mut queued[e as usize], true) {
                queue.push(e);
            }
        }
    }
    flips
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::data::cube_grid;
    use crate::geometry::criteria::Criterion;
    use crate::kernel::{flip_in_plane, InPlane};
    use crate::recon::{reconstruct, ReconOptions, Silent, Starts};

    /// A cube's `cells + 1`-point face grids (dyadic for `cells` a power of two, so every
    /// plane and every grid line is exact), triangulated by `cube_grid` and then scrambled by
    /// `flips` random flips inside its faces' planes: slivers, as the carcase leaves them.
    pub(in crate::recon) fn scrambled_grid_cube(cells: u32, flips: usize) -> (Mesh, Vec<Point>) {
        let cube = cube_grid(1.0, cells);
        let pos = cube.vertices;
        let mut mesh = Mesh::from_faces(pos.len(), &cube.faces).unwrap();
        let mut state = 11u64;
        for _ in 0..flips {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let h = (state >> 33) as u32 % mesh.n_halfedges() as u32;
            let p = |v: u32| &pos[v as usize];
            let (c, d) = (mesh.opposite(h), mesh.opposite(mesh.twin(h)));
            if mesh.can_flip(h)
                && flip_in_plane(p(mesh.origin(h)), p(mesh.target(h)), p(c), p(d))
                    == InPlane::Retiles
            {
                mesh.flip(h).unwrap();
            }
        }
        (mesh, pos)
    }

    fn min_angle(pos: &[Point], f: [u32; 3]) -> f64 {
        let [a, b, c] = f.map(|v| pos[v as usize]);
        [(a, b, c), (b, c, a), (c, a, b)]
            .map(|(p, q, r)| (q - p).angle(&(r - p)))
            .into_iter()
            .fold(f64::INFINITY, f64::min)
            .to_degrees()
    }

    pub(in crate::recon) fn smallest_angle(mesh: &Mesh, pos: &[Point]) -> f64 {
        mesh.faces()
            .into_iter()
            .map(|f| min_angle(pos, f))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn slivers_in_planes_come_out_delaunay_with_every_energy_kept() {
        let (mut mesh, pos) = scrambled_grid_cube(8, 20_000);
        let before = smallest_angle(&mesh, &pos);
        assert!(before < 10.0, "the scramble left no sliver: {before}°");
        let energies = |mesh: &Mesh| Criterion::ALL.map(|c| c.get().energy(mesh, &pos));
        let was = energies(&mesh);
        let flips = delaunay_in_planes(&mut mesh, &pos);
        mesh.check().unwrap();
        assert!(flips > 0);
        // The grid's squares are cocircular, a tie, so each keeps one diagonal: every face
        // is half a square.
        let after = smallest_angle(&mesh, &pos);
        assert!((after - 45.0).abs() < 1e-9, "{after}°");
        assert_eq!(delaunay_in_planes(&mut mesh, &pos), 0);
        let now = energies(&mesh);
        for (k, c) in Criterion::ALL.into_iter().enumerate() {
            assert!(
                (now[k] - was[k]).abs() <= 1e-9 * was[k].max(1.0),
                "{c:?}: {was:?} {now:?}"
            );
        }
        // A cube's total absolute curvature, slivers or not.
        let tight = Criterion::ALL.iter().position(|&c| c == Criterion::Tight);
        let tight = was[tight.unwrap()];
        assert!((tight - 4.0 * std::f64::consts::PI).abs() < 1e-9, "{tight}");
    }

    #[test]
    fn a_reconstructed_grid_cube_is_delaunay_on_its_faces() {
        let grid = cube_grid(1.0, 8).vertices;
        let plain = ReconOptions {
            starts: Starts::Count(1),
            repair: false,
            ..ReconOptions::default()
        };
        let r = reconstruct(&grid, &plain, &Silent).unwrap();
        assert!(
            r.report.flat_flips > 0,
            "the carcase left no sliver to flip"
        );
        let pos = r.mesh.vertices;
        let mesh = Mesh::from_faces(pos.len(), &r.mesh.faces).unwrap();
        for f in mesh.faces() {
            let on_a_face = (0..3).any(|k| {
                let side = pos[f[0] as usize][k];
                side.abs() == 0.5 && f.iter().all(|&v| pos[v as usize][k] == side)
            });
            assert!(on_a_face, "{f:?}");
        }
        let angle = smallest_angle(&mesh, &pos);
        assert!((angle - 45.0).abs() < 1e-9, "{angle}°");
    }
}
