//! Faces far from every input point: what repair's last tier goes after (beyond the
//! thesis; [`super::repair`]).
//!
//! Every point is a vertex, so a face of a good surface lies within about half a local
//! spacing of some point: its centroid is nearer than that to its own corners. A *web* does
//! not: two sheets of faces a fraction of a spacing apart, spanning a limb or the gap
//! between two, where the surface should go round. Homer's 50k points had one between the
//! legs (stop 25: faces 2.5–4 spacings long, the sheets 0.4 apart), camel's had one across a
//! leg and a small tent elsewhere, 1.3–1.6 spacings from every point. Their edges are long,
//! but so are those around them, and the bridge passes that took them out grew them back.
//! Found by their faces instead, their regions reach the points beneath them.

use rayon::prelude::*;

use crate::geometry::Point;
use crate::mesh::{FaceId, HalfEdgeId, Mesh};

use super::long_edges::Sampling;

/// A face is far when its centroid lies farther than this many local spacings (the largest
/// of its corners') from every point. On the random samples of the dense suite at stop 25,
/// 9–46 faces of 100k lay beyond 0.8 spacings, and 0–22 beyond 0.9: homer's 6 (its web),
/// camel's 22 (two webs), cow's 19, no more than 8 on the others. The 100k sphere's
/// farthest face lies 0.88 spacings from its points, so its repair finds none.
pub(super) const FAR: f64 = 0.9;

/// Where a far face is, and how far from the points.
#[derive(Clone, Copy, Debug)]
pub(super) struct FarFace {
    pub centroid: Point,
    /// To the nearest point.
    pub distance: f64,
    /// The largest local spacing of its corners.
    pub spacing: f64,
}

/// Face `f` of `mesh`, if it is far.
pub(super) fn far_face(
    mesh: &Mesh,
    pos: &[Point],
    sampling: &Sampling,
    f: FaceId,
) -> Option<FarFace> {
    let corners = mesh.face(f);
    let [a, b, c] = corners.map(|v| pos[v as usize]);
    let centroid = Point::from((a.coords + b.coords + c.coords) / 3.0);
    let spacing = corners
        .iter()
        .map(|&v| sampling.spacing(v))
        .fold(0.0, f64::max);
    // The corners are points: most faces are near one, and need no search.
    let to_corner = [a, b, c]
        .iter()
        .map(|p| (p - centroid).norm())
        .fold(f64::INFINITY, f64::min);
    if to_corner <= FAR * spacing {
        return None;
    }
    let distance = sampling.tree.nearest(&centroid, 1).first()?.0.sqrt();
    (distance > FAR * spacing).then_some(FarFace {
        centroid,
        distance,
        spacing,
    })
}

/// The far faces of `mesh`, each by its first half-edge, with how many spacings beyond
/// `FAR` it lies.
pub(super) fn far_faces(mesh: &Mesh, pos: &[Point], sampling: &Sampling) -> Vec<(f64, HalfEdgeId)> {
    (0..mesh.n_faces() as FaceId)
        .into_par_iter()
        .with_min_len(1024)
        .filter_map(|f| {
            let far = far_face(mesh, pos, sampling, f)?;
            Some((far.distance / far.spacing - FAR, 3 * f))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::geodesic_sphere;

    #[test]
    fn a_face_far_from_every_point_is_found_and_a_good_surface_has_none() {
        let sphere = geodesic_sphere(1.0, 4);
        let pos = sphere.vertices.clone();
        let mesh = Mesh::from_faces(pos.len(), &sphere.faces).unwrap();
        let sampling = Sampling::over(&pos);
        assert!(far_faces(&mesh, &pos, &sampling).is_empty());
        // A tetrahedron whose faces are large against the spacing of its points: a cluster
        // at each corner makes every corner's spacing small, and the centroids lie far from
        // every point.
        let mut pos: Vec<Point> = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ]
        .map(|[x, y, z]| Point::new(x, y, z))
        .to_vec();
        let corners = pos.clone();
        for c in &corners {
            for k in 0..8 {
                let t = f64::from(k) * std::f64::consts::TAU / 8.0;
                pos.push(c + 0.01 * nalgebra::Vector3::new(t.cos(), t.sin(), 0.5));
            }
        }
        let tet = Mesh::from_faces(pos.len(), &[[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]);
        let tet = tet.unwrap();
        let sampling = Sampling::over(&pos);
        let far = far_faces(&tet, &pos, &sampling);
        assert_eq!(far.len(), 4, "{far:?}");
        for &(excess, h) in &far {
            let f = far_face(&tet, &pos, &sampling, tet.face_of(h)).unwrap();
            assert!(excess > 10.0 && f.distance > 0.3, "{excess} {f:?}");
        }
    }
}
