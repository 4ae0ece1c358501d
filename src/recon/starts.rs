//! Several independent reconstructions, the one of lowest energy kept (beyond the thesis).
//!
//! Where a membrane or a bridge forms depends on the insertion path, and two choices that
//! change nothing but the path move single results by large factors in both directions:
//! how deep MEFA searches after each carcase batch, and how a point ranks the visible faces
//! of one kind (summed distance to the corners, or distance to the face). The criterion's
//! energy tells the good path from the bad without the true surface (README, "Four
//! starts"), so the starts are these choices' combinations, the user's own first.

use std::time::Instant;

use super::optimize::Optimizer;
use super::pipeline::ReconOptions;
use super::progress::{Progress, Silent};
use super::visibility::Ranking;

/// The MEFA depth after each carcase batch in the shallow starts.
pub const SHALLOW_CARCASE_DEPTH: usize = 2;

/// Most starts a reconstruction runs: every combination of the two choices.
pub const MAX_STARTS: usize = 4;

/// What one start chooses; everything else is the user's options.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StartPlan {
    /// MEFA depth of the optimisation after each carcase batch.
    pub carcase_depth: usize,
    /// How the carcase and the completion rank visible faces of one kind.
    pub ranking: Ranking,
}

/// The first `opts.starts` plans: the options as given, then the shallow carcase, then the
/// other ranking with each depth. A shallow start is left out where it would repeat a deep
/// one (no MEFA, or MEFA no deeper than the shallow depth).
pub fn plans(opts: &ReconOptions) -> Vec<StartPlan> {
    let shallow_differs =
        opts.optimizer == Optimizer::Mefa && opts.mefa_depth > SHALLOW_CARCASE_DEPTH;
    let other = match opts.ranking {
        Ranking::Spread => Ranking::Distance,
        Ranking::Distance => Ranking::Spread,
    };
    let mut plans = Vec::new();
    for ranking in [opts.ranking, other] {
        plans.push(StartPlan {
            carcase_depth: opts.mefa_depth,
            ranking,
        });
        if shallow_differs {
            plans.push(StartPlan {
                carcase_depth: SHALLOW_CARCASE_DEPTH,
                ranking,
            });
        }
    }
    plans.truncate(opts.starts.clamp(1, MAX_STARTS));
    plans
}

/// Runs `build` for every plan, two at a time (much of a start is sequential, and two at a
/// time bound the memory by two starts' working sets), and hands each result with its wall
/// time and plan index to `done`, in plan order, as soon as its pair has finished. The first
/// start of each pair reports progress.
pub fn run_all<T: Send>(
    plans: &[StartPlan],
    progress: &dyn Progress,
    build: impl Fn(StartPlan, &dyn Progress) -> T + Sync,
    mut done: impl FnMut(usize, T, f64),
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
        done(2 * k, first.0, first.1);
        if let Some((r, seconds)) = second {
            done(2 * k + 1, r, seconds);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(carcase_depth: usize, ranking: Ranking) -> StartPlan {
        StartPlan {
            carcase_depth,
            ranking,
        }
    }

    #[test]
    fn plans_vary_depth_then_ranking_and_never_repeat() {
        let opts = |starts, optimizer, mefa_depth, ranking| ReconOptions {
            starts,
            optimizer,
            mefa_depth,
            ranking,
            ..ReconOptions::default()
        };
        use Ranking::{Distance, Spread};
        let all = plans(&opts(4, Optimizer::Mefa, 4, Spread));
        let want = [
            plan(4, Spread),
            plan(2, Spread),
            plan(4, Distance),
            plan(2, Distance),
        ];
        assert_eq!(all, want);
        for n in 1..=4 {
            assert_eq!(plans(&opts(n, Optimizer::Mefa, 4, Spread)), want[..n]);
        }
        assert_eq!(
            plans(&opts(4, Optimizer::Mefa, 3, Distance)),
            [
                plan(3, Distance),
                plan(2, Distance),
                plan(3, Spread),
                plan(2, Spread)
            ]
        );
        // Without a deeper search the shallow start would be the same run.
        for (optimizer, depth) in [(Optimizer::Efa, 4), (Optimizer::Mefa, 2)] {
            assert_eq!(
                plans(&opts(4, optimizer, depth, Spread)),
                [plan(depth, Spread), plan(depth, Distance)]
            );
        }
        assert_eq!(
            plans(&opts(9, Optimizer::Mefa, 4, Spread)).len(),
            MAX_STARTS
        );
    }

    #[test]
    fn every_plan_runs_once_and_results_keep_plan_order() {
        let all = plans(&ReconOptions {
            starts: 3,
            ..ReconOptions::default()
        });
        let built = std::sync::Mutex::new(Vec::new());
        let mut got = Vec::new();
        run_all(
            &all,
            &Silent,
            |p, _| {
                built.lock().unwrap().push(p);
                p
            },
            |i, p, _| got.push((i, p)),
        );
        let want: Vec<(usize, StartPlan)> = all.iter().copied().enumerate().collect();
        assert_eq!(got, want);
        assert_eq!(built.into_inner().unwrap().len(), 3);
    }
}
