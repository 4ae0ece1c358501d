//! The long edges repair goes after ([`super::repair`]): edges longer than `LONG` times the
//! sampling at their ends, of four kinds ([`Target`]).
//!
//! A repair pass changes a region of a few thousand points, and on a large input most long
//! edges lie elsewhere: a dense slice stack of 286k points has 72k of them, every edge across
//! a slice gap. Finding them all again after each pass was a third of repair's time there,
//! so [`Long::after`] finds again only the edges at the vertices the pass touched and keeps
//! the rest, and each point's nearest neighbours are found once ([`Sampling`]). Both give
//! the list a search from scratch would give, in the same order.

use rayon::prelude::*;

use crate::geometry::kdtree::KdTree;
use crate::geometry::Point;
use crate::mesh::{HalfEdgeId, Mesh, VertexId};

use super::far_faces::far_faces;
use super::pieces::Pieces;

/// The neighbour whose distance measures the local spacing.
pub(super) const SPACING_NEIGHBOUR: usize = 8;
/// An edge is long when it exceeds this many local spacings.
const LONG: f64 = 2.0;
/// A point is near an edge's middle within this fraction of its half-length.
const CROWDED: f64 = 0.75;
/// A point lies in a face's plane when closer to it than this fraction of the edge length:
/// rounding, on planes that are flat only to rounding (a tilted cube: 1e-16).
const FLAT: f64 = 1e-9;

/// What repair knows of the input points: a k-d tree over them, and for each point its
/// `SPACING_NEIGHBOUR` nearest others and the distance to the last of them (its local
/// spacing, which adapts "long" to varying density).
pub(super) struct Sampling {
    pub(super) tree: KdTree,
    /// The `stride` nearest points of each point (itself first), as the tree gives them:
    /// `SPACING_NEIGHBOUR + 1`, or all when there are fewer points.
    near: Vec<u32>,
    stride: usize,
    spacing: Vec<f64>,
}

impl Sampling {
    pub(super) fn over(pos: &[Point]) -> Sampling {
        let tree = KdTree::over(pos);
        let stride = (SPACING_NEIGHBOUR + 1).min(pos.len());
        // Written in place: a list per point would hold ~170 bytes a point at once.
        let mut near = vec![0; stride * pos.len()];
        let spacing = near
            .par_chunks_mut(stride.max(1))
            .zip(pos.par_iter())
            .map(|(out, p)| {
                let nearest = tree.nearest(p, stride);
                assert_eq!(
                    nearest.len(),
                    stride,
                    "the tree gives every point's nearest"
                );
                for (o, &(_, w)) in out.iter_mut().zip(&nearest) {
                    *o = w;
                }
                nearest.last().map_or(0.0, |d| d.0.sqrt())
            })
            .collect();
        Sampling {
            tree,
            near,
            stride,
            spacing,
        }
    }

    /// The number of points.
    pub(super) fn len(&self) -> usize {
        self.spacing.len()
    }

    /// The distance from `v` to its `SPACING_NEIGHBOUR`th nearest other point.
    pub(super) fn spacing(&self, v: VertexId) -> f64 {
        self.spacing[v as usize]
    }

    /// The length beyond which an edge from `a` to `b` is long: `LONG` times the coarser
    /// local spacing of its ends.
    pub(super) fn long_beyond(&self, a: VertexId, b: VertexId) -> f64 {
        LONG * self.spacing(a).max(self.spacing(b))
    }

    /// `v`'s nearest points, `v` itself among them.
    pub(super) fn near(&self, v: VertexId) -> &[u32] {
        let from = v as usize * self.stride;
        &self.near[from..from + self.stride]
    }
}

/// Which long edges a repair pass goes after.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Target {
    /// Long edges whose middle has an input point closer than `CROWDED` half-lengths, off
    /// the plane of one of the edge's faces: a membrane over a concavity has the
    /// concavity's points beneath it. The test spares the edges that are long because the
    /// sampling is sparse there, as across a slice stack's end cap, where nothing lies near
    /// the middle of an edge, and the slivers of a region flat to rounding, where the
    /// points lie in the faces' planes.
    Membrane,
    /// Long edges with nothing near their middle that are also more than `LONG` times the
    /// median edge at each endpoint: a bridge from one sheet of the surface to another
    /// across the gap between them (bunny00's vertices: six edges 4× the median between
    /// the two sides of a fold, the whole Hausdorff distance, 19.9 ‰). Across a slice gap
    /// or an end cap, edges that long are the rule at their endpoints, not the exception.
    Bridge,
    /// Long edges at a stray point: one connected to none of its `SPACING_NEIGHBOUR` nearest
    /// points. It went in early, into a face far away, before its neighbours were in, and
    /// stayed: on a triceratops cut by 40 z-planes one point at a foot was the apex of three
    /// triangles 1.9 units long (7 local spacings) down to the other foot, which made the
    /// whole Hausdorff distance (44 ‰). Its pass takes out that point alone and puts it
    /// back, now beside its neighbours (29 ‰); if it cannot come out alone, its mesh
    /// neighbours come out first.
    Stray,
    /// Bridges that separate the mesh, and the piece hanging on them ([`super::pieces`]):
    /// its pass takes the piece out whole and grows it back front by front from where it
    /// meets the rest, so that it does not regrow across the gap.
    Hanging,
    /// Not edges but faces: those far from every point ([`super::far_faces`]), each listed
    /// by its first half-edge. Their passes regrow front by front, as hanging pieces do.
    Far,
}

/// Whether none of `v`'s mesh neighbours is among its `SPACING_NEIGHBOUR` nearest points,
/// and its faces and those points are not all in one plane.
///
/// In a region flat to rounding every triangulation is as close to the points, so a point
/// whose star lies flat among its neighbours is where it belongs however it is joined: on a
/// cube's 31 × 31 face grids the carcase's slivers made 6,594 stray-point edges and five
/// refused passes, 17 s of a 30 s reconstruction, around an exact mesh.
pub(super) fn is_stray(mesh: &Mesh, pos: &[Point], sampling: &Sampling, v: VertexId) -> bool {
    let near = sampling.near(v);
    !mesh.outgoing(v).any(|h| near.contains(&mesh.target(h))) && !lies_flat(mesh, pos, near, v)
}

/// Whether `v`'s faces and the points `near` all lie in one plane, to rounding.
fn lies_flat(mesh: &Mesh, pos: &[Point], near: &[u32], v: VertexId) -> bool {
    let p = pos[v as usize];
    mesh.star_faces(v).all(|f| {
        let [a, b, c] = mesh.face(f).map(|w| pos[w as usize]);
        let n = (b - a).cross(&(c - a));
        let size = (b - a).norm().max((c - a).norm()).max((c - b).norm());
        near.iter().all(|&w| {
            let d = pos[w as usize] - p;
            (d.dot(&n)).abs() <= FLAT * (d.norm() + size) * n.norm()
        })
    })
}

/// The long edges of one kind, and for hanging pieces the pieces they hang on.
pub(super) struct Long {
    /// (Excess length, half-edge), longest excess first; each edge by its smaller
    /// half-edge, as [`Mesh::edges`] gives it (for `Target::Far`: excess distance, each
    /// face by its first half-edge).
    pub(super) edges: Vec<(f64, HalfEdgeId)>,
    /// For `Target::Hanging`: the mesh cut at every bridge. It stays valid as long as the
    /// mesh it was cut from: a refused pass restores that mesh, ids included.
    pub(super) pieces: Option<Pieces>,
}

impl Long {
    /// The long edges of `target`'s kind in `mesh`: edges longer than `LONG` local spacings
    /// that pass `target`'s test.
    pub(super) fn find(mesh: &Mesh, pos: &[Point], sampling: &Sampling, target: Target) -> Long {
        if target == Target::Far {
            return Long::from_found(mesh, far_faces(mesh, pos, sampling), target);
        }
        let edges: Vec<HalfEdgeId> = mesh.edges().collect();
        let found = edges
            .par_iter()
            .filter_map(|&h| excess(mesh, pos, sampling, target, h).map(|x| (x, h)))
            .collect();
        Long::from_found(mesh, found, target)
    }

    /// The long edges of `mesh` as it is after a pass, `self` being those of `before`, the
    /// mesh before it: an edge can change kind only where a face at one of its ends
    /// changed, so only the edges at such vertices are tested again. Hanging pieces depend
    /// on the whole mesh, so that kind is found from scratch, and so are far faces, whose
    /// passes are few.
    pub(super) fn after(
        &self,
        before: &Mesh,
        mesh: &Mesh,
        pos: &[Point],
        sampling: &Sampling,
        target: Target,
    ) -> Long {
        if matches!(target, Target::Hanging | Target::Far) {
            return Long::find(mesh, pos, sampling, target);
        }
        let touched = mesh.changed_vertices(before);
        let untouched = |v: VertexId| !touched[v as usize];
        let mut found: Vec<(f64, HalfEdgeId)> = self
            .edges
            .iter()
            .filter(|&&(_, h)| untouched(before.origin(h)) && untouched(before.target(h)))
            .copied()
            .collect();
        let again = mesh.edges_at(&touched);
        found.par_extend(
            again
                .par_iter()
                .filter_map(|&h| excess(mesh, pos, sampling, target, h).map(|x| (x, h))),
        );
        Long::from_found(mesh, found, target)
    }

    fn from_found(mesh: &Mesh, mut found: Vec<(f64, HalfEdgeId)>, target: Target) -> Long {
        let pieces = (target == Target::Hanging).then(|| {
            let pieces = Pieces::cut(mesh, found.iter().map(|e| e.1));
            found.retain(|e| pieces.hanging(mesh, e.1).is_some());
            pieces
        });
        found.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        Long {
            edges: found,
            pieces,
        }
    }
}

/// How much longer than `LONG` local spacings the edge of `h` is, if it is and it passes
/// `target`'s test.
fn excess(
    mesh: &Mesh,
    pos: &[Point],
    sampling: &Sampling,
    target: Target,
    h: HalfEdgeId,
) -> Option<f64> {
    let (a, b) = (mesh.origin(h), mesh.target(h));
    let (pa, pb) = (pos[a as usize], pos[b as usize]);
    let len = (pa - pb).norm();
    let excess = len - sampling.long_beyond(a, b);
    if excess <= 0.0 {
        return None;
    }
    // The input points near the edge's middle (its endpoints aside).
    let crowding = || -> Vec<Point> {
        let mid = Point::from((pa.coords + pb.coords) / 2.0);
        let r2 = (CROWDED * len / 2.0).powi(2);
        sampling
            .tree
            .nearest(&mid, 3)
            .iter()
            .filter(|&&(d2, v)| v != a && v != b && d2 < r2)
            .map(|&(_, v)| pos[v as usize])
            .collect()
    };
    let hit = match target {
        Target::Stray => is_stray(mesh, pos, sampling, a) || is_stray(mesh, pos, sampling, b),
        Target::Membrane => {
            let planes = [h, mesh.twin(h)].map(|g| {
                let [p, q, r] = mesh.face(mesh.face_of(g)).map(|v| pos[v as usize]);
                (p, (q - p).cross(&(r - p)).normalize())
            });
            // A point in the planes of both faces at the edge is on a region flat to
            // rounding, where every triangulation is as close to the points: no target.
            crowding().iter().any(|w| {
                planes
                    .iter()
                    .any(|(p, n)| (w - p).dot(n).abs() > FLAT * len)
            })
        }
        Target::Far => unreachable!("far faces are found by face"),
        Target::Bridge | Target::Hanging => {
            crowding().is_empty()
                && [a, b]
                    .into_iter()
                    .all(|v| len > LONG * median_edge(mesh, pos, v))
        }
    };
    hit.then_some(excess)
}

/// The median length of the edges at `v`.
fn median_edge(mesh: &Mesh, pos: &[Point], v: VertexId) -> f64 {
    let p = pos[v as usize];
    let mut lens: Vec<f64> = mesh
        .outgoing(v)
        .map(|h| (pos[mesh.target(h) as usize] - p).norm())
        .collect();
    let mid = lens.len() / 2;
    *lens.select_nth_unstable_by(mid, f64::total_cmp).1
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::data::{blob, random_on_surface, tilt};
    use crate::recon::{reconstruct, ReconOptions, Silent};

    /// A closed tube of `rings` rings of 12 points, 6 apart, with fan caps: the band edges
    /// are long (the 8th neighbour of a rim point is 1.73 away) and nothing lies near their
    /// middles.
    pub(in crate::recon) fn tube(rings: usize) -> (Mesh, Vec<Point>) {
        const M: u32 = 12;
        let mut pos: Vec<Point> = (0..rings)
            .flat_map(|r| {
                (0..M).map(move |i| {
                    let t = std::f64::consts::TAU * f64::from(i) / f64::from(M);
                    Point::new(t.cos(), t.sin(), 6.0 * r as f64)
                })
            })
            .collect();
        let ring = |r: usize, i: u32| r as u32 * M + i % M;
        let (bottom, top) = (pos.len() as u32, pos.len() as u32 + 1);
        pos.push(Point::new(0.0, 0.0, 0.0));
        pos.push(Point::new(0.0, 0.0, 6.0 * (rings - 1) as f64));
        let mut faces = Vec::new();
        for i in 0..M {
            faces.push([bottom, ring(0, i + 1), ring(0, i)]);
            faces.push([top, ring(rings - 1, i), ring(rings - 1, i + 1)]);
            for r in 0..rings - 1 {
                faces.push([ring(r, i), ring(r, i + 1), ring(r + 1, i + 1)]);
                faces.push([ring(r, i), ring(r + 1, i + 1), ring(r + 1, i)]);
            }
        }
        (Mesh::from_faces(pos.len(), &faces).unwrap(), pos)
    }

    #[test]
    fn bridges_are_long_edges_that_are_the_exception_at_both_ends() {
        let count = |rings: usize, target: Target| {
            let (mesh, pos) = tube(rings);
            let sampling = Sampling::over(&pos);
            Long::find(&mesh, &pos, &sampling, target).edges.len()
        };
        // Two rings: every rim point has two rim edges and its cap's centre close by, so its
        // two band edges are bridges, as between two sheets of a fold.
        assert_eq!(count(2, Target::Bridge), 24);
        // Three rings: at the middle ring band edges are the rule, as across slice gaps.
        assert_eq!(count(3, Target::Bridge), 0);
        // Nothing lies near any band edge's middle: no membranes either way.
        assert_eq!(count(2, Target::Membrane) + count(3, Target::Membrane), 0);
    }

    #[test]
    fn a_point_in_the_plane_of_both_faces_does_not_make_a_membrane() {
        // A square (A B C D, with c by the middle of the diagonal A C) over an apex: the
        // diagonal is long and c lies by its middle.
        let pillow = |lift: f64| {
            let pos: Vec<Point> = [
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.5, 0.52, lift],
                [0.5, 0.5, -1.0],
            ]
            .iter()
            .map(|&[x, y, z]| tilt(Point::new(x, y, z)))
            .collect();
            let faces = [
                [0, 1, 2],
                [0, 2, 4],
                [4, 2, 3],
                [0, 4, 3],
                [1, 0, 5],
                [2, 1, 5],
                [3, 2, 5],
                [0, 3, 5],
            ];
            let mesh = Mesh::from_faces(pos.len(), &faces).unwrap();
            let sampling = Sampling {
                spacing: vec![0.1; 6],
                ..Sampling::over(&pos)
            };
            let long = Long::find(&mesh, &pos, &sampling, Target::Membrane);
            long.edges.iter().any(|&(_, h)| {
                let mut ends = [mesh.origin(h), mesh.target(h)];
                ends.sort_unstable();
                ends == [0, 2]
            })
        };
        // Flat only to rounding (the square is turned), c in the plane: no membrane.
        assert!(!pillow(0.0));
        // c off the plane of A B C: the diagonal spans over it.
        assert!(pillow(0.05));
    }

    #[test]
    fn a_point_lying_flat_among_its_neighbours_is_not_stray() {
        // The 12-triangle cube with a point at the centroid of a face on its top and of one
        // on its bottom, each joined to that face's far corners only, as a carcase's early
        // point in a sliver is. The top point's nearest lie in the top's plane; the bottom
        // point's lie a little inside the cube, off its plane.
        let cube = crate::data::cube_grid(1.0, 1);
        let on = |z: f64| {
            cube.faces
                .iter()
                .position(|f| f.iter().all(|&v| cube.vertices[v as usize].z == z))
                .unwrap() as u32
        };
        let (top, bottom) = (on(0.5), on(-0.5));
        let mut pos = cube.vertices.clone();
        let centroid = |f: u32| {
            let c = cube.faces[f as usize].map(|v| cube.vertices[v as usize].coords);
            Point::from((c[0] + c[1] + c[2]) / 3.0)
        };
        let (up, down) = (pos.len() as u32, pos.len() as u32 + 1);
        pos.extend([centroid(top), centroid(bottom)]);
        let step = 1.0 / 16.0;
        for (c, z) in [(centroid(top), 0.5), (centroid(bottom), -0.5 + step)] {
            for (dx, dy) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                pos.push(Point::new(
                    c.x + f64::from(dx) * step,
                    c.y + f64::from(dy) * step,
                    z,
                ));
            }
        }
        let mut mesh = Mesh::from_faces(pos.len(), &cube.faces).unwrap();
        mesh.split_face(top, up).unwrap();
        mesh.split_face(bottom, down).unwrap();
        let sampling = Sampling::over(&pos);
        for v in [up, down] {
            let near = sampling.near(v);
            assert!(!mesh.outgoing(v).any(|h| near.contains(&mesh.target(h))));
        }
        assert!(!is_stray(&mesh, &pos, &sampling, up));
        assert!(is_stray(&mesh, &pos, &sampling, down));
    }

    /// The plain method's mesh (one start, no repair) of `n` random points on a blob: it
    /// has long edges of every kind.
    pub(in crate::recon) fn plain_blob(n: usize) -> (Mesh, Vec<Point>) {
        let pts = random_on_surface(&blob(5), n, 6);
        let plain = ReconOptions {
            starts: crate::recon::Starts::Count(1),
            repair: false,
            ..ReconOptions::default()
        };
        let r = reconstruct(&pts, &plain, &Silent).unwrap();
        let mesh = Mesh::from_faces(r.mesh.vertices.len(), &r.mesh.faces).unwrap();
        (mesh, r.mesh.vertices)
    }

    #[test]
    fn the_edges_found_after_a_change_are_those_found_from_scratch() {
        // The changes are flips (faces changed in place) and vertex removals (faces dropped
        // and moved to other slots), as a pass makes them.
        let (mut mesh, pos) = plain_blob(1500);
        let sampling = Sampling::over(&pos);
        let targets = [Target::Membrane, Target::Bridge, Target::Stray];
        let mut long = targets.map(|t| Long::find(&mesh, &pos, &sampling, t));
        let mut seen = 0;
        let mut state = 7u64;
        let mut next = |n: usize| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as usize % n
        };
        let mut changes = 0;
        for round in 0..40 {
            let before = mesh.clone();
            for _ in 0..1 + next(30) {
                if round % 3 == 0 {
                    // A vertex of degree 3 (flips make them), which can be removed.
                    let from = next(pos.len());
                    if let Some(v) = (0..pos.len() as u32)
                        .map(|i| (i + from as u32) % pos.len() as u32)
                        .find(|&v| mesh.degree(v) == 3)
                    {
                        let _ = mesh.remove_vertex(v);
                    }
                } else {
                    let _ = mesh.flip(next(mesh.n_halfedges()) as u32);
                }
            }
            changes += usize::from(before != mesh);
            for (t, l) in targets.into_iter().zip(&mut long) {
                let updated = l.after(&before, &mesh, &pos, &sampling, t);
                let fresh = Long::find(&mesh, &pos, &sampling, t);
                assert_eq!(updated.edges, fresh.edges, "{t:?}, round {round}");
                seen += updated.edges.len();
                *l = updated;
            }
        }
        assert!(
            changes > 30 && seen > 1000,
            "{changes} changes, {seen} long edges"
        );
    }
}
