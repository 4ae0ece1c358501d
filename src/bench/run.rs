//! Running a suite: build every data set, run every (data set, method) job in a child
//! process of the `carcase` binary, evaluate each output against the ground truth, and
//! render it.
//!
//! Contract: [`run_suite`] returns one [`Row`] per data set × method, in suite order, no
//! matter how the jobs end (a data set that cannot be built gives failed rows for all its
//! methods). Only an unusable output directory is an error. Up to `jobs` children run at
//! once; with more than one, their timings disturb each other (two cores here), which is
//! why the default is 1. Files land under the output directory: `inputs/`, `meshes/`,
//! `logs/` (child stderr and JSON report) and `renders/`.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use super::child::{last_error, run_limited, Exit};
use super::dataset::{Dataset, DatasetError};
use super::record::{Row, Status};
use super::render::{render, write_png};
use super::spec::{criterion_name, MethodKind, MethodSpec, Suite};
use crate::eval::evaluate;
use crate::io;
use crate::recon::{Batch, Optimizer, Order, Ranking, Starts};

/// How to run a suite.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The `carcase` executable the jobs run (normally the current one).
    pub exe: PathBuf,
    /// The output directory.
    pub out_dir: PathBuf,
    /// Jobs at once (≥ 1).
    pub jobs: usize,
    /// Time limit per job, seconds.
    pub timeout: f64,
    /// Write a PNG picture of every output mesh.
    pub render: bool,
}

/// Progress of a suite run, for the CLI to show.
#[derive(Debug)]
pub enum Event<'a> {
    /// A data set was built (or failed to build).
    Dataset {
        /// Its name.
        name: &'a str,
        /// Its point count, or why it failed.
        result: Result<usize, &'a DatasetError>,
    },
    /// A job finished.
    JobDone {
        /// Jobs finished so far.
        done: usize,
        /// Jobs in all.
        total: usize,
        /// Its row.
        row: &'a Row,
    },
}

/// Receives [`Event`]s; the library never prints.
pub trait Observer: Sync {
    /// Called for every event, from any worker thread.
    fn event(&self, event: Event<'_>);
}

/// An observer that ignores everything.
pub struct Quiet;

impl Observer for Quiet {
    fn event(&self, _: Event<'_>) {}
}

/// The output directory could not be prepared.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {source}")]
pub struct RunError {
    /// The path that failed.
    pub path: PathBuf,
    /// Why.
    #[source]
    pub source: std::io::Error,
}

/// Runs every job of `suite` (paths relative to `base`) and returns the rows.
pub fn run_suite(
    suite: &Suite,
    base: &Path,
    opts: &RunOptions,
    observer: &dyn Observer,
) -> Result<Vec<Row>, RunError> {
    for sub in ["inputs", "meshes", "logs", "renders"] {
        let p = opts.out_dir.join(sub);
        std::fs::create_dir_all(&p).map_err(|source| RunError { path: p, source })?;
    }
    let datasets: Vec<Result<Dataset, DatasetError>> = suite
        .datasets
        .iter()
        .map(|spec| {
            let d = Dataset::materialize(spec, base).and_then(|d| {
                let path = input_path(&opts.out_dir, &d.name);
                io::write_points(&path, &d.points, None, false).map_err(|e| DatasetError {
                    dataset: d.name.clone(),
                    message: e.to_string(),
                })?;
                Ok(d)
            });
            observer.event(Event::Dataset {
                name: &spec.name,
                result: d.as_ref().map(|d| d.points.len()),
            });
            d
        })
        .collect();
    let jobs: Vec<(usize, usize)> = (0..datasets.len())
        .flat_map(|d| (0..suite.methods.len()).map(move |m| (d, m)))
        .collect();
    let rows: Mutex<Vec<Option<Row>>> = Mutex::new(vec![None; jobs.len()]);
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..opts.jobs.max(1).min(jobs.len().max(1)) {
            s.spawn(|| loop {
                let j = next.fetch_add(1, Ordering::SeqCst);
                let Some(&(d, m)) = jobs.get(j) else { break };
                let spec = &suite.datasets[d];
                let method = &suite.methods[m];
                let row = match &datasets[d] {
                    Ok(data) => run_job(data, method, opts),
                    Err(e) => {
                        let mut row = Row::new(&spec.name, "?", 0, &method.name, algorithm(method));
                        row.options = method.kind.options();
                        row.message = e.message.clone();
                        row
                    }
                };
                let k = done.fetch_add(1, Ordering::SeqCst) + 1;
                observer.event(Event::JobDone {
                    done: k,
                    total: jobs.len(),
                    row: &row,
                });
                rows.lock().unwrap()[j] = Some(row);
            });
        }
    });
    Ok(rows.into_inner().unwrap().into_iter().flatten().collect())
}

fn input_path(dir: &Path, dataset: &str) -> PathBuf {
    dir.join("inputs").join(format!("{dataset}.ply"))
}

/// The algorithm name of a method.
pub fn algorithm(m: &MethodSpec) -> &'static str {
    match m.kind {
        MethodKind::Carcase(_) => "carcase",
        MethodKind::Afsr => "afsr",
        MethodKind::Alpha => "alpha",
        MethodKind::Hull => "hull",
    }
}

/// The child command line (after the executable) that runs `method` on `input`.
pub fn job_args(method: &MethodSpec, input: &Path, output: &Path, report: &Path) -> Vec<String> {
    let path = |p: &Path| p.display().to_string();
    let mut args = match method.kind {
        MethodKind::Carcase(o) => {
            let mut a = vec!["reconstruct".to_string(), "--quiet".to_string()];
            a.extend(["--criterion".into(), criterion_name(o.criterion).into()]);
            let opt = match o.optimizer {
                Optimizer::Efa => "efa",
                Optimizer::Mefa => "mefa",
                Optimizer::None => "none",
            };
            a.extend(["--optimizer".into(), opt.into()]);
            a.extend(["--mefa-depth".into(), o.mefa_depth.to_string()]);
            let batch = match o.batch {
                Batch::All => "all".to_string(),
                Batch::Size(k) => k.to_string(),
            };
            a.extend(["--batch".into(), batch]);
            let order = match o.order {
                Order::Thesis => "thesis",
                Order::Input => "input",
                Order::Random => "random",
                Order::Coarse => "coarse",
                Order::Sculpt => "sculpt",
            };
            a.extend(["--order".into(), order.into()]);
            a.extend(["--seed".into(), o.seed.to_string()]);
            if o.ranking == Ranking::Distance {
                a.extend(["--ranking".into(), "distance".into()]);
            }
            if !o.repair {
                a.push("--no-repair".into());
            }
            if let Starts::Count(n) = o.starts {
                a.extend(["--starts".into(), n.to_string()]);
            }
            a
        }
        _ => vec![
            "baseline".to_string(),
            "--method".to_string(),
            algorithm(method).to_string(),
        ],
    };
    args.extend([path(input), "-o".into(), path(output)]);
    args.extend(["--report".into(), path(report)]);
    args
}

fn run_job(data: &Dataset, method: &MethodSpec, opts: &RunOptions) -> Row {
    let mut row = Row::new(
        &data.name,
        data.kind,
        data.points.len(),
        &method.name,
        algorithm(method),
    );
    row.options = method.kind.options();
    let stem = format!("{}__{}", data.name, method.name);
    let dir = &opts.out_dir;
    let output = dir.join("meshes").join(format!("{stem}.ply"));
    let report = dir.join("logs").join(format!("{stem}.json"));
    let log = dir.join("logs").join(format!("{stem}.log"));
    for stale in [&output, &report] {
        let _ = std::fs::remove_file(stale);
    }
    let mut cmd = Command::new(&opts.exe);
    cmd.args(job_args(
        method,
        &input_path(dir, &data.name),
        &output,
        &report,
    ));
    let outcome = run_limited(cmd, &log, opts.timeout);
    row.wall_seconds = outcome.seconds;
    row.peak_memory_bytes = outcome.peak_memory_bytes;
    match outcome.exit {
        Exit::Success => {}
        Exit::TimedOut => {
            row.status = Status::Timeout;
            row.message = format!("killed after the {} s limit", opts.timeout);
            return row;
        }
        Exit::Code(_) => {
            row.status = Status::Failed;
            row.message = last_error(&log);
            return row;
        }
        Exit::Signal(sig) => {
            row.status = Status::Crashed;
            row.message = format!("signal {sig}: {}", last_error(&log));
            return row;
        }
        Exit::NotStarted => {
            row.status = Status::Failed;
            row.message = outcome.spawn_error.unwrap_or_default();
            return row;
        }
    }
    if let Ok(text) = std::fs::read_to_string(&report) {
        if let Ok(json) = serde_json::from_str::<serde_json::Value>(&text) {
            row.seconds = json["seconds"].as_f64();
            if let Some(m) = json["peak_memory_bytes"].as_u64() {
                row.peak_memory_bytes = Some(row.peak_memory_bytes.map_or(m, |p| p.max(m)));
            }
        }
    }
    let mesh = match io::read_mesh(&output, None) {
        Ok((mesh, _)) => mesh,
        Err(e) => {
            row.status = Status::Failed;
            row.message = format!("reading the output: {e}");
            return row;
        }
    };
    let e = evaluate(&mesh, Some(&data.points), data.truth.as_ref());
    row.set_evaluation(&e);
    row.status = Status::Ok;
    row.mesh = Some(format!("meshes/{stem}.ply"));
    if opts.render {
        let image = render(&mesh, 256, 256);
        let rel = format!("renders/{stem}.png");
        if write_png(&dir.join(&rel), &image).is_ok() {
            row.render = Some(rel);
        }
    }
    row
}
