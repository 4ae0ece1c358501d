//! Writing a finished run: report.md, results.csv, results.json and the SVG plots in one
//! directory.
//!
//! Contract: every file is written to a temporary file in the same directory and renamed,
//! so a reader never sees half a report. The plots are `plots/hausdorff.svg`,
//! `plots/mean_distance.svg` (per data set and method, log scale) and `plots/time.svg`
//! (time against n, log–log, one fitted slope per method).

use std::path::{Path, PathBuf};

use serde_json::json;

use super::csv::csv;
use super::markdown::{report, RunFacts};
use super::record::{Row, Status};
use super::svg::{bar_chart, loglog_chart, Bars};

/// Writes `text` to `path` atomically, creating its folder.
pub fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    crate::io::write_bytes_atomically(path, text.as_bytes())
}

fn ordered<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for n in names {
        if !out.iter().any(|o| o == n) {
            out.push(n.to_string());
        }
    }
    out
}

/// The grouped-bar data of one metric: data sets × methods.
pub fn metric_bars(
    rows: &[Row],
    title: &str,
    y_label: &str,
    value: impl Fn(&Row) -> Option<f64>,
) -> Bars {
    let groups = ordered(rows.iter().map(|r| r.dataset.as_str()));
    let series = ordered(rows.iter().map(|r| r.method.as_str()));
    let values = groups
        .iter()
        .map(|g| {
            series
                .iter()
                .map(|m| {
                    rows.iter()
                        .find(|r| &r.dataset == g && &r.method == m && r.status == Status::Ok)
                        .and_then(&value)
                })
                .collect()
        })
        .collect();
    Bars {
        title: title.to_string(),
        y_label: y_label.to_string(),
        groups,
        series,
        values,
    }
}

/// `(n, seconds)` per method over the successful rows.
pub fn time_series(rows: &[Row]) -> Vec<(String, Vec<(f64, f64)>)> {
    ordered(rows.iter().map(|r| r.method.as_str()))
        .into_iter()
        .map(|m| {
            let pts = rows
                .iter()
                .filter(|r| r.method == m && r.status == Status::Ok)
                .filter_map(|r| r.seconds.map(|s| (r.n as f64, s)))
                .collect();
            (m, pts)
        })
        .collect()
}

/// Writes every output file of a run into `dir`; returns the paths written.
pub fn write_all(dir: &Path, rows: &[Row], facts: &RunFacts) -> std::io::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let mut put = |rel: &str, text: &str| -> std::io::Result<()> {
        let p = dir.join(rel);
        write_atomic(&p, text)?;
        written.push(p);
        Ok(())
    };
    let permille = |v: Option<f64>| v.map(|x| 1000.0 * x);
    put(
        "plots/hausdorff.svg",
        &bar_chart(&metric_bars(
            rows,
            "Hausdorff distance ÷ diagonal",
            "‰ (log)",
            |r| permille(r.hausdorff),
        )),
    )?;
    put(
        "plots/mean_distance.svg",
        &bar_chart(&metric_bars(
            rows,
            "Mean distance ÷ diagonal",
            "‰ (log)",
            |r| permille(r.mean_distance),
        )),
    )?;
    put(
        "plots/time.svg",
        &loglog_chart(
            "Algorithm time against input size",
            "n (points)",
            "seconds",
            &time_series(rows),
        ),
    )?;
    let plots = [
        ("Hausdorff distance", "plots/hausdorff.svg"),
        ("Mean distance", "plots/mean_distance.svg"),
        ("Time against n", "plots/time.svg"),
    ];
    put("results.csv", &csv(rows))?;
    let json = json!({
        "suite": facts.suite,
        "jobs": facts.jobs,
        "timeout_seconds": facts.timeout,
        "wall_seconds": facts.wall_seconds,
        "rows": rows,
    });
    put(
        "results.json",
        &(serde_json::to_string_pretty(&json).map_err(std::io::Error::other)? + "\n"),
    )?;
    put("report.md", &report(rows, facts, &plots))?;
    Ok(written)
}
