//! The breaking load along one direction: a bracket grown from twice the capacity, then
//! bisection on the load's size.

use crate::sim::TrialOutcome;

/// The first upper end of the bracket, as a multiple of the capacity `c`.
pub const START_FACTOR: f64 = 2.0;

/// The largest load tried, as a multiple of the capacity: a direction that still holds
/// there is reported as breaking at this load, and flagged `capped`.
pub const CAP_FACTOR: f64 = 8.0;

/// Bisection steps once the breaking load is bracketed.
pub const BISECTION_STEPS: u32 = 10;

/// One simulated load and how its trial ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// The load's size along the direction, in force units.
    pub load: f64,
    /// The trial's outcome.
    pub outcome: TrialOutcome,
}

/// How a bisection ended.
#[derive(Clone, Debug, PartialEq)]
pub enum BisectionEnd {
    /// The breaking load lies in `[lo, hi]`.
    Bracketed,
    /// The load [`CAP_FACTOR`]`·c` held: the breaking load is at least that.
    Capped,
    /// A trial failed (`sim_error`), with its reason: there is no breaking load.
    Failed(String),
}

/// The breaking-load search along one direction (see [`bisect`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Bisection {
    /// Every simulated load, in the order tried.
    pub steps: Vec<Step>,
    /// The largest load that held (0 when none did: load 0 is never simulated).
    pub lo: f64,
    /// The smallest load that broke ([`CAP_FACTOR`]`·c` when capped).
    pub hi: f64,
    /// How it ended.
    pub end: BisectionEnd,
}

impl Bisection {
    /// The breaking load: the middle of the final bracket, the cap when capped, `None`
    /// when a trial failed.
    pub fn breaking_load(&self) -> Option<f64> {
        match self.end {
            BisectionEnd::Bracketed => Some(0.5 * (self.lo + self.hi)),
            BisectionEnd::Capped => Some(self.hi),
            BisectionEnd::Failed(_) => None,
        }
    }
}

/// Finds where the load along a direction stops holding: `trial(s)` runs one hold trial
/// with the load of size `s` and returns its outcome (with the reason of a `sim_error`);
/// a load *holds* when the outcome is [`TrialOutcome::held`] (held or shifted).
///
/// ```text
/// bracket    try 2c; while it holds, double it (4c, 8c); 8c holding ends the search
///            (capped: breaking load 8c). The bracket [lo, hi] is then
///            [0, 2c], [2c, 4c] or [4c, 8c]  (width w0 = 2c, 2c or 4c)
/// bisect     10 times: m = (lo + hi)/2; lo = m if m holds, else hi = m
///            → hi − lo = w0 / 1024
/// result     breaking load b = (lo + hi)/2. If holding is monotone in s with threshold
///            t, |b − t| ≤ w0/2048: b/c is within 1/1024 of t/c below 4c, 1/512 up to 8c
/// trials     11 (b < 2c), 12 (b < 4c), 13 (b < 8c), 3 (capped)
/// ```
///
/// Edge cases: a `sim_error` (or a settling outcome, which a settled grasp never gives)
/// ends the search as [`BisectionEnd::Failed`] with its reason; `capacity` must be
/// positive and finite (the caller flags other directions and does not bisect them).
///
/// ```
/// use trigrasp::sim::TrialOutcome;
/// // A synthetic grip that holds below 1.3 capacities.
/// let b = trigrasp::campaign::calibrate::bisect(10.0, |s| {
///     (if s < 13.0 { TrialOutcome::Held } else { TrialOutcome::Slipped }, None)
/// });
/// assert_eq!(b.steps.len(), 11); // 20 broke: the bracket is [0, 20], then 10 halvings
/// assert!((b.breaking_load().unwrap() - 13.0).abs() <= 20.0 / 2048.0);
/// ```
pub fn bisect(
    capacity: f64,
    mut trial: impl FnMut(f64) -> (TrialOutcome, Option<String>),
) -> Bisection {
    let mut search = Search::new(capacity);
    while let Some(load) = search.next_load() {
        let (outcome, error) = trial(load);
        search.record(outcome, error);
    }
    search.finish()
}

/// [`bisect`] one trial at a time, for a caller that runs the trials of many searches
/// together: ask [`Search::next_load`], run that trial, [`Search::record`] its outcome,
/// until `next_load` is `None`; then [`Search::finish`]. The same loads in the same order
/// as `bisect`, and the same result.
///
/// ```
/// use trigrasp::campaign::calibrate::{bisect, Search};
/// use trigrasp::sim::TrialOutcome;
/// let grip = |s: f64| (if s < 13.0 { TrialOutcome::Held } else { TrialOutcome::Slipped }, None);
/// let mut search = Search::new(10.0);
/// while let Some(load) = search.next_load() {
///     let (outcome, error) = grip(load);
///     search.record(outcome, error);
/// }
/// assert_eq!(search.finish(), bisect(10.0, grip));
/// ```
#[derive(Clone, Debug)]
pub struct Search {
    b: Bisection,
    cap: f64,
    /// Bisection steps taken, once the bracket is found (`None` while it grows).
    halvings: Option<u32>,
    over: bool,
}

impl Search {
    /// A search along a direction of capacity `capacity` (positive and finite).
    pub fn new(capacity: f64) -> Self {
        Self {
            b: Bisection {
                steps: Vec::new(),
                lo: 0.0,
                hi: START_FACTOR * capacity,
                end: BisectionEnd::Bracketed,
            },
            cap: CAP_FACTOR * capacity,
            halvings: None,
            over: false,
        }
    }

    /// The load to try next, `None` once the search is over.
    pub fn next_load(&self) -> Option<f64> {
        match self.halvings {
            _ if self.over => None,
            None => Some(self.b.hi),
            Some(_) => Some(0.5 * (self.b.lo + self.b.hi)),
        }
    }

    /// The outcome of the trial at [`Search::next_load`] (with the reason of a
    /// `sim_error`). Does nothing once the search is over.
    pub fn record(&mut self, outcome: TrialOutcome, error: Option<String>) {
        let Some(load) = self.next_load() else {
            return;
        };
        let b = &mut self.b;
        b.steps.push(Step { load, outcome });
        let held = match outcome {
            TrialOutcome::Held | TrialOutcome::Shifted => true,
            TrialOutcome::Slipped => false,
            TrialOutcome::SimError | TrialOutcome::SlippedSettling => {
                b.end = BisectionEnd::Failed(
                    error.unwrap_or_else(|| format!("the trial at load {load} ended {outcome:?}")),
                );
                self.over = true;
                return;
            }
        };
        match self.halvings {
            None if !held => self.halvings = Some(0),
            None if load >= self.cap => {
                b.lo = load;
                b.end = BisectionEnd::Capped;
                self.over = true;
                return;
            }
            None => {
                b.lo = load;
                b.hi = 2.0 * load;
            }
            Some(n) => {
                if held {
                    b.lo = load;
                } else {
                    b.hi = load;
                }
                self.halvings = Some(n + 1);
            }
        }
        self.over = self.halvings == Some(BISECTION_STEPS);
    }

    /// The search's result (as far as it went, if it is not over).
    pub fn finish(self) -> Bisection {
        self.b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grasps::GraspRng;

    fn threshold(t: f64) -> impl FnMut(f64) -> (TrialOutcome, Option<String>) {
        move |s| {
            let o = if s <= t {
                TrialOutcome::Held
            } else {
                TrialOutcome::Slipped
            };
            (o, None)
        }
    }

    /// The documented precision and trial counts, against grips with known thresholds
    /// (random, seeded, and at the bracket's ends).
    #[test]
    fn the_breaking_load_is_within_the_documented_precision_of_a_known_threshold() {
        let mut rng = GraspRng::new(2024, 7);
        let mut cases: Vec<(f64, f64)> = (0..2000)
            .map(|_| (rng.range(0.01, 100.0), rng.range(0.0, 9.0)))
            .collect();
        cases.extend([
            (1.0, 0.0),
            (1.0, 1.999),
            (1.0, 2.0),
            (3.0, 4.0),
            (7.0, 7.99),
        ]);
        for (c, f) in cases {
            let t = f * c;
            let b = bisect(c, threshold(t));
            if f >= CAP_FACTOR {
                assert_eq!(b.end, BisectionEnd::Capped, "c {c} t {t}");
                assert_eq!(b.breaking_load(), Some(CAP_FACTOR * c));
                assert_eq!(b.steps.len(), 3);
                continue;
            }
            let (w0, trials) = if t < 2.0 * c {
                (2.0 * c, 11)
            } else if t < 4.0 * c {
                (2.0 * c, 12)
            } else {
                (4.0 * c, 13)
            };
            assert_eq!(b.end, BisectionEnd::Bracketed);
            assert_eq!(b.steps.len(), trials, "c {c} t {t}");
            let width = b.hi - b.lo;
            assert!((width - w0 / 1024.0).abs() <= 1e-12 * w0, "c {c} t {t}");
            assert!(b.lo <= t && t <= b.hi, "c {c} t {t}: [{}, {}]", b.lo, b.hi);
            let err = (b.breaking_load().unwrap() - t).abs();
            assert!(
                err <= w0 / 2048.0 * (1.0 + 1e-12),
                "c {c} t {t}: off by {err}"
            );
            // The steps say the same as the bracket: every load at most lo held, every
            // one at least hi broke.
            for s in &b.steps {
                assert_eq!(s.outcome.held(), s.load <= b.lo, "{s:?}");
            }
        }
    }

    #[test]
    fn a_failed_trial_ends_the_search_with_its_reason() {
        let mut n = 0;
        let b = bisect(1.0, |s| {
            n += 1;
            if n == 4 {
                (
                    TrialOutcome::SimError,
                    Some("the state became non-finite".into()),
                )
            } else {
                threshold(0.7)(s)
            }
        });
        assert_eq!(b.steps.len(), 4);
        assert_eq!(
            b.end,
            BisectionEnd::Failed("the state became non-finite".into())
        );
        assert_eq!(b.breaking_load(), None);
    }
    /// `bisect` as it was written before [`Search`] (one loop growing the bracket, one
    /// loop halving it), kept as the oracle of the state machine.
    fn bisect_as_loops(
        capacity: f64,
        mut trial: impl FnMut(f64) -> (TrialOutcome, Option<String>),
    ) -> Bisection {
        let mut b = Bisection {
            steps: Vec::new(),
            lo: 0.0,
            hi: START_FACTOR * capacity,
            end: BisectionEnd::Bracketed,
        };
        let cap = CAP_FACTOR * capacity;
        let mut run = |b: &mut Bisection, load: f64| -> Option<bool> {
            let (outcome, error) = trial(load);
            b.steps.push(Step { load, outcome });
            match outcome {
                TrialOutcome::Held | TrialOutcome::Shifted => Some(true),
                TrialOutcome::Slipped => Some(false),
                _ => {
                    b.end =
                        BisectionEnd::Failed(error.unwrap_or_else(|| {
                            format!("the trial at load {load} ended {outcome:?}")
                        }));
                    None
                }
            }
        };
        loop {
            let hi = b.hi;
            match run(&mut b, hi) {
                None => return b,
                Some(false) => break,
                Some(true) if hi >= cap => {
                    b.lo = hi;
                    b.end = BisectionEnd::Capped;
                    return b;
                }
                Some(true) => {
                    b.lo = hi;
                    b.hi = 2.0 * hi;
                }
            }
        }
        for _ in 0..BISECTION_STEPS {
            let mid = 0.5 * (b.lo + b.hi);
            match run(&mut b, mid) {
                None => return b,
                Some(true) => b.lo = mid,
                Some(false) => b.hi = mid,
            }
        }
        b
    }

    /// The same loads, outcomes and end as the loops, on grips whose outcomes are drawn
    /// at random (not monotone in the load; failures, with and without a reason, and
    /// settling outcomes included), and on monotone ones.
    #[test]
    fn the_search_tries_what_the_loops_tried() {
        let outcomes = [
            TrialOutcome::Held,
            TrialOutcome::Shifted,
            TrialOutcome::Slipped,
            TrialOutcome::SimError,
            TrialOutcome::SlippedSettling,
        ];
        for case in 0..5000u64 {
            let mut rng = GraspRng::new(77, case);
            let c = rng.range(0.01, 50.0);
            // Mostly held or slipped, a failure now and then.
            let weights = [rng.range(0.0, 1.0), 0.2, rng.range(0.0, 1.0), 0.03, 0.01];
            let grip = |seed: u64| {
                let mut r = GraspRng::new(seed, 1);
                move |_s: f64| {
                    let total: f64 = weights.iter().sum();
                    let mut x = r.range(0.0, total);
                    let mut k = 0;
                    while k + 1 < weights.len() && x >= weights[k] {
                        x -= weights[k];
                        k += 1;
                    }
                    let o = outcomes[k];
                    let reason =
                        (o == TrialOutcome::SimError && x < 0.015).then(|| "boom".to_string());
                    (o, reason)
                }
            };
            assert_eq!(
                bisect(c, grip(case)),
                bisect_as_loops(c, grip(case)),
                "case {case}"
            );
            let t = rng.range(0.0, 9.0) * c;
            assert_eq!(bisect(c, threshold(t)), bisect_as_loops(c, threshold(t)));
        }
    }
}
