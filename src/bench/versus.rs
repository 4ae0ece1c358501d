//! The report's section against AFSR: the bar, counted per method, so that a suite
//! run answers "how often is this method the row no baseline has" without a spreadsheet.
//!
//! The bar: one closed, manifold, genus-0 piece through every input point without
//! self-intersections, and no farther from the truth (Hausdorff) than AFSR on the same data
//! set. Where AFSR made no mesh, any mesh meets the distance part. Comparisons are exact:
//! a distance above AFSR's by the sampler's noise counts as a miss and is listed, so the
//! reader judges it, not a tolerance chosen here.

use std::fmt::Write;

use super::growth::times;
use super::record::{Row, Status};

/// Whether `r` is the kind of mesh carcase promises.
fn sound(r: &Row) -> bool {
    r.status == Status::Ok
        && r.closed == Some(true)
        && r.manifold == Some(true)
        && r.genus == Some(0)
        && r.components == Some(1)
        && r.self_intersections == Some(0)
}

fn every_point(r: &Row) -> bool {
    r.status == Status::Ok && r.points_as_vertices == Some(1.0)
}

/// Per mille with two decimals.
fn permille(x: f64) -> String {
    format!("{:.2}", 1000.0 * x)
}

/// What one method did on the data sets AFSR also ran.
#[derive(Default)]
struct Tally {
    datasets: usize,
    sound: usize,
    every_point: usize,
    /// Data sets where both distances are known, and where this method's is no larger.
    compared: usize,
    nearer: usize,
    /// `(data set, this method's distance, AFSR's)` where it is farther.
    farther: Vec<(String, f64, f64)>,
    /// `this method's time ÷ AFSR's` per data set where both ran.
    ratios: Vec<f64>,
    seconds: f64,
    afsr_seconds: f64,
}

impl Tally {
    fn add(&mut self, r: &Row, afsr: &Row) {
        self.datasets += 1;
        self.sound += usize::from(sound(r));
        self.every_point += usize::from(every_point(r));
        if r.status == Status::Ok {
            match (r.hausdorff, afsr.status, afsr.hausdorff) {
                (Some(mine), Status::Ok, Some(theirs)) => {
                    self.compared += 1;
                    if mine <= theirs {
                        self.nearer += 1;
                    } else {
                        self.farther.push((r.dataset.clone(), mine, theirs));
                    }
                }
                // AFSR made no mesh: any mesh is nearer. (A mesh of AFSR's without a
                // distance, as without a truth, compares with nothing.)
                (Some(_), status, _) if status != Status::Ok => {
                    self.compared += 1;
                    self.nearer += 1;
                }
                _ => {}
            }
        }
        if let (Status::Ok, Status::Ok, Some(t), Some(a)) =
            (r.status, afsr.status, r.seconds, afsr.seconds)
        {
            if a > 0.0 {
                self.ratios.push(t / a);
                self.seconds += t;
                self.afsr_seconds += a;
            }
        }
    }

    /// Median and largest time ratio, and the ratio of the summed times.
    fn time_cells(&self) -> (String, String) {
        if self.ratios.is_empty() {
            return ("—".into(), "—".into());
        }
        let mut r = self.ratios.clone();
        r.sort_by(f64::total_cmp);
        let mid = r.len() / 2;
        let median = if r.len() % 2 == 1 {
            r[mid]
        } else {
            (r[mid - 1] + r[mid]) / 2.0
        };
        (
            format!("{} ({})", times(median), times(r[r.len() - 1])),
            times(self.seconds / self.afsr_seconds),
        )
    }
}

/// The section, or `None` when the suite has no AFSR run or no other method.
pub fn versus_section(rows: &[Row]) -> Option<String> {
    let afsr_of = |dataset: &str| {
        rows.iter()
            .find(|r| r.algorithm == "afsr" && r.dataset == dataset)
    };
    let mut methods: Vec<&str> = Vec::new();
    for r in rows.iter().filter(|r| r.algorithm != "afsr") {
        if afsr_of(&r.dataset).is_some() && !methods.contains(&r.method.as_str()) {
            methods.push(&r.method);
        }
    }
    if methods.is_empty() {
        return None;
    }
    let mut s = String::from("## Against AFSR\n\n");
    s.push_str(
        "Counted over the data sets AFSR ran too. Sound: one closed, manifold, genus-0 piece \
         without self-intersections (exact). Nearer: a Hausdorff distance to the truth no \
         larger than AFSR's on the same data set, or AFSR made no mesh. Times: the method's \
         ÷ AFSR's on each data set (median, largest), and the summed times' ratio.\n\n",
    );
    s.push_str(
        "| method | data sets | sound | every point a vertex | nearer than AFSR | \
         time × AFSR: median (largest) | summed time × AFSR |\n|---|---|---|---|---|---|---|\n",
    );
    let mut afsr_tally = Tally::default();
    let mut seen_afsr: Vec<&str> = Vec::new();
    let mut misses = String::new();
    for m in &methods {
        let mut t = Tally::default();
        for r in rows.iter().filter(|r| r.method == *m) {
            let Some(afsr) = afsr_of(&r.dataset) else {
                continue;
            };
            t.add(r, afsr);
            if !seen_afsr.contains(&afsr.dataset.as_str()) {
                seen_afsr.push(&afsr.dataset);
                afsr_tally.datasets += 1;
                afsr_tally.sound += usize::from(sound(afsr));
                afsr_tally.every_point += usize::from(every_point(afsr));
            }
        }
        let (median, summed) = t.time_cells();
        let _ = writeln!(
            s,
            "| {m} | {} | {} | {} | {} of {} | {median} | {summed} |",
            t.datasets, t.sound, t.every_point, t.nearer, t.compared
        );
        if !t.farther.is_empty() {
            let list: Vec<String> = t
                .farther
                .iter()
                .map(|(d, mine, theirs)| {
                    format!("{d} {} against {} ‰", permille(*mine), permille(*theirs))
                })
                .collect();
            let _ = writeln!(misses, "- {m} farther than AFSR: {}.", list.join("; "));
        }
    }
    let _ = writeln!(
        s,
        "| afsr | {} | {} | {} | — | — | — |",
        afsr_tally.datasets, afsr_tally.sound, afsr_tally.every_point
    );
    if !misses.is_empty() {
        s.push('\n');
        s.push_str(&misses);
    }
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(dataset: &str, method: &str, algorithm: &str, hausdorff: f64, seconds: f64) -> Row {
        let mut r = Row::new(dataset, "random", 1000, method, algorithm);
        r.status = Status::Ok;
        r.seconds = Some(seconds);
        r.hausdorff = Some(hausdorff);
        r.closed = Some(true);
        r.manifold = Some(true);
        r.genus = Some(0);
        r.components = Some(1);
        r.self_intersections = Some(0);
        r.points_as_vertices = Some(1.0);
        r
    }

    #[test]
    fn the_bar_is_counted_per_method_and_misses_are_named() {
        let mut open = row("b", "afsr", "afsr", 0.001, 1.0);
        open.closed = Some(false);
        open.border_edges = Some(12);
        let mut failed = row("c", "afsr", "afsr", 0.0, 1.0);
        failed.status = Status::Failed;
        failed.hausdorff = None;
        let mut lost = row("c", "carcase", "carcase", 0.004, 6.0);
        lost.points_as_vertices = Some(0.99);
        let rows = vec![
            row("a", "carcase", "carcase", 0.002, 10.0),
            row("a", "afsr", "afsr", 0.003, 1.0),
            row("b", "carcase", "carcase", 0.0025, 4.0),
            open,
            lost,
            failed,
            // No AFSR run on this data set: not counted.
            row("d", "carcase", "carcase", 0.5, 100.0),
        ];
        let s = versus_section(&rows).unwrap();
        // a nearer, b farther, c nearer (AFSR failed); ratios 10 and 4 (c has no AFSR time).
        assert!(
            s.contains("| carcase | 3 | 3 | 2 | 2 of 3 | 7.0× (10×) | 7.0× |"),
            "{s}"
        );
        assert!(s.contains("| afsr | 3 | 1 | 2 | — | — | — |"), "{s}");
        assert!(
            s.contains("- carcase farther than AFSR: b 2.50 against 1.00 ‰."),
            "{s}"
        );
    }

    #[test]
    fn an_afsr_mesh_without_a_distance_compares_with_nothing() {
        let mut unmeasured = row("a", "afsr", "afsr", 0.0, 1.0);
        unmeasured.hausdorff = None;
        let rows = vec![row("a", "carcase", "carcase", 0.002, 3.0), unmeasured];
        let s = versus_section(&rows).unwrap();
        assert!(
            s.contains("| carcase | 1 | 1 | 1 | 0 of 0 | 3.0× (3.0×) | 3.0× |"),
            "{s}"
        );
    }

    #[test]
    fn no_afsr_no_section() {
        let rows = vec![row("a", "carcase", "carcase", 0.002, 1.0)];
        assert!(versus_section(&rows).is_none());
    }
}
