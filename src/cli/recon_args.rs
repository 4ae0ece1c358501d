//! The options `reconstruct` and `batch` share: the reconstruction options (one clap struct
//! flattened into both, so they are spelled, defaulted and documented once), the slice-stack
//! input option, and reading a scan file or slice stack with its warnings printed.

use std::path::Path;

use anyhow::{bail, Context, Result};
use carcase::geometry::Point;
use carcase::io::{self, Format, SliceStats};
use carcase::recon::{Batch, Order, Ranking, ReconOptions, Starts};
use clap::{Args, ValueEnum};

use super::reconstruct::FlipArgs;

/// Everything that shapes a reconstruction, as command-line options.
#[derive(Args, Clone)]
pub struct ReconOptArgs {
    /// Insertion order: thesis (v* = an end of the diameter, then by decreasing distance
    /// from v*), input, random, coarse (octree levels, coarse to fine, no carcase, at most
    /// 2 flips deep while inserting), or sculpt (the carcase carved out of the Delaunay
    /// tetrahedralisation, the points it leaves inside coarse to fine; the fastest, with
    /// --starts 1 about a tenth of four starts' time).
    #[arg(long, value_enum, default_value = "thesis")]
    pub order: OrderArg,
    /// Seed of --order random and of the coarse-to-fine order (also of the points the
    /// sculpted carcase leaves inside); draws of one start use this seed and the next.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Points per carcase batch (a number, or "all"); the mesh is optimised after each.
    #[arg(long, default_value = "64")]
    pub batch: String,
    #[command(flatten)]
    pub flips: FlipArgs,
    /// Merge points closer than this fraction of the bounding-box diagonal.
    #[arg(long, default_value_t = 1e-9)]
    pub merge_tol: f64,
    /// How the completion ranks visible faces of the same visibility kind: spread (summed
    /// distance to the face's vertices, the thesis) or distance (to the face itself).
    #[arg(long, value_enum, default_value = "spread")]
    pub ranking: RankingArg,
    /// Skip the repair stage (taking out and re-inserting the points around edges far longer
    /// than the local spacing): the thesis' plain method.
    #[arg(long)]
    pub no_repair: bool,
    /// Independent reconstructions, run two at a time, the one of lowest energy kept unless
    /// another lies over twice as close to the points where they differ: 1 is the thesis'
    /// single run; then the other --ranking, then coarse to fine (--order coarse) and the
    /// sculpted carcase (--order sculpt), both optimised at most 2 flips deep while
    /// inserting (different paths, often a much better result). Default: 4, or on inputs
    /// of 20,000 points or more up to three draws of one start (the sculpted start, or the
    /// --order chosen) with --seed and the next two seeds: one where the seed orders
    /// nothing, two where the first two fit the points alike.
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=4))]
    pub starts: Option<u8>,
}

/// Site rankings on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum RankingArg {
    /// Summed distance to the face's vertices (thesis §8.2.3).
    Spread,
    /// Distance to the face.
    Distance,
}

/// Insertion orders on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum OrderArg {
    /// Thesis alg. 8.2.4.
    Thesis,
    /// As in the file.
    Input,
    /// Seeded shuffle.
    Random,
    /// Coarse to fine (octree levels), straight into the completion.
    Coarse,
    /// Carved out of the Delaunay tetrahedralisation; what it leaves inside coarse to fine.
    Sculpt,
}

impl ReconOptArgs {
    /// The library options these flags select.
    pub fn options(&self) -> Result<ReconOptions> {
        Ok(ReconOptions {
            order: match self.order {
                OrderArg::Thesis => Order::Thesis,
                OrderArg::Input => Order::Input,
                OrderArg::Random => Order::Random,
                OrderArg::Coarse => Order::Coarse,
                OrderArg::Sculpt => Order::Sculpt,
            },
            seed: self.seed,
            batch: parse_batch(&self.batch)?,
            criterion: self.flips.criterion.into(),
            optimizer: self.flips.optimizer.into(),
            mefa_depth: self.flips.mefa_depth,
            merge_tol: self.merge_tol,
            ranking: match self.ranking {
                RankingArg::Spread => Ranking::Spread,
                RankingArg::Distance => Ranking::Distance,
            },
            repair: !self.no_repair,
            starts: self
                .starts
                .map_or(Starts::Auto, |n| Starts::Count(n.into())),
        })
    }
}

fn parse_batch(s: &str) -> Result<Batch> {
    if s == "all" {
        return Ok(Batch::All);
    }
    match s.parse::<usize>() {
        Ok(k) if k > 0 => Ok(Batch::Size(k)),
        _ => bail!("--batch must be a positive number or \"all\", not {s:?}"),
    }
}

/// How slice stacks (folders of per-slice XYZ files) are read.
#[derive(Args, Clone)]
pub struct SliceArgs {
    /// Distance between slices of a 2-column (x y) slice stack: the slice at position i of
    /// the file names' natural order ("slice2" before "slice10") lies at z = i × S.
    /// 3-column slices keep their own z.
    #[arg(long, value_name = "S", value_parser = parse_spacing)]
    pub slice_spacing: Option<f64>,
}

fn parse_spacing(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("{s:?} is not a positive number")),
    }
}

/// Reads the points of a scan file, or of a slice stack when `path` is a folder; prints
/// reader warnings unless `quiet`. The stack's slice statistics come back with the points.
pub fn read_input(
    path: &Path,
    format: Option<Format>,
    slices: &SliceArgs,
    quiet: bool,
) -> Result<(Vec<Point>, Option<SliceStats>)> {
    if !path.is_dir() {
        return Ok((super::read_points(path, format, quiet)?, None));
    }
    let stack = io::read_slice_stack(path, slices.slice_spacing)
        .with_context(|| format!("reading the slice stack {}", path.display()))?;
    if !quiet {
        for w in &stack.warnings {
            eprintln!("warning: {w}");
        }
    }
    let stats = stack.stats();
    Ok((stack.points, Some(stats)))
}

/// The human-readable line about a slice stack.
pub fn slice_line(s: &SliceStats) -> String {
    format!(
        "slices              {} (points per slice: min {}, max {}, mean {:.1})",
        s.slices, s.min, s.max, s.mean
    )
}
