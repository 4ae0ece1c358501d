//! Repair (beyond the thesis; open problem 8.3.1): take out the points around edges far longer
//! than the sampling there, and insert them again.
//!
//! Insertion plus flips leaves "membranes" on dense scans: a few long triangles spanning a
//! concavity whose points went in elsewhere, over a sheet of the true surface that blocks
//! every flip to the short diagonals (bunny ears: edges 12× the local spacing, Hausdorff 90 ‰).
//! No flip sequence the optimiser can see undoes that, but emptying the region can: every
//! vertex within half an edge length of a long edge is flipped down to degree 3 and removed
//! (each step exact-checked like any flip), then the removed points go back coarse to fine
//! into the faces nearest them, and the region is optimised again.
//!
//! A pass is kept only if it shortens the long edges without raising the criterion's energy;
//! otherwise the mesh is restored, so repair never makes a result worse by either measure and
//! never loses a point. (Shorter edges alone are not enough: on a sphere cut by 40 x-planes
//! re-inserting a cap shortened them but folded the cap, doubling the Hausdorff distance and
//! raising the mean-curvature energy by 19 %.) "Long" is relative to each endpoint's distance
//! to its 8th nearest point, which adapts to varying density.

use crate::geometry::kdtree::KdTree;
use crate::geometry::Point;
use crate::kernel::collinear;
use crate::mesh::{HalfEdgeId, Mesh, VertexId};

use super::completion::complete;
use super::optimize::{flip_is_legal, FlipSession, OptimizeSettings};
use super::oracle::ContactOracle;
use super::reorder::coarse_levels;
use super::visibility::Ranking;
use super::{ReconError, Silent};

/// The neighbour whose distance measures the local spacing.
const SPACING_NEIGHBOUR: usize = 8;
/// An edge is long when it exceeds this many local spacings.
const LONG: f64 = 2.0;
/// An edge's middle is crowded when a point lies within this fraction of its half-length.
const CROWDED: f64 = 0.75;
/// Points taken out per pass: a quarter of them, at most this many. Regions of a few thousand
/// points re-grow well and keep a refused pass cheap on large inputs (bunny00's 37,706
/// vertices: 14.3 ‰ uncapped, 4.0 ‰ at 8,192, 0.96 ‰ at 4,096, 21 ‰ at 2,048; a 100k-point
/// sphere's repair took 29 s instead of 94 s).
const MAX_REGION: usize = 4096;
/// Refused passes after which repair gives up.
const MAX_REFUSED: usize = 3;
/// Repair takes out at most this many times as many points as there are, in all passes:
/// about the cost of two more completions. With one, the budget, not a refusal, ended
/// repair on the bunny's 20k random points while its passes still lowered the energy
/// (51.5 → 49.6 with two; Hausdorff 11.3 → 3.3 ‰) and on a 2k cube (76.7 → 64.1;
/// 39.6 → 33.0 ‰); on the 9 other inputs of the guard suite it changed nothing.
const MAX_WORK: usize = 2;

/// What repair did.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct RepairStats {
    /// Passes kept.
    pub passes: u64,
    /// Points taken out and inserted again in kept passes.
    pub reinserted: u64,
    /// Long edges before and after (see the module doc).
    pub long_edges_before: u64,
    /// Long edges after.
    pub long_edges_after: u64,
}

/// Distance from each point to its 8th nearest other point.
fn local_spacing(pos: &[Point], tree: &KdTree) -> Vec<f64> {
    use rayon::prelude::*;
    pos.par_iter()
        .map(|p| {
            tree.nearest(p, SPACING_NEIGHBOUR + 1)
                .last()
                .map_or(0.0, |d| d.0.sqrt())
        })
        .collect()
}

/// The long edges as (excess length, half-edge), longest excess first: edges longer than
/// `LONG` local spacings whose middle has an input point closer than `CROWDED` half-lengths.
/// The second test spares the edges that are long because the sampling is sparse there, as
/// across a slice stack's end cap, where nothing lies near the middle of an edge; a membrane
/// over a concavity has the concavity's points beneath it.
fn long_edges(
    mesh: &Mesh,
    pos: &[Point],
    tree: &KdTree,
    spacing: &[f64],
) -> Vec<(f64, HalfEdgeId)> {
    use rayon::prelude::*;
    let edges: Vec<HalfEdgeId> = mesh.edges().collect();
    let mut out: Vec<(f64, HalfEdgeId)> = edges
        .par_iter()
        .filter_map(|&h| {
            let (a, b) = (mesh.origin(h), mesh.target(h));
            let (pa, pb) = (pos[a as usize], pos[b as usize]);
            let len = (pa - pb).norm();
            let excess = len - LONG * spacing[a as usize].max(spacing[b as usize]);
            if excess <= 0.0 {
                return None;
            }
            let mid = Point::from((pa.coords + pb.coords) / 2.0);
            let r2 = (CROWDED * len / 2.0).powi(2);
            let crowded = tree
                .nearest(&mid, 3)
                .iter()
                .any(|&(d2, v)| v != a && v != b && d2 < r2);
            crowded.then_some((excess, h))
        })
        .collect();
    out.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    out
}

fn total_excess(edges: &[(f64, HalfEdgeId)]) -> f64 {
    edges.iter().map(|e| e.0).sum()
}

/// Flips `v` down to degree 3 (shortest new edge first, every flip exact-checked) and removes
/// it; false, with only legal flips done, when it cannot be.
fn take_out(mesh: &mut Mesh, pos: &[Point], oracle: &mut ContactOracle, v: VertexId) -> bool {
    while mesh.degree(v) > 3 {
        let best = mesh
            .outgoing(v)
            .filter(|&h| flip_is_legal(mesh, pos, oracle, h))
            .map(|h| {
                let (c, d) = (mesh.opposite(h), mesh.opposite(mesh.twin(h)));
                ((pos[c as usize] - pos[d as usize]).norm_squared(), h)
            })
            .min_by(|x, y| x.0.total_cmp(&y.0));
        let Some((_, h)) = best else {
            return false;
        };
        mesh.flip(h).expect("checked by flip_is_legal");
        oracle.touch(mesh, pos, mesh.face_of(h));
        oracle.touch(mesh, pos, mesh.face_of(mesh.twin(h)));
    }
    let star: Vec<u32> = mesh.star_faces(v).collect();
    let link: Vec<VertexId> = mesh.link(v).collect();
    let [a, b, c] = [0, 1, 2].map(|i| pos[link[i] as usize]);
    if collinear(&a, &b, &c) || !oracle.is_free(pos, [link[0], link[1], link[2]], &star) {
        return false;
    }
    let Ok(r) = mesh.remove_vertex(v) else {
        return false;
    };
    for d in r.dropped {
        oracle.forget(d);
    }
    for (_, new) in r.moved {
        oracle.touch(mesh, pos, new);
    }
    oracle.touch(mesh, pos, r.face);
    true
}

/// The vertices near the long edges without a blocked endpoint, longest first, at most about
/// `budget`.
fn region(
    mesh: &Mesh,
    pos: &[Point],
    tree: &KdTree,
    long: &[(f64, HalfEdgeId)],
    blocked: &[bool],
    budget: usize,
) -> Vec<VertexId> {
    let mut seen = vec![false; pos.len()];
    let mut out = Vec::new();
    for &(_, h) in long {
        let (u, v) = (mesh.origin(h), mesh.target(h));
        if blocked[u as usize] || blocked[v as usize] {
            continue;
        }
        let (a, b) = (pos[u as usize], pos[v as usize]);
        let mid = Point::from((a.coords + b.coords) / 2.0);
        let mut near = tree.within(&mid, 0.5 * (a - b).norm());
        near.extend([u, v]);
        for w in near {
            if !std::mem::replace(&mut seen[w as usize], true) {
                out.push(w);
            }
        }
        if out.len() >= budget {
            break;
        }
    }
    out
}

/// One pass: take out the region's points, put them back. `Ok(None)` when nothing could be
/// taken out; `Err(Unplaced)` when some point found no place again (the caller restores).
fn pass(
    mesh: &mut Mesh,
    pos: &[Point],
    oracle: &mut ContactOracle,
    targets: &[VertexId],
    settings: OptimizeSettings,
    flips: &mut FlipSession,
) -> Result<Option<u64>, ReconError> {
    let mut removed = Vec::new();
    // Blocked vertices may come free once their neighbours are out.
    let mut left: Vec<VertexId> = targets.to_vec();
    loop {
        let before = removed.len();
        left.retain(|&v| {
            if mesh.n_faces() > 4 && take_out(mesh, pos, oracle, v) {
                removed.push(v);
                false
            } else {
                true
            }
        });
        if removed.len() == before || left.is_empty() {
            break;
        }
    }
    if removed.is_empty() {
        return Ok(None);
    }
    let sub: Vec<Point> = removed.iter().map(|&v| pos[v as usize]).collect();
    let groups: Vec<Vec<u32>> = coarse_levels(&sub, 0)
        .into_iter()
        .map(|level| level.into_iter().map(|i| removed[i as usize]).collect())
        .collect();
    complete(
        mesh,
        pos,
        oracle,
        groups,
        settings,
        Ranking::Distance,
        flips,
        &Silent,
    )?;
    Ok(Some(removed.len() as u64))
}

/// Repairs `mesh` (every point of `pos` a vertex) region by region, keeping the passes that
/// shorten the long edges without raising the energy.
pub fn repair(
    mesh: &mut Mesh,
    pos: &[Point],
    oracle: &mut ContactOracle,
    settings: OptimizeSettings,
    flips: &mut FlipSession,
) -> Result<RepairStats, ReconError> {
    let tree = KdTree::new(
        pos.iter()
            .enumerate()
            .map(|(i, p)| (*p, i as u32))
            .collect(),
    );
    let spacing = local_spacing(pos, &tree);
    let mut long = long_edges(mesh, pos, &tree, &spacing);
    let mut out = RepairStats {
        long_edges_before: long.len() as u64,
        long_edges_after: long.len() as u64,
        ..Default::default()
    };
    let budget = (pos.len() / 4).clamp(64, MAX_REGION);
    let mut energy = settings.criterion.energy(mesh, pos);
    // Vertices of regions whose pass was refused: left alone from then on.
    let mut blocked = vec![false; pos.len()];
    let (mut work, mut refused) = (0, 0);
    while work < MAX_WORK * pos.len() && refused < MAX_REFUSED {
        let targets = region(mesh, pos, &tree, &long, &blocked, budget);
        if targets.is_empty() {
            break;
        }
        work += targets.len();
        let (saved_mesh, saved_stats) = (mesh.clone(), flips.stats);
        let kept = match pass(mesh, pos, oracle, &targets, settings, flips) {
            Ok(Some(n)) => {
                let now = long_edges(mesh, pos, &tree, &spacing);
                let e = settings.criterion.energy(mesh, pos);
                let better = total_excess(&now) < total_excess(&long) && e <= energy;
                if better {
                    (long, energy) = (now, e);
                    out.passes += 1;
                    out.reinserted += n;
                }
                better
            }
            Ok(None) | Err(ReconError::Unplaced { .. }) => false,
            Err(e) => return Err(e),
        };
        if !kept {
            refused += 1;
            *mesh = saved_mesh;
            flips.stats = saved_stats;
            for v in targets {
                blocked[v as usize] = true;
            }
            // The oracle saw the refused pass's edits, not the restored mesh.
            oracle.refresh(mesh, pos)?;
        }
    }
    out.long_edges_after = long.len() as u64;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::{blob, random_on_surface};
    use crate::eval::AabbTree;
    use crate::geometry::criteria::test_support::bumpy_mesh;
    use crate::geometry::IndexedMesh;
    use crate::kernel::MeshIndex;
    use crate::recon::{reconstruct, ReconOptions};

    #[test]
    fn taking_out_a_vertex_keeps_the_mesh_embedded_and_the_oracle_current() {
        let (base, pos) = bumpy_mesh();
        let mut removed = 0;
        for v in 0..pos.len() as u32 {
            let mut mesh = base.clone();
            let mut oracle = ContactOracle::new(&mesh, &pos).unwrap();
            if !take_out(&mut mesh, &pos, &mut oracle, v) {
                continue;
            }
            removed += 1;
            mesh.check().unwrap();
            assert!(mesh.is_isolated(v));
            let faces = mesh.faces();
            assert!(MeshIndex::build(&pos, &faces)
                .unwrap()
                .self_intersections()
                .is_empty());
            // The oracle sees exactly the current faces: each is free of all the others.
            for (f, &tri) in faces.iter().enumerate() {
                assert!(
                    oracle.is_free(&pos, tri, &[f as u32]),
                    "vertex {v}, face {f}"
                );
            }
        }
        assert!(removed >= pos.len() / 2, "only {removed} vertices came out");
    }

    /// Largest and mean distance from the face centroids of `mesh` to `truth`.
    fn centroid_distances(mesh: &IndexedMesh, truth: &IndexedMesh) -> (f64, f64) {
        let tree = AabbTree::new(truth);
        let d: Vec<f64> = mesh
            .faces
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|v| mesh.vertices[v as usize].coords);
                tree.distance(&Point::from((a + b + c) / 3.0)).unwrap()
            })
            .collect();
        let max = d.iter().copied().fold(0.0, f64::max);
        (max, d.iter().sum::<f64>() / d.len() as f64)
    }

    #[test]
    fn repair_shortens_long_edges_and_brings_the_mesh_closer() {
        // A sample on which repair keeps a pass (seed 5's did until the completion's site
        // search changed; it now needs none).
        let truth = blob(5);
        let pts = random_on_surface(&truth, 1500, 6);
        // One start each, so the repair is all that differs.
        let single = ReconOptions {
            starts: 1,
            ..ReconOptions::default()
        };
        let plain = ReconOptions {
            repair: false,
            ..single
        };
        let without = reconstruct(&pts, &plain, &Silent).unwrap();
        let with = reconstruct(&pts, &single, &Silent).unwrap();
        let r = with.report.repair;
        assert!(r.passes > 0 && r.reinserted > 0, "{r:?}");
        assert!(r.long_edges_after < r.long_edges_before, "{r:?}");
        assert_eq!(with.mesh.vertices.len(), pts.len());
        assert!(with.report.energy_after <= without.report.energy_after * (1.0 + 1e-12));
        let (max0, mean0) = centroid_distances(&without.mesh, &truth);
        let (max1, mean1) = centroid_distances(&with.mesh, &truth);
        assert!(
            max1 <= max0 && mean1 < mean0,
            "repair {max1} / {mean1} vs plain {max0} / {mean0}"
        );
    }
}
