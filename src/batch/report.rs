//! The batch report: `batch-report.csv` and `batch-report.json` in the output folder.
//!
//! Contract: both files are written atomically (a temporary file in the same folder, synced,
//! then renamed over the old report), so a reader never sees half a report. A sharded run
//! writes `batch-report.shard-I-of-M.csv/.json` instead, so the shards of a job array never
//! overwrite each other's reports; a later unsharded run over the same inputs (which skips
//! everything already converted, each skipped record carrying the facts stored in its
//! sidecar) writes the merged `batch-report.*`. The CSV has one header line and one line per
//! input in list order, with the columns of [`CSV_COLUMNS`]; empty cells stand for unknown
//! values; fields are quoted as RFC 4180 says. The JSON holds the same records plus the
//! settings, fingerprint, shard, limits, totals and wall time.

use crate::io::write_bytes_atomically;
use std::path::{Path, PathBuf};

use super::record::{FileRecord, Status};
use super::shard::Shard;

/// The columns of `batch-report.csv`.
pub const CSV_COLUMNS: [&str; 21] = [
    "input",
    "kind",
    "output",
    "status",
    "points",
    "vertices",
    "isolated_vertices",
    "faces",
    "genus",
    "closed",
    "manifold",
    "components",
    "self_intersections",
    "seconds",
    "peak_memory_bytes",
    "memory_estimate_bytes",
    "slices",
    "slice_points_min",
    "slice_points_max",
    "slice_points_mean",
    "error",
];

/// How many inputs ended in each status.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Counts {
    /// Converted.
    pub ok: usize,
    /// Up to date.
    pub skipped: usize,
    /// Failed.
    pub failed: usize,
}

impl Counts {
    /// The counts of `records`.
    pub fn of(records: &[FileRecord]) -> Self {
        let mut c = Counts::default();
        for r in records {
            match r.status {
                Status::Ok => c.ok += 1,
                Status::Skipped => c.skipped += 1,
                Status::Failed => c.failed += 1,
            }
        }
        c
    }
}

/// Everything a batch reports.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BatchReport {
    /// The carcase version.
    pub carcase_version: String,
    /// The output folder.
    pub out_dir: String,
    /// The method name.
    pub method: String,
    /// The settings (as fingerprinted for files).
    pub settings: serde_json::Value,
    /// The settings fingerprint for files.
    pub fingerprint: String,
    /// Which shard this run handled.
    pub shard: Shard,
    /// Pool threads.
    pub jobs: usize,
    /// Memory budget in bytes.
    pub memory_budget_bytes: u64,
    /// Whether up-to-date outputs were redone.
    pub force: bool,
    /// Wall time of the whole batch in seconds.
    pub seconds: f64,
    /// Peak resident memory of the whole process in bytes, when known.
    pub peak_memory_bytes: Option<u64>,
    /// Totals.
    pub counts: Counts,
    /// One record per input, in list order.
    pub files: Vec<FileRecord>,
}

/// The report paths (CSV, JSON) in `out_dir` for `shard`.
pub fn report_paths(out_dir: &Path, shard: Shard) -> (PathBuf, PathBuf) {
    let stem = if shard.is_all() {
        "batch-report".to_owned()
    } else {
        format!("batch-report.shard-{}-of-{}", shard.index, shard.count)
    };
    (
        out_dir.join(format!("{stem}.csv")),
        out_dir.join(format!("{stem}.json")),
    )
}

impl BatchReport {
    /// Writes the CSV and JSON reports into the output folder; returns their paths.
    pub fn write(&self, out_dir: &Path) -> std::io::Result<(PathBuf, PathBuf)> {
        std::fs::create_dir_all(out_dir)?;
        let (csv, json) = report_paths(out_dir, self.shard);
        write_bytes_atomically(&csv, csv_text(&self.files).as_bytes())?;
        let text = serde_json::to_string_pretty(self).map_err(std::io::Error::other)?;
        write_bytes_atomically(&json, text.as_bytes())?;
        Ok((csv, json))
    }
}

/// The CSV text of `records`.
pub fn csv_text(records: &[FileRecord]) -> String {
    let mut out = CSV_COLUMNS.join(",");
    out.push('\n');
    for r in records {
        let f = r.facts.as_ref();
        let s = f.and_then(|f| f.slices.as_ref());
        let num = |v: Option<String>| v.unwrap_or_default();
        let cells = [
            r.input.clone(),
            kind_name(r),
            r.output.clone(),
            r.status.name().to_owned(),
            num(f.map(|f| f.points.to_string())),
            num(f.map(|f| f.vertices.to_string())),
            num(f.map(|f| f.isolated_vertices.to_string())),
            num(f.map(|f| f.faces.to_string())),
            num(f.and_then(|f| f.genus).map(|g| g.to_string())),
            num(f.map(|f| f.closed.to_string())),
            num(f.map(|f| f.manifold.to_string())),
            num(f.map(|f| f.components.to_string())),
            num(f.map(|f| f.self_intersections.to_string())),
            num(f.map(|f| format!("{:.3}", f.seconds))),
            num(r.peak_memory_bytes.map(|b| b.to_string())),
            r.memory_estimate_bytes.to_string(),
            num(s.map(|s| s.slices.to_string())),
            num(s.map(|s| s.min.to_string())),
            num(s.map(|s| s.max.to_string())),
            num(s.map(|s| format!("{:.1}", s.mean))),
            r.error.clone().unwrap_or_default(),
        ];
        let line: Vec<String> = cells.iter().map(|c| csv_field(c)).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    out
}

fn kind_name(r: &FileRecord) -> String {
    match r.kind {
        super::discover::InputKind::File => "file".into(),
        super::discover::InputKind::SliceStack => "slice-stack".into(),
    }
}

/// A CSV field, quoted when it holds a comma, quote or line break.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::discover::InputKind;
    use crate::batch::record::Facts;
    use crate::io::SliceStats;

    fn records() -> Vec<FileRecord> {
        let mut ok = FileRecord::new(
            "in/a.xyz".into(),
            InputKind::File,
            "out/a.ply".into(),
            Status::Ok,
        );
        ok.facts = Some(Facts {
            points: 10,
            vertices: 10,
            faces: 16,
            genus: Some(0),
            closed: true,
            manifold: true,
            components: 1,
            seconds: 0.25,
            ..Default::default()
        });
        let mut stack = FileRecord::new(
            "in/stack".into(),
            InputKind::SliceStack,
            "out/stack.ply".into(),
            Status::Skipped,
        );
        stack.facts = Some(Facts {
            slices: Some(SliceStats {
                slices: 3,
                min: 2,
                max: 5,
                mean: 3.5,
            }),
            ..Default::default()
        });
        let mut bad = FileRecord::new(
            "in/b,c.ply".into(),
            InputKind::File,
            "out/b,c.ply".into(),
            Status::Failed,
        );
        bad.error = Some("in/b,c.ply: vertex 3: file ends early: \"x\"".into());
        vec![ok, stack, bad]
    }

    #[test]
    fn csv_has_a_header_one_line_per_record_and_quotes() {
        let text = csv_text(&records());
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4);
        assert_eq!(lines[0].split(',').count(), CSV_COLUMNS.len());
        assert!(
            lines[1].starts_with("in/a.xyz,file,out/a.ply,ok,10,10,0,16,0,true,true,1,0,0.250,,"),
            "{}",
            lines[1]
        );
        assert!(
            lines[2].contains(",slice-stack,") && lines[2].contains(",3,2,5,3.5,"),
            "{}",
            lines[2]
        );
        assert!(
            lines[3].starts_with("\"in/b,c.ply\",file,\"out/b,c.ply\",failed,"),
            "{}",
            lines[3]
        );
        assert!(
            lines[3].ends_with("\"in/b,c.ply: vertex 3: file ends early: \"\"x\"\"\""),
            "{}",
            lines[3]
        );
    }

    #[test]
    fn reports_are_written_atomically_under_shard_names() {
        let dir = tempfile::tempdir().unwrap();
        let files = records();
        let mut report = BatchReport {
            carcase_version: "test".into(),
            out_dir: dir.path().display().to_string(),
            method: "carcase".into(),
            settings: serde_json::json!({}),
            fingerprint: "fnv1a64:0".into(),
            shard: Shard::ALL,
            jobs: 1,
            memory_budget_bytes: 1,
            force: false,
            seconds: 1.0,
            peak_memory_bytes: None,
            counts: Counts::of(&files),
            files,
        };
        assert_eq!(
            report.counts,
            Counts {
                ok: 1,
                skipped: 1,
                failed: 1
            }
        );
        let (csv, json) = report.write(dir.path()).unwrap();
        assert_eq!(csv, dir.path().join("batch-report.csv"));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
        assert_eq!(v["files"][0]["vertices"], 10);
        assert_eq!(v["files"][2]["status"], "failed");
        report.shard = Shard::new(1, 3).unwrap();
        let (csv, _) = report.write(dir.path()).unwrap();
        assert_eq!(csv, dir.path().join("batch-report.shard-1-of-3.csv"));
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
    }
}
