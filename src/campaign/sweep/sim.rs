//! `sweep --sim`: the validator at each half-angle, on the sweep's first grasps.

use serde::{Deserialize, Serialize};
use trigrasp_core::Friction;

use crate::campaign::sweep::SweepConfig;
use crate::campaign::validate::{validate, ValidateConfig};
use crate::campaign::wilson_interval;
use crate::input::Scenario;
use crate::output::Progress;
use crate::sim::SimConfig;
use crate::Error;

/// What `--sim` runs at each half-angle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweepSim {
    /// How many grasps are simulated: the sweep's first ones (the same contacts at every
    /// half-angle, as the analytic part).
    pub grasps: u64,
    /// Random wrenches per grasp (their directions depend on the seed and the grasp's
    /// index only, so they too are the same at every half-angle).
    pub wrenches: usize,
    /// The physics.
    pub sim: SimConfig,
}

impl Default for SweepSim {
    fn default() -> Self {
        Self {
            grasps: 200,
            wrenches: 16,
            sim: SimConfig::default(),
        }
    }
}

/// The simulation at one half-angle: how many grasps held, and how often the exact
/// test disagreed with the simulation, with its Wilson 95% interval.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SimPoint {
    /// Grasps simulated.
    pub grasps: u64,
    /// Grasps that held under every wrench.
    pub held: u64,
    /// `held / grasps`.
    pub held_fraction: f64,
    /// Grasps where the exact verdict disagrees with the simulation.
    pub disagreements: u64,
    /// `disagreements / grasps`.
    pub disagreement_rate: f64,
    /// Lower end of its Wilson 95% interval.
    pub disagreement_rate_lo: f64,
    /// Upper end of its Wilson 95% interval.
    pub disagreement_rate_hi: f64,
}

/// What the simulation at one half-angle counted: the journaled state of a
/// [`SimPoint`] (counts add up across shards; the rates are recomputed from them).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SimCounts {
    /// Grasps simulated.
    pub grasps: u64,
    /// Grasps that held under every wrench.
    pub held: u64,
    /// Grasps where the exact verdict disagrees with the simulation.
    pub disagreements: u64,
}

impl SimCounts {
    /// The rates and the Wilson 95% interval of the counts.
    ///
    /// ```
    /// let p = trigrasp::campaign::sweep::SimCounts { grasps: 4, held: 3, disagreements: 1 }.point();
    /// assert_eq!((p.held_fraction, p.disagreement_rate), (0.75, 0.25));
    /// ```
    pub fn point(&self) -> SimPoint {
        let (lo, hi) = wilson_interval(self.disagreements, self.grasps);
        let frac = |k: u64| {
            if self.grasps == 0 {
                0.0
            } else {
                k as f64 / self.grasps as f64
            }
        };
        SimPoint {
            grasps: self.grasps,
            held: self.held,
            held_fraction: frac(self.held),
            disagreements: self.disagreements,
            disagreement_rate: frac(self.disagreements),
            disagreement_rate_lo: lo,
            disagreement_rate_hi: hi,
        }
    }
}

/// Runs the validator on the sweep's first `config.grasps` grasps with `friction` (its
/// random grasps, or with `sweep.explicit` the scenario's explicit ones), those of the
/// sweep's shard only.
pub(super) fn simulate_at(
    scenario: &Scenario,
    friction: Friction,
    sweep: &SweepConfig,
    config: &SweepSim,
    progress: &Progress,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<SimCounts, Error> {
    let mut sc = scenario.clone();
    sc.friction = friction;
    if !sweep.explicit {
        sc.grasps.clear();
    }
    let vc = ValidateConfig {
        grasps: config.grasps,
        wrenches: config.wrenches,
        seed: sweep.seed,
        sim: config.sim.clone(),
        band: crate::campaign::validate::DEFAULT_BAND,
        slide: crate::campaign::validate::DEFAULT_SLIDE,
        shard: sweep.shard,
        regions: false,
    };
    // A stop inside the half-angle's simulations ends them at once (validate checks it
    // per grasp); the half-angle is not committed and a resume simulates it again.
    let s = validate(&sc, &vc, None, progress, stop)?;
    let m = s.methods.wrench.per_grasp;
    Ok(SimCounts {
        grasps: s.grasps,
        held: m.fc_held + m.nonfc_held,
        disagreements: m.disagreements(),
    })
}
