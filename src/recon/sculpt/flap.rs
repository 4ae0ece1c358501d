//! Removing several cells at once. A cell whose apex is already on the surface (uncovered
//! from another side) cannot go alone: the surface would pinch there. Together with other
//! cells it can, when the cells form a ball that meets the surface in one disk: then the
//! solid stays a ball (the surface loses the disk and gains the rest of the set's boundary,
//! which the disk's rim joins to the rest). The single-cell rules of the carving are the
//! cases of one cell.

use rustc_hash::FxHashMap;

/// An edge by its sorted vertex ids.
pub(super) type Edge = (u32, u32);

pub(super) fn edge_key(a: u32, b: u32) -> Edge {
    (a.min(b), a.max(b))
}

/// What a set's removal would do to the surface's edge lengths.
pub(super) struct Removal {
    /// The longest edge of the facets that leave the surface.
    pub(super) old: f64,
    /// The longest edge of the facets that join it.
    pub(super) new: f64,
}

/// The link of a vertex in the set's boundary: one edge (the other two vertices) per
/// boundary facet at it, and the same for its open facets alone.
#[derive(Default)]
struct Links {
    all: Vec<(u32, u32)>,
    open: Vec<(u32, u32)>,
}

#[derive(Default)]
struct EdgeUse {
    all: u32,
    open: u32,
}

/// Whether the triangles at a vertex, given as the edges of its link (the other two
/// vertices of each), form one fan: a cycle when `closed`, else a path.
fn one_fan(link: &[(u32, u32)], closed: bool) -> bool {
    let mut degree: FxHashMap<u32, u32> = FxHashMap::default();
    for &(a, b) in link {
        *degree.entry(a).or_default() += 1;
        *degree.entry(b).or_default() += 1;
    }
    let ends: Vec<u32> = degree
        .iter()
        .filter(|(_, &d)| d == 1)
        .map(|(&w, _)| w)
        .collect();
    if ends.len() != if closed { 0 } else { 2 } || degree.values().any(|&d| d > 2) {
        return false;
    }
    // Degrees at most two: the link is paths and cycles; one fan walks all of it.
    let mut used = vec![false; link.len()];
    let Some(mut at) = ends.first().copied().or(link.first().map(|e| e.0)) else {
        return false;
    };
    let mut walked = 0;
    while let Some(i) = (0..link.len()).find(|&i| !used[i] && (link[i].0 == at || link[i].1 == at))
    {
        used[i] = true;
        walked += 1;
        at = if link[i].0 == at {
            link[i].1
        } else {
            link[i].0
        };
    }
    walked == link.len()
}

/// Whether `facets` are edge-connected.
fn connected(facets: &[[u32; 3]]) -> bool {
    let mut by_edge: FxHashMap<Edge, Vec<usize>> = FxHashMap::default();
    for (i, f) in facets.iter().enumerate() {
        for k in 0..3 {
            by_edge
                .entry(edge_key(f[k], f[(k + 1) % 3]))
                .or_default()
                .push(i);
        }
    }
    let mut reached = vec![false; facets.len()];
    let mut stack = vec![0];
    reached[0] = true;
    let mut n = 1;
    while let Some(i) = stack.pop() {
        let f = facets[i];
        for k in 0..3 {
            for &j in &by_edge[&edge_key(f[k], f[(k + 1) % 3])] {
                if !reached[j] {
                    reached[j] = true;
                    n += 1;
                    stack.push(j);
                }
            }
        }
    }
    n == facets.len()
}

/// Whether the carving may remove a set of cells whose boundary is `facets` (each marked
/// open when it is on the solid's surface now): the set is a ball (its boundary one sphere
/// through all of the set's `vertices`), its open facets one disk with every vertex on the
/// disk's rim (an inner vertex would leave the surface), and the set meets the surface
/// nowhere else (`exposed_vertex`/`exposed_edge` say what is on it now). What the removal
/// would do to the edge lengths is [`lengths`].
pub(super) fn may_remove(
    facets: &[([u32; 3], bool)],
    vertices: &[u32],
    exposed_vertex: impl Fn(u32) -> bool,
    exposed_edge: impl Fn(Edge) -> bool,
) -> bool {
    let open: Vec<[u32; 3]> = facets.iter().filter(|f| f.1).map(|f| f.0).collect();
    if open.is_empty() {
        return false;
    }
    let mut uses: FxHashMap<Edge, EdgeUse> = FxHashMap::default();
    let mut links: FxHashMap<u32, Links> = FxHashMap::default();
    for &(f, is_open) in facets {
        for k in 0..3 {
            let u = uses.entry(edge_key(f[k], f[(k + 1) % 3])).or_default();
            u.all += 1;
            u.open += u32::from(is_open);
            let l = links.entry(f[k]).or_default();
            let e = (f[(k + 1) % 3], f[(k + 2) % 3]);
            l.all.push(e);
            if is_open {
                l.open.push(e);
            }
        }
    }
    // A sphere: every edge in two facets, V - E + F = 2, connected, a cycle at each vertex.
    if uses.values().any(|u| u.all != 2)
        || links.len() + facets.len() != uses.len() + 2
        || vertices.iter().any(|v| !links.contains_key(v))
    {
        return false;
    }
    let all: Vec<[u32; 3]> = facets.iter().map(|f| f.0).collect();
    if !links.values().all(|l| one_fan(&l.all, true)) || !connected(&all) {
        return false;
    }
    // The open facets: one disk, all its vertices on its rim; nothing else exposed.
    let open_vertices = links.values().filter(|l| !l.open.is_empty()).count();
    let open_edges = uses.values().filter(|u| u.open > 0).count();
    if open_vertices + open.len() != open_edges + 1 || !connected(&open) {
        return false;
    }
    for (&v, l) in &links {
        let fine = if l.open.is_empty() {
            !exposed_vertex(v)
        } else {
            one_fan(&l.open, false)
        };
        if !fine {
            return false;
        }
    }
    !uses.iter().any(|(&e, u)| u.open == 0 && exposed_edge(e))
}

/// What removing a set whose boundary is `facets` does to the surface's edges: the longest
/// edge of the open facets, and the longest of the edges no open facet has. Cheap (a few
/// dozen edges), so a caller that wants only removals that shorten the surface asks this
/// before [`may_remove`]: on 20 slices of a bunny (31k points) the mending searched sets of
/// cells for 170k cells, and the topology was most of its 39 s.
pub(super) fn lengths(facets: &[([u32; 3], bool)], len: impl Fn(u32, u32) -> f64) -> Removal {
    let edges = |open: bool| {
        facets
            .iter()
            .filter(move |f| f.1 == open)
            .flat_map(|&(f, _)| (0..3).map(move |k| edge_key(f[k], f[(k + 1) % 3])))
    };
    let mut open: Vec<Edge> = edges(true).collect();
    open.sort_unstable();
    open.dedup();
    let longest =
        |es: &mut dyn Iterator<Item = Edge>| es.map(|e| len(e.0, e.1)).fold(0.0, f64::max);
    Removal {
        old: longest(&mut open.iter().copied()),
        new: longest(&mut edges(false).filter(|e| open.binary_search(e).is_err())),
    }
}
