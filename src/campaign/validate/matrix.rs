//! The confusion matrices of a validation: each method's verdict per grasp and per
//! wrench against the simulated outcome, and the capacity's prediction per trial.

use serde::{Deserialize, Serialize};

use super::Prediction;
use crate::sim::TrialOutcome;

/// A method's per-grasp confusion matrix against the simulation (a grasp is "held" when
/// it held under every wrench; marginal verdicts count as not force closure).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct GraspMatrix {
    /// Force closure, held.
    pub fc_held: u64,
    /// Force closure, slipped (under a load or while settling).
    pub fc_slipped: u64,
    /// Not force closure, held.
    pub nonfc_held: u64,
    /// Not force closure, slipped.
    pub nonfc_slipped: u64,
}

impl GraspMatrix {
    pub(super) fn add(&mut self, fc: bool, held: bool) {
        match (fc, held) {
            (true, true) => self.fc_held += 1,
            (true, false) => self.fc_slipped += 1,
            (false, true) => self.nonfc_held += 1,
            (false, false) => self.nonfc_slipped += 1,
        }
    }

    /// `fc_slipped + nonfc_held`.
    pub fn disagreements(&self) -> u64 {
        self.fc_slipped + self.nonfc_held
    }
}

/// The per-wrench confusion matrix of the exact prediction (resistible ⇔ −w in the cone
/// of the primitive wrenches) against the simulated trials: those of grasps that settled.
/// A grasp that slips while settling never gets a load; its trials are counted apart
/// (`SettlingReport`, the summary's `slipped_settling`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct WrenchMatrix {
    /// Predicted resistible, held.
    pub resistible_held: u64,
    /// Predicted resistible, slipped.
    pub resistible_slipped: u64,
    /// Predicted unresistible, held.
    pub unresistible_held: u64,
    /// Predicted unresistible, slipped.
    pub unresistible_slipped: u64,
}

impl WrenchMatrix {
    pub(super) fn add(&mut self, resistible: bool, outcome: TrialOutcome) {
        match (resistible, outcome.held()) {
            (true, true) => self.resistible_held += 1,
            (true, false) => self.resistible_slipped += 1,
            (false, true) => self.unresistible_held += 1,
            (false, false) => self.unresistible_slipped += 1,
        }
    }

    /// All trials.
    pub fn trials(&self) -> u64 {
        self.resistible_held
            + self.resistible_slipped
            + self.unresistible_held
            + self.unresistible_slipped
    }

    /// `resistible_slipped + unresistible_held`.
    pub fn disagreements(&self) -> u64 {
        self.resistible_slipped + self.unresistible_held
    }
}

/// The per-trial confusion matrix of the bounded-force capacity's prediction
/// ([`Prediction`]) against the simulated trials (those of grasps that settled; a
/// `shifted` trial counts as held).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CapacityMatrix {
    /// Predicted to hold, held.
    pub hold_held: u64,
    /// Predicted to hold, slipped: a true disagreement.
    pub hold_slipped: u64,
    /// Predicted to slip, held: a true disagreement.
    pub slip_held: u64,
    /// Predicted to slip, slipped.
    pub slip_slipped: u64,
    /// Within the band around the capacity: either outcome is expected.
    pub borderline: u64,
}

impl CapacityMatrix {
    pub(super) fn add(&mut self, p: Prediction, held: bool) {
        match (p, held) {
            (Prediction::Hold, true) => self.hold_held += 1,
            (Prediction::Hold, false) => self.hold_slipped += 1,
            (Prediction::Slip, true) => self.slip_held += 1,
            (Prediction::Slip, false) => self.slip_slipped += 1,
            (Prediction::Borderline, _) => self.borderline += 1,
        }
    }

    pub(super) fn merge(&mut self, o: &CapacityMatrix) {
        self.hold_held += o.hold_held;
        self.hold_slipped += o.hold_slipped;
        self.slip_held += o.slip_held;
        self.slip_slipped += o.slip_slipped;
        self.borderline += o.borderline;
    }

    /// `hold_slipped + slip_held`.
    pub fn disagreements(&self) -> u64 {
        self.hold_slipped + self.slip_held
    }

    /// The trials that are not borderline.
    pub fn decided(&self) -> u64 {
        self.hold_held + self.hold_slipped + self.slip_held + self.slip_slipped
    }
}

/// The bounded-force capacity against the simulation: the prediction that compares like
/// with like (a finite grip against a finite grip).
#[derive(Clone, Debug, Default, Serialize)]
pub struct CapacityReport {
    /// The relative band around the capacity whose trials are borderline.
    pub band: f64,
    /// Per-trial confusion matrix.
    pub per_trial: CapacityMatrix,
    /// `(hold_slipped + slip_held) / (hold_held + hold_slipped + slip_held +
    /// slip_slipped)`.
    pub disagreement_rate: f64,
    /// Trials that held only after shifting (counted as held in `per_trial`).
    pub shifted: u64,
    /// Per-grasp confusion matrix: a grasp is predicted to hold ("fc" here) when every
    /// trial is predicted to hold, to slip when some trial is predicted to slip; grasps
    /// with a borderline trial and none predicted to slip are left out.
    pub per_grasp: GraspMatrix,
    /// `fc_slipped + nonfc_held` of `per_grasp`.
    pub disagreements: u64,
    /// `disagreements` over the grasps in `per_grasp`.
    pub per_grasp_disagreement_rate: f64,
}

/// The grasps that slipped while settling (the squeeze alone pushed them out), with the
/// trials that were therefore never run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct SettlingReport {
    /// Grasps that slipped while settling.
    pub grasps: u64,
    /// Of them, force closure by the exact test.
    pub force_closure: u64,
    /// Their trials, never run.
    pub trials: u64,
    /// Of those, predicted resistible.
    pub resistible: u64,
}

/// One analytic method against the simulation.
#[derive(Clone, Debug, Default, Serialize)]
pub struct MethodReport {
    /// Per-grasp confusion matrix.
    pub per_grasp: GraspMatrix,
    /// `fc_slipped + nonfc_held`.
    pub disagreements: u64,
    /// `disagreements / grasps`.
    pub disagreement_rate: f64,
}
