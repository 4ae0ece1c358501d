//! Kernel micro-benchmarks (issue 2): exact predicate calls per second, Embree segment
//! queries per second against a brute-force loop over all faces of a 112,500-face mesh, and
//! the contact oracle's triangle queries (a face among its neighbours, a needle).
//!
//!     cargo bench --bench kernel
//!
//! Criterion prints the throughput of each case; a summary with the speed-ups follows.

use std::hint::black_box;
use std::time::Instant;

use carcase::data::geodesic_sphere;
use carcase::geometry::Point;
use carcase::kernel::{
    orientation, segment_meets_triangle, triangles_meet_improperly, MeshIndex, Triangle,
};
use criterion::{criterion_group, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Frequency 75: 20 × 75² = 112,500 faces.
const FREQUENCY: u32 = 75;
const BATCH: usize = 1024;

fn random_point(rng: &mut impl Rng) -> Point {
    Point::new(rng.gen(), rng.gen(), rng.gen())
}

/// Pairs of random triangles in the unit cube, about a third of which cross.
fn triangle_pairs(rng: &mut impl Rng) -> Vec<(Triangle, Triangle)> {
    (0..BATCH)
        .map(|i| {
            let i = i as u32;
            let t = Triangle {
                corners: [(); 3].map(|_| random_point(rng)),
                ids: [6 * i, 6 * i + 1, 6 * i + 2],
            };
            let f = Triangle {
                corners: [(); 3].map(|_| random_point(rng)),
                ids: [6 * i + 3, 6 * i + 4, 6 * i + 5],
            };
            (t, f)
        })
        .collect()
}

/// Short radial segments through the unit sphere (each crosses it once), the shape of a
/// visibility query.
fn segments(rng: &mut impl Rng, n: usize) -> Vec<(Point, Point)> {
    (0..n)
        .map(|_| {
            let d = loop {
                let v = random_point(rng).coords * 2.0 - nalgebra::Vector3::repeat(1.0);
                let l = v.norm();
                if l > 0.1 && l < 1.0 {
                    break v / l;
                }
            };
            (Point::from(d * 0.95), Point::from(d * 1.05))
        })
        .collect()
}

struct Fixture {
    index: MeshIndex,
    triangles: Vec<Triangle>,
    segments: Vec<(Point, Point)>,
}

fn fixture() -> Fixture {
    let mesh = geodesic_sphere(1.0, FREQUENCY);
    assert!(mesh.faces.len() >= 100_000);
    let index = MeshIndex::build(&mesh.vertices, &mesh.faces).unwrap();
    let triangles = (0..mesh.faces.len() as u32)
        .map(|f| index.triangle(f))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    Fixture {
        index,
        triangles,
        segments: segments(&mut rng, BATCH),
    }
}

fn brute_hits(triangles: &[Triangle], a: &Point, b: &Point) -> usize {
    triangles
        .iter()
        .filter(|t| segment_meets_triangle(a, b, t))
        .count()
}

fn boxed_brute_hits(triangles: &[Triangle], a: &Point, b: &Point) -> usize {
    let (lo, hi) = (a.inf(b), a.sup(b));
    triangles
        .iter()
        .filter(|t| {
            let (tl, th) = t.bounding_box();
            (0..3).all(|k| tl[k] <= hi[k] && th[k] >= lo[k])
        })
        .filter(|t| segment_meets_triangle(a, b, t))
        .count()
}

fn predicates(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let quads: Vec<[Point; 4]> = (0..BATCH)
        .map(|_| [(); 4].map(|_| random_point(&mut rng)))
        .collect();
    let pairs = triangle_pairs(&mut rng);
    let mut g = c.benchmark_group("exact predicates");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("orientation (random points)", |b| {
        b.iter(|| {
            for [p, q, r, s] in &quads {
                black_box(orientation(p, q, r, s));
            }
        })
    });
    g.bench_function("triangles_meet_improperly (random pairs)", |b| {
        b.iter(|| {
            for (t, f) in &pairs {
                black_box(triangles_meet_improperly(t, f));
            }
        })
    });
    g.finish();
}

fn segment_queries(c: &mut Criterion) {
    let fx = fixture();
    let mut g = c.benchmark_group(format!("segment queries, {} faces", fx.triangles.len()));
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("MeshIndex::segment_hits (Embree)", |b| {
        let mut out = Vec::new();
        b.iter(|| {
            for (p, q) in &fx.segments {
                out.clear();
                fx.index.segment_hits(p, q, &mut out);
                black_box(out.len());
            }
        })
    });
    g.bench_function("MeshIndex::segment_is_free (Embree + exact)", |b| {
        b.iter(|| {
            for (p, q) in &fx.segments {
                black_box(fx.index.segment_is_free(p, q, &[]));
            }
        })
    });
    g.throughput(Throughput::Elements(1));
    g.sample_size(10);
    g.bench_function("brute force: exact test on every face", |b| {
        let mut k = 0;
        b.iter(|| {
            let (p, q) = &fx.segments[k % BATCH];
            k += 1;
            black_box(brute_hits(&fx.triangles, p, q))
        })
    });
    g.finish();
}

/// Queries per second of `f` over `n` calls.
fn rate(n: usize, mut f: impl FnMut(usize)) -> f64 {
    let t = Instant::now();
    for i in 0..n {
        f(i);
    }
    n as f64 / t.elapsed().as_secs_f64()
}

fn summary() {
    let fx = fixture();
    let n = fx.segments.len();
    // The answers agree before anything is timed.
    for (p, q) in fx.segments.iter().take(64) {
        let brute = brute_hits(&fx.triangles, p, q);
        assert_eq!(fx.index.segment_is_free(p, q, &[]), brute == 0);
        assert!(brute > 0);
    }
    let mut out = Vec::new();
    let hits = rate(50 * n, |i| {
        out.clear();
        let (p, q) = &fx.segments[i % n];
        fx.index.segment_hits(p, q, &mut out);
        black_box(out.len());
    });
    let free = rate(50 * n, |i| {
        let (p, q) = &fx.segments[i % n];
        black_box(fx.index.segment_is_free(p, q, &[]));
    });
    let brute = rate(40, |i| {
        let (p, q) = &fx.segments[i % n];
        black_box(brute_hits(&fx.triangles, p, q));
    });
    let boxed = rate(400, |i| {
        let (p, q) = &fx.segments[i % n];
        black_box(boxed_brute_hits(&fx.triangles, p, q));
    });
    // The contact oracle's two kinds of query: a face against the rest (its neighbours
    // share corners), and a carcase needle from a vertex to a far one and its neighbour.
    let faces: Vec<[u32; 3]> = fx.triangles.iter().map(|t| t.ids).collect();
    let local = rate(10 * BATCH, |i| {
        let f = (i * 7919) % faces.len();
        black_box(fx.index.triangle_is_free(faces[f], &[f as u32]));
    });
    let needles: Vec<[u32; 3]> = (0..BATCH)
        .map(|i| {
            let [a, b, _] = faces[(i * 7919) % faces.len()];
            let [_, _, c] = faces[(i * 104_729 + faces.len() / 2) % faces.len()];
            [c, a, b]
        })
        .collect();
    let needle = rate(BATCH, |i| {
        black_box(fx.index.triangle_is_free(needles[i], &[]));
    });
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let quads: Vec<[Point; 4]> = (0..BATCH)
        .map(|_| [(); 4].map(|_| random_point(&mut rng)))
        .collect();
    let pairs = triangle_pairs(&mut rng);
    let orient = rate(2000 * BATCH, |i| {
        let [p, q, r, s] = &quads[i % BATCH];
        black_box(orientation(p, q, r, s));
    });
    let tt = rate(500 * BATCH, |i| {
        let (t, f) = &pairs[i % BATCH];
        black_box(triangles_meet_improperly(t, f));
    });
    let crossing = pairs
        .iter()
        .filter(|(t, f)| triangles_meet_improperly(t, f))
        .count();
    println!("\nsummary ({} faces, one thread)", fx.triangles.len());
    println!(
        "  orientation                       {:>12.0} calls/s",
        orient
    );
    println!(
        "  triangles_meet_improperly         {:>12.0} calls/s ({crossing} of {BATCH} pairs meet)",
        tt
    );
    println!(
        "  segment_hits (Embree)             {:>12.0} queries/s",
        hits
    );
    println!(
        "  segment_is_free (Embree + exact)  {:>12.0} queries/s",
        free
    );
    println!(
        "  triangle_is_free, a face          {:>12.0} queries/s",
        local
    );
    println!(
        "  triangle_is_free, a needle        {:>12.0} queries/s",
        needle
    );
    println!(
        "  brute force, exact on all faces   {:>12.1} queries/s",
        brute
    );
    println!(
        "  brute force, box filter + exact   {:>12.1} queries/s",
        boxed
    );
    println!(
        "  speed-up segment_is_free vs brute force: {:.0}× (vs box-filtered brute force {:.0}×)",
        free / brute,
        free / boxed
    );
}

criterion_group!(benches, predicates, segment_queries);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    summary();
}
