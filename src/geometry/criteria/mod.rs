//! Discrete curvature criteria of the thesis, ch. 7 (and DESIGN.md): energies a triangulation
//! of fixed points is optimised against by edge flips. Each criterion knows its total energy
//! and the O(1) change one flip would make, computed without touching the mesh, so the flip
//! drivers (EFA, MEFA) stay independent of any one criterion.

mod abn;
mod area;
mod cone;
mod edge_terms;
mod mean;
pub mod memo;
mod tight;

pub use abn::AngleBetweenNormals;
pub use area::Area;
pub use cone::cone_curvature;
pub use mean::MeanCurvature;
pub use memo::DeltaMemo;
pub use tight::TightCurvature;

use crate::geometry::Point;
use crate::mesh::{HalfEdgeId, Mesh};

/// An energy on closed triangle meshes with a local flip delta.
pub trait FlipCriterion: Sync + Send {
    /// The name used on the command line and in reports.
    fn name(&self) -> &'static str;
    /// The energy of the whole mesh.
    fn energy(&self, mesh: &Mesh, pos: &[Point]) -> f64;
    /// Energy after flipping the edge of `h` minus energy before, from the faces around it.
    /// Only meaningful when `mesh.can_flip(h)`.
    fn flip_delta(&self, mesh: &Mesh, pos: &[Point], h: HalfEdgeId) -> f64;
    /// The same value, taking what it can of the mesh as it is from `memo`: the flip search
    /// evaluates many overlapping flips. Criteria without such terms ignore the memo.
    fn flip_delta_memo(
        &self,
        mesh: &Mesh,
        pos: &[Point],
        h: HalfEdgeId,
        memo: &mut DeltaMemo,
    ) -> f64 {
        let _ = memo;
        self.flip_delta(mesh, pos, h)
    }
    /// An upper bound on how much flipping the edge of `h` can lower the energy, where the
    /// criterion has a cheap one: the flip search then skips last flips that cannot gain
    /// enough, without evaluating them.
    fn flip_gain_bound(
        &self,
        mesh: &Mesh,
        pos: &[Point],
        h: HalfEdgeId,
        memo: &mut DeltaMemo,
    ) -> Option<f64> {
        let _ = (mesh, pos, h, memo);
        None
    }
    /// A value never above what [`flip_delta_memo`](Self::flip_delta_memo) returns (its
    /// rounding included), cheaper to compute, where the criterion has one: the flip search
    /// then refuses most last flips without computing their deltas. It may stop early, with a
    /// value of at least `enough`, once part of its sum shows that the bound reaches it.
    /// `gain` is the flip's [`flip_gain_bound`](Self::flip_gain_bound), where the caller
    /// has it (the search has just read it), so that it need not be found again.
    fn flip_delta_at_least(
        &self,
        mesh: &Mesh,
        pos: &[Point],
        h: HalfEdgeId,
        memo: &mut DeltaMemo,
        enough: f64,
        gain: Option<f64>,
    ) -> Option<f64> {
        let _ = (mesh, pos, h, memo, enough, gain);
        None
    }
    /// [`flip_gain_bound`](Self::flip_gain_bound) of each edge of the quadrilateral as it
    /// will be once `h` is flipped, in the order `[next(h), prev(h), next(twin), prev(twin)]`
    /// of the flipped mesh, with the same bits; `None` where the criterion has no bound.
    /// Read from what the last delta, [`flip_delta_memo`](Self::flip_delta_memo) of `h`,
    /// computed, so the search can see that no last flip after `h` can win without making
    /// `h`.
    fn gain_bounds_after_flip(
        &self,
        mesh: &Mesh,
        pos: &[Point],
        h: HalfEdgeId,
        memo: &mut DeltaMemo,
    ) -> Option<[f64; 4]> {
        let _ = (mesh, pos, h, memo);
        None
    }
}

/// The criterion choices a user has.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Criterion {
    /// Σ_e |β_e|·‖e‖: discrete total absolute mean curvature.
    Mean,
    /// Σ_v (K⁺ + K⁻): total absolute Gaussian curvature (tight triangulations).
    Tight,
    /// Σ_f area.
    Area,
    /// Σ_e |β_e|: angles between normals.
    Abn,
}

impl Criterion {
    /// All criteria, in the order reports list them.
    pub const ALL: [Criterion; 4] = [
        Criterion::Mean,
        Criterion::Tight,
        Criterion::Area,
        Criterion::Abn,
    ];

    /// The criterion's implementation.
    pub fn get(self) -> &'static dyn FlipCriterion {
        match self {
            Criterion::Mean => &MeanCurvature,
            Criterion::Tight => &TightCurvature,
            Criterion::Area => &Area,
            Criterion::Abn => &AngleBetweenNormals,
        }
    }

    /// Parses a command-line name.
    pub fn parse(s: &str) -> Option<Criterion> {
        Criterion::ALL.into_iter().find(|c| c.get().name() == s)
    }
}

/// The unnormalised normal of triangle `a b c` (its length is twice the area).
///
/// Computed from the corner opposite the longest edge, so the result does not depend on which
/// corner a face lists first: for the slivers slice data produces (three nearly collinear
/// points of one cross-section) the naive `(b − a) × (c − a)` can point almost anywhere
/// depending on the rotation, which made energies, and so EFA/MEFA decisions, depend on the
/// mesh's internal layout.
pub fn normal(a: &Point, b: &Point, c: &Point) -> nalgebra::Vector3<f64> {
    let (ab, bc, ca) = (
        (b - a).norm_squared(),
        (c - b).norm_squared(),
        (a - c).norm_squared(),
    );
    if bc >= ab && bc >= ca {
        (b - a).cross(&(c - a))
    } else if ca >= ab {
        (c - b).cross(&(a - b))
    } else {
        (a - c).cross(&(b - c))
    }
}

/// The angle between two vectors in [0, π], robust for nearly parallel ones.
pub fn angle_between(u: &nalgebra::Vector3<f64>, v: &nalgebra::Vector3<f64>) -> f64 {
    u.cross(v).norm().atan2(u.dot(v))
}

/// The sine of [`angle_between`], never above the angle itself, and without its arctangent
/// (an eighth of a large optimisation's time).
pub fn sine_between(u: &nalgebra::Vector3<f64>, v: &nalgebra::Vector3<f64>) -> f64 {
    let (y, x) = (u.cross(v).norm(), u.dot(v));
    // Where the squares overflow or vanish the bound is 0, still a bound.
    let r = (x * x + y * y).sqrt();
    if r > 0.0 {
        y / r
    } else {
        0.0
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    use super::*;

    /// The regular octahedron: vertices ±e_i, eight outward faces.
    pub fn octahedron() -> (Vec<Point>, [[u32; 3]; 8]) {
        let pos = (0..6)
            .map(|i| {
                let mut p = Point::origin();
                p[i / 2] = if i % 2 == 0 { 1.0 } else { -1.0 };
                p
            })
            .collect();
        let faces = [
            [0, 2, 4],
            [2, 1, 4],
            [1, 3, 4],
            [3, 0, 4],
            [2, 0, 5],
            [1, 2, 5],
            [3, 1, 5],
            [0, 3, 5],
        ];
        (pos, faces)
    }

    /// An irregular closed mesh: an octahedron with its vertices pushed about, split a few
    /// times, so every flip delta has non-trivial neighbours.
    pub fn bumpy_mesh() -> (Mesh, Vec<Point>) {
        let mut pos = vec![
            Point::new(1.1, 0.1, 0.0),
            Point::new(-0.9, 0.05, 0.1),
            Point::new(0.0, 1.2, -0.1),
            Point::new(0.1, -1.0, 0.0),
            Point::new(0.05, 0.0, 0.8),
            Point::new(-0.1, 0.1, -1.3),
        ];
        let (_, faces) = octahedron();
        let extra = [
            Point::new(0.7, 0.7, 0.6),
            Point::new(-0.6, -0.5, -0.7),
            Point::new(0.5, -0.6, -0.4),
            Point::new(-0.5, 0.6, 0.7),
        ];
        let mut mesh = Mesh::from_faces(pos.len() + extra.len(), &faces).unwrap();
        for (i, p) in extra.iter().enumerate() {
            pos.push(*p);
            let f = [0u32, 6, 7, 1][i];
            mesh.split_face(f, (6 + i) as u32).unwrap();
        }
        (mesh, pos)
    }

    /// Checks that `flip_delta_at_least`, whether it stops early or not, is never above
    /// `flip_delta_memo`, on the bumpy mesh (large angles) and on a fine one round a sphere
    /// (small angles, where the bound must be close, or the search gains nothing from it,
    /// except where a flip folds its quadrilateral); returns the median gap on the fine one
    /// relative to the terms the flip changes, before and after.
    pub fn delta_at_least_is_a_bound(c: &dyn FlipCriterion) -> f64 {
        let (mut mesh, mut pos) = bumpy_mesh();
        let mut memo = DeltaMemo::new();
        let check = |mesh: &Mesh, pos: &[Point], memo: &mut DeltaMemo| {
            let mut gaps = Vec::new();
            for h in mesh.edges().filter(|&h| mesh.can_flip(h)) {
                let exact = c.flip_delta_memo(mesh, pos, h, memo);
                let at_least = c.flip_delta_at_least(mesh, pos, h, memo, f64::INFINITY, None);
                let at_least = at_least.expect("a bound");
                assert!(at_least <= exact, "edge {h}: {at_least} > {exact}");
                // Stopped as early as it may: after the new edge's term.
                let early = c.flip_delta_at_least(mesh, pos, h, memo, f64::NEG_INFINITY, None);
                assert!(early.unwrap() <= at_least, "edge {h}");
                // The terms before and after: Σ after = delta + Σ before.
                let before = c.flip_gain_bound(mesh, pos, h, memo).expect("a bound");
                // With the gain bound given, summed in the search's order.
                let given = c.flip_delta_at_least(mesh, pos, h, memo, f64::INFINITY, Some(before));
                assert!(given.unwrap() <= exact, "edge {h}");
                gaps.push((exact - at_least) / (exact + 2.0 * before));
            }
            gaps.sort_by(f64::total_cmp);
            gaps[gaps.len() / 2]
        };
        for _ in 0..3 {
            check(&mesh, &pos, &mut memo);
            for h in (0..mesh.n_halfedges() as u32).step_by(5) {
                let _ = mesh.flip(h);
            }
        }
        // Every face of the octahedron cut into 8 × 8 and pushed out to the unit sphere: its
        // grid points are integer combinations of the corners, so they are found again exactly.
        let (corners, faces) = octahedron();
        let n = 8i64;
        let mut index = std::collections::HashMap::new();
        let mut tris = Vec::new();
        pos.clear();
        for face in faces {
            let [a, b, c] = face.map(|v| corners[v as usize].coords.map(|x| x as i64));
            let mut id = |i: i64, j: i64| {
                let key = a * (n - i - j) + b * i + c * j;
                *index.entry(key).or_insert_with(|| {
                    pos.push(Point::from(key.map(|x| x as f64).normalize()));
                    pos.len() as u32 - 1
                })
            };
            for i in 0..n {
                for j in 0..n - i {
                    tris.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
                    if i + j + 1 < n {
                        tris.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
                    }
                }
            }
        }
        let mesh = Mesh::from_faces(pos.len(), &tris).unwrap();
        let mut memo = DeltaMemo::new();
        check(&mesh, &pos, &mut memo)
    }

    /// Checks `flip_delta` against recomputing the whole energy, for every flippable edge.
    pub fn delta_matches_energy(c: &dyn FlipCriterion) {
        let (mesh, pos) = bumpy_mesh();
        let before = c.energy(&mesh, &pos);
        let mut tested = 0;
        for h in mesh.edges().collect::<Vec<_>>() {
            if !mesh.can_flip(h) {
                continue;
            }
            let delta = c.flip_delta(&mesh, &pos, h);
            let mut flipped = mesh.clone();
            flipped.flip(h).unwrap();
            let after = c.energy(&flipped, &pos);
            assert!(
                (after - before - delta).abs() < 1e-9 * (1.0 + before.abs()),
                "{}: edge {h}: delta {delta} but energy changed by {}",
                c.name(),
                after - before
            );
            tested += 1;
        }
        assert!(tested > 10);
    }
}
