//! `validate --convergence`: do the outcomes depend on the time step?

use rayon::prelude::*;
use serde::Serialize;

use super::{plan_wrenches, validate_grasp, validate_total, Prediction, ValidateConfig};
use crate::input::Scenario;
use crate::sim::{simulate_many, SimConfig, TrialOutcome, MAX_RIGS};

/// How many grasps the convergence check re-simulates: the first ones of the run (of
/// its shard), all of them when there are fewer.
pub const CONVERGENCE_GRASPS: u64 = 200;

/// How the outcomes of a subsample change when the simulation is refined: the run's
/// first [`CONVERGENCE_GRASPS`] grasps simulated again with half the time step and twice
/// the solver substeps.
///
/// ```text
/// flip      a trial simulated both times (its grasp settled both times, no sim_error)
///           whose held() differs
/// flip_rate flips / trials
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Convergence {
    /// Grasps re-simulated.
    pub grasps: u64,
    /// The refined time step, s.
    pub dt: f64,
    /// The refined substeps.
    pub substeps: usize,
    /// Trials simulated at both settings.
    pub trials: u64,
    /// Of them, whose outcome (held or not) changed.
    pub flips: u64,
    /// `flips / trials` (0 when there are no trials).
    pub flip_rate: f64,
    /// Trials simulated at both settings that the capacity does not call borderline.
    pub decided_trials: u64,
    /// Of them, whose outcome changed.
    pub decided_flips: u64,
    /// `decided_flips / decided_trials`.
    pub decided_flip_rate: f64,
    /// Grasps that settled at one setting and not at the other.
    pub settle_flips: u64,
}

/// Runs the convergence check of a validation (see [`Convergence`]): every grasp of the
/// subsample is simulated at the run's settings and at the refined ones, on all cores.
///
/// Edge cases: a refined substep count above the simulation's limit (64) is capped there.
pub fn convergence(scenario: &Scenario, config: &ValidateConfig) -> Convergence {
    let fine = SimConfig {
        dt: config.sim.dt / 2.0,
        substeps: (config.sim.substeps * 2).min(64),
        ..config.sim.clone()
    };
    let n = config
        .shard
        .len(validate_total(scenario, config))
        .min(CONVERGENCE_GRASPS);
    let plan = config.wrench_plan(&scenario.polygon);
    let load = |rho_limit: f64| config.sim.load_ratio * rho_limit;
    // In chunks simulated together, as `validate` does (the same bits as alone).
    let chunks: Vec<u64> = (0..n).step_by(MAX_RIGS).collect();
    let per_grasp: Vec<[u64; 5]> = chunks
        .into_par_iter()
        .flat_map_iter(|start| {
            let planned: Vec<_> = (start..(start + MAX_RIGS as u64).min(n))
                .map(|j| {
                    let (id, grasp) = validate_grasp(scenario, config, config.shard.global(j));
                    let fc = trigrasp_core::wrench_verdict(&grasp).is_force_closure();
                    let wrenches = plan_wrenches(&grasp, &id, fc, &plan);
                    let dirs: Vec<_> = wrenches.iter().map(|w| w.dir).collect();
                    (grasp, wrenches, dirs)
                })
                .collect();
            let jobs: Vec<_> = planned.iter().map(|(g, _, d)| (g, &d[..])).collect();
            let coarse = simulate_many(&scenario.polygon, &config.sim, &jobs);
            let refined = simulate_many(&scenario.polygon, &fine, &jobs);
            let run = |o: &TrialOutcome| {
                !matches!(o, TrialOutcome::SlippedSettling | TrialOutcome::SimError)
            };
            let counts: Vec<[u64; 5]> = planned
                .iter()
                .zip(coarse.iter().zip(&refined))
                .map(|((_, wrenches, _), (a, b))| {
                    let mut c = [0u64; 5];
                    let pairs = a.trials.iter().zip(&b.trials);
                    for (w, ((x, _), (y, _))) in wrenches.iter().zip(pairs) {
                        if run(x) && run(y) {
                            let flip = u64::from(x.held() != y.held());
                            c[0] += 1;
                            c[1] += flip;
                            let p = w.prediction(load(a.force_limit), config.band);
                            if p != Prediction::Borderline {
                                c[2] += 1;
                                c[3] += flip;
                            }
                        }
                    }
                    c[4] = u64::from(a.settled != b.settled);
                    c
                })
                .collect();
            counts
        })
        .collect();
    let sum = per_grasp.iter().fold([0u64; 5], |mut s, c| {
        s.iter_mut().zip(c).for_each(|(x, y)| *x += y);
        s
    });
    let rate = |a: u64, b: u64| if b == 0 { 0.0 } else { a as f64 / b as f64 };
    let [trials, flips, decided_trials, decided_flips, settle_flips] = sum;
    Convergence {
        grasps: n,
        dt: fine.dt,
        substeps: fine.substeps,
        trials,
        flips,
        flip_rate: rate(flips, trials),
        decided_trials,
        decided_flips,
        decided_flip_rate: rate(decided_flips, decided_trials),
        settle_flips,
    }
}
