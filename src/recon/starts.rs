//! Several independent reconstructions, the one of lowest energy kept unless another lies
//! far closer to the points (beyond the thesis).
//!
//! Where a membrane or a bridge forms depends on the insertion path, and choices that change
//! nothing but the path move single results by large factors in both directions: the order
//! the points go in (the thesis' sweep away from v*, or coarse to fine), how deep MEFA
//! searches after each insertion batch, and how a point ranks the visible faces of one kind
//! (summed distance to the corners, or distance to the face), or whether there is a path at
//! all (the carcase carved out of the Delaunay tetrahedralisation, `super::sculpt`). The
//! criterion's energy, overruled where one result lies far closer to the points than the
//! other (`super::misfit::Judgement::prevails`), tells the good result from the bad without
//! the true surface (README, "Four starts" and "Draws"), so the starts are four such ways,
//! the user's own options first. A dense input leaves the path less to decide, so from
//! [`ONE_START_FROM`] points one start runs unless the user asks for more, drawn up to
//! [`DRAWS`] times: its seed orders the points it inserts, and on dense scans the draw
//! alone moves the result by large factors.

use std::time::Instant;

use super::optimize::Optimizer;
use super::pipeline::ReconOptions;
use super::progress::{Progress, Silent};
use super::reorder::Order;
use super::visibility::Ranking;

/// Most starts a reconstruction runs.
pub const MAX_STARTS: usize = 4;

/// Inputs of this many distinct points or more run one start unless the user asks for
/// more. On the 37 inputs of the three CGAL suites, one sculpted start had the four starts'
/// Hausdorff distance (to 0.01 ‰) on every input from 10,875 points up (13 inputs; 6 of
/// them from 20,000 up, at a fifth to a tenth of the time), while on the 24 smaller ones the
/// starts changed it by more than 0.02 ‰ on 7. Dense inputs leave the insertion path little to decide,
/// and the extra starts cost each about what the sculpted one does, or up to six times
/// more (the thesis starts): a 100k sample of a sphere took 58× AFSR's time with four, 4.7×
/// with the sculpted start alone.
pub const ONE_START_FROM: usize = 20_000;

/// How many draws of the one start run on inputs of [`ONE_START_FROM`] points or more, with
/// the seeds `seed`, `seed + 1`, …: the draws differ in the order the points the sculpted
/// carcase leaves inside go in, and with that in where membranes form and which repair
/// passes succeed. Seeds 0, 1, 2 on the dense suite's 50k-point scans (README, "Draws"):
/// camel 151.6, 35.2 and 29.5 ‰, camel's slices 74.3, 151.9 and 28.6, dino 17.0, 14.8 and
/// 3.69; at stop 22 three draws put 11 of its 15 inputs within AFSR's distance (one: 9).
/// Where the seed orders nothing (the carcase left no point inside, or the order takes no
/// seed) one draw runs, so a sphere's 100k points cost what one start costs; where the
/// first two fit the points alike ([`super::misfit::Judgement::settled`]) the third does
/// not run.
pub const DRAWS: usize = 3;

/// How many starts a reconstruction runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Starts {
    /// All four, or on inputs of [`ONE_START_FROM`] points or more [`DRAWS`] draws of one:
    /// the sculpted start, or the user's order where it is not the thesis'.
    Auto,
    /// The first n plans (1 to [`MAX_STARTS`]).
    Count(usize),
}

impl serde::Serialize for Starts {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self {
            Starts::Auto => s.serialize_str("auto"),
            Starts::Count(n) => s.serialize_u64(n as u64),
        }
    }
}

/// The MEFA depth after each insertion round of the starts without a thesis carcase (coarse
/// to fine, and the points a sculpted carcase left inside). On the 37 inputs of the three
/// CGAL suites, one start each, coarse to fine with depth 2 during insertion and the full
/// depth only in the final pass was closer to the true surface than with the full depth
/// throughout on 7 and farther on 3, and 1.1× faster (1.5× on a 100k sphere, at the same
/// final energy).
pub const SHALLOW_INSERTION_DEPTH: usize = 2;

/// What one start chooses; everything else is the user's options.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StartPlan {
    /// Insertion order.
    pub order: Order,
    /// MEFA depth of the optimisation after each insertion batch: the carcase's batches, or
    /// in the coarse-to-fine order (which has no carcase) the completion's rounds. The final
    /// optimisation always searches to the user's depth.
    pub insertion_depth: usize,
    /// How the carcase and the completion rank visible faces of one kind.
    pub ranking: Ranking,
    /// The seed of the order (random, and coarse to fine for the points a coarse or
    /// sculpted start inserts).
    pub seed: u64,
}

impl StartPlan {
    /// What decides the run: without MEFA the insertion depth does not matter. (The plans
    /// compared here all have the user's seed, and depths no deeper than the user's MEFA.)
    fn effective(&self, opts: &ReconOptions) -> (Order, usize, Ranking) {
        let depth = match opts.optimizer {
            Optimizer::None => 0,
            Optimizer::Efa => 1,
            Optimizer::Mefa => self.insertion_depth.max(1),
        };
        (self.order, depth, self.ranking)
    }
}

/// The plans of `opts.starts` for `n` distinct points: the user's order and depth with
/// their ranking, then with the other ranking, then coarse to fine and the sculpted carcase,
/// both with shallow flips during insertion. A plan that would repeat an earlier run is left
/// out, so `--order coarse` and `--order sculpt` run three starts. [`Starts::Auto`] on a
/// large input runs [`DRAWS`] draws of the sculpted plan (the user's, if they chose another
/// order than the thesis'), one where the order takes no seed.
///
/// Chosen by running every candidate start alone on the 37 inputs of the three CGAL suites
/// and reading off which start the energy would keep in each set (README, "Four starts" and
/// "The sculpted start"): the sculpted start took the place of coarse to fine with EFA
/// alone, for two more inputs within AFSR's distance (28), a lower geometric mean distance
/// and a fraction of that start's time.
pub fn plans(opts: &ReconOptions, n: usize) -> Vec<StartPlan> {
    let other = match opts.ranking {
        Ranking::Spread => Ranking::Distance,
        Ranking::Distance => Ranking::Spread,
    };
    // The starts without a thesis carcase insert with shallow flips whoever asks for them.
    let user_depth = match opts.order {
        Order::Coarse | Order::Sculpt => opts.mefa_depth.min(SHALLOW_INSERTION_DEPTH),
        _ => opts.mefa_depth,
    };
    let user = |ranking| StartPlan {
        order: opts.order,
        insertion_depth: user_depth,
        ranking,
        seed: opts.seed,
    };
    // Never deeper than the user's MEFA: `--mefa-depth 1` inserted with depth-2 sequences
    // in these starts, so its runs were not EFA's.
    let shallow = |order| StartPlan {
        order,
        insertion_depth: SHALLOW_INSERTION_DEPTH.min(opts.mefa_depth),
        ranking: opts.ranking,
        seed: opts.seed,
    };
    let all = [
        user(opts.ranking),
        user(other),
        shallow(Order::Coarse),
        shallow(Order::Sculpt),
    ];
    let mut plans: Vec<StartPlan> = Vec::new();
    for plan in all {
        if !plans
            .iter()
            .any(|p| p.effective(opts) == plan.effective(opts))
        {
            plans.push(plan);
        }
    }
    match opts.starts {
        Starts::Count(k) => plans.truncate(k.clamp(1, MAX_STARTS)),
        Starts::Auto if n < ONE_START_FROM => {}
        Starts::Auto => {
            let one = if opts.order == Order::Thesis {
                shallow(Order::Sculpt)
            } else {
                plans[0]
            };
            let draws = if one.order.takes_seed() { DRAWS } else { 1 };
            plans = (0..draws as u64)
                .map(|i| StartPlan {
                    seed: opts.seed.wrapping_add(i),
                    ..one
                })
                .collect();
        }
    }
    plans
}

/// Whether `plans` are draws of one start: the same plan with different seeds.
pub fn are_draws(plans: &[StartPlan]) -> bool {
    let unseeded = |p: &StartPlan| StartPlan { seed: 0, ..*p };
    plans.len() > 1 && plans.iter().all(|p| unseeded(p) == unseeded(&plans[0]))
}

/// Runs `build` for every plan, two at a time (much of a start is sequential, and two at a
/// time bound the memory by two starts' working sets), and hands each result with its wall
/// time and plan index to `done`, in plan order, as soon as its pair has finished. The first
/// start of each pair reports progress. What `done` answers for the last start of a pair
/// decides whether the next pair runs.
pub fn run_all<T: Send>(
    plans: &[StartPlan],
    progress: &dyn Progress,
    build: impl Fn(StartPlan, &dyn Progress) -> T + Sync,
    mut done: impl FnMut(usize, T, f64) -> bool,
) {
    let timed = |plan: StartPlan, progress: &dyn Progress| {
        let t = Instant::now();
        let r = build(plan, progress);
        (r, t.elapsed().as_secs_f64())
    };
    for (k, pair) in plans.chunks(2).enumerate() {
        let (first, second) = match *pair {
            [a, b] => {
                let (x, y) = rayon::join(|| timed(a, progress), || timed(b, &Silent));
                (x, Some(y))
            }
            [a] => (timed(a, progress), None),
            _ => unreachable!("chunks of two"),
        };
        let mut go_on = done(2 * k, first.0, first.1);
        if let Some((r, seconds)) = second {
            go_on = done(2 * k + 1, r, seconds);
        }
        if !go_on {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(order: Order, insertion_depth: usize, ranking: Ranking) -> StartPlan {
        StartPlan {
            order,
            insertion_depth,
            ranking,
            seed: 0,
        }
    }

    fn opts(starts: usize, order: Order, optimizer: Optimizer, depth: usize) -> ReconOptions {
        ReconOptions {
            starts: Starts::Count(starts),
            order,
            optimizer,
            mefa_depth: depth,
            ..ReconOptions::default()
        }
    }

    #[test]
    fn plans_vary_ranking_then_order_and_never_repeat() {
        use Order::{Coarse, Sculpt, Thesis};
        use Ranking::{Distance, Spread};
        let all = plans(&opts(4, Thesis, Optimizer::Mefa, 4), 100);
        let want = [
            plan(Thesis, 4, Spread),
            plan(Thesis, 4, Distance),
            plan(Coarse, 2, Spread),
            plan(Sculpt, 2, Spread),
        ];
        assert_eq!(all, want);
        for n in 1..=4 {
            assert_eq!(plans(&opts(n, Thesis, Optimizer::Mefa, 4), 100), want[..n]);
        }
        // The user's ranking leads, and the shallow starts take it.
        let distance = ReconOptions {
            ranking: Distance,
            ..opts(4, Order::Random, Optimizer::Mefa, 3)
        };
        assert_eq!(
            plans(&distance, 100),
            [
                plan(Order::Random, 3, Distance),
                plan(Order::Random, 3, Spread),
                plan(Coarse, 2, Distance),
                plan(Sculpt, 2, Distance)
            ]
        );
        // Coarse to fine or sculpted, asked for, inserts shallow too, and one of the
        // shallow starts is then a repeat.
        let coarse = [
            plan(Coarse, 2, Spread),
            plan(Coarse, 2, Distance),
            plan(Sculpt, 2, Spread),
        ];
        let sculpt = [
            plan(Sculpt, 2, Spread),
            plan(Sculpt, 2, Distance),
            plan(Coarse, 2, Spread),
        ];
        assert_eq!(plans(&opts(4, Coarse, Optimizer::Mefa, 4), 100), coarse);
        assert_eq!(plans(&opts(4, Sculpt, Optimizer::Mefa, 4), 100), sculpt);
        // A depth the optimiser does not reach repeats a run, and is left out.
        let repeats: [(ReconOptions, &[StartPlan]); 3] = [
            (
                opts(4, Coarse, Optimizer::Mefa, 1),
                &[
                    plan(Coarse, 1, Spread),
                    plan(Coarse, 1, Distance),
                    plan(Sculpt, 1, Spread),
                ],
            ),
            (opts(4, Sculpt, Optimizer::Efa, 4), &sculpt),
            (
                opts(4, Thesis, Optimizer::Efa, 4),
                &[
                    plan(Thesis, 4, Spread),
                    plan(Thesis, 4, Distance),
                    plan(Coarse, 2, Spread),
                    plan(Sculpt, 2, Spread),
                ],
            ),
        ];
        for (o, want) in repeats {
            assert_eq!(plans(&o, 100), want);
        }
        assert_eq!(
            plans(&opts(9, Thesis, Optimizer::Mefa, 4), 100).len(),
            MAX_STARTS
        );
    }

    #[test]
    fn large_inputs_run_draws_of_one_start_unless_starts_are_asked_for() {
        use Order::{Coarse, Input, Random, Sculpt, Thesis};
        let auto = |order| ReconOptions {
            order,
            seed: 7,
            ..ReconOptions::default()
        };
        let four = plans(&auto(Thesis), ONE_START_FROM - 1);
        assert!(four.iter().all(|p| p.seed == 7));
        assert_eq!(
            four,
            plans(
                &ReconOptions {
                    seed: 7,
                    ..opts(4, Thesis, Optimizer::Mefa, 4)
                },
                1
            )
        );
        let large = ONE_START_FROM;
        let draws = plans(&auto(Thesis), large);
        assert_eq!(draws.len(), DRAWS);
        for (i, d) in draws.iter().enumerate() {
            assert_eq!(
                *d,
                StartPlan {
                    seed: 7 + i as u64,
                    ..four[3]
                }
            );
        }
        assert_eq!(four[3].order, Sculpt);
        // The user's own order, where they chose one; one draw where it takes no seed.
        for order in [Random, Coarse, Sculpt] {
            let got = plans(&auto(order), large);
            assert_eq!(got.len(), DRAWS);
            assert_eq!(got[..1], plans(&auto(order), 10)[..1]);
        }
        assert_eq!(plans(&auto(Input), large), plans(&auto(Input), 10)[..1]);
        let asked = ReconOptions {
            starts: Starts::Count(4),
            ..auto(Thesis)
        };
        assert_eq!(plans(&asked, 10 * large), four);
    }

    #[test]
    fn every_plan_runs_once_and_results_keep_plan_order() {
        let all = plans(
            &ReconOptions {
                starts: Starts::Count(3),
                ..ReconOptions::default()
            },
            100,
        );
        let built = std::sync::Mutex::new(Vec::new());
        let mut got = Vec::new();
        run_all(
            &all,
            &Silent,
            |p, _| {
                built.lock().unwrap().push(p);
                p
            },
            |i, p, _| {
                got.push((i, p));
                true
            },
        );
        let want: Vec<(usize, StartPlan)> = all.iter().copied().enumerate().collect();
        assert_eq!(got, want);
        assert_eq!(built.into_inner().unwrap().len(), 3);
        assert!(!are_draws(&all));
    }

    #[test]
    fn the_answer_for_a_pair_decides_whether_the_next_runs() {
        let draws = plans(&ReconOptions::default(), ONE_START_FROM);
        assert!(are_draws(&draws) && draws.len() == 3);
        assert!(!are_draws(&draws[..1]));
        for stop_after in [0, 1, 2] {
            let mut got = Vec::new();
            run_all(
                &draws,
                &Silent,
                |p, _| p.seed,
                |i, seed, _| {
                    got.push(seed);
                    i != stop_after
                },
            );
            // Only the pair's last answer counts, and a pair that stops hands in both.
            let want: &[u64] = if stop_after == 1 { &[0, 1] } else { &[0, 1, 2] };
            assert_eq!(got, want, "stop after {stop_after}");
        }
    }
}
