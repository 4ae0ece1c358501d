//! Integration tests: the real binary on generated data and, when fetched, CGAL's example
//! meshes (scripts/fetch-cgal-data.sh).

mod common;
use common::{reconstruct_and_eval, run_err, run_ok, write_xyz};

use std::path::{Path, PathBuf};

fn cgal_mesh(name: &str) -> Option<PathBuf> {
    let root = std::env::var("CARCASE_CGAL_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|_| Path::new(env!("CARGO_MANIFEST_DIR")).join(".cache/cgal/data"));
    let p = root.join("meshes").join(name);
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "skipping: {} not found; run scripts/fetch-cgal-data.sh to fetch CGAL's example data",
            p.display()
        );
        None
    }
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn fibonacci(n: usize, scale: [f64; 3]) -> Vec<[f64; 3]> {
    let g = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let t = g * i as f64;
            [scale[0] * r * t.cos(), scale[1] * r * t.sin(), scale[2] * z]
        })
        .collect()
}

/// Reconstructs `input` and checks the promise: closed, manifold, genus 0, no self-
/// intersections, every distinct point a vertex.
fn assert_reconstructs(input: &Path, distinct: usize, extra: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.ply");
    let report = dir.path().join("report.json");
    let mut args = vec![
        "reconstruct",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--quiet",
        "--report",
        report.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run_ok(&args);
    let r = json(&report);
    let m = &r["mesh"];
    assert_eq!(m["closed"], true, "{r}");
    assert_eq!(m["manifold"], true, "{r}");
    assert_eq!(m["genus"], 0, "{r}");
    assert_eq!(m["components"], 1, "{r}");
    assert_eq!(m["self_intersections"], 0, "{r}");
    assert_eq!(m["vertices"], distinct, "{r}");
    assert_eq!(m["isolated_vertices"], 0, "{r}");
    // The written file says the same, read back independently.
    let info = run_ok(&["info", out.to_str().unwrap(), "--json"]);
    let info: serde_json::Value = serde_json::from_str(&info).unwrap();
    assert_eq!(info["mesh"]["genus"], 0);
    assert_eq!(info["mesh"]["self_intersections"], 0);
    r
}

#[test]
fn reconstructs_the_shipped_dumbbell_slices() {
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dumbbell-slices.xyz");
    let r = assert_reconstructs(&input, 2172, &[]);
    // Four starts by default on 2,172 points; the kept one is the one reported.
    let starts = r["starts"].as_array().unwrap();
    assert_eq!(starts.len(), 4, "{r}");
    let plans: Vec<(&str, u64, &str)> = starts
        .iter()
        .map(|s| {
            let (order, ranking) = (s["order"].as_str(), s["ranking"].as_str());
            (
                order.unwrap(),
                s["insertion_depth"].as_u64().unwrap(),
                ranking.unwrap(),
            )
        })
        .collect();
    assert_eq!(
        plans,
        [
            ("thesis", 4, "spread"),
            ("thesis", 4, "distance"),
            ("coarse", 2, "spread"),
            ("sculpt", 2, "spread")
        ]
    );
    let kept = &starts[r["kept_start"].as_u64().unwrap() as usize];
    assert_eq!(kept["energy"], r["energy_after"]);
    assert!(starts
        .iter()
        .all(|s| s["energy"].as_f64().unwrap().is_finite()));
    let single = assert_reconstructs(&input, 2172, &["--starts", "1", "--no-repair"]);
    assert_eq!(single["starts"].as_array().unwrap().len(), 1);
    assert_eq!(single["starts"][0]["order"], "thesis");
    assert_eq!(single["starts"][0]["insertion_depth"], 4);
    assert_eq!(single["starts"][0]["ranking"], "spread");
    // The sculpted carcase alone: carved out of the Delaunay tetrahedralisation, it holds
    // most points before the completion sees any.
    let sculpted = assert_reconstructs(&input, 2172, &["--order", "sculpt", "--starts", "1"]);
    assert_eq!(sculpted["starts"][0]["order"], "sculpt");
    let carcase = &sculpted["stages"][1];
    assert_eq!(carcase["name"], "carcase", "{sculpted}");
    assert!(
        carcase["placed"].as_u64().unwrap() > 2172 * 9 / 10,
        "{sculpted}"
    );
}

#[test]
fn a_large_input_runs_one_draw_where_the_seed_orders_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("sphere20k.xyz");
    write_xyz(&input, &fibonacci(20_000, [1.0, 1.5, 2.0]));
    let r = assert_reconstructs(&input, 20_000, &[]);
    assert_eq!(r["options"]["starts"], "auto", "{r}");
    let starts = r["starts"].as_array().unwrap();
    assert_eq!(starts.len(), 1, "{r}");
    assert_eq!(starts[0]["order"], "sculpt");
    assert_eq!(starts[0]["energy"], r["energy_after"]);
    // Every point of a convex shape is on the carved carcase, so no seed orders anything.
    assert_eq!(r["completion_points"], 0, "{r}");
}

#[test]
fn a_large_input_runs_draws_of_its_order_where_the_seed_orders_the_points() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("sphere20k.xyz");
    write_xyz(&input, &fibonacci(20_000, [1.0, 1.5, 2.0]));
    let r = assert_reconstructs(&input, 20_000, &["--order", "coarse", "--seed", "5"]);
    let starts = r["starts"].as_array().unwrap();
    // Two draws, and a third unless the first two fit the points alike.
    assert!((2..=3).contains(&starts.len()), "{r}");
    for (i, s) in starts.iter().enumerate() {
        assert_eq!(s["order"], "coarse");
        assert_eq!(s["seed"], 5 + i as u64);
    }
    let kept = &starts[r["kept_start"].as_u64().unwrap() as usize];
    assert_eq!(kept["energy"], r["energy_after"]);
}

#[test]
fn reconstructs_spheres_and_ellipsoids_with_every_criterion() {
    let dir = tempfile::tempdir().unwrap();
    let sphere = dir.path().join("sphere.xyz");
    write_xyz(&sphere, &fibonacci(1000, [1.0, 1.0, 1.0]));
    let ellipsoid = dir.path().join("ellipsoid.xyz");
    write_xyz(&ellipsoid, &fibonacci(800, [1.0, 2.0, 4.0]));
    for c in ["mean", "tight", "area", "abn"] {
        assert_reconstructs(&sphere, 1000, &["--criterion", c]);
    }
    for opt in ["efa", "mefa", "none"] {
        assert_reconstructs(&ellipsoid, 800, &["--optimizer", opt, "--batch", "all"]);
    }
    assert_reconstructs(&ellipsoid, 800, &["--order", "random", "--seed", "3"]);
    assert_reconstructs(
        &ellipsoid,
        800,
        &["--order", "coarse", "--ranking", "distance"],
    );
    assert_reconstructs(&sphere, 1000, &["--order", "input", "--batch", "1"]);
    assert_reconstructs(
        &ellipsoid,
        800,
        &["--order", "sculpt", "--criterion", "tight", "--starts", "2"],
    );
}

#[test]
fn duplicates_are_merged_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    let mut pts = fibonacci(300, [1.0, 1.0, 1.0]);
    pts.extend_from_within(..50);
    let input = dir.path().join("dups.xyz");
    write_xyz(&input, &pts);
    let r = assert_reconstructs(&input, 300, &[]);
    assert_eq!(r["points_merged"], 50);
}

#[test]
fn bad_input_is_a_clear_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.ply");
    let cases: Vec<(&str, String, &str)> = vec![
        ("nan.xyz", "0 0 0\n1 0 0\n0 nan 1\n0 1 0\n".into(), "line 3"),
        ("word.xyz", "0 0 0\n1 0 0\n0 x 1\n".into(), "non-numeric"),
        ("empty.xyz", String::new(), "no points"),
        (
            "flat.xyz",
            (0..20)
                .map(|i| format!("{} {} 0\n", i, i * i % 7))
                .collect(),
            "coplanar",
        ),
        (
            "three.xyz",
            "0 0 0\n1 0 0\n0 1 0\n".into(),
            "at least 4 distinct points",
        ),
    ];
    for (name, text, expect) in cases {
        let input = dir.path().join(name);
        std::fs::write(&input, text).unwrap();
        let err = run_err(&[
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(err.contains(expect), "{name}: {err}");
        assert!(
            err.contains(name),
            "{name}: the error should name the file: {err}"
        );
        assert!(!out.exists(), "{name}: no output on failure");
    }
    let missing = dir.path().join("missing.xyz");
    let err = run_err(&[
        "reconstruct",
        missing.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(err.contains("missing.xyz"), "{err}");
    assert_eq!(err.matches("No such file").count(), 1, "said once: {err}");
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dumbbell-slices.xyz");
    let err = run_err(&[
        "reconstruct",
        shipped.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--starts",
        "5",
    ]);
    assert!(err.contains("--starts"), "{err}");
    assert_eq!(
        std::fs::read_dir(dir.path())
            .unwrap()
            .filter(|e| e
                .as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "ply"))
            .count(),
        0
    );
}

#[test]
fn convert_round_trips_and_optimize_keeps_topology() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("s.xyz");
    write_xyz(&input, &fibonacci(400, [1.0, 1.5, 0.7]));
    let ply = dir.path().join("s.ply");
    run_ok(&[
        "reconstruct",
        input.to_str().unwrap(),
        "-o",
        ply.to_str().unwrap(),
        "--optimizer",
        "none",
        "--quiet",
    ]);
    let off = dir.path().join("s.off");
    run_ok(&["convert", ply.to_str().unwrap(), off.to_str().unwrap()]);
    let opt = dir.path().join("opt.obj");
    let report = dir.path().join("opt.json");
    let optimize = |extra: &[&str]| {
        let mut args = vec![
            "optimize",
            off.to_str().unwrap(),
            "-o",
            opt.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        run_ok(&args)
    };
    assert!(optimize(&[]).contains("energy (mean)"));
    // Quiet, for scripts: the mesh and the report, nothing on stdout.
    std::fs::remove_file(&opt).unwrap();
    assert_eq!(optimize(&["--quiet"]), "");
    assert!(opt.exists());
    let r = json(&report);
    assert_eq!(r["mesh"]["genus"], 0);
    assert_eq!(r["mesh"]["self_intersections"], 0);
    assert!(
        r["optimize"]["energy_after"].as_f64().unwrap()
            <= r["optimize"]["energy_before"].as_f64().unwrap()
    );
}

#[test]
fn info_on_cgal_meshes_matches_openmesh_and_known_topology() {
    for (name, genus, intersecting) in [
        ("bunny00.off", Some(0), false),
        ("elephant.off", Some(3), false),
        ("cow.off", None, true),
    ] {
        let Some(path) = cgal_mesh(name) else { return };
        let info: serde_json::Value =
            serde_json::from_str(&run_ok(&["info", path.to_str().unwrap(), "--json"])).unwrap();
        let m = &info["mesh"];
        if let Some(g) = genus {
            assert_eq!(m["genus"], g, "{name}");
            assert_eq!(m["closed"], true, "{name}");
            assert_eq!(m["components"], 1, "{name}");
        }
        assert_eq!(
            m["self_intersections"].as_u64().unwrap() > 0,
            intersecting,
            "{name}"
        );
        let om = carcase::kernel::openmesh_read(&path).unwrap();
        assert_eq!(
            m["vertices"].as_u64().unwrap() + m["isolated_vertices"].as_u64().unwrap(),
            om.vertices as u64,
            "{name}"
        );
        assert_eq!(
            m["faces"].as_u64().unwrap(),
            om.mesh.faces.len() as u64,
            "{name}"
        );
        assert_eq!(m["edges"].as_u64().unwrap(), om.edges as u64, "{name}");
        assert_eq!(
            m["border_edges"].as_u64().unwrap(),
            om.boundary_edges as u64,
            "{name}"
        );
    }
}

#[test]
fn our_io_reads_what_openmesh_reads() {
    // sphere966.off starts with comment lines, which OpenMesh 9 refuses to read (ours reads it).
    for name in ["bunny00.off", "ellipsoid.off", "elephant.off", "blobby.off"] {
        let Some(path) = cgal_mesh(name) else { return };
        let (ours, _) = carcase::io::read_mesh(&path, None).unwrap();
        let om = carcase::kernel::openmesh_read(&path).unwrap();
        assert_eq!(ours.vertices.len(), om.mesh.vertices.len(), "{name}");
        for (a, b) in ours.vertices.iter().zip(&om.mesh.vertices) {
            assert!(
                (a - b).norm() <= 1e-6 * (1.0 + a.coords.norm()),
                "{name}: {a} vs {b}"
            );
        }
        assert_eq!(ours.faces, om.mesh.faces, "{name}");
        // And OpenMesh reads back what we write.
        let dir = tempfile::tempdir().unwrap();
        for ext in ["off", "ply", "obj"] {
            let out = dir.path().join(format!("m.{ext}"));
            carcase::io::write_mesh(&out, &ours, None, ext == "ply").unwrap();
            let back = carcase::kernel::openmesh_read(&out).unwrap();
            assert_eq!(back.mesh.faces, ours.faces, "{name} via {ext}");
        }
    }
}

#[test]
fn reconstructs_cgal_genus0_vertex_sets() {
    for name in ["sphere966.off", "ellipsoid.off", "blobby.off"] {
        let Some(path) = cgal_mesh(name) else { return };
        let (mesh, _) = carcase::io::read_mesh(&path, None).unwrap();
        let distinct = {
            let mut v: Vec<[u64; 3]> = mesh
                .vertices
                .iter()
                .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                .collect();
            v.sort();
            v.dedup();
            v.len()
        };
        assert_reconstructs(&path, distinct, &[]);
        // Regression: MEFA's undo used to swap face ids behind the oracle's back (blobby).
        assert_reconstructs(&path, distinct, &["--batch", "all"]);
    }
}

#[test]
fn sample_then_reconstruct_then_eval_against_the_source() {
    let dir = tempfile::tempdir().unwrap();
    let truth = dir.path().join("blob.ply");
    carcase::io::write_mesh(&truth, &carcase::data::blob(3), None, false).unwrap();
    let pts = dir.path().join("slices.xyz");
    let out = run_ok(&[
        "sample",
        truth.to_str().unwrap(),
        "-o",
        pts.to_str().unwrap(),
        "--slices",
        "20",
        "--axis",
        "x",
        "--spacing",
        "0.02",
    ]);
    assert!(out.contains("points"), "{out}");
    let n = std::fs::read_to_string(&pts).unwrap().lines().count();
    assert!(n > 300, "{n} points");
    let e = reconstruct_and_eval(&pts, &truth, &dir.path().join("mesh.ply"));
    assert_eq!(e["genus"], 0);
    assert_eq!(e["self_intersections"], 0);
    assert_eq!(e["points_as_vertices"], 1.0);
    // Honest bound: 20 slices of a unit-size blob are 0.1 apart; the mesh stays within a
    // fraction of that spacing of the true surface (measured here: see the README table).
    assert!(e["hausdorff"].as_f64().unwrap() < 0.05, "{e}");
    // A mesh against itself is at distance 0.
    let self_e: serde_json::Value = serde_json::from_str(&run_ok(&[
        "eval",
        truth.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
        "--json",
    ]))
    .unwrap();
    assert!(self_e["hausdorff"].as_f64().unwrap() < 1e-12, "{self_e}");
    let err = run_err(&[
        "sample",
        truth.to_str().unwrap(),
        "-o",
        pts.to_str().unwrap(),
    ]);
    assert!(err.contains("--vertices"), "{err}");
}

/// 50,000 random points on CGAL's cow (the dense suite's row): AFSR's mesh is 10.69 ‰ from the
/// truth and open. Ours was 10.04 ‰ until a refused repair pass over several far faces was
/// followed by the farthest face's region alone (`src/recon/repair.rs`): 7.29 ‰. Bound:
/// under 9 ‰, and one sound piece through every point.
#[test]
fn dense_cow_points_come_within_afsrs_distance() {
    let Some(truth) = cgal_mesh("cow.off") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let pts = dir.path().join("cow.xyz");
    let (t, p) = (truth.to_str().unwrap(), pts.to_str().unwrap());
    run_ok(&["sample", t, "-o", p, "--random", "50000", "--seed", "2"]);
    let e = reconstruct_and_eval(&pts, &truth, &dir.path().join("cow.ply"));
    assert_eq!(e["closed"], true, "{e}");
    assert_eq!(e["genus"], 0, "{e}");
    assert_eq!(e["components"], 1, "{e}");
    assert_eq!(e["self_intersections"], 0, "{e}");
    assert_eq!(e["points_as_vertices"], 1.0, "{e}");
    let h = e["hausdorff"].as_f64().unwrap();
    assert!(h < 0.009, "Hausdorff {:.2} ‰", 1000.0 * h);
}
