//! Helpers the integration tests share: running the real binary and writing point files.
#![allow(dead_code)] // each test file uses its own subset

use std::path::Path;
use std::process::Command;

/// The `carcase` binary under test.
pub fn carcase() -> Command {
    Command::new(env!("CARGO_BIN_EXE_carcase"))
}

/// Runs carcase, asserts success, returns stdout.
pub fn run_ok(args: &[&str]) -> String {
    let out = carcase().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "carcase {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Runs carcase, asserts failure, returns stderr.
pub fn run_err(args: &[&str]) -> String {
    let out = carcase().args(args).output().unwrap();
    assert!(!out.status.success(), "carcase {args:?} should fail");
    String::from_utf8(out.stderr).unwrap()
}

/// Writes points as an XYZ file.
pub fn write_xyz(path: &Path, pts: &[[f64; 3]]) {
    let text: String = pts
        .iter()
        .map(|p| format!("{} {} {}\n", p[0], p[1], p[2]))
        .collect();
    std::fs::write(path, text).unwrap();
}

/// Reconstructs `points` into `out` with the defaults and returns `carcase eval --json` of
/// the result against `truth`.
pub fn reconstruct_and_eval(points: &Path, truth: &Path, out: &Path) -> serde_json::Value {
    run_ok(&[
        "reconstruct",
        points.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    serde_json::from_str(&run_ok(&[
        "eval",
        out.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
        "--points",
        points.to_str().unwrap(),
        "--json",
    ]))
    .unwrap()
}
