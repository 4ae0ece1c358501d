//! `carcase global-opt POINTS`: the true optimum of a criterion over every embedded
//! triangulation of a small point set; `--experiment`: how often reconstruct finds it.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use carcase::geometry::criteria::Criterion;
use carcase::geometry::IndexedMesh;
use carcase::io::{self, Format};
use carcase::optimum::{
    global_optimum, run_experiment, ExperimentConfig, Method, SearchOptions, MAX_POINTS,
};
use clap::Args;
use serde_json::json;

use super::progress::Bars;
use super::reconstruct::CriterionArg;

/// Realises every combinatorial triangulation of the sphere on 4 to 10 points in every way,
/// drops the self-intersecting realisations (exact predicates) and reports the minimum of
/// the criterion, how many realisations were valid, and the time. With --experiment, runs
/// reconstruct (EFA, MEFA) on generated point sets and tabulates how often it reaches that
/// optimum.
#[derive(Args)]
pub struct GlobalOptArgs {
    /// Points: XYZ, PLY, OBJ or OFF (4 to 10 points; only the vertices of a mesh are used).
    #[arg(required_unless_present = "experiment")]
    pub points: Option<PathBuf>,
    /// Input format instead of the extension's.
    #[arg(long, value_parser = super::parse_format)]
    pub format: Option<Format>,
    /// The energy to minimise [default: mean; with --experiment: all four].
    #[arg(long, value_enum)]
    pub criterion: Option<CriterionArg>,
    /// Write the optimal mesh here (PLY, OBJ, OFF or STL by extension); with --experiment,
    /// the Markdown table.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Write text PLY/STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    /// Print the result as JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Realise every labelled triangulation whole instead of rejecting partial labellings
    /// early (same result, far slower; for checking).
    #[arg(long)]
    pub no_prune: bool,
    /// Compare reconstruct with the global optimum on generated point sets (spheres,
    /// ellipsoids 1:2:4 and blobs in turn) and print a Markdown table.
    #[arg(long, conflicts_with_all = ["points", "no_prune", "ascii", "format"])]
    pub experiment: bool,
    /// Number of point sets of the experiment.
    #[arg(long, default_value_t = 300, requires = "experiment")]
    pub sets: usize,
    /// Points per set: one count ("8"), an inclusive range ("7..9") or a list ("7,9"),
    /// cycled through.
    #[arg(long, default_value = "7..9", requires = "experiment")]
    pub n: String,
    /// Seed of the experiment's point sets.
    #[arg(long, default_value_t = 0, requires = "experiment")]
    pub seed: u64,
    /// Deepest MEFA compared (EFA and MEFA depths 1 to this).
    #[arg(long, default_value_t = 4, requires = "experiment")]
    pub max_depth: usize,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Parses "8", "7..9" or "7,8,9" into point counts.
fn parse_sizes(s: &str) -> Result<Vec<usize>> {
    let number = |t: &str| -> Result<usize> {
        t.trim()
            .parse()
            .with_context(|| format!("--n: {t:?} is not a number"))
    };
    let sizes: Vec<usize> = if let Some((a, b)) = s.split_once("..") {
        let (a, b) = (number(a)?, number(b.trim_start_matches('='))?);
        (a..=b).collect()
    } else {
        s.split(',').map(number).collect::<Result<_>>()?
    };
    if sizes.is_empty() {
        bail!("--n {s:?} names no point count");
    }
    if let Some(n) = sizes.iter().find(|n| !(4..=MAX_POINTS).contains(*n)) {
        bail!("--n: {n} points is out of range; the global search takes 4 to {MAX_POINTS}");
    }
    Ok(sizes)
}

/// Runs `global-opt`.
pub fn run(args: &GlobalOptArgs) -> Result<()> {
    if args.experiment {
        return experiment(args);
    }
    let path = args.points.as_ref().expect("clap requires POINTS");
    if let Some(out) = &args.output {
        Format::from_path(out)?;
    }
    let criterion: Criterion = args.criterion.unwrap_or(CriterionArg::Mean).into();
    let points = super::read_points(path, args.format, args.quiet)?;
    if !(4..=MAX_POINTS).contains(&points.len()) {
        bail!(
            "{} has {} points; the global search takes 4 to {MAX_POINTS}",
            path.display(),
            points.len()
        );
    }
    let opts = SearchOptions {
        prune: !args.no_prune,
    };
    let report = global_optimum(&points, &[criterion], &opts)
        .with_context(|| format!("searching all triangulations of {}", path.display()))?;
    let best = report.optimum(criterion);
    if let (Some(out), Some(best)) = (&args.output, best) {
        let mesh = IndexedMesh {
            vertices: points.clone(),
            faces: best.faces.clone(),
        };
        io::write_mesh(out, &mesh, None, args.ascii)
            .with_context(|| format!("writing {}", out.display()))?;
    }
    if args.json {
        let value = json!({
            "input": path.display().to_string(),
            "output": args.output.as_ref().filter(|_| best.is_some()).map(|p| p.display().to_string()),
            "criterion": criterion,
            "search": report,
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        let name = criterion.get().name();
        println!("points              {}", report.points);
        match best {
            Some(b) => {
                println!("minimum {name:<11} {:.12}", b.energy);
                println!(
                    "optimal             triangulation #{} of {} (|Aut| = {}), {} faces",
                    b.triangulation,
                    report.triangulations,
                    b.automorphisms,
                    b.faces.len()
                );
            }
            None => println!("minimum {name:<11} none: no triangulation is embedded"),
        }
        println!(
            "valid realisations  {} of {} labelled triangulations ({:.3}%)",
            report.valid,
            report.labelled,
            100.0 * report.valid as f64 / report.labelled.max(1) as f64
        );
        println!(
            "search              {} partial labellings, {} complete ({})",
            report.nodes,
            report.complete,
            if opts.prune { "pruned" } else { "no pruning" }
        );
        println!("time                {:.3}s", report.seconds);
        if let (Some(out), Some(_)) = (&args.output, best) {
            println!("wrote {}", out.display());
        }
    }
    if best.is_none() {
        bail!(
            "no triangulation of {} is free of self-intersections (repeated or coplanar points?)",
            path.display()
        );
    }
    Ok(())
}

/// Runs `global-opt --experiment`.
fn experiment(args: &GlobalOptArgs) -> Result<()> {
    let cfg = ExperimentConfig {
        sets: args.sets,
        sizes: parse_sizes(&args.n)?,
        seed: args.seed,
        criteria: match args.criterion {
            Some(c) => vec![c.into()],
            None => Criterion::ALL.to_vec(),
        },
        methods: std::iter::once(Method::Efa)
            .chain((1..=args.max_depth).map(Method::Mefa))
            .collect(),
    };
    let bars = Bars::new(args.quiet);
    let result = run_experiment(&cfg, &bars);
    bars.finish();
    let report = result.context("running the experiment")?;
    let text = if args.json {
        serde_json::to_string_pretty(&report)? + "\n"
    } else {
        report.markdown()
    };
    match &args.output {
        Some(path) => {
            carcase::io::write_bytes_atomically(path, text.as_bytes())
                .with_context(|| format!("writing {}", path.display()))?;
            println!("wrote {}", path.display());
        }
        None => print!("{text}"),
    }
    Ok(())
}
