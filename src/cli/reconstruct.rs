//! `carcase reconstruct POINTS -o MESH`: the main job.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use carcase::geometry::criteria::Criterion;
use carcase::io::{self, Format};
use carcase::recon::starts::{DRAWS, ONE_START_FROM};
use carcase::recon::{reconstruct, Optimizer, Starts};
use clap::{Args, ValueEnum};
use serde_json::json;

use super::progress::Bars;
use super::recon_args::{read_input, slice_line, ReconOptArgs, SliceArgs};
use super::summary::{yes, MeshFacts};

/// The criterion names on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum CriterionArg {
    /// Total absolute mean curvature Σ|β_e|·‖e‖ (the thesis' choice).
    Mean,
    /// Total absolute Gaussian curvature (tight triangulations).
    Tight,
    /// Total area.
    Area,
    /// Sum of angles between normals Σ|β_e|.
    Abn,
}

impl From<CriterionArg> for Criterion {
    fn from(c: CriterionArg) -> Self {
        match c {
            CriterionArg::Mean => Criterion::Mean,
            CriterionArg::Tight => Criterion::Tight,
            CriterionArg::Area => Criterion::Area,
            CriterionArg::Abn => Criterion::Abn,
        }
    }
}

/// The optimiser names on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum OptimizerArg {
    /// Lawson's edge flips: flip while a single flip lowers the energy.
    Efa,
    /// Multi-edge flips: also sequences of up to --mefa-depth flips.
    Mefa,
    /// No optimisation (the raw carcase + completion triangulation).
    None,
}

impl From<OptimizerArg> for Optimizer {
    fn from(o: OptimizerArg) -> Self {
        match o {
            OptimizerArg::Efa => Optimizer::Efa,
            OptimizerArg::Mefa => Optimizer::Mefa,
            OptimizerArg::None => Optimizer::None,
        }
    }
}

/// Options shared by reconstruct and optimize.
#[derive(Args, Clone)]
pub struct FlipArgs {
    /// The discrete curvature energy the edge flips minimise.
    #[arg(long, value_enum, default_value = "mean")]
    pub criterion: CriterionArg,
    /// The flip driver.
    #[arg(long, value_enum, default_value = "mefa")]
    pub optimizer: OptimizerArg,
    /// Longest flip sequence MEFA tries per edge (the thesis flips at most 3; 4 measured better,
    /// see the README).
    #[arg(long, default_value_t = 4)]
    pub mefa_depth: usize,
}

/// Turns a point set into a closed, 2-manifold, genus-0 mesh through every distinct point
/// with no self-intersections, then optimises it by edge flips.
#[derive(Args)]
pub struct ReconstructArgs {
    /// Points: XYZ, PLY, OBJ or OFF (only the vertices of a mesh file are used), or a
    /// folder of per-slice XYZ files read as one slice stack.
    pub points: PathBuf,
    /// Output mesh (PLY, OBJ, OFF or STL by extension).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Input format instead of the extension's.
    #[arg(long, value_parser = super::parse_format)]
    pub format: Option<Format>,
    /// Output format instead of the extension's.
    #[arg(long, value_parser = super::parse_format)]
    pub output_format: Option<Format>,
    /// Write text PLY/STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    #[command(flatten)]
    pub recon: ReconOptArgs,
    #[command(flatten)]
    pub slices: SliceArgs,
    /// Also write the summary as JSON to this file.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// No progress bars and no summary.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Runs `reconstruct`.
pub fn run(args: &ReconstructArgs) -> Result<()> {
    let opts = args.recon.options()?;
    // Fail on an unwritable output before the work, not after.
    if args.output_format.is_none() {
        Format::from_path(&args.output)?;
    }
    let (points, slices) = read_input(&args.points, args.format, &args.slices, args.quiet)?;
    let bars = Bars::new(args.quiet);
    let start = Instant::now();
    let result = reconstruct(&points, &opts, &bars);
    bars.finish();
    let rec = result.with_context(|| format!("reconstructing {}", args.points.display()))?;
    let seconds = start.elapsed().as_secs_f64();
    io::write_mesh(&args.output, &rec.mesh, args.output_format, args.ascii)
        .with_context(|| format!("writing {}", args.output.display()))?;
    // The final check inside `reconstruct` found these on the very faces written (at 1M
    // points, working them out again cost as much as that check, 12 s).
    let facts = MeshFacts {
        topo: rec.topology.clone(),
        self_intersections: rec.report.self_intersections,
    };
    let r = &rec.report;
    let report = json!({
        "input": args.points.display().to_string(),
        "output": args.output.display().to_string(),
        "options": opts,
        "slices": slices,
        "points_in": r.points_in, "points_merged": r.points_merged,
        "carcase_points": r.carcase_points, "completion_points": r.completion_points,
        "mesh": facts.json(),
        "criterion": opts.criterion,
        "energy_before": r.energy_before, "energy_after": r.energy_after,
        "flips": r.flips, "flat_flips": r.flat_flips, "repair": r.repair, "stages": r.stages,
        "starts": r.starts, "kept_start": r.kept_start,
        "seconds": seconds, "peak_memory_bytes": super::peak_memory(),
    });
    if let Some(path) = &args.report {
        super::write_json(path, &report)?;
    }
    if !args.quiet {
        println!("wrote {}", args.output.display());
        if let Some(s) = &slices {
            println!("{}", slice_line(s));
        }
        println!(
            "points in           {} ({} merged as duplicates)",
            r.points_in, r.points_merged
        );
        println!(
            "placed by           carcase {}, completion {}",
            r.carcase_points, r.completion_points
        );
        for l in facts.lines() {
            println!("{l}");
        }
        println!(
            "closed genus-0      {}",
            yes(facts.topo.is_closed_genus0_manifold())
        );
        println!(
            "energy ({:>5})      {:.6} before optimisation, {:.6} after ({} flips in {} rounds; {} more inside planes, making flat regions Delaunay)",
            args.recon.flips.criterion_name(),
            r.energy_before,
            r.energy_after,
            r.flips.applied,
            r.flips.rounds,
            r.flat_flips
        );
        if opts.repair {
            println!(
                "repair              {} membrane, {} bridge, {} separating-bridge and {} stray-point edges and {} far faces before, {}, {}, {}, {} and {} after ({} points re-inserted in {} passes kept; {} passes over {} points refused and undone)",
                r.repair.long_edges_before,
                r.repair.bridges_before,
                r.repair.hanging_before,
                r.repair.strays_before,
                r.repair.far_before,
                r.repair.long_edges_after,
                r.repair.bridges_after,
                r.repair.hanging_after,
                r.repair.strays_after,
                r.repair.far_after,
                r.repair.reinserted,
                r.repair.passes,
                r.repair.refused,
                r.repair.refused_points
            );
        }
        if r.starts.len() == 1 && opts.starts == Starts::Auto {
            println!(
                "starts              1 ({} order, seed {}): inputs of {ONE_START_FROM} points or more run up to {DRAWS} draws of one start, one where, as here, the seed orders nothing; --starts 4 runs four",
                format!("{:?}", r.starts[0].order).to_lowercase(),
                r.starts[0].seed
            );
        }
        if r.starts.len() > 1 {
            let all: Vec<String> = r
                .starts
                .iter()
                .map(|s| {
                    let plan = format!(
                        "{:?} order, insertion depth {}, {:?}, seed {}",
                        s.order, s.insertion_depth, s.ranking, s.seed
                    );
                    match &s.error {
                        None => format!("{:.6} ({})", s.energy, plan.to_lowercase()),
                        Some(e) => format!("failed ({}): {e}", plan.to_lowercase()),
                    }
                })
                .collect();
            println!(
                "starts              kept {} of {}: energies {}",
                r.kept_start + 1,
                r.starts.len(),
                all.join(", ")
            );
        }
        let stages: Vec<String> = r
            .stages
            .iter()
            .map(|s| format!("{} {:.3}s", s.name, s.seconds))
            .collect();
        println!("time                {seconds:.3}s ({})", stages.join(", "));
        if let Some(m) = super::peak_memory() {
            println!("peak memory         {:.1} MiB", m as f64 / 1048576.0);
        }
    }
    Ok(())
}

impl FlipArgs {
    /// The criterion's name.
    pub fn criterion_name(&self) -> &'static str {
        Criterion::from(self.criterion).get().name()
    }
}
