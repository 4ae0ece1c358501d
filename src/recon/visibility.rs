//! Visibility of a face from a new point (thesis def. 8.2.1) and the four kinds of §8.2.3 by
//! which the insertion chooses among visible faces.
//!
//! Inserting p into face a b c replaces it by a b p, b c p, c a p; the face is visible when
//! those three triangles meet the rest of the mesh only in shared vertices and edges (exact,
//! through the contact oracle). That is exactly what keeps the surface embedded. A point
//! lying on an edge (fig. 8.6b) splits the edge instead: four triangles, both faces replaced.
//! A point inside a face's plane and triangle (fig. 8.6c) is the coplanar case of the same
//! face insertion and needs nothing special.

use crate::eval::closest_point_on_triangle;
use crate::geometry::Point;
use crate::kernel::{collinear, first_improper_contact, split_in_plane, InPlane, Triangle};
use crate::mesh::{FaceId, HalfEdgeId, Mesh};

use super::oracle::{Blocker, ContactOracle};

/// Where a point goes. Ordered only to break ties between sites of equal rank.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Site {
    /// 1→3 split of a face.
    Face(FaceId),
    /// 2→4 split of the edge of a half-edge (the point lies on it).
    Edge(HalfEdgeId),
}

/// A visible site with its §8.2.3 kind (1 perpendicular foot inside, 2 all new triangles
/// acute, 3 any visible) and the two measures that can rank sites of one kind. The thesis
/// ranks by the summed distance to the face's vertices; ranking by the distance to the face
/// itself more than halves the Hausdorff error on CGAL's blobby (8.9 → 3.9 ‰) but raises it
/// on a 5k-point bunny (31 → 53 ‰), so the thesis' measure stays the default.
#[derive(Clone, Copy, Debug)]
pub struct Placement {
    /// The site.
    pub site: Site,
    /// Visibility kind, lower is preferred.
    pub kind: u8,
    /// Distance from the point to the face.
    pub distance: f64,
    /// Σ distances from the point to the face's vertices (the thesis' kind-3 measure).
    pub spread: f64,
}

/// How sites of one kind are ranked.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Ranking {
    /// By the distance from the point to the face.
    Distance,
    /// By the summed distance to the face's vertices (the thesis, §8.2.3; default).
    #[default]
    Spread,
}

impl Placement {
    /// Orders placements: kind first, then by `ranking`, then by site. The last makes the
    /// choice a function of the mesh alone, not of the order the candidate faces came in
    /// (which follows the contact oracle's index): a point on an edge ties exactly between
    /// the edge's two faces, and slice stacks and flat regions are full of such points.
    pub fn order(&self, other: &Placement, ranking: Ranking) -> std::cmp::Ordering {
        let key = |p: &Placement| match ranking {
            Ranking::Distance => p.distance,
            Ranking::Spread => p.spread,
        };
        self.kind
            .cmp(&other.kind)
            .then_with(|| key(self).total_cmp(&key(other)))
    }

    /// Whether this placement is strictly better than `other`.
    pub fn better_than(&self, other: &Placement, ranking: Ranking) -> bool {
        self.order(other, ranking).is_lt()
    }
}

/// The triangles a site creates for point `p`, and the faces it removes.
pub fn site_triangles(mesh: &Mesh, site: Site, p: u32) -> (Vec<[u32; 3]>, Vec<FaceId>) {
    match site {
        Site::Face(f) => {
            let [a, b, c] = mesh.face(f);
            (vec![[a, b, p], [b, c, p], [c, a, p]], vec![f])
        }
        Site::Edge(h) => {
            let t = mesh.twin(h);
            let (a, b, c, d) = (
                mesh.origin(h),
                mesh.target(h),
                mesh.opposite(h),
                mesh.opposite(t),
            );
            (
                vec![[a, p, c], [p, b, c], [b, p, d], [p, a, d]],
                vec![mesh.face_of(h), mesh.face_of(t)],
            )
        }
    }
}

fn foot_inside(p: &Point, a: &Point, b: &Point, c: &Point) -> bool {
    let n = (b - a).cross(&(c - a));
    [(a, b), (b, c), (c, a)]
        .iter()
        .all(|(u, v)| (*v - *u).cross(&(p - *u)).dot(&n) >= 0.0)
}

fn acute(p: &Point, q: &Point, r: &Point) -> bool {
    (q - p).dot(&(r - p)) > 0.0 && (p - q).dot(&(r - q)) > 0.0 && (p - r).dot(&(q - r)) > 0.0
}

/// The edge of face `f` that `p` lies on strictly inside, if any (exact: on the line by
/// CGAL, and between the ends by comparing one coordinate, which on the line orders points
/// as the line does, along an axis the edge is not square to).
fn edge_containing(mesh: &Mesh, pos: &[Point], f: FaceId, p: &Point) -> Option<HalfEdgeId> {
    (3 * f..3 * f + 3).find(|&h| {
        let (u, v) = (&pos[mesh.origin(h) as usize], &pos[mesh.target(h) as usize]);
        let k = (v - u).iamax();
        let between = (u[k] < p[k] && p[k] < v[k]) || (v[k] < p[k] && p[k] < u[k]);
        between && collinear(u, v, p)
    })
}

/// What `site` does if it lies in one plane ([`split_in_plane`]): every edge site tiles its
/// two faces again, so it is free without a search; a face site in its face's plane either
/// does that too or folds.
fn in_plane(mesh: &Mesh, pos: &[Point], site: Site, p: u32) -> InPlane {
    match site {
        Site::Edge(_) => InPlane::Retiles,
        Site::Face(f) => {
            let [a, b, c] = mesh.face(f).map(|v| &pos[v as usize]);
            split_in_plane(a, b, c, &pos[p as usize])
        }
    }
}

/// Whether inserting point `p` at `site` keeps the mesh embedded (exact).
pub fn site_is_free(
    mesh: &Mesh,
    pos: &[Point],
    oracle: &ContactOracle,
    site: Site,
    p: u32,
) -> bool {
    in_plane(mesh, pos, site, p).or_search(|| {
        let (tris, removed) = site_triangles(mesh, site, p);
        tris.iter().all(|&t| oracle.is_free(pos, t, &removed))
    })
}

/// The placement of point `p` into face `f` if its kind is no worse than `max_kind`,
/// before any exact test: whether the site is free is [`site_is_free`]'s to say.
fn placement(mesh: &Mesh, pos: &[Point], f: FaceId, p: u32, max_kind: u8) -> Option<Placement> {
    let pp = &pos[p as usize];
    let [a, b, c] = mesh.face(f).map(|v| pos[v as usize]);
    let site = match edge_containing(mesh, pos, f, pp) {
        Some(h) => Site::Edge(h),
        None => Site::Face(f),
    };
    let kind = if foot_inside(pp, &a, &b, &c) {
        1
    } else if site_triangles(mesh, site, p).0.iter().all(|t| {
        let [x, y, z] = t.map(|v| pos[v as usize]);
        acute(&x, &y, &z)
    }) {
        2
    } else {
        3
    };
    (kind <= max_kind).then(|| Placement {
        site,
        kind,
        distance: (pp - closest_point_on_triangle(pp, &a, &b, &c)).norm(),
        spread: (pp - a).norm() + (pp - b).norm() + (pp - c).norm(),
    })
}

/// The sites of `p` in `faces` of kind at most `max_kind`, best first ([`Placement::order`]),
/// not yet checked for being free.
pub fn ranked_sites(
    mesh: &Mesh,
    pos: &[Point],
    faces: impl IntoIterator<Item = FaceId>,
    p: u32,
    max_kind: u8,
    ranking: Ranking,
) -> Vec<Placement> {
    let mut sites: Vec<Placement> = faces
        .into_iter()
        .filter_map(|f| placement(mesh, pos, f, p, max_kind))
        .collect();
    sites.sort_by(|x, y| x.order(y, ranking));
    sites
}

/// One point's search for a site on a frozen mesh. It remembers the faces that blocked the
/// latest sites it tested and tries them first on the next one: most of a point's sites
/// are blocked by the same few faces (a point on a plane, far from the mesh, tests dozens
/// of sites and nearly all fail: 901 points of a grid with one point above it made 880k
/// site tests in 40k searches). A test against a remembered face costs one exact predicate,
/// not an index query and every face it returns. The remembered faces are faces of the same
/// frozen mesh, so every verdict is exactly the full test's.
pub struct SiteSearch<'a> {
    mesh: &'a Mesh,
    pos: &'a [Point],
    oracle: &'a ContactOracle,
    p: u32,
    /// Most recent first.
    blockers: Vec<Blocker>,
}

/// Blocking faces a [`SiteSearch`] remembers.
const RECENT_BLOCKERS: usize = 8;

impl<'a> SiteSearch<'a> {
    /// A search for point `p`.
    pub fn new(mesh: &'a Mesh, pos: &'a [Point], oracle: &'a ContactOracle, p: u32) -> Self {
        SiteSearch {
            mesh,
            pos,
            oracle,
            p,
            blockers: Vec::new(),
        }
    }

    /// The best visible placement among `faces`, by kind then `ranking`. The exact tests,
    /// which dominate (points on a plane make every one exact arithmetic), run best first
    /// and stop at the first free site.
    pub fn best_among(
        &mut self,
        faces: impl IntoIterator<Item = FaceId>,
        max_kind: u8,
        ranking: Ranking,
    ) -> Option<Placement> {
        let sites = ranked_sites(self.mesh, self.pos, faces, self.p, max_kind, ranking);
        self.first_free(&sites)
    }

    /// The first of `sites` that is free (exact): the best, when they are ranked.
    pub fn first_free(&mut self, sites: &[Placement]) -> Option<Placement> {
        sites.iter().find(|s| self.is_free(s.site)).copied()
    }

    /// [`site_is_free`], remembered blockers first.
    fn is_free(&mut self, site: Site) -> bool {
        in_plane(self.mesh, self.pos, site, self.p).or_search(|| self.searched_free(site))
    }

    /// The search of [`Self::is_free`], for sites not in one plane.
    fn searched_free(&mut self, site: Site) -> bool {
        let (tris, removed) = site_triangles(self.mesh, site, self.p);
        let known: Vec<Triangle> = self
            .blockers
            .iter()
            .filter(|(f, _)| !removed.contains(f))
            .map(|&(_, t)| t)
            .collect();
        let pos = self.pos;
        if !known.is_empty()
            && tris
                .iter()
                .any(|&t| first_improper_contact(&Triangle::from_ids(pos, t), &known).is_some())
        {
            return false;
        }
        for &t in &tris {
            if let Some(b) = self.oracle.blocker(pos, t, &removed) {
                self.blockers.retain(|k| k.0 != b.0);
                self.blockers.insert(0, b);
                self.blockers.truncate(RECENT_BLOCKERS);
                return false;
            }
        }
        true
    }
}

/// The best visible placement of `p` among `faces` ([`SiteSearch::best_among`]).
pub fn best_among(
    mesh: &Mesh,
    pos: &[Point],
    oracle: &ContactOracle,
    faces: impl IntoIterator<Item = FaceId>,
    p: u32,
    max_kind: u8,
    ranking: Ranking,
) -> Option<Placement> {
    SiteSearch::new(mesh, pos, oracle, p).best_among(faces, max_kind, ranking)
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::data::cube_grid;
    use crate::geometry::criteria::test_support::bumpy_mesh;

    /// The points of a 6 × 6 × 6 cube of unit cells, each face's inner grid points moved
    /// within the face by up to an eighth (dyadic steps, so every point lies exactly in its
    /// face's plane), as the thesis' single start meshes them (and the last pass makes its
    /// flat regions Delaunay): convex and reflex flat quadrilaterals, and creases between.
    pub(in crate::recon) fn wobbly_cube() -> (Mesh, Vec<Point>) {
        let cube = cube_grid(6.0, 6);
        let mut pos = cube.vertices.clone();
        for (i, p) in pos.iter_mut().enumerate() {
            let on_face: Vec<usize> = (0..3).filter(|&k| p[k].abs() < 3.0).collect();
            if on_face.len() == 2 {
                for (j, &k) in on_face.iter().enumerate() {
                    let step = ((i * 7 + j * 3) % 5) as f64 - 2.0;
                    p[k] += step / 16.0;
                }
            }
        }
        let opts = crate::recon::ReconOptions {
            starts: crate::recon::Starts::Count(1),
            repair: false,
            ..Default::default()
        };
        let out = crate::recon::reconstruct(&pos, &opts, &crate::recon::Silent).unwrap();
        let mesh = Mesh::from_faces(out.mesh.vertices.len(), &out.mesh.faces).unwrap();
        (mesh, out.mesh.vertices)
    }

    #[test]
    fn sites_in_a_plane_are_decided_as_the_search_decides_them() {
        let (mesh, mut pos) = wobbly_cube();
        let p = pos.len() as u32;
        pos.push(Point::origin());
        let oracle = ContactOracle::new(&mesh, &pos).unwrap();
        let mut seen = [0; 3];
        // Points of the plane z = 3, on the face and beyond it, some on its edges.
        for i in 0..40 {
            let t = f64::from(i);
            let (x, y) = ((t * 0.37).sin() * 4.0, (t * 0.61).cos() * 4.0);
            let snap = |v: f64| (v * 8.0).round() / 8.0;
            pos[p as usize] = Point::new(snap(x), snap(y), 3.0);
            for f in 0..mesh.n_faces() as u32 {
                let Some(c) = placement(&mesh, &pos, f, p, 3) else {
                    continue;
                };
                let verdict = in_plane(&mesh, &pos, c.site, p);
                let (tris, removed) = site_triangles(&mesh, c.site, p);
                let searched = tris.iter().all(|&t| oracle.is_free(&pos, t, &removed));
                match verdict {
                    InPlane::Retiles => assert!(searched, "point {i} face {f}"),
                    InPlane::Folds => assert!(!searched, "point {i} face {f}"),
                    InPlane::Neither => {}
                }
                seen[verdict as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&k| k > 0), "{seen:?}");
    }

    /// The best free site by trying every face, as the search did before it stopped early.
    fn best_by_trying_all(
        mesh: &Mesh,
        pos: &[Point],
        oracle: &ContactOracle,
        p: u32,
        max_kind: u8,
        ranking: Ranking,
    ) -> Option<Placement> {
        let mut best: Option<Placement> = None;
        for f in 0..mesh.n_faces() as u32 {
            let Some(c) = placement(mesh, pos, f, p, max_kind) else {
                continue;
            };
            if site_is_free(mesh, pos, oracle, c.site, p)
                && best.is_none_or(|b| c.better_than(&b, ranking))
            {
                best = Some(c);
            }
        }
        best
    }

    #[test]
    fn stopping_at_the_first_free_ranked_site_finds_the_best_free_site() {
        let (base, mut pos) = bumpy_mesh();
        let p = pos.len() as u32;
        pos.push(Point::origin());
        let mesh = Mesh::from_faces(pos.len(), &base.faces()).unwrap();
        let all = || 0..mesh.n_faces() as u32;
        let mut found = [0; 4];
        let mut first_not_free = 0;
        // Points inside, outside and near the surface, so that the best site is often not
        // free and some points see no face at all.
        for i in 0..400 {
            let t = f64::from(i);
            let r = 0.3 + 1.4 * ((t * 0.618_034).fract());
            let dir = Point::new((t * 1.3).sin(), (t * 0.7).cos(), (t * 2.1).sin()).coords;
            pos[p as usize] = Point::from(r * dir.normalize());
            let oracle = ContactOracle::new(&mesh, &pos).unwrap();
            for ranking in [Ranking::Spread, Ranking::Distance] {
                for max_kind in [1, 3] {
                    let got = best_among(&mesh, &pos, &oracle, all(), p, max_kind, ranking);
                    let want = best_by_trying_all(&mesh, &pos, &oracle, p, max_kind, ranking);
                    assert_eq!(got.map(|s| s.site), want.map(|s| s.site), "point {i}");
                    let ranked = ranked_sites(&mesh, &pos, all(), p, max_kind, ranking);
                    if ranked.first().map(|s| s.site) != got.map(|s| s.site) {
                        first_not_free += 1;
                    }
                    found[got.map_or(0, |s| s.kind as usize)] += 1;
                }
            }
        }
        // Every outcome occurs: no site, each of the three kinds, and a best-ranked site
        // that is not free.
        assert!(found.iter().all(|&k| k > 0), "{found:?}");
        assert!(first_not_free > 0);
    }
}
