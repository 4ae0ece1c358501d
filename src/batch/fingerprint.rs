//! Up-to-date checks: the options fingerprint, and the sidecar file written beside every
//! output that records how and from what it was made.
//!
//! Contract: after an output `OUT/a.ply` is written, `OUT/a.ply.carcase.json` (the sidecar,
//! written atomically after the mesh) holds the fingerprint of the settings that made it, a
//! stamp of the input (total bytes, file count and newest modification time — for a slice
//! stack over the folder and all its slice files) and the facts of the mesh. An input is up
//! to date, and a re-run skips it, only when the output and its sidecar exist, the sidecar's
//! fingerprint equals the current one, its input stamp equals the input's current stamp,
//! and the output is not older than the input. Anything else (no output, no or unreadable
//! sidecar, other options, a changed input) converts again; `--force` ignores sidecars. The
//! fingerprint is a fixed hash (FNV-1a 64) of the canonical JSON of the settings that shape
//! the mesh: method, reconstruction options, output format and text/binary choice, and for
//! slice stacks the slice spacing; not the crate version (recorded, but an upgrade does not
//! redo a batch; use `--force`), nor the scheduling options (jobs, memory, shard).

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use super::discover::{Input, InputKind};
use super::record::Facts;

/// Suffix appended to an output's file name to name its sidecar.
pub const SIDECAR_SUFFIX: &str = ".carcase.json";

/// Size and age of an input, to notice when it changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Stamp {
    /// Total bytes (all slice files of a stack).
    pub bytes: u64,
    /// Files (1, or the slice files of a stack).
    pub files: usize,
    /// Newest modification time, nanoseconds since the Unix epoch.
    pub modified_ns: u64,
}

/// The sidecar beside an output: how and from what it was made.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sidecar {
    /// The carcase version that wrote it.
    pub carcase_version: String,
    /// The settings fingerprint.
    pub fingerprint: String,
    /// The settings themselves, for people.
    pub settings: serde_json::Value,
    /// The input, as given.
    pub input: String,
    /// The input's stamp when it was converted.
    pub input_stamp: Stamp,
    /// Facts of the mesh written.
    pub facts: Facts,
}

/// Whether an output can be reused.
#[derive(Clone, Debug, PartialEq)]
pub enum Freshness {
    /// Up to date; its stored facts.
    UpToDate(Box<Facts>),
    /// The output does not exist.
    NoOutput,
    /// No sidecar, or one that cannot be read.
    NoSidecar,
    /// Made with other settings.
    OtherSettings,
    /// The input changed since (or cannot be read now).
    InputChanged,
}

/// The fingerprint of `settings` (canonical JSON): `fnv1a64:` and 16 hex digits.
pub fn fingerprint(settings: &serde_json::Value) -> String {
    let text = serde_json::to_string(settings).expect("JSON values serialise");
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

/// The sidecar path of `output`.
pub fn sidecar_path(output: &Path) -> PathBuf {
    let mut name = output.as_os_str().to_owned();
    name.push(SIDECAR_SUFFIX);
    PathBuf::from(name)
}

/// The current stamp of `input`.
pub fn input_stamp(input: &Input) -> std::io::Result<Stamp> {
    match input.kind {
        InputKind::File => {
            let meta = std::fs::metadata(&input.path)?;
            Ok(Stamp {
                bytes: meta.len(),
                files: 1,
                modified_ns: nanos(meta.modified()?),
            })
        }
        InputKind::SliceStack => {
            let (files, _) = crate::io::slice_files(&input.path).map_err(std::io::Error::other)?;
            let mut stamp = Stamp {
                bytes: 0,
                files: files.len(),
                modified_ns: nanos(std::fs::metadata(&input.path)?.modified()?),
            };
            for f in files {
                let meta = std::fs::metadata(f)?;
                stamp.bytes += meta.len();
                stamp.modified_ns = stamp.modified_ns.max(nanos(meta.modified()?));
            }
            Ok(stamp)
        }
    }
}

fn nanos(t: SystemTime) -> u64 {
    t.duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos().min(u128::from(u64::MAX)) as u64)
}

/// Whether `output` of `input` is up to date for settings with `fingerprint`.
pub fn freshness(input: &Input, output: &Path, fingerprint: &str) -> Freshness {
    let Ok(out_meta) = std::fs::metadata(output) else {
        return Freshness::NoOutput;
    };
    let Some(sidecar) = read_sidecar(output) else {
        return Freshness::NoSidecar;
    };
    if sidecar.fingerprint != fingerprint {
        return Freshness::OtherSettings;
    }
    let Ok(now) = input_stamp(input) else {
        return Freshness::InputChanged;
    };
    let out_modified = out_meta.modified().map(nanos).unwrap_or(0);
    if now != sidecar.input_stamp || out_modified < now.modified_ns {
        return Freshness::InputChanged;
    }
    Freshness::UpToDate(Box::new(sidecar.facts))
}

/// The sidecar of `output`, if there is a readable one.
pub fn read_sidecar(output: &Path) -> Option<Sidecar> {
    let text = std::fs::read_to_string(sidecar_path(output)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Writes the sidecar of `output` atomically.
pub fn write_sidecar(output: &Path, sidecar: &Sidecar) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(sidecar).map_err(std::io::Error::other)?;
    crate::io::write_bytes_atomically(&sidecar_path(output), text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn setup() -> (tempfile::TempDir, Input, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.xyz");
        std::fs::write(&path, "0 0 0\n").unwrap();
        let input = Input {
            path,
            kind: InputKind::File,
            rel: "a.xyz".into(),
        };
        let output = dir.path().join("out/a.ply");
        (dir, input, output)
    }

    fn make(input: &Input, output: &Path, fp: &str) {
        std::fs::create_dir_all(output.parent().unwrap()).unwrap();
        std::fs::write(output, "mesh").unwrap();
        let sidecar = Sidecar {
            carcase_version: "test".into(),
            fingerprint: fp.into(),
            settings: json!({}),
            input: input.path.display().to_string(),
            input_stamp: input_stamp(input).unwrap(),
            facts: Facts {
                points: 1,
                ..Default::default()
            },
        };
        write_sidecar(output, &sidecar).unwrap();
        assert_eq!(read_sidecar(output), Some(sidecar));
    }

    #[test]
    fn fingerprint_is_fixed_and_changes_with_settings() {
        let a = fingerprint(&json!({"method": "carcase", "format": "ply"}));
        assert_eq!(
            a,
            fingerprint(&json!({"format": "ply", "method": "carcase"}))
        );
        assert_ne!(
            a,
            fingerprint(&json!({"method": "carcase", "format": "obj"}))
        );
        assert!(a.starts_with("fnv1a64:") && a.len() == 8 + 16, "{a}");
        // FNV-1a 64 of "null", computed independently.
        assert_eq!(fingerprint(&json!(null)), "fnv1a64:5b9bc4ba528108e4");
    }

    #[test]
    fn sidecar_sits_beside_the_output() {
        assert_eq!(
            sidecar_path(Path::new("out/sub/a.ply")),
            Path::new("out/sub/a.ply.carcase.json")
        );
    }

    #[test]
    fn fresh_only_with_output_sidecar_same_settings_and_same_input() {
        let (_dir, input, output) = setup();
        assert_eq!(freshness(&input, &output, "f1"), Freshness::NoOutput);
        std::fs::create_dir_all(output.parent().unwrap()).unwrap();
        std::fs::write(&output, "mesh").unwrap();
        assert_eq!(freshness(&input, &output, "f1"), Freshness::NoSidecar);
        make(&input, &output, "f1");
        assert!(matches!(
            freshness(&input, &output, "f1"),
            Freshness::UpToDate(f) if f.points == 1
        ));
        assert_eq!(freshness(&input, &output, "f2"), Freshness::OtherSettings);
        std::fs::write(&input.path, "0 0 0\n1 1 1\n").unwrap();
        assert_eq!(freshness(&input, &output, "f1"), Freshness::InputChanged);
        std::fs::write(sidecar_path(&output), "{ not json").unwrap();
        assert_eq!(freshness(&input, &output, "f1"), Freshness::NoSidecar);
    }

    #[test]
    fn output_older_than_input_is_stale() {
        let (_dir, input, output) = setup();
        make(&input, &output, "f");
        let old = SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000);
        std::fs::File::options()
            .write(true)
            .open(&output)
            .unwrap()
            .set_modified(old)
            .unwrap();
        assert_eq!(freshness(&input, &output, "f"), Freshness::InputChanged);
    }

    #[test]
    fn stack_stamp_covers_every_slice() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s1.xyz"), "0 0\n").unwrap();
        let input = Input {
            path: dir.path().to_owned(),
            kind: InputKind::SliceStack,
            rel: "stack".into(),
        };
        let before = input_stamp(&input).unwrap();
        std::fs::write(dir.path().join("s2.xyz"), "0 0\n").unwrap();
        let after = input_stamp(&input).unwrap();
        assert_eq!((before.files, after.files), (1, 2));
        assert_ne!(before, after);
    }
}
