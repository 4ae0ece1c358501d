//! The carcase (thesis alg. 8.2.6, step 1): points, in batches of k, go into faces of the
//! star of v* — for each point the faces at the edge from v* to the star vertex nearest the
//! point, visible with the perpendicular foot inside (footnote 3 of §8.2.3). A face made in
//! the batch takes no second point; points that find no face wait for the completion.
//! The mesh is optimised after each batch.

use rayon::prelude::*;

use crate::geometry::Point;
use crate::mesh::{HalfEdgeId, Mesh};

use super::insert::apply_round;
use super::optimize::{optimize, FlipSession, OptimizeSettings};
use super::oracle::ContactOracle;
use super::progress::Progress;
use super::visibility::{best_among, Placement, Ranking};
use super::KernelError;

/// Runs the carcase over `points` (in order) and returns the points left waiting.
#[allow(clippy::too_many_arguments)]
pub fn build_carcase(
    mesh: &mut Mesh,
    pos: &[Point],
    oracle: &mut ContactOracle,
    star: u32,
    points: &[u32],
    batch: usize,
    settings: OptimizeSettings,
    ranking: Ranking,
    flips: &mut FlipSession,
    progress: &dyn Progress,
) -> Result<(Vec<u32>, u64), KernelError> {
    let mut waiting = Vec::new();
    let mut rounds = 0;
    for (i, chunk) in points.chunks(batch.max(1)).enumerate() {
        rounds += 1;
        // The spokes of v*, found once per batch: v*'s degree grows with the carcase.
        let spokes: Vec<HalfEdgeId> = mesh.outgoing(star).collect();
        let frozen: &Mesh = mesh;
        let frozen_oracle: &ContactOracle = oracle;
        let proposals: Vec<(u32, Option<Placement>)> = chunk
            .par_iter()
            .map(|&p| {
                let pp = &pos[p as usize];
                let nearest = spokes
                    .iter()
                    .map(|&h| ((pos[frozen.target(h) as usize] - pp).norm_squared(), h))
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                let placement = nearest.and_then(|(_, h)| {
                    let faces = [frozen.face_of(h), frozen.face_of(frozen.twin(h))];
                    best_among(frozen, pos, frozen_oracle, faces, p, 1, ranking)
                });
                (p, placement)
            })
            .collect();
        let found: Vec<(u32, Placement)> = proposals
            .iter()
            .filter_map(|&(p, pl)| pl.map(|pl| (p, pl)))
            .collect();
        waiting.extend(
            proposals
                .iter()
                .filter(|(_, pl)| pl.is_none())
                .map(|(p, _)| *p),
        );
        let result = apply_round(mesh, pos, oracle, &found);
        waiting.extend(result.deferred);
        optimize(mesh, pos, oracle, settings, Some(result.dirty_edges), flips)?;
        oracle.refresh_if_stale(mesh, pos)?;
        progress.advance(((i + 1) * batch).min(points.len()) as u64);
    }
    Ok((waiting, rounds))
}
