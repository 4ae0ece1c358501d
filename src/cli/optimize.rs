//! `carcase optimize MESH -o OUT`: curvature optimisation of any closed manifold mesh.

use std::path::PathBuf;

use anyhow::{Context, Result};
use carcase::io::{self, Format};
use carcase::recon::optimize_mesh;
use clap::Args;

use super::reconstruct::FlipArgs;
use super::summary::MeshFacts;

/// Optimises a closed oriented 2-manifold mesh (from carcase or another tool) by edge flips
/// under a curvature criterion. Every flip is legal by the same exact rules as in
/// reconstruct, so the topology is kept and no new self-intersection appears.
#[derive(Args)]
pub struct OptimizeArgs {
    /// Input mesh (PLY, OBJ, OFF).
    pub mesh: PathBuf,
    /// Output mesh.
    #[arg(short, long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub flips: FlipArgs,
    /// Write text PLY/STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    /// Also write the summary as JSON to this file.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// No summary and no reader warnings (as `reconstruct --quiet`).
    #[arg(short, long)]
    pub quiet: bool,
}

/// Runs `optimize`.
pub fn run(args: &OptimizeArgs) -> Result<()> {
    Format::from_path(&args.output)?;
    let input = super::read_mesh(&args.mesh, None, args.quiet)?;
    let (out, r) = optimize_mesh(
        &input,
        args.flips.criterion.into(),
        args.flips.optimizer.into(),
        args.flips.mefa_depth,
    )
    .with_context(|| format!("optimising {}", args.mesh.display()))?;
    io::write_mesh(&args.output, &out, None, args.ascii)
        .with_context(|| format!("writing {}", args.output.display()))?;
    let facts = MeshFacts::of(&out)?;
    if let Some(path) = &args.report {
        super::write_json(
            path,
            &serde_json::json!({ "mesh": facts.json(), "optimize": r }),
        )?;
    }
    if args.quiet {
        return Ok(());
    }
    println!("wrote {}", args.output.display());
    for l in facts.lines() {
        println!("{l}");
    }
    println!(
        "energy ({})         {:.6} before, {:.6} after ({} flips, {} rounds; {} more inside planes, making flat regions Delaunay; {:.3}s)",
        args.flips.criterion_name(),
        r.energy_before,
        r.energy_after,
        r.flips.applied,
        r.flips.rounds,
        r.flat_flips,
        r.seconds
    );
    Ok(())
}
