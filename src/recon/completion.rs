//! Completion (thesis alg. 8.2.6, step 2): the waiting points go into visible faces of the
//! star of their nearest mesh vertex, chosen by the visibility kinds of §8.2.3 in order
//! (perpendicular foot inside, all new triangles acute, least summed distance). Where the
//! thesis gives up — no visible face in that star — the search widens: the stars of the
//! nearest dozen vertices, then every face within growing distance (Embree boxes). Where
//! it would settle for a face whose triangle does not contain the point's foot, a closer
//! face that does is preferred (beyond the thesis; see [`squarely_closer`]). Rounds:
//! all waiting points search in parallel against the frozen mesh, then are applied in order;
//! the mesh is optimised after each round. A round rebuilds nothing over the whole mesh
//! unless much of it changed (the oracle's snapshot when stale, the vertex tree when it
//! doubled), so a repair pass's small rounds cost what their points cost.

use rayon::prelude::*;

use crate::geometry::morton::space_order;
use crate::geometry::Point;
use crate::kernel::Triangle;
use crate::mesh::Mesh;

use super::insert::apply_round;
use super::mesh_vertices::MeshVertices;
use super::optimize::{optimize, FlipSession, OptimizeSettings};
use super::oracle::ContactOracle;
use super::progress::Progress;
use super::visibility::{ranked_sites, Placement, Ranking, SiteSearch};
use super::ReconError;

/// Vertices whose stars the widened search looks at.
const WIDE_STARS: usize = 12;

fn find_site(
    mesh: &Mesh,
    pos: &[Point],
    oracle: &ContactOracle,
    tree: &MeshVertices,
    p: u32,
    ranking: Ranking,
) -> Option<Placement> {
    let pp = &pos[p as usize];
    let near = tree.nearest(pp, WIDE_STARS);
    let (d2, v) = *near.first()?;
    let mut search = SiteSearch::new(mesh, pos, oracle, p);
    let mut best = search.best_among(mesh.star_faces(v), 3, ranking);
    if best.is_none_or(|b| b.kind > 1) {
        let mut faces: Vec<u32> = near[1..]
            .iter()
            .flat_map(|&(_, w)| mesh.star_faces(w))
            .collect();
        faces.sort_unstable();
        faces.dedup();
        // With a site in hand, only a kind-1 face is worth the exact tests.
        let max_kind = if best.is_some() { 1 } else { 3 };
        let wide = search.best_among(faces, max_kind, ranking);
        best = better(best, wide, ranking);
    }
    if let Some(b) = best {
        if b.kind > 1 {
            let closer = squarely_closer(mesh, pos, oracle, &mut search, p, &b, ranking);
            best = better(best, closer, ranking);
        }
        return best;
    }
    // Faces by distance: all within r, r growing; only faces of the current mesh count.
    let mut r = 2.0 * d2.sqrt().max(f64::MIN_POSITIVE);
    for _ in 0..4 {
        let cands = faces_within(mesh, pos, oracle, pp, r);
        if let Some(pl) = search.best_among(cands, 3, ranking) {
            return Some(pl);
        }
        r *= 3.0;
    }
    None
}

/// The better of two optional placements (`a` on a tie).
fn better(a: Option<Placement>, b: Option<Placement>, ranking: Ranking) -> Option<Placement> {
    match (a, b) {
        (Some(x), Some(y)) if y.better_than(&x, ranking) => Some(y),
        (None, y) => y,
        (x, _) => x,
    }
}

/// A face closer to `p` than `found` whose triangle contains the foot of `p` (kind 1), if
/// one is free: the nearest vertices' stars can miss the face a point lies on. On a flat
/// region, the triangle under a point often has none of the point's nearest vertices as a
/// corner, and the stars then offer only faces beside it, from which the point's new
/// triangles fold back over the face it lies on (a rotated cube's 2k random points: 1,620
/// such placements, a fold for most, where a free kind-1 face lay within 1e-16).
fn squarely_closer(
    mesh: &Mesh,
    pos: &[Point],
    oracle: &ContactOracle,
    search: &mut SiteSearch,
    p: u32,
    found: &Placement,
    ranking: Ranking,
) -> Option<Placement> {
    let cands = faces_within(mesh, pos, oracle, &pos[p as usize], found.distance);
    let mut sites = ranked_sites(mesh, pos, cands, p, 1, ranking);
    sites.retain(|s| s.distance < found.distance);
    search.first_free(&sites)
}

/// The faces of the current mesh whose boxes meet the cube of half-side `r` about `p`, by
/// id: exactly those, whatever the oracle's index returns beyond them and in whatever
/// order, so that the choice among them is the mesh's alone.
fn faces_within(mesh: &Mesh, pos: &[Point], oracle: &ContactOracle, p: &Point, r: f64) -> Vec<u32> {
    let d = nalgebra::Vector3::repeat(r);
    let (lo, hi) = (p - d, p + d);
    let mut cands = Vec::new();
    oracle.faces_near(&lo, &hi, &mut cands);
    cands.retain(|&f| {
        (f as usize) < mesh.n_faces() && {
            let (a, b) = Triangle::from_ids(pos, mesh.face(f)).bounding_box();
            (0..3).all(|k| a[k] <= hi[k] && b[k] >= lo[k])
        }
    });
    cands.sort_unstable();
    cands.dedup();
    cands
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
    let mut tree = MeshVertices::new(mesh, pos);
    for (g, group) in groups.into_iter().enumerate() {
        waiting.extend(group);
        while !waiting.is_empty() {
            rounds += 1;
            oracle.refresh_if_stale(mesh, pos)?;
            let frozen: &Mesh = mesh;
            let frozen_oracle: &ContactOracle = oracle;
            // Searched in space order, for the caches; applied in the order given.
            let order = space_order(pos, waiting.iter().copied());
            let sites: Vec<Option<Placement>> = order
                .par_iter()
                .map(|&i| find_site(frozen, pos, frozen_oracle, &tree, waiting[i], ranking))
                .collect();
            let mut found: Vec<(u32, Option<Placement>)> =
                waiting.iter().map(|&p| (p, None)).collect();
            for (&i, site) in order.iter().zip(sites) {
                found[i].1 = site;
            }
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
            tree.add(pos, &result.placed);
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
