//! The report's growth section: how each method's time and peak memory grow with n (fitted
//! exponents), and each method's time as a multiple of AFSR's on the same data set — ratios
//! from one run, so the shared machine's load mostly cancels.

use std::fmt::Write;

use super::fit::loglog_slope;
use super::record::{Row, Status};

fn ordered_methods(rows: &[Row]) -> Vec<&str> {
    let mut out: Vec<&str> = Vec::new();
    for r in rows {
        if !out.contains(&r.method.as_str()) {
            out.push(&r.method);
        }
    }
    out
}

/// A ratio with two significant digits at most: 0.35×, 2.4×, 88×.
pub(super) fn times(r: f64) -> String {
    if r < 1.0 {
        format!("{r:.2}×")
    } else if r < 10.0 {
        format!("{r:.1}×")
    } else {
        format!("{r:.0}×")
    }
}

fn exponent(points: &[(f64, f64)]) -> String {
    loglog_slope(points).map_or("—".into(), |f| format!("{:.2}", f.slope))
}

/// The points at the three largest distinct n, or none when there are fewer than four sizes
/// (then the whole fit already is this one).
fn largest_sizes(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut sizes: Vec<f64> = points.iter().map(|p| p.0).collect();
    sizes.sort_by(f64::total_cmp);
    sizes.dedup();
    if sizes.len() < 4 {
        return Vec::new();
    }
    let from = sizes[sizes.len() - 3];
    points.iter().copied().filter(|p| p.0 >= from).collect()
}

/// The growth section, or `None` when no method ran on two or more sizes.
pub fn growth_section(rows: &[Row]) -> Option<String> {
    let ok: Vec<&Row> = rows.iter().filter(|r| r.status == Status::Ok).collect();
    let methods = ordered_methods(rows);
    let mut sizes: Vec<usize> = ok.iter().map(|r| r.n).collect();
    sizes.sort_unstable();
    sizes.dedup();
    if sizes.len() < 2 {
        return None;
    }
    let mut s = String::from("## Growth with n\n\n");
    s.push_str(
        "Exponents b of least-squares fits t ≈ a·nᵇ over every successful run of the method \
         (n log n shows as a little over 1), and over the runs at the three largest n: small \
         inputs are dominated by fixed costs, and carcase runs more starts below 20,000 \
         points, so the asymptotic growth is the second.\n\n",
    );
    s.push_str(
        "| method | time exponent | peak-memory exponent | time exponent, three largest n \
         | peak-memory exponent, three largest n | runs |\n|---|---|---|---|---|---|\n",
    );
    for m in &methods {
        let mine: Vec<&&Row> = ok.iter().filter(|r| r.method == *m).collect();
        let time: Vec<(f64, f64)> = mine
            .iter()
            .filter_map(|r| r.seconds.map(|t| (r.n as f64, t)))
            .collect();
        let memory: Vec<(f64, f64)> = mine
            .iter()
            .filter_map(|r| r.peak_memory_bytes.map(|b| (r.n as f64, b as f64)))
            .collect();
        let _ = writeln!(
            s,
            "| {m} | {} | {} | {} | {} | {} |",
            exponent(&time),
            exponent(&memory),
            exponent(&largest_sizes(&time)),
            exponent(&largest_sizes(&memory)),
            mine.len()
        );
    }
    let afsr = |dataset: &str| {
        ok.iter()
            .find(|r| r.algorithm == "afsr" && r.dataset == dataset)
            .and_then(|r| r.seconds)
    };
    let others: Vec<&str> = methods
        .iter()
        .copied()
        .filter(|m| ok.iter().any(|r| r.method == *m && r.algorithm != "afsr"))
        .collect();
    if others.is_empty() || !ok.iter().any(|r| r.algorithm == "afsr") {
        return Some(s);
    }
    s.push_str("\nTime as a multiple of AFSR's on the same data set, and peak memory:\n\n");
    let _ = writeln!(
        s,
        "| data set | n | AFSR s | {} |",
        others
            .iter()
            .map(|m| format!("{m} s (× AFSR) | {m} MiB"))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let _ = writeln!(s, "|---|---|---|{}", "---|---|".repeat(others.len()));
    let mut datasets: Vec<(&str, usize)> = ok.iter().map(|r| (r.dataset.as_str(), r.n)).collect();
    datasets.sort_by_key(|d| (d.1, d.0));
    datasets.dedup();
    for (d, n) in datasets {
        let base = afsr(d);
        let cells: Vec<String> = others
            .iter()
            .map(
                |m| match ok.iter().find(|r| r.method == *m && r.dataset == d) {
                    Some(r) => {
                        let t = r.seconds.map_or("—".into(), |t| match base {
                            Some(b) if b > 0.0 => format!("{t:.3} ({})", times(t / b)),
                            _ => format!("{t:.3}"),
                        });
                        let mem = r
                            .peak_memory_bytes
                            .map_or("—".into(), |b| format!("{:.0}", b as f64 / 1048576.0));
                        format!("{t} | {mem}")
                    }
                    None => "— | —".into(),
                },
            )
            .collect();
        let _ = writeln!(
            s,
            "| {d} | {n} | {} | {} |",
            base.map_or("—".into(), |b| format!("{b:.3}")),
            cells.join(" | ")
        );
    }
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(dataset: &str, n: usize, method: &str, seconds: f64, mib: u64) -> Row {
        let mut r = Row::new(dataset, "random", n, method, method);
        r.status = Status::Ok;
        r.seconds = Some(seconds);
        r.peak_memory_bytes = Some(mib << 20);
        r
    }

    #[test]
    fn exponents_and_ratios_come_from_the_rows() {
        let rows = vec![
            row("s1k", 1000, "carcase", 1.0, 10),
            row("s10k", 10000, "carcase", 10.0, 100),
            row("s1k", 1000, "afsr", 0.5, 5),
            row("s10k", 10000, "afsr", 2.0, 50),
        ];
        let s = growth_section(&rows).unwrap();
        assert!(s.contains("| carcase | 1.00 | 1.00 | — | — | 2 |"), "{s}");
        assert!(s.contains("| afsr | 0.60 | 1.00 | — | — | 2 |"), "{s}");
        assert!(
            s.contains("| s10k | 10000 | 2.000 | 10.000 (5.0×) | 100 |"),
            "{s}"
        );
    }

    #[test]
    fn the_largest_sizes_have_their_own_exponent() {
        // Flat up to 10k (fixed costs), then linear: the whole fit is below 1, the fit over
        // 10k, 100k and 1M is 1.
        let rows: Vec<Row> = [
            (1e3, 2.0),
            (3e3, 2.0),
            (1e4, 2.0),
            (1e5, 20.0),
            (1e6, 200.0),
        ]
        .iter()
        .map(|&(n, t)| {
            row(
                &format!("s{n}"),
                n as usize,
                "carcase",
                t,
                1 + n as u64 / 1000,
            )
        })
        .collect();
        let s = growth_section(&rows).unwrap();
        let line = s.lines().find(|l| l.starts_with("| carcase |")).unwrap();
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let whole: f64 = cells[2].parse().unwrap();
        assert!(whole < 0.8, "{line}");
        assert_eq!(cells[4], "1.00", "{line}");
        assert_eq!(cells[6], "5", "{line}");
    }

    #[test]
    fn one_size_has_no_growth() {
        let rows = vec![
            row("a", 1000, "carcase", 1.0, 1),
            row("b", 1000, "afsr", 1.0, 1),
        ];
        assert!(growth_section(&rows).is_none());
    }
}
