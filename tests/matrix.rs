//! The reconstruction test matrix of the issue, on generated shapes with known surfaces: each
//! input goes through the real binary, and the mesh is judged by `carcase eval` against the
//! true surface. Every case must be closed, manifold, genus 0, free of self-intersections and
//! have every distinct point as a vertex; its Hausdorff distance (‰ of the diagonal) must stay
//! under a bound of about twice what the defaults measured here on 2026-12-13, which the
//! deterministic run reproduces on any x86-64 machine. For scale: the sampling spacing is
//! 16 ‰ for the 3k dumb-bell, 26–32 ‰ for the 1k–1.5k spheres, one slice gap for the
//! stacks (41 ‰ for the 20-slice ellipsoid, which is where its caps end). The worst case
//! measured is the dumb-bell's neck at about three spacings (50 ‰).

mod common;

use std::path::Path;

use carcase::data::{self, Axis};
use carcase::geometry::{IndexedMesh, Point};
use common::{reconstruct_and_eval, run_ok, write_xyz};

fn to_xyz(dir: &Path, name: &str, pts: &[Point]) -> std::path::PathBuf {
    let path = dir.join(format!("{name}.xyz"));
    let raw: Vec<[f64; 3]> = pts.iter().map(|p| [p.x, p.y, p.z]).collect();
    write_xyz(&path, &raw);
    path
}

fn distinct(pts: &[Point]) -> usize {
    let mut v: Vec<[u64; 3]> = pts
        .iter()
        .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
        .collect();
    v.sort_unstable();
    v.dedup();
    v.len()
}

/// Reconstructs `pts`, checks the promise, and bounds the Hausdorff distance in ‰.
fn check(dir: &Path, name: &str, truth: &IndexedMesh, pts: &[Point], bound: f64) {
    let input = to_xyz(dir, name, pts);
    let truth_path = dir.join(format!("{name}-truth.ply"));
    carcase::io::write_mesh(&truth_path, truth, None, false).unwrap();
    let e = reconstruct_and_eval(&input, &truth_path, &dir.join(format!("{name}.ply")));
    assert_eq!(e["closed"], true, "{name}: {e}");
    assert_eq!(e["manifold"], true, "{name}: {e}");
    assert_eq!(e["genus"], 0, "{name}: {e}");
    assert_eq!(e["self_intersections"], 0, "{name}: {e}");
    assert_eq!(e["points_as_vertices"], 1.0, "{name}: {e}");
    assert_eq!(e["vertices"], distinct(pts), "{name}: {e}");
    let h = 1000.0 * e["hausdorff"].as_f64().unwrap();
    eprintln!("{name}: Hausdorff {h:.2} ‰ (bound {bound})");
    assert!(h <= bound, "{name}: Hausdorff {h:.2} ‰ > {bound} ‰");
}

#[test]
fn spheres_uniform_and_clustered() {
    let dir = tempfile::tempdir().unwrap();
    let sphere = data::geodesic_sphere(1.0, 40);
    check(
        dir.path(),
        "sphere-1k",
        &sphere,
        &data::random_on_surface(&sphere, 1000, 1),
        15.0,
    );
    check(
        dir.path(),
        "sphere-10k",
        &sphere,
        &data::random_on_surface(&sphere, 10000, 2),
        1.5,
    );
    check(
        dir.path(),
        "sphere-clustered",
        &sphere,
        &data::clustered_on_sphere(1500, 3),
        27.0,
    );
}

#[test]
fn ellipsoid_cube_and_dumbbell() {
    let dir = tempfile::tempdir().unwrap();
    let ellipsoid = data::ellipsoid(1.0, 2.0, 4.0);
    check(
        dir.path(),
        "ellipsoid",
        &ellipsoid,
        &data::random_on_surface(&ellipsoid, 2000, 4),
        10.0,
    );
    // Points on the faces and edges of a cube: coplanar and collinear runs everywhere.
    let cube = data::cube_grid(2.0, 12);
    check(dir.path(), "cube-grid", &cube, &data::vertices(&cube), 0.5);
    let dumbbell = data::dumbbell();
    check(
        dir.path(),
        "dumbbell",
        &dumbbell,
        &data::random_on_surface(&dumbbell, 3000, 5),
        100.0,
    );
}

#[test]
fn slice_stacks() {
    let dir = tempfile::tempdir().unwrap();
    let sphere = data::geodesic_sphere(1.0, 40);
    let ellipsoid = data::ellipsoid(1.0, 2.0, 4.0);
    let dumbbell = data::dumbbell();
    let cases = [
        ("sphere-slices-z", &sphere, 30, Axis::Z, 40.0),
        ("ellipsoid-slices-x", &ellipsoid, 40, Axis::X, 11.0),
        ("ellipsoid-slices-z", &ellipsoid, 20, Axis::Z, 85.0),
        ("dumbbell-slices-z", &dumbbell, 30, Axis::Z, 60.0),
    ];
    for (name, mesh, k, axis, bound) in cases {
        check(
            dir.path(),
            name,
            mesh,
            &data::slices(mesh, k, axis, 0.01),
            bound,
        );
    }
}

#[test]
fn mefa_never_ends_above_efa_nor_efa_above_the_start() {
    let dir = tempfile::tempdir().unwrap();
    let blob = data::blob(7);
    let input = to_xyz(dir.path(), "blob", &data::random_on_surface(&blob, 1500, 7));
    let raw = dir.path().join("raw.ply");
    run_ok(&[
        "reconstruct",
        input.to_str().unwrap(),
        "-o",
        raw.to_str().unwrap(),
        "--optimizer",
        "none",
        "--no-repair",
        "--quiet",
    ]);
    let energy = |optimizer: &str| -> (f64, f64) {
        let out = dir.path().join(format!("{optimizer}.ply"));
        let text = run_ok(&[
            "optimize",
            raw.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--optimizer",
            optimizer,
        ]);
        // "energy (mean)  BEFORE before, AFTER after (…)"
        let line = text.lines().find(|l| l.starts_with("energy")).unwrap();
        let words: Vec<&str> = line.split_whitespace().collect();
        let at = |w: &str| -> f64 {
            let i = words
                .iter()
                .position(|x| x.trim_end_matches(',') == w)
                .unwrap();
            words[i - 1].parse().unwrap()
        };
        (at("before"), at("after"))
    };
    let (start, efa) = energy("efa");
    let (start2, mefa) = energy("mefa");
    assert_eq!(start, start2);
    assert!(efa < start, "EFA {efa} vs start {start}");
    assert!(mefa <= efa, "MEFA {mefa} vs EFA {efa}");
}
