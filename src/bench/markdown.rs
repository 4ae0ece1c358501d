//! The Markdown report: one table per data-set kind, the best value per column and data set
//! in bold, failures spelled out, plots and renders linked.
//!
//! Contract: only rows with status `ok` compete for "best"; a column is marked only where at
//! least two rows of the same data set have a value; ties (equal as printed) are all bold.
//! Which way is better is fixed per column (time, memory, border edges, self-intersections,
//! distances, energies: lower; share of points as vertices, smallest angle: higher); columns
//! with no "better" (closed, manifold, genus, components) are not marked. Energies compete
//! only among rows that keep every input point as a vertex.

use std::fmt::Write;

use super::record::{Row, Status};

/// Which way a column improves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Better {
    /// Smaller is better.
    Lower,
    /// Larger is better.
    Higher,
}

/// A report column: header, printed value, numeric value for ranking, direction.
pub struct Column {
    /// The header text.
    pub header: &'static str,
    /// The printed cell ("" when absent).
    pub text: fn(&Row) -> String,
    /// The value that is ranked, if the column is ranked.
    pub value: fn(&Row) -> Option<f64>,
    /// Which way is better, `None` for unranked columns.
    pub better: Option<Better>,
}

fn opt<T>(v: Option<T>, f: impl Fn(T) -> String) -> String {
    v.map(f).unwrap_or_default()
}

fn yes(b: bool) -> String {
    if b { "yes" } else { "no" }.to_string()
}

fn seconds(s: f64) -> String {
    if s < 10.0 {
        format!("{s:.3}")
    } else {
        format!("{s:.1}")
    }
}

/// Energies compare only triangulations of the same vertex set: the rows that use every
/// input point (a hull that skips the concave points has a trivially lower energy).
fn interpolates(r: &Row) -> bool {
    r.points_as_vertices == Some(1.0)
}

fn none(_: &Row) -> Option<f64> {
    None
}

/// The columns of the per-kind tables, in order.
pub fn columns() -> Vec<Column> {
    use Better::*;
    vec![
        Column {
            header: "data set",
            text: |r| r.dataset.clone(),
            value: none,
            better: None,
        },
        Column {
            header: "n",
            text: |r| r.n.to_string(),
            value: none,
            better: None,
        },
        Column {
            header: "method",
            text: |r| {
                if r.options.is_empty() {
                    r.method.clone()
                } else {
                    format!("{} ({})", r.method, r.options)
                }
            },
            value: none,
            better: None,
        },
        Column {
            header: "status",
            text: |r| r.status.name().to_string(),
            value: none,
            better: None,
        },
        Column {
            header: "time s",
            text: |r| opt(r.seconds, seconds),
            value: |r| r.seconds,
            better: Some(Lower),
        },
        Column {
            header: "peak MiB",
            text: |r| {
                opt(r.peak_memory_bytes, |m| {
                    format!("{:.0}", m as f64 / 1048576.0)
                })
            },
            value: |r| r.peak_memory_bytes.map(|m| (m as f64 / 1048576.0).round()),
            better: Some(Lower),
        },
        Column {
            header: "closed",
            text: |r| opt(r.closed, yes),
            value: none,
            better: None,
        },
        Column {
            header: "manifold",
            text: |r| opt(r.manifold, yes),
            value: none,
            better: None,
        },
        Column {
            header: "genus",
            text: |r| opt(r.genus, |g| g.to_string()),
            value: none,
            better: None,
        },
        Column {
            header: "comp.",
            text: |r| opt(r.components, |c| c.to_string()),
            value: none,
            better: None,
        },
        Column {
            header: "border edges",
            text: |r| opt(r.border_edges, |c| c.to_string()),
            value: |r| r.border_edges.map(|c| c as f64),
            better: Some(Lower),
        },
        Column {
            header: "self-int.",
            text: |r| opt(r.self_intersections, |c| c.to_string()),
            value: |r| r.self_intersections.map(|c| c as f64),
            better: Some(Lower),
        },
        Column {
            header: "points as vertices %",
            text: |r| opt(r.points_as_vertices, |p| format!("{:.1}", 100.0 * p)),
            value: |r| r.points_as_vertices,
            better: Some(Higher),
        },
        Column {
            header: "Hausdorff ‰",
            text: |r| opt(r.hausdorff, |h| format!("{:.2}", 1000.0 * h)),
            value: |r| r.hausdorff,
            better: Some(Lower),
        },
        Column {
            header: "mean dist. ‰",
            text: |r| opt(r.mean_distance, |h| format!("{:.3}", 1000.0 * h)),
            value: |r| r.mean_distance,
            better: Some(Lower),
        },
        Column {
            header: "min angle °",
            text: |r| opt(r.min_angle, |a| format!("{a:.2}")),
            value: |r| r.min_angle,
            better: Some(Higher),
        },
        Column {
            header: "E mean",
            text: |r| opt(r.mean_energy, |e| format!("{e:.3}")),
            value: |r| r.mean_energy.filter(|_| interpolates(r)),
            better: Some(Lower),
        },
        Column {
            header: "E tight",
            text: |r| opt(r.tight_energy, |e| format!("{e:.3}")),
            value: |r| r.tight_energy.filter(|_| interpolates(r)),
            better: Some(Lower),
        },
        Column {
            header: "picture",
            text: |r| opt(r.render.as_ref(), |p| format!("[png]({p})")),
            value: none,
            better: None,
        },
    ]
}

/// For each row, whether its cell in `col` is a best value among the rows of its data set.
pub fn best_cells(rows: &[&Row], col: &Column) -> Vec<bool> {
    let mut marks = vec![false; rows.len()];
    let Some(better) = col.better else {
        return marks;
    };
    let mut datasets: Vec<&str> = rows.iter().map(|r| r.dataset.as_str()).collect();
    datasets.dedup();
    for d in datasets {
        let members: Vec<usize> = (0..rows.len())
            .filter(|&i| rows[i].dataset == d && rows[i].status == Status::Ok)
            .filter(|&i| (col.value)(rows[i]).is_some_and(f64::is_finite))
            .collect();
        if members.len() < 2 {
            continue;
        }
        let key = |i: usize| (col.value)(rows[i]).unwrap();
        let best = members
            .iter()
            .copied()
            .reduce(|a, b| {
                let better_b = match better {
                    Better::Lower => key(b) < key(a),
                    Better::Higher => key(b) > key(a),
                };
                if better_b {
                    b
                } else {
                    a
                }
            })
            .unwrap();
        let best_text = (col.text)(rows[best]);
        for i in members {
            if (col.text)(rows[i]) == best_text {
                marks[i] = true;
            }
        }
    }
    marks
}

/// One Markdown table of `rows` with best cells in bold.
pub fn table(rows: &[&Row]) -> String {
    let cols = columns();
    let marks: Vec<Vec<bool>> = cols.iter().map(|c| best_cells(rows, c)).collect();
    let mut s = String::new();
    let headers: Vec<&str> = cols.iter().map(|c| c.header).collect();
    let _ = writeln!(s, "| {} |", headers.join(" | "));
    let rule: Vec<&str> = cols
        .iter()
        .map(|c| if c.better.is_some() { "---:" } else { "---" })
        .collect();
    let _ = writeln!(s, "|{}|", rule.join("|"));
    for (i, r) in rows.iter().enumerate() {
        let cells: Vec<String> = cols
            .iter()
            .zip(&marks)
            .map(|(c, m)| {
                let t = (c.text)(r).replace('|', "\\|");
                if m[i] && !t.is_empty() {
                    format!("**{t}**")
                } else {
                    t
                }
            })
            .collect();
        let _ = writeln!(s, "| {} |", cells.join(" | "));
    }
    s
}

/// Facts about the run that the report states up front.
#[derive(Clone, Debug)]
pub struct RunFacts {
    /// The suite's name.
    pub suite: String,
    /// Jobs run at once.
    pub jobs: usize,
    /// Time limit per job, seconds.
    pub timeout: f64,
    /// Wall-clock seconds of the whole run.
    pub wall_seconds: f64,
}

/// The data-set kinds in report order.
pub const KINDS: [&str; 5] = ["vertices", "random", "slices", "file", "?"];

/// The whole report.
pub fn report(rows: &[Row], facts: &RunFacts, plots: &[(&str, &str)]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Benchmark: {}\n", facts.suite);
    let ok = rows.iter().filter(|r| r.status == Status::Ok).count();
    let _ = writeln!(
        s,
        "{} runs ({} ok) in {:.0} s wall-clock; {} job{} at a time{}; limit {} s per run. \
         Times are the algorithm's own (IO excluded); peak memory is the child process's \
         resident peak. Distances are ÷ the ground truth's bounding-box diagonal, in ‰. \
         Bold: best value per data set among the runs that succeeded (energies: among the runs that keep every point as a vertex).\n",
        rows.len(),
        ok,
        facts.wall_seconds,
        facts.jobs,
        if facts.jobs == 1 { "" } else { "s" },
        if facts.jobs == 1 {
            ""
        } else {
            " (parallel jobs share the cores, so times are inflated)"
        },
        facts.timeout
    );
    for kind in KINDS {
        let group: Vec<&Row> = rows.iter().filter(|r| r.kind == kind).collect();
        if group.is_empty() {
            continue;
        }
        let title = match kind {
            "vertices" => "Mesh vertices as input",
            "random" => "Uniform random samples",
            "slices" => "Slice-by-slice scans",
            "file" => "Point files",
            _ => "Data sets that could not be built",
        };
        let _ = writeln!(s, "## {title}\n");
        s.push_str(&table(&group));
        s.push('\n');
        let failures: Vec<&&Row> = group.iter().filter(|r| r.status != Status::Ok).collect();
        if !failures.is_empty() {
            let _ = writeln!(s, "Runs without a mesh:\n");
            for r in failures {
                let _ = writeln!(
                    s,
                    "- {} × {}: **{}** — {}",
                    r.dataset,
                    r.method,
                    r.status.name(),
                    r.message.replace('\n', " ")
                );
            }
            s.push('\n');
        }
    }
    if let Some(v) = super::versus::versus_section(rows) {
        s.push_str(&v);
        s.push('\n');
    }
    if let Some(g) = super::growth::growth_section(rows) {
        s.push_str(&g);
        s.push('\n');
    }
    if !plots.is_empty() {
        let _ = writeln!(s, "## Plots\n");
        for (title, path) in plots {
            let _ = writeln!(s, "![{title}]({path})\n");
        }
    }
    gallery(&mut s, rows);
    s
}

fn gallery(s: &mut String, rows: &[Row]) {
    if rows.iter().all(|r| r.render.is_none()) {
        return;
    }
    let _ = writeln!(
        s,
        "## Pictures\n\nBlue-grey: the outside; orange: a face seen from behind — the inside \
         showing through a hole or cleft, or a face oriented against its neighbours.\n"
    );
    let mut datasets: Vec<&str> = rows.iter().map(|r| r.dataset.as_str()).collect();
    datasets.dedup();
    for d in datasets {
        let runs: Vec<&Row> = rows
            .iter()
            .filter(|r| r.dataset == d && r.render.is_some())
            .collect();
        if runs.is_empty() {
            continue;
        }
        let _ = writeln!(s, "### {d}\n");
        let names: Vec<&str> = runs.iter().map(|r| r.method.as_str()).collect();
        let _ = writeln!(s, "| {} |", names.join(" | "));
        let _ = writeln!(s, "|{}|", vec!["---"; runs.len()].join("|"));
        let images: Vec<String> = runs
            .iter()
            .map(|r| {
                format!(
                    "<img src=\"{}\" width=\"160\" alt=\"{} on {}\">",
                    r.render.as_deref().unwrap_or(""),
                    r.method,
                    r.dataset
                )
            })
            .collect();
        let _ = writeln!(s, "| {} |\n", images.join(" | "));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(d: &str, m: &str, h: Option<f64>, angle: f64, status: Status) -> Row {
        let mut r = Row::new(d, "random", 100, m, "hull");
        r.status = status;
        r.hausdorff = h;
        r.min_angle = Some(angle);
        r
    }

    #[test]
    fn best_values_are_bold_per_data_set() {
        let rows = [
            row("a", "x", Some(0.002), 10.0, Status::Ok),
            row("a", "y", Some(0.001), 30.0, Status::Ok),
            row("a", "z", Some(0.0005), 40.0, Status::Timeout),
            row("b", "x", Some(0.004), 20.0, Status::Ok),
            row("b", "y", Some(0.0040001), 20.0, Status::Ok),
            row("c", "x", Some(0.1), 1.0, Status::Ok),
        ];
        let refs: Vec<&Row> = rows.iter().collect();
        let cols = columns();
        let h = cols.iter().find(|c| c.header == "Hausdorff ‰").unwrap();
        // Lower wins; the timed-out row does not compete; ties as printed are all bold; a
        // lone row is not marked.
        assert_eq!(
            best_cells(&refs, h),
            [false, true, false, true, true, false]
        );
        let a = cols.iter().find(|c| c.header == "min angle °").unwrap();
        assert_eq!(
            best_cells(&refs, a),
            [false, true, false, true, true, false]
        );
        let t = table(&refs);
        assert!(t.contains("| **1.00** |"), "{t}");
        assert!(t.contains("| 2.00 |"), "{t}");
        assert_eq!(t.lines().count(), 2 + rows.len());
        let m = cols.iter().find(|c| c.header == "method").unwrap();
        assert!(best_cells(&refs, m).iter().all(|b| !b));
    }

    #[test]
    fn the_report_lists_failures_under_their_kind() {
        let mut bad = row("a", "z", None, 0.0, Status::Failed);
        bad.message = "no tetrahedron".into();
        let rows = [row("a", "x", Some(0.002), 10.0, Status::Ok), bad];
        let facts = RunFacts {
            suite: "t".into(),
            jobs: 1,
            timeout: 5.0,
            wall_seconds: 1.0,
        };
        let md = report(&rows, &facts, &[("time", "plots/time.svg")]);
        assert!(md.contains("## Uniform random samples"));
        assert!(md.contains("- a × z: **failed** — no tetrahedron"), "{md}");
        assert!(md.contains("![time](plots/time.svg)"));
    }
}
