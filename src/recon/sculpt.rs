//! The sculpted carcase (beyond the thesis; Boissonnat's sculpting, 1984): start from the
//! Delaunay tetrahedralisation's convex hull and carve tetrahedra away from outside until
//! every point is on the surface or nothing more may go.
//!
//! The thesis grows its carcase from one tetrahedron, point by point, and every insertion
//! and flip needs an exact contact query. Here the Delaunay cells are a proper simplicial
//! complex (CGAL's predicates are exact), so the boundary of any set of them meets itself
//! only in shared vertices and edges: carving needs no contact query at all and costs
//! O(n log n) on top of the tetrahedralisation. It keeps the solid a ball, so its surface a
//! closed genus-0 2-manifold, by removing only cells that meet the surface in a disk whose
//! removal uncovers nothing else:
//!
//! - one facet on the surface, and the opposite vertex not on it (the vertex comes out);
//! - two facets on the surface, and the edge joining their opposite vertices not on it (the
//!   surface's edge between the two facets turns into that edge, as a flip would).
//!
//! A cell with three facets on the surface would take their common vertex off it, so it
//! stays. The floats only choose: the cell whose surface facets have the longest edge goes
//! first (the hull's long facets spanning a concavity), and only if what it uncovers is
//! not much longer than what it takes away, so the carving descends into concavities but
//! does not tunnel through the inside, whose cells reach across the object. Carving stops
//! once every point is out: beyond that it would only dent the surface between its points.
//! Points it cannot uncover (the pinches of sculpting, where a vertex is already out) are
//! left to the completion.
//!
//! Then the membranes: facets with a long edge (in repair's sense) left stretched over a
//! concavity whose points came out from another side, so that their cells are
//! pinch-blocked. Those cells go together with up to three neighbours when the set meets
//! the surface in one disk ([`flap`]), which the single-cell rules cannot see; on 50,000
//! random points of CGAL's camel this took the sculpted surface's area from 2.12 to 1.99
//! (the truth's: 1.23) and, after repair, the Hausdorff distance from 144 ‰ to 16 ‰ in
//! half the time, since repair had far less to mend.

mod flap;

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use rustc_hash::{FxHashMap, FxHashSet};

use flap::edge_key;

use super::long_edges::Sampling;
use crate::geometry::Point;
use crate::kernel::{Tetrahedralization, OUTSIDE};

/// How much longer than a long surface edge (in repair's sense, [`Sampling::long_beyond`])
/// the edge a two-facet removal uncovers in its place may be. With 1 (only shorter) the
/// carving stalled on the dumb-bell's neck with 666 faces over half its length left; with
/// 1.5 it reached every point there. Across shorter edges a two-facet removal must shorten,
/// as a one-facet removal always must (or the carving would tunnel): with 1.5 there too, a
/// 100k sample of the polyhedral test sphere, whose points lie a rounding error off its
/// flat facets, folded everywhere (energy 1,292 before the optimisation, against 116).
const FLIP_STRETCH: f64 = 1.5;

/// The most cells the mending takes out at once. On camel's 50,000 random points, sets of
/// up to 4 took 278 pinch-blocked cells out and let 710 single cells follow; up to 6 left
/// a tenth fewer blocked (area 1.99 → 1.92) in ten times the time.
const FLAP: usize = 4;

/// The carved surface and the points it left inside.
#[derive(Clone, Debug, Default)]
pub struct Sculpted {
    /// Outward triangles over the point ids: a closed genus-0 2-manifold.
    pub faces: Vec<[u32; 3]>,
    /// Points not on the surface, in id order.
    pub inside: Vec<u32>,
}

/// Carves `tets` (the Delaunay tetrahedralisation of `pos`, whose local spacing `sampling`
/// measures) as described above.
pub(super) fn sculpt(pos: &[Point], tets: &Tetrahedralization, sampling: &Sampling) -> Sculpted {
    let mut carver = Carver::new(pos, tets, sampling);
    carver.carve();
    carver.mend();
    carver.finish()
}

/// The facet opposite vertex `i` of a positively oriented cell, ordered to face away from
/// vertex `i`.
fn facet(cell: &[u32; 4], i: usize) -> [u32; 3] {
    let [a, b, c] = [cell[(i + 1) & 3], cell[(i + 2) & 3], cell[(i + 3) & 3]];
    // (i, i+1, i+2, i+3) is an even permutation of the cell for even i.
    if i.is_multiple_of(2) {
        [a, b, c]
    } else {
        [a, c, b]
    }
}

/// A heap entry: the length that ranks a removable cell, largest first, ties by cell id.
#[derive(Clone, Copy, PartialEq)]
struct Candidate {
    length: f64,
    cell: u32,
}

impl Eq for Candidate {}

impl Ord for Candidate {
    fn cmp(&self, other: &Self) -> Ordering {
        self.length
            .total_cmp(&other.length)
            .then(other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Candidate {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

struct Carver<'a> {
    pos: &'a [Point],
    tets: &'a Tetrahedralization,
    sampling: &'a Sampling,
    solid: Vec<bool>,
    /// Surface facets at each vertex.
    at_vertex: Vec<u32>,
    /// Surface facets at each surface edge.
    at_edge: FxHashMap<(u32, u32), u32>,
    /// Points still inside that some cell holds.
    buried: usize,
    heap: BinaryHeap<Candidate>,
}

impl<'a> Carver<'a> {
    fn new(pos: &'a [Point], tets: &'a Tetrahedralization, sampling: &'a Sampling) -> Self {
        let n_cells = tets.cells.len();
        let mut carver = Carver {
            pos,
            tets,
            sampling,
            solid: vec![true; n_cells],
            at_vertex: vec![0; pos.len()],
            at_edge: FxHashMap::default(),
            buried: 0,
            heap: BinaryHeap::new(),
        };
        let mut held = vec![false; pos.len()];
        for (c, cell) in tets.cells.iter().enumerate() {
            for v in cell {
                held[*v as usize] = true;
            }
            for i in 0..4 {
                if tets.neighbors[c][i] == OUTSIDE {
                    carver.count(&facet(cell, i), 1);
                }
            }
        }
        carver.buried = (0..pos.len())
            .filter(|&v| held[v] && carver.at_vertex[v] == 0)
            .count();
        for c in 0..n_cells as u32 {
            carver.offer(c);
        }
        carver
    }

    /// Adds `delta` (±1) surface uses to a facet's vertices and edges.
    fn count(&mut self, f: &[u32; 3], delta: i32) {
        for k in 0..3 {
            let v = &mut self.at_vertex[f[k] as usize];
            *v = v.wrapping_add_signed(delta);
            let e = edge_key(f[k], f[(k + 1) % 3]);
            let n = self.at_edge.entry(e).or_insert(0);
            *n = n.wrapping_add_signed(delta);
            if *n == 0 {
                self.at_edge.remove(&e);
            }
        }
    }

    fn on_surface(&self, c: usize, i: usize) -> bool {
        let n = self.tets.neighbors[c][i];
        n == OUTSIDE || !self.solid[n as usize]
    }

    fn len(&self, a: u32, b: u32) -> f64 {
        (self.pos[a as usize] - self.pos[b as usize]).norm()
    }

    fn longest_edge(&self, f: [u32; 3]) -> f64 {
        self.len(f[0], f[1])
            .max(self.len(f[1], f[2]))
            .max(self.len(f[2], f[0]))
    }

    /// The rank of cell `c` if it can be carved now and should be: the longest edge of its
    /// surface facets.
    fn rank(&self, c: usize) -> Option<f64> {
        if !self.solid[c] {
            return None;
        }
        let cell = &self.tets.cells[c];
        let (mut open, mut n_open) = ([0; 4], 0);
        for i in (0..4).filter(|&i| self.on_surface(c, i)) {
            open[n_open] = i;
            n_open += 1;
        }
        match open[..n_open] {
            [i] => {
                let d = cell[i];
                if self.at_vertex[d as usize] > 0 {
                    return None;
                }
                let old = self.longest_edge(facet(cell, i));
                let new = (0..4)
                    .filter(|&k| k != i)
                    .map(|k| self.len(d, cell[k]))
                    .fold(0.0, f64::max);
                (new < old).then_some(old)
            }
            [i, j] => {
                let (c_, d) = (cell[i], cell[j]);
                if self.at_edge.contains_key(&edge_key(c_, d)) {
                    return None;
                }
                let mut shared = (0..4).filter(|&k| k != i && k != j).map(|k| cell[k]);
                let (a, b) = (shared.next(), shared.next());
                let (Some(a), Some(b)) = (a, b) else {
                    unreachable!("a cell has four vertices")
                };
                let replaced = self.len(a, b);
                let stretch = if replaced > self.sampling.long_beyond(a, b) {
                    FLIP_STRETCH
                } else {
                    1.0
                };
                if self.len(c_, d) >= stretch * replaced {
                    return None;
                }
                Some(
                    self.longest_edge(facet(cell, i))
                        .max(self.longest_edge(facet(cell, j))),
                )
            }
            _ => None,
        }
    }

    fn offer(&mut self, c: u32) {
        if let Some(length) = self.rank(c as usize) {
            self.heap.push(Candidate { length, cell: c });
        }
    }

    fn carve(&mut self) {
        while self.buried > 0 {
            let Some(top) = self.heap.pop() else { break };
            let c = top.cell as usize;
            // An entry whose rank changed was offered again when it changed (only a
            // neighbour's removal changes it). A cell refused because its edge was on the
            // surface is not offered again when the edge leaves it: a chance missed, never
            // a wrong removal, since every pop checks again.
            if self.rank(c) != Some(top.length) {
                continue;
            }
            self.remove(c);
            for n in self.tets.neighbors[c] {
                if n != OUTSIDE {
                    self.offer(n);
                }
            }
        }
    }

    /// The boundary facets of the cells `set` (sorted), each marked when on the surface.
    fn boundary(&self, set: &[u32]) -> Vec<([u32; 3], bool)> {
        let mut facets = Vec::with_capacity(4 * set.len());
        for &c in set {
            for i in 0..4 {
                let n = self.tets.neighbors[c as usize][i];
                if n == OUTSIDE || set.binary_search(&n).is_err() {
                    let f = facet(&self.tets.cells[c as usize], i);
                    facets.push((f, self.on_surface(c as usize, i)));
                }
            }
        }
        facets
    }

    /// The rank of removing the cells `set` (sorted) together, as [`Self::rank`] ranks one:
    /// the longest edge of the facets it takes off the surface, if the removal keeps the
    /// solid a ball and uncovers only shorter edges.
    fn set_rank(&self, set: &[u32]) -> Option<f64> {
        let boundary = self.boundary(set);
        let len = |a, b| self.len(a, b);
        let r = flap::lengths(&boundary, len);
        if r.new >= r.old {
            return None;
        }
        let mut vertices: Vec<u32> = set
            .iter()
            .flat_map(|&c| self.tets.cells[c as usize])
            .collect();
        vertices.sort_unstable();
        vertices.dedup();
        flap::may_remove(
            &boundary,
            &vertices,
            |v| self.at_vertex[v as usize] > 0,
            |e| self.at_edge.contains_key(&e),
        )
        .then_some(r.old)
    }

    /// The smallest facet-connected set of up to [`FLAP`] solid cells with `c` among them
    /// that may go together, the highest ranked of its size.
    fn flap(&self, c: u32) -> Option<Vec<u32>> {
        // Sets as sorted arrays padded with `UNUSED` (above every id): a search tries about
        // a hundred, and vectors cost two allocations each.
        const UNUSED: u32 = u32::MAX;
        let mut layer = vec![[UNUSED; FLAP]];
        layer[0][0] = c;
        let mut seen: FxHashSet<[u32; FLAP]> = FxHashSet::default();
        for size in 2..=FLAP {
            let mut next = Vec::new();
            let mut best: Option<(f64, [u32; FLAP])> = None;
            for set in &layer {
                let live = &set[..size - 1];
                for &m in live {
                    for &n in &self.tets.neighbors[m as usize] {
                        if n == OUTSIDE || !self.solid[n as usize] || live.contains(&n) {
                            continue;
                        }
                        let mut grown = *set;
                        grown[size - 1] = n;
                        grown.sort_unstable();
                        if !seen.insert(grown) {
                            continue;
                        }
                        if let Some(rank) = self.set_rank(&grown[..size]) {
                            if best.is_none_or(|b| rank > b.0) {
                                best = Some((rank, grown));
                            }
                        }
                        next.push(grown);
                    }
                }
            }
            if let Some((_, set)) = best {
                return Some(set[..size].to_vec());
            }
            layer = next;
        }
        None
    }

    /// The longest long edge (in repair's sense) of a solid cell's surface facets.
    fn long_open(&self, c: usize) -> Option<f64> {
        if !self.solid[c] {
            return None;
        }
        let cell = &self.tets.cells[c];
        (0..4)
            .filter(|&i| self.on_surface(c, i))
            .flat_map(|i| {
                let f = facet(cell, i);
                (0..3).map(move |k| (f[k], f[(k + 1) % 3]))
            })
            .map(|(a, b)| (self.len(a, b), self.sampling.long_beyond(a, b)))
            .filter(|(l, long)| l > long)
            .map(|(l, _)| l)
            .reduce(f64::max)
    }

    /// After the carving, the membranes: surface facets with a long edge, stretched over a
    /// concavity whose points are already out, so that their cells are pinch-blocked (their
    /// apex was uncovered from the other side). Their cells go, longest edge first, alone
    /// where they may or in the smallest [`Self::flap`] that may go, until none can. The
    /// points are all out (or the carving stalled), so nothing but long edges goes: the
    /// surface is not dented between its points.
    fn mend(&mut self) {
        let mut heap: BinaryHeap<Candidate> = (0..self.tets.cells.len() as u32)
            .filter_map(|c| {
                let length = self.long_open(c as usize)?;
                Some(Candidate { length, cell: c })
            })
            .collect();
        while let Some(top) = heap.pop() {
            let c = top.cell;
            if self.long_open(c as usize) != Some(top.length) {
                continue;
            }
            let set = match self.rank(c as usize) {
                Some(_) => vec![c],
                None => match self.flap(c) {
                    Some(set) => set,
                    None => continue,
                },
            };
            for &m in &set {
                self.remove(m as usize);
            }
            for &m in &set {
                for &n in &self.tets.neighbors[m as usize] {
                    if let Some(length) =
                        (n != OUTSIDE).then(|| self.long_open(n as usize)).flatten()
                    {
                        heap.push(Candidate { length, cell: n });
                    }
                }
            }
        }
    }

    /// Takes cell `c` out of the solid and its facets into the surface counts. The caller
    /// offers the neighbours: the carving and the mending rank them differently.
    fn remove(&mut self, c: usize) {
        let cell = self.tets.cells[c];
        let open: [bool; 4] = std::array::from_fn(|i| self.on_surface(c, i));
        let was_buried = cell.map(|v| self.at_vertex[v as usize] == 0);
        for (i, &is_open) in open.iter().enumerate() {
            let f = facet(&cell, i);
            if is_open {
                self.count(&f, -1);
            } else {
                // The neighbour's new surface facet: only the counts matter here.
                self.count(&f, 1);
            }
        }
        self.buried -= (0..4)
            .filter(|&k| was_buried[k] && self.at_vertex[cell[k] as usize] > 0)
            .count();
        self.solid[c] = false;
    }

    fn finish(self) -> Sculpted {
        let mut faces = Vec::new();
        for (c, cell) in self.tets.cells.iter().enumerate() {
            if !self.solid[c] {
                continue;
            }
            for i in 0..4 {
                if self.on_surface(c, i) {
                    faces.push(facet(cell, i));
                }
            }
        }
        let inside = (0..self.pos.len() as u32)
            .filter(|&v| self.at_vertex[v as usize] == 0)
            .collect();
        Sculpted { faces, inside }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::{dumbbell, random_on_surface, slices, sphere, Axis};
    use crate::kernel::{delaunay, orientation, MeshIndex, Orientation};
    use proptest::prelude::*;

    /// Closed genus-0 2-manifold, faces outward, no two faces meeting improperly (exact),
    /// and every point either a vertex or listed inside.
    fn assert_valid(pos: &[Point], s: &Sculpted) {
        let topo = crate::mesh::analyze(pos.len(), &s.faces);
        assert!(topo.is_closed_genus0_manifold(), "{topo:?}");
        assert_eq!(topo.components, 1);
        assert_eq!(topo.vertices + s.inside.len(), pos.len());
        assert!(MeshIndex::build(pos, &s.faces)
            .unwrap()
            .self_intersections()
            .is_empty());
        let volume: f64 = s
            .faces
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|v| pos[v as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum();
        assert!(volume > 0.0, "faces point outwards");
    }

    fn carve(pos: &[Point]) -> Sculpted {
        sculpt(pos, &delaunay(pos).unwrap(), &Sampling::over(pos))
    }

    /// On one cell, the general removal test says what the carving's two rules say
    /// (one surface facet and its apex off the surface, or two and their far edge off it).
    #[test]
    fn removing_one_cell_is_the_single_cell_rules() {
        let pts = random_on_surface(&dumbbell(), 2000, 5);
        let t = delaunay(&pts).unwrap();
        let sampling = Sampling::over(&pts);
        let mut carver = Carver::new(&pts, &t, &sampling);
        carver.carve();
        let (mut allowed, mut checked) = (0, 0);
        for c in 0..t.cells.len() {
            if !carver.solid[c] {
                continue;
            }
            let cell = t.cells[c];
            let open: Vec<usize> = (0..4).filter(|&i| carver.on_surface(c, i)).collect();
            let rule = match open[..] {
                [i] => carver.at_vertex[cell[i] as usize] == 0,
                [i, j] => !carver.at_edge.contains_key(&edge_key(cell[i], cell[j])),
                _ => false,
            };
            let general = flap::may_remove(
                &carver.boundary(&[c as u32]),
                &cell,
                |v| carver.at_vertex[v as usize] > 0,
                |e| carver.at_edge.contains_key(&e),
            );
            assert_eq!(general, rule, "cell {c} with {} surface facets", open.len());
            allowed += usize::from(rule);
            checked += usize::from(!open.is_empty());
        }
        assert!(allowed > 10 && checked > allowed, "{allowed} of {checked}");
    }

    /// Where the carving left long facets over pinch-blocked cells, the mending takes some
    /// out in sets of several cells, and the surface stays a ball's.
    #[test]
    fn mending_takes_membranes_out_by_several_cells() {
        // A star-shaped blob's dents: 20 cells under long facets pinch-blocked.
        let pts = random_on_surface(&crate::data::blob(2), 5000, 1);
        let t = delaunay(&pts).unwrap();
        let sampling = Sampling::over(&pts);
        let mut carver = Carver::new(&pts, &t, &sampling);
        carver.carve();
        let long = |carver: &Carver| {
            (0..t.cells.len())
                .filter(|&c| carver.long_open(c).is_some())
                .count()
        };
        let before = long(&carver);
        let blocked: Vec<u32> = (0..t.cells.len() as u32)
            .filter(|&c| {
                carver.long_open(c as usize).is_some() && carver.rank(c as usize).is_none()
            })
            .collect();
        let flaps = blocked
            .iter()
            .filter(|&&c| carver.flap(c).is_some())
            .count();
        carver.mend();
        let after = long(&carver);
        let s = carver.finish();
        assert_valid(&pts, &s);
        assert!(
            flaps * 2 > blocked.len() && after * 2 < before,
            "{before} -> {after} long, {flaps} of {} blocked in a set",
            blocked.len()
        );
    }

    #[test]
    fn facets_face_away_from_their_cell() {
        let pts = random_on_surface(&dumbbell(), 300, 1);
        let t = delaunay(&pts).unwrap();
        for cell in &t.cells {
            for i in 0..4 {
                let [a, b, c] = facet(cell, i).map(|v| pts[v as usize]);
                let inside = pts[cell[i] as usize];
                assert_eq!(orientation(&a, &b, &c, &inside), Orientation::Negative);
            }
        }
    }

    #[test]
    fn points_on_a_convex_surface_are_its_hull() {
        let pts = random_on_surface(&sphere(1.0), 400, 2);
        let s = carve(&pts);
        assert_valid(&pts, &s);
        assert!(s.inside.is_empty());
        assert_eq!(s.faces.len(), 2 * 400 - 4);
    }

    #[test]
    fn the_dumbbells_neck_is_carved_out_of_its_hull() {
        let truth = dumbbell();
        let pts = random_on_surface(&truth, 3000, 3);
        let hull = crate::kernel::baseline(crate::kernel::Baseline::Hull, &pts).unwrap();
        let s = carve(&pts);
        assert_valid(&pts, &s);
        // The hull bridges the neck with long faces and leaves the neck's points inside.
        let hull_vertices = crate::mesh::analyze(pts.len(), &hull.faces).vertices;
        assert!(hull_vertices < pts.len() * 9 / 10, "{hull_vertices}");
        assert!(s.inside.is_empty(), "{} inside", s.inside.len());
        let longest = |faces: &[[u32; 3]]| {
            faces
                .iter()
                .flat_map(|f| (0..3).map(move |k| (f[k], f[(k + 1) % 3])))
                .map(|(a, b)| (pts[a as usize] - pts[b as usize]).norm())
                .fold(0.0, f64::max)
        };
        // Carved down to the neck: no face spans from ball to ball any more.
        assert!(longest(&s.faces) < 0.3 * longest(&hull.faces));
    }

    #[test]
    fn slices_carve_to_a_valid_surface() {
        let pts = slices(&dumbbell(), 20, Axis::Z, 0.01);
        let s = carve(&pts);
        assert_valid(&pts, &s);
        assert!(
            s.inside.len() * 100 < pts.len(),
            "{} inside",
            s.inside.len()
        );
    }

    #[test]
    fn the_carving_does_not_tunnel_to_a_point_deep_inside() {
        let mut pts = random_on_surface(&sphere(1.0), 400, 4);
        pts.push(Point::origin());
        let s = carve(&pts);
        assert_valid(&pts, &s);
        assert_eq!(s.inside, [400]);
        assert_eq!(s.faces.len(), 2 * 400 - 4);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// Any point cloud, however it sits: the carving keeps a ball's surface.
        #[test]
        fn carving_keeps_a_closed_genus0_surface(
            raw in prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), 5..120),
            grid in prop::bool::ANY,
        ) {
            // On a grid, many points are cospherical and coplanar: degenerate cases.
            let pts: Vec<Point> = raw
                .iter()
                .map(|&(x, y, z)| {
                    let q = |c: f64| if grid { (c * 3.0).round() / 3.0 } else { c };
                    Point::new(q(x), q(y), q(z))
                })
                .collect();
            let mut distinct = pts.clone();
            distinct.sort_by(|a, b| a.coords.as_slice().partial_cmp(b.coords.as_slice()).unwrap());
            distinct.dedup();
            let Ok(t) = delaunay(&distinct) else { return Ok(()) };
            let s = sculpt(&distinct, &t, &Sampling::over(&distinct));
            assert_valid(&distinct, &s);
        }

        /// Samples of dented shapes, where the mending takes sets of cells out: the surface
        /// stays a ball's and keeps every point the carving had put on it.
        #[test]
        fn mending_keeps_a_closed_genus0_surface(shape in 0u64..40, seed in 0u64..1000) {
            let pts = random_on_surface(&crate::data::blob(shape), 2000, seed);
            let t = delaunay(&pts).unwrap();
            let sampling = Sampling::over(&pts);
            let mut carver = Carver::new(&pts, &t, &sampling);
            carver.carve();
            let out: Vec<bool> = carver.at_vertex.iter().map(|&n| n > 0).collect();
            carver.mend();
            prop_assert!(carver.at_vertex.iter().zip(&out).all(|(&n, &was)| n > 0 || !was));
            assert_valid(&pts, &carver.finish());
        }
    }
}
