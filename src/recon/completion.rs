//! Completion (thesis alg. 8.2.6, step 2): the waiting points go into visible faces of the
//! star of their nearest mesh vertex, chosen by the visibility kinds of §8.2.3 in order
//! (perpendicular foot inside, all new triangles acute, least summed distance). Where the
//! thesis gives up — no visible face in that star — the search widens: the stars of the
//! nearest dozen vertices, then every face within growing distance (Embree boxes). Rounds:
//! all waiting points search in parallel against the frozen mesh, then are applied in order;
//! the mesh is optimised after each round.

use rayon::prelude::*;

use crate::geometry::kdtree::KdTree;
use crate::geometry::Point;
use crate::mesh::Mesh;

use super::insert::apply_round;
use super::optimize::{optimize, FlipSession, OptimizeSettings};
use super::oracle::ContactOracle;
use super::progress::Progress;
use super::visibility::{best_among, Placement, Ranking};
use super::ReconError;

/// Vertices whose stars the widened search looks at.
const WIDE_STARS: usize = 12;

fn inserted_vertices(mesh: &Mesh, pos: &[Point]) -> KdTree {
    KdTree::new(
        (0..mesh.n_vertices() as u32)
            .filter(|&v| !mesh.is_isolated(v))
            .map(|v| (pos[v as usize], v))
            .collect(),
    )
}

fn find_site(
    mesh: &Mesh,
    pos: &[Point],
    oracle: &ContactOracle,
    tree: &KdTree,
    p: u32,
    ranking: Ranking,
) -> Option<Placement> {
    let pp = &pos[p as usize];
    let near = tree.nearest(pp, WIDE_STARS);
    let (d2, v) = *near.first()?;
    if let Some(pl) = best_among(mesh, pos, oracle, mesh.star_faces(v), p, 3, ranking) {
        return Some(pl);
    }
    let mut faces: Vec<u32> = near[1..]
        .iter()
        .flat_map(|&(_, w)| mesh.star_faces(w))
        .collect();
    faces.sort_unstable();
    faces.dedup();
    if let Some(pl) = best_among(mesh, pos, oracle, faces.iter().copied(), p, 3, ranking) {
        return Some(pl);
    }
    // Faces by distance: all within r, r growing; only faces of the current mesh count.
    let mut r = 2.0 * d2.sqrt().max(f64::MIN_POSITIVE);
    for _ in 0..4 {
        let d = nalgebra::Vector3::repeat(r);
        let mut cands = Vec::new();
        oracle.faces_near(&(pp - d), &(pp + d), &mut cands);
        cands.retain(|&f| (f as usize) < mesh.n_faces());
        if let Some(pl) = best_among(mesh, pos, oracle, cands, p, 3, ranking) {
            return Some(pl);
        }
        r *= 3.0;
    }
    None
}

/// Inserts every point of `groups`, group after group (a point that fits nowhere yet moves
/// on to the next group), or fails naming the points that fit nowhere at the end.
#[allow(clippy::too_many_arguments)]
pub fn complete(
    mesh: &mut Mesh,
    pos: &[Point],
    oracle: &mut ContactOracle,
    groups: Vec<Vec<u32>>,
    settings: OptimizeSettings,
    ranking: Ranking,
    flips: &mut FlipSession,
    progress: &dyn Progress,
) -> Result<u64, ReconError> {
    let n_groups = groups.len();
    let mut rounds = 0;
    let mut placed_total = 0u64;
    let mut waiting: Vec<u32> = Vec::new();
    for (g, group) in groups.into_iter().enumerate() {
        waiting.extend(group);
        while !waiting.is_empty() {
            rounds += 1;
            oracle.refresh(mesh, pos)?;
            let tree = inserted_vertices(mesh, pos);
            let frozen: &Mesh = mesh;
            let frozen_oracle: &ContactOracle = oracle;
            let found: Vec<(u32, Option<Placement>)> = waiting
                .par_iter()
                .map(|&p| (p, find_site(frozen, pos, frozen_oracle, &tree, p, ranking)))
                .collect();
            let nowhere: Vec<u32> = found
                .iter()
                .filter(|f| f.1.is_none())
                .map(|f| f.0)
                .collect();
            let proposals: Vec<(u32, Placement)> = found
                .iter()
                .filter_map(|&(p, pl)| pl.map(|pl| (p, pl)))
                .collect();
            let result = apply_round(mesh, pos, oracle, &proposals);
            if result.placed.is_empty() {
                if g + 1 == n_groups {
                    return Err(ReconError::Unplaced {
                        points: nowhere.iter().map(|&p| p as usize).collect(),
                    });
                }
                break; // the next, finer group may open the way
            }
            placed_total += result.placed.len() as u64;
            optimize(mesh, pos, oracle, settings, Some(result.dirty_edges), flips)
                .map_err(ReconError::from)?;
            // Points that found nothing may see a face once their neighbours are in.
            waiting = result.deferred;
            waiting.extend(nowhere);
            progress.advance(placed_total);
        }
    }
    Ok(rounds)
}
