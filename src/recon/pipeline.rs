//! The whole reconstruction (thesis alg. 8.2.6 with the improvements noted in each stage):
//! merge duplicates → reorder → tetrahedron → carcase (or one carved out of the Delaunay
//! tetrahedralisation) → completion → final optimisation → repair, per start; then, on the
//! kept start's mesh, flat regions made Delaunay and an independent from-scratch check of
//! the result before anyone sees it.

use std::sync::OnceLock;
use std::time::Instant;

use crate::geometry::criteria::Criterion;
use crate::geometry::{IndexedMesh, Point};
use crate::kernel::{delaunay, MeshIndex};
use crate::mesh::{Mesh, TopologyReport};

use super::carcase::build_carcase;
use super::completion::complete;
use super::flat_delaunay::delaunay_in_planes;
use super::long_edges::Sampling;
use super::merge::merge_points;
use super::misfit::Fit;
use super::optimize::{optimize, FlipSession, FlipStats, OptimizeSettings, Optimizer};
use super::oracle::ContactOracle;
use super::progress::Progress;
use super::renumber::Renumbering;
use super::reorder::{coarse_levels, insertion_order, Order};
use super::repair::{repair, RepairStats};
use super::sculpt::sculpt;
use super::starts::{are_draws, plans, run_all, StartPlan, Starts};
use super::tetrahedron::initial_tetrahedron;
pub use super::visibility::Ranking;
use super::ReconError;

/// How many points the carcase takes per batch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Batch {
    /// `k` points per batch.
    Size(usize),
    /// All points in one batch.
    All,
}

/// Everything a user can choose about a reconstruction.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct ReconOptions {
    /// Insertion order.
    pub order: Order,
    /// Seed of the random and coarse-to-fine orders (and of the order in which the sculpted
    /// carcase's inside points go in); draws of one start take this seed and the next ones.
    pub seed: u64,
    /// Carcase batch size.
    pub batch: Batch,
    /// The energy minimised by flips.
    pub criterion: Criterion,
    /// EFA, MEFA or none.
    pub optimizer: Optimizer,
    /// Longest MEFA flip sequence.
    pub mefa_depth: usize,
    /// Merge points closer than this fraction of the bounding-box diagonal.
    pub merge_tol: f64,
    /// How sites of one visibility kind are ranked (the thesis: summed vertex distance).
    pub ranking: Ranking,
    /// Take out and re-insert the points around edges far longer than the local spacing
    /// (not in the thesis; `false` is its plain variant).
    pub repair: bool,
    /// Independent reconstructions, the one of lowest energy kept unless another lies far
    /// closer to the points: 1 is the thesis' single run; up to 4 ([`super::starts::plans`]: the other site ranking, then coarse to
    /// fine and the sculpted carcase, both with shallow flips during insertion); by default
    /// four, or on large inputs [`super::starts::DRAWS`] draws of one.
    pub starts: Starts,
}

impl Default for ReconOptions {
    fn default() -> Self {
        ReconOptions {
            order: Order::Thesis,
            seed: 0,
            batch: Batch::Size(64),
            criterion: Criterion::Mean,
            optimizer: Optimizer::Mefa,
            mefa_depth: 4,
            merge_tol: 1e-9,
            ranking: Ranking::Spread,
            repair: true,
            starts: Starts::Auto,
        }
    }
}

/// Time and work of one stage.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct StageReport {
    /// Stage name.
    pub name: &'static str,
    /// Wall time in seconds.
    pub seconds: f64,
    /// Insertion rounds (batches) or optimisation rounds.
    pub rounds: u64,
    /// Points placed in this stage.
    pub placed: u64,
}

/// What a reconstruction did, for the summary and `--report`.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct ReconReport {
    /// Input points.
    pub points_in: usize,
    /// Points merged into another (duplicates).
    pub points_merged: usize,
    /// Mesh vertices.
    pub vertices: usize,
    /// Mesh faces.
    pub faces: usize,
    /// Points placed by the carcase / by the completion.
    pub carcase_points: usize,
    /// Points placed by the completion.
    pub completion_points: usize,
    /// The energy of the triangulation before the final optimisation.
    pub energy_before: f64,
    /// The energy after.
    pub energy_after: f64,
    /// Flip counters over the whole run.
    pub flips: FlipStats,
    /// What the repair stage did.
    pub repair: RepairStats,
    /// Flips inside planes that made the kept mesh's flat regions Delaunay, last
    /// ([`super::flat_delaunay`]; no energy changes).
    pub flat_flips: u64,
    /// Per stage.
    pub stages: Vec<StageReport>,
    /// Closed 2-manifold of genus 0 (always true for a returned mesh).
    pub genus0_closed_manifold: bool,
    /// Self-intersecting face pairs in the final exact check (always 0 when returned).
    pub self_intersections: usize,
    /// Every start, in order; `stages`, `flips` and `repair` are those of the one kept.
    pub starts: Vec<StartReport>,
    /// Index into `starts` of the start kept.
    pub kept_start: usize,
}

/// One independent reconstruction of a multi-start run.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct StartReport {
    /// Its insertion order.
    pub order: Order,
    /// MEFA depth of the optimisation after each insertion batch.
    pub insertion_depth: usize,
    /// How it ranked visible faces of one kind.
    pub ranking: Ranking,
    /// Its seed.
    pub seed: u64,
    /// Its final energy (NaN when it failed).
    pub energy: f64,
    /// Its wall time in seconds (starts run two at a time).
    pub seconds: f64,
    /// Why it failed, when it did and another start succeeded.
    pub error: Option<String>,
}

/// A reconstructed mesh over the distinct input points, and its report.
pub struct Reconstruction {
    /// Vertices (the distinct input points) and faces.
    pub mesh: IndexedMesh,
    /// The topology of `mesh` as the final check found it (closed, genus 0, one piece, no
    /// self-intersecting pair), so that a caller need not work it out again.
    pub topology: TopologyReport,
    /// What happened.
    pub report: ReconReport,
}

fn stage<T>(
    report: &mut ReconReport,
    name: &'static str,
    f: impl FnOnce() -> Result<(T, u64, u64), ReconError>,
) -> Result<T, ReconError> {
    let t = Instant::now();
    let (out, rounds, placed) = f()?;
    report.stages.push(StageReport {
        name,
        seconds: t.elapsed().as_secs_f64(),
        rounds,
        placed,
    });
    Ok(out)
}

/// Reconstructs a closed genus-0 embedded mesh through all distinct `points`.
///
/// It builds once per start plan ([`super::starts`]) and keeps the one of lowest energy,
/// unless another lies far closer to the points where they differ
/// ([`super::misfit::Judgement::prevails`]). A start that fails while another succeeds is
/// reported, not fatal.
pub fn reconstruct(
    points: &[Point],
    opts: &ReconOptions,
    progress: &dyn Progress,
) -> Result<Reconstruction, ReconError> {
    let mut report = ReconReport {
        points_in: points.len(),
        ..Default::default()
    };
    if let Some((index, p)) = points
        .iter()
        .enumerate()
        .find(|(_, p)| !p.iter().all(|c| c.is_finite()))
    {
        return Err(ReconError::NonFinite {
            index,
            x: p.x,
            y: p.y,
            z: p.z,
        });
    }
    let diag = crate::geometry::bounding_box(points).map_or(0.0, |(lo, hi)| (hi - lo).norm());
    let merged = merge_points(points, opts.merge_tol * diag);
    let pos = merged.points;
    report.points_merged = points.len() - pos.len();
    if pos.len() < 4 {
        return Err(ReconError::TooFewPoints {
            distinct: pos.len(),
            total: points.len(),
        });
    }
    let ids = Renumbering::in_space_order(&pos);
    let run_pos = ids.points(&pos);
    let mut plans = plans(opts, pos.len());
    let mut best: Option<(usize, Mesh, ReconReport)> = None;
    let mut first_error = None;
    // The local spacing and the sculpted carcase depend on the points alone: found once, by
    // the first start that needs them, for all.
    let sampling = OnceLock::new();
    let carved = OnceLock::new();
    // Sculpted starts (the draws on a large input) differ only in how the points their
    // carcase leaves inside go in (seed, ranking, depth): where it leaves none, one stands
    // for all.
    if plans.len() > 1 && plans.iter().all(|p| p.order == Order::Sculpt) {
        let c: &Option<Carved> = carved.get_or_init(|| Carved::new(&run_pos, &sampling));
        if c.as_ref().is_some_and(|c| c.inside.is_empty()) {
            plans.truncate(1);
        }
    }
    let draws = are_draws(&plans);
    let build_one = |plan, progress: &dyn Progress| {
        build((&run_pos, &ids), (&sampling, &carved), opts, plan, progress)
    };
    // Only the best mesh so far is kept, so memory holds at most three starts' meshes (and
    // the sculpted carcase they copy).
    run_all(&plans, progress, build_one, |i, result, seconds| {
        let mut settled = false;
        let mut start = StartReport {
            order: plans[i].order,
            insertion_depth: plans[i].insertion_depth,
            ranking: plans[i].ranking,
            seed: plans[i].seed,
            energy: f64::NAN,
            seconds,
            error: None,
        };
        match result {
            Ok((mesh, r)) => {
                start.energy = r.energy_after;
                let judged = best.as_ref().map(|(_, kept, k)| {
                    let tree = &sampling.get_or_init(|| Sampling::over(&run_pos)).tree;
                    let (this, that) = (
                        Fit::of(&mesh, r.energy_after),
                        Fit::of(kept, k.energy_after),
                    );
                    this.against(&that, &run_pos, tree)
                });
                settled = judged.is_some_and(|j| j.settled());
                if judged.is_none_or(|j| j.prevails()) {
                    best = Some((i, mesh, r));
                }
            }
            Err(e) => {
                // Point ids in errors are the input's, not the merged points'.
                let e = match e {
                    ReconError::Unplaced { points } => ReconError::Unplaced {
                        points: points
                            .iter()
                            .map(|&p| merged.first_input[ids.merged_id(p as u32) as usize])
                            .collect(),
                    },
                    other => other,
                };
                start.error = Some(e.to_string());
                first_error.get_or_insert(e);
            }
        }
        report.starts.push(start);
        // Draws that fit alike where they differ leave the next draw little to decide.
        !(draws && settled)
    });
    let Some((kept, mut mesh, kept_report)) = best else {
        return Err(first_error.expect("at least one start ran"));
    };
    let mut report = ReconReport {
        points_in: report.points_in,
        points_merged: report.points_merged,
        starts: report.starts,
        kept_start: kept,
        ..kept_report
    };

    report.flat_flips = stage(&mut report, "flat", || {
        Ok((delaunay_in_planes(&mut mesh, &run_pos), 0, 0))
    })?;
    if report.flat_flips > 0 {
        // The same in exact arithmetic; in floats the written mesh's own, so the report
        // and a recomputation agree.
        report.energy_after = opts.criterion.get().energy(&mesh, &run_pos);
    }
    let (out, topology) = stage(&mut report, "check", || {
        let (checked, topology) = final_check(&mesh, run_pos)?;
        Ok(((ids.mesh_to_merged(checked, pos), topology), 0, 0))
    })?;
    report.vertices = out.vertices.len();
    report.faces = out.faces.len();
    report.genus0_closed_manifold = true;
    report.self_intersections = 0;
    Ok(Reconstruction {
        mesh: out,
        topology,
        report,
    })
}

/// The merged points by run id, and the run ids of the merged points (for `--order input`).
type Points<'a> = (&'a [Point], &'a Renumbering);

/// What the starts of one run share, each found by the first start that needs it: the local
/// spacing, and the sculpted carcase (`None` where the points span no tetrahedron).
type Shared<'a> = (&'a OnceLock<Sampling>, &'a OnceLock<Option<Carved>>);

/// One start: tetrahedron → carcase → completion (the insertion batches optimised as deep as
/// `plan` says) → final optimisation → repair, on the run's points; the mesh has run ids.
fn build(
    points: Points,
    (sampling, carved): Shared,
    opts: &ReconOptions,
    plan: StartPlan,
    progress: &dyn Progress,
) -> Result<(Mesh, ReconReport), ReconError> {
    let mut report = ReconReport::default();
    let settings = OptimizeSettings {
        criterion: opts.criterion.get(),
        optimizer: opts.optimizer,
        depth: opts.mefa_depth,
    };
    let ranking = plan.ranking;
    // The sculpted and the coarse-to-fine starts have no thesis carcase: the points they
    // still hold go through the completion level by level, so the levels are kept.
    let levels = matches!(plan.order, Order::Coarse | Order::Sculpt);
    let (pos, ids) = points;
    let (order, coarse) = stage(&mut report, "reorder", || {
        let r = if levels {
            let l = coarse_levels(pos, plan.seed);
            (l.concat(), l)
        } else if plan.order == Order::Input {
            let n = pos.len() as u32;
            ((0..n).map(|m| ids.run_id(m)).collect(), Vec::new())
        } else {
            (insertion_order(pos, plan.order, plan.seed), Vec::new())
        };
        Ok((r, 0, 0))
    })?;
    let insertion = OptimizeSettings {
        depth: plan.insertion_depth,
        ..settings
    };
    let mut flips = FlipSession::default();
    let (mut mesh, mut oracle, waiting, carcase_points) = if plan.order == Order::Sculpt {
        progress.stage("carcase", pos.len() as u64);
        let (mesh, inside) = stage(&mut report, "carcase", || {
            let c = carved.get_or_init(|| Carved::new(pos, sampling));
            let c = c.as_ref().ok_or(ReconError::Coplanar(pos.len()))?;
            let placed = (pos.len() - c.inside.len()) as u64;
            Ok(((c.mesh.clone(), c.inside.clone()), 1, placed))
        })?;
        // The carving's own time, whichever start carved.
        if let (Some(s), Some(c)) = (
            report.stages.last_mut(),
            carved.get().and_then(Option::as_ref),
        ) {
            s.seconds = c.seconds;
        }
        let oracle = ContactOracle::new(&mesh, pos)?;
        let placed = pos.len() - inside.len();
        (mesh, oracle, inside, placed)
    } else {
        let (tet, faces) =
            initial_tetrahedron(pos, &order).ok_or(ReconError::Coplanar(pos.len()))?;
        let mut mesh = Mesh::from_faces(pos.len(), &faces).expect("a tetrahedron is a valid mesh");
        let mut oracle = ContactOracle::new(&mesh, pos)?;
        let rest: Vec<u32> = order.iter().copied().filter(|v| !tet.contains(v)).collect();
        progress.stage("carcase", rest.len() as u64);
        let batch = match opts.batch {
            Batch::Size(k) => k,
            Batch::All => rest.len(),
        };
        let waiting = stage(&mut report, "carcase", || {
            if levels {
                // Coarse to fine needs no carcase: every level goes straight to the completion.
                return Ok((rest.clone(), 0, 0));
            }
            let (w, rounds) = build_carcase(
                &mut mesh,
                pos,
                &mut oracle,
                tet[0],
                &rest,
                batch,
                insertion,
                ranking,
                &mut flips,
                progress,
            )?;
            let placed = (rest.len() - w.len()) as u64;
            Ok((w, rounds, placed))
        })?;
        let placed = rest.len() - waiting.len();
        (mesh, oracle, waiting, placed)
    };
    report.carcase_points = carcase_points;
    report.completion_points = waiting.len();

    progress.stage("completion", waiting.len() as u64);
    let n_wait = waiting.len() as u64;
    let groups = if levels {
        let mut wait = vec![false; pos.len()];
        for &v in &waiting {
            wait[v as usize] = true;
        }
        coarse
            .into_iter()
            .map(|l| l.into_iter().filter(|&v| wait[v as usize]).collect())
            .collect()
    } else {
        vec![waiting]
    };
    stage(&mut report, "completion", || {
        let rounds = complete(
            &mut mesh,
            pos,
            &mut oracle,
            groups,
            // The coarse order's rounds are its insertion batches.
            if levels { insertion } else { settings },
            ranking,
            &mut flips,
            progress,
        )?;
        Ok(((), rounds, n_wait))
    })?;

    report.energy_before = settings.criterion.energy(&mesh, pos);
    progress.stage("optimize", mesh.n_edges() as u64);
    stage(&mut report, "optimize", || {
        oracle.refresh(&mesh, pos)?;
        let before = flips.stats.rounds;
        optimize(&mut mesh, pos, &mut oracle, settings, None, &mut flips)?;
        Ok(((), flips.stats.rounds - before, 0))
    })?;
    if opts.repair {
        report.repair = stage(&mut report, "repair", || {
            let sampling = sampling.get_or_init(|| Sampling::over(pos));
            let r = repair(&mut mesh, pos, sampling, &mut oracle, settings, &mut flips)?;
            Ok((r, r.passes, r.reinserted))
        })?;
    }
    report.energy_after = settings.criterion.energy(&mesh, pos);
    report.flips = flips.stats;

    Ok((mesh, report))
}

/// The carcase carved out of the Delaunay tetrahedralisation ([`super::sculpt`]), and the
/// points it left inside.
struct Carved {
    mesh: Mesh,
    inside: Vec<u32>,
    /// Wall time of the carving.
    seconds: f64,
}

impl Carved {
    /// CGAL tetrahedralises on one thread, so the local spacing the carving also needs is
    /// found beside it, if no other start has found it yet (on 1M points the two take 10.5 s
    /// and 3.7 s one after the other). `None` when the points span no tetrahedron.
    fn new(pos: &[Point], sampling: &OnceLock<Sampling>) -> Option<Carved> {
        let t = Instant::now();
        let (tets, sampling) = rayon::join(
            || delaunay(pos),
            || sampling.get_or_init(|| Sampling::over(pos)),
        );
        let tets = tets.ok()?;
        let mut s = sculpt(pos, &tets, sampling);
        // By lowest corner, so that with the points in space order the faces are too, and
        // the half-edges and the flip search's memo entries of one neighbourhood share cache
        // lines (1M points of a sphere: optimisation 38.5 → 25.7 s).
        s.faces
            .sort_unstable_by_key(|f| (f.iter().copied().min(), *f));
        drop(tets);
        crate::kernel::return_freed_memory();
        let mesh =
            Mesh::from_faces(pos.len(), &s.faces).expect("a carved ball's surface is a mesh");
        Some(Carved {
            mesh,
            inside: s.inside,
            seconds: t.elapsed().as_secs_f64(),
        })
    }
}

/// What optimising an existing mesh did.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct OptimizeReport {
    /// Energy before.
    pub energy_before: f64,
    /// Energy after.
    pub energy_after: f64,
    /// Flip counters.
    pub flips: FlipStats,
    /// Flips inside planes that made flat regions Delaunay, last ([`super::flat_delaunay`]).
    pub flat_flips: u64,
    /// Wall time in seconds.
    pub seconds: f64,
}

/// Why an existing mesh cannot be optimised.
#[derive(Debug, thiserror::Error)]
pub enum OptimizeError {
    /// Not a closed, oriented 2-manifold.
    #[error("the mesh is not a closed oriented 2-manifold: {0}")]
    Topology(#[from] crate::mesh::MeshError),
    /// The kernel failed.
    #[error(transparent)]
    Kernel(#[from] crate::kernel::KernelError),
}

/// Optimises any closed oriented manifold mesh by legal flips (its topology is kept; flips
/// never create an intersection, existing ones are left as they are), then makes its flat
/// regions Delaunay, as a reconstruction's last stage does: no criterion sees how a plane
/// is triangulated, so the optimiser leaves its slivers where they were.
pub fn optimize_mesh(
    input: &IndexedMesh,
    criterion: Criterion,
    optimizer: Optimizer,
    depth: usize,
) -> Result<(IndexedMesh, OptimizeReport), OptimizeError> {
    let t = Instant::now();
    let mut mesh = Mesh::from_faces(input.vertices.len(), &input.faces)?;
    let pos = &input.vertices;
    let settings = OptimizeSettings {
        criterion: criterion.get(),
        optimizer,
        depth,
    };
    let mut oracle = ContactOracle::new(&mesh, pos)?;
    let mut report = OptimizeReport {
        energy_before: settings.criterion.energy(&mesh, pos),
        ..Default::default()
    };
    let mut flips = FlipSession::default();
    optimize(&mut mesh, pos, &mut oracle, settings, None, &mut flips)?;
    report.flips = flips.stats;
    report.flat_flips = delaunay_in_planes(&mut mesh, pos);
    report.energy_after = settings.criterion.energy(&mesh, pos);
    report.seconds = t.elapsed().as_secs_f64();
    Ok((
        IndexedMesh {
            vertices: pos.clone(),
            faces: mesh.faces(),
        },
        report,
    ))
}

/// Checks the result from scratch, independently of how it was built: half-edge invariants,
/// topology of the exported faces, every point a vertex, and no self-intersecting pair.
fn final_check(mesh: &Mesh, pos: Vec<Point>) -> Result<(IndexedMesh, TopologyReport), ReconError> {
    let faces = mesh.faces();
    // The connectivity and topology checks are sequential, the face-pair test parallel: side
    // by side, and the errors in the order the checks would have run one after the other.
    let (topo, pairs) = rayon::join(
        || {
            mesh.check().map_err(ReconError::Check)?;
            Ok::<_, ReconError>(crate::mesh::analyze(pos.len(), &faces))
        },
        || MeshIndex::build(&pos, &faces).map(|index| index.self_intersections()),
    );
    let topo = topo?;
    if !topo.is_closed_genus0_manifold() || topo.components != 1 {
        return Err(ReconError::Check(format!(
            "not a closed genus-0 manifold: {topo:?}"
        )));
    }
    if topo.isolated_vertices > 0 || topo.vertices != pos.len() {
        return Err(ReconError::Check(format!(
            "{} points are not vertices",
            pos.len() - topo.vertices
        )));
    }
    let pairs = pairs?;
    if let Some(&(f, g)) = pairs.first() {
        let show = |f: u32| {
            let ids = faces[f as usize];
            format!("{ids:?} at {:?}", ids.map(|v| pos[v as usize]))
        };
        return Err(ReconError::Check(format!(
            "{} self-intersecting face pairs, e.g. faces {f} {} and {g} {}",
            pairs.len(),
            show(f),
            show(g)
        )));
    }
    let mesh = IndexedMesh {
        vertices: pos,
        faces,
    };
    Ok((mesh, topo))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recon::Silent;

    #[test]
    fn mefa_of_depth_1_is_efa_in_every_start() {
        // A lumpy sphere, so that sequences of two flips find what single flips do not.
        let pts: Vec<Point> = fibonacci_sphere(300)
            .into_iter()
            .enumerate()
            .map(|(i, p)| p * (1.0 + 0.1 * ((i * 7919 % 13) as f64 / 13.0 - 0.5)))
            .collect();
        let energies = |optimizer, mefa_depth| -> Vec<u64> {
            let opts = ReconOptions {
                optimizer,
                mefa_depth,
                starts: Starts::Count(4),
                ..ReconOptions::default()
            };
            let r = reconstruct(&pts, &opts, &Silent).unwrap();
            r.report.starts.iter().map(|s| s.energy.to_bits()).collect()
        };
        let efa = energies(Optimizer::Efa, 4);
        assert_eq!(efa.len(), 4);
        assert_eq!(energies(Optimizer::Mefa, 1), efa);
        assert_ne!(energies(Optimizer::Mefa, 2), efa);
    }

    #[test]
    fn optimising_a_mesh_makes_its_flat_regions_delaunay() {
        use super::super::flat_delaunay::tests::{scrambled_grid_cube, smallest_angle};
        let (mesh, pos) = scrambled_grid_cube(4, 5_000);
        assert!(smallest_angle(&mesh, &pos) < 10.0);
        let input = IndexedMesh {
            vertices: pos,
            faces: mesh.faces(),
        };
        let (out, r) = optimize_mesh(&input, Criterion::Mean, Optimizer::Mefa, 3).unwrap();
        assert!(r.flat_flips > 0);
        let optimised = Mesh::from_faces(out.vertices.len(), &out.faces).unwrap();
        let angle = smallest_angle(&optimised, &out.vertices);
        assert!((angle - 45.0).abs() < 1e-9, "{angle}°");
        // A cube's mean-curvature energy: 12 edges of length 1 bent by π/2.
        assert!((r.energy_after - 6.0 * std::f64::consts::PI).abs() < 1e-9);
    }

    fn fibonacci_sphere(n: usize) -> Vec<Point> {
        let g = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let t = g * i as f64;
                Point::new(r * t.cos(), r * t.sin(), z)
            })
            .collect()
    }

    #[test]
    fn sphere_reconstructs_closed_genus0_through_every_point() {
        let pts = fibonacci_sphere(500);
        let r = reconstruct(&pts, &ReconOptions::default(), &Silent).unwrap();
        assert_eq!(r.mesh.vertices.len(), 500);
        assert_eq!(r.mesh.faces.len(), 2 * 500 - 4);
        let (before, after) = (r.report.energy_before, r.report.energy_after);
        // Equal up to the rounding of summing the same terms in another order.
        assert!(after <= before * (1.0 + 1e-12), "{before} -> {after}");
    }

    #[test]
    fn the_mesh_depends_on_the_points_not_on_the_order_a_file_lists_them() {
        use rand::{seq::SliceRandom, SeedableRng};
        let truth = crate::data::blob(4);
        let pts = crate::data::random_on_surface(&truth, 500, 4);
        let mut shuffled = pts.clone();
        shuffled.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(9));
        assert_ne!(shuffled, pts);
        // Faces as the coordinates of their corners, turned to start at the least.
        let triangles = |m: &IndexedMesh| {
            let mut t: Vec<[[u64; 3]; 3]> = m
                .faces
                .iter()
                .map(|f| {
                    let mut c = f.map(|v| m.vertices[v as usize].coords.map(f64::to_bits).into());
                    let k = (0..3).min_by_key(|&i| c[i]).unwrap();
                    c.rotate_left(k);
                    c
                })
                .collect();
            t.sort_unstable();
            t
        };
        let options = ReconOptions::default();
        let a = reconstruct(&pts, &options, &Silent).unwrap();
        let b = reconstruct(&shuffled, &options, &Silent).unwrap();
        // Written in each file's own order, and the same surface.
        assert_eq!(a.mesh.vertices, pts);
        assert_eq!(b.mesh.vertices, shuffled);
        assert_eq!(triangles(&a.mesh), triangles(&b.mesh));
        assert_eq!(
            a.report.energy_after.to_bits(),
            b.report.energy_after.to_bits()
        );
        // `--order input` follows the file.
        let input = ReconOptions {
            order: Order::Input,
            starts: Starts::Count(1),
            ..options
        };
        let c = reconstruct(&pts, &input, &Silent).unwrap();
        let d = reconstruct(&shuffled, &input, &Silent).unwrap();
        assert_ne!(triangles(&c.mesh), triangles(&d.mesh));
    }

    #[test]
    fn the_start_that_prevails_is_kept_and_the_first_is_the_single_run() {
        let truth = crate::data::blob(3);
        let pts = crate::data::random_on_surface(&truth, 600, 3);
        let all = reconstruct(&pts, &ReconOptions::default(), &Silent).unwrap();
        let single = ReconOptions {
            starts: Starts::Count(1),
            ..ReconOptions::default()
        };
        let one = reconstruct(&pts, &single, &Silent).unwrap();
        let r = &all.report;
        let run: Vec<StartPlan> = r
            .starts
            .iter()
            .map(|s| StartPlan {
                order: s.order,
                insertion_depth: s.insertion_depth,
                ranking: s.ranking,
                seed: s.seed,
            })
            .collect();
        assert_eq!(run, plans(&ReconOptions::default(), pts.len()));
        assert_eq!(run.len(), crate::recon::starts::MAX_STARTS);
        assert_eq!(r.energy_after, r.starts[r.kept_start].energy);
        // Every start is kept alone with --starts 1 and its plan, so the kept mesh is one
        // of them, and none after it prevails over it.
        let sampling = Sampling::over(&all.mesh.vertices);
        let kept = Mesh::from_faces(pts.len(), &all.mesh.faces).unwrap();
        let mut distinct = 0;
        for (i, s) in r.starts.iter().enumerate() {
            let opts = ReconOptions {
                order: s.order,
                ranking: s.ranking,
                starts: Starts::Count(1),
                ..ReconOptions::default()
            };
            let alone = reconstruct(&pts, &opts, &Silent).unwrap();
            assert_eq!(
                alone.report.energy_after.to_bits(),
                s.energy.to_bits(),
                "start {i}"
            );
            let m = Mesh::from_faces(pts.len(), &alone.mesh.faces).unwrap();
            let (this, that) = (Fit::of(&m, s.energy), Fit::of(&kept, r.energy_after));
            if i != r.kept_start {
                assert!(
                    !this
                        .against(&that, &all.mesh.vertices, &sampling.tree)
                        .prevails()
                        || i < r.kept_start
                );
            }
            distinct += usize::from(m.faces() != kept.faces());
        }
        assert!(distinct > 0, "the starts should not all make one mesh");
        // The first start is exactly the single run.
        assert_eq!(one.report.starts.len(), 1);
        assert_eq!(one.report.energy_after, r.starts[0].energy);
        if r.kept_start == 0 {
            assert_eq!(one.mesh.faces, all.mesh.faces);
        }
    }

    #[test]
    fn points_on_faces_flat_to_rounding_leave_few_folds() {
        use std::f64::consts::PI;
        // Each face of the tilted cube is coplanar only to rounding, so exact predicates see
        // its points as in general position and allow flaps folded flat onto a face. The
        // nearest vertices' stars used to offer only such sites (1,620 of 5,150 placements
        // on 2k points, and 267 of the 4k faces facing inwards).
        let truth = crate::data::tilted_cube(2.0);
        let pts = crate::data::random_on_surface(&truth, 1000, 7);
        let single = ReconOptions {
            starts: Starts::Count(1),
            repair: false,
            ..ReconOptions::default()
        };
        let r = reconstruct(&pts, &single, &Silent).unwrap();
        // Folds, where two faces turn by more than 120°, are rare (the old search: 129).
        let bends = crate::eval::energy::edge_bends(&r.mesh.vertices, &r.mesh.faces);
        let folds = bends.iter().filter(|b| b.0 > 2.0 * PI / 3.0).count();
        assert!(folds < 10, "{folds} folded edges");
        // The cube's own energy is 12 edges of length 2 bent by π/2: 12π.
        let cube = 12.0 * PI;
        let energy = r.report.energy_after;
        assert!(energy < 1.2 * cube, "{energy}");
    }

    #[test]
    fn degenerate_inputs_are_clear_errors() {
        let flat: Vec<Point> = (0..20)
            .map(|i| Point::new(i as f64, (i % 7) as f64, 0.0))
            .collect();
        assert!(matches!(
            reconstruct(&flat, &ReconOptions::default(), &Silent),
            Err(ReconError::Coplanar(20))
        ));
        let few = vec![Point::new(0., 0., 0.); 10];
        assert!(matches!(
            reconstruct(&few, &ReconOptions::default(), &Silent),
            Err(ReconError::TooFewPoints {
                distinct: 1,
                total: 10
            })
        ));
        let mut nan = fibonacci_sphere(10);
        nan[3].y = f64::NAN;
        assert!(matches!(
            reconstruct(&nan, &ReconOptions::default(), &Silent),
            Err(ReconError::NonFinite { index: 3, .. })
        ));
    }
}
