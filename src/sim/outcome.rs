//! How a trial ended, and how far the object moved while it ran.

use serde::Serialize;

use super::{FingerForce, CONE_SLACK};

/// How a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrialOutcome {
    /// The object came to rest under the load within the hold tolerance.
    Held,
    /// It came to rest with every finger in contact, but moved beyond the hold
    /// tolerance first (within the slip tolerance): it re-stuck after a small slide.
    Shifted,
    /// It moved beyond the slip tolerance, or was not at rest by the end of the trial.
    Slipped,
    /// It did not settle under the squeeze alone, before any load (moved beyond the
    /// settle tolerance, did not come to rest, or has no balanced squeeze): the
    /// trial was never run.
    SlippedSettling,
    /// The simulation failed: its state became non-finite, it exceeded
    /// [`SimConfig::step_budget`](super::SimConfig::step_budget), or it panicked. Neither held nor slipped; the reason
    /// is in [`super::GraspSimulation::errors`].
    SimError,
}

impl TrialOutcome {
    /// The word used in CSV: `held`, `shifted`, `slipped`, `slipped_settling` or
    /// `sim_error`.
    pub fn as_str(self) -> &'static str {
        match self {
            TrialOutcome::Held => "held",
            TrialOutcome::Shifted => "shifted",
            TrialOutcome::Slipped => "slipped",
            TrialOutcome::SlippedSettling => "slipped_settling",
            TrialOutcome::SimError => "sim_error",
        }
    }

    /// Whether the object held: at rest at the end, [`TrialOutcome::Held`] or
    /// [`TrialOutcome::Shifted`].
    pub fn held(self) -> bool {
        matches!(self, TrialOutcome::Held | TrialOutcome::Shifted)
    }
}

/// The largest motion seen in a phase, and the forces at its last step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Largest translation of the centroid, in scene length units.
    pub displacement: f64,
    /// Largest rotation, radians (absolute).
    pub rotation: f64,
    /// Steps simulated.
    pub steps: u64,
    /// Finger forces at the last step.
    pub forces: [FingerForce; 3],
}

impl Motion {
    /// The largest `|t| / (mu·n)` over the fingers at the last step (≤ 1 inside the
    /// cones).
    pub fn cone_ratio(&self, mu: f64) -> f64 {
        self.forces
            .iter()
            .map(|f| f.cone_ratio(mu))
            .fold(0.0, f64::max)
    }

    /// Whether every finger force lies in its friction cone (with [`CONE_SLACK`]).
    ///
    /// Edge cases: a finger with no force is in its cone; one with a tangential force and
    /// no normal one is not.
    ///
    /// ```
    /// use trigrasp::sim::{FingerForce, Motion};
    /// let f = |normal: f64, tangent: f64| FingerForce { normal, tangent, extra_contacts: 0 };
    /// let m = |t: f64| Motion {
    ///     displacement: 0.0, rotation: 0.0, steps: 1,
    ///     forces: [f(2.0, 0.5 * t), f(1.0, 0.0), f(0.0, 0.0)],
    /// };
    /// // mu = 0.25: the first finger's cone edge is |t| = 0.5; the slack is a millionth.
    /// assert!(m(1.0 + 1e-7).in_cones(0.25));
    /// assert!(!m(1.0 + 1e-5).in_cones(0.25));
    /// assert!(!Motion { forces: [f(0.0, 1e-300), f(1.0, 0.0), f(1.0, 0.0)], ..m(0.0) }.in_cones(0.25));
    /// ```
    pub fn in_cones(&self, mu: f64) -> bool {
        self.cone_ratio(mu) <= 1.0 + CONE_SLACK
    }

    /// Extra contacts at the last step, over the three fingers.
    pub fn extra_contacts(&self) -> u32 {
        self.forces.iter().map(|f| f.extra_contacts).sum()
    }
}
