//! One validated grasp as it is recorded and written: its verdicts, measures and trial
//! outcomes, the rows of grasps.csv and trials.csv.

use trigrasp_core::{Grasp, Verdict};

use crate::input::csvrow::{frame_fields, grasp_fields};
use crate::sim::{GraspSimulation, TrialOutcome};

use crate::evaluate::{Evaluation, Measures};
use crate::Error;

use super::{PlannedWrench, Prediction, ValidateConfig, ValidateOutput};

/// One validated grasp.
#[derive(Clone, Debug)]
pub struct GraspRecord {
    /// Its id (the explicit id, or the sample index).
    pub id: String,
    /// The grasp.
    pub grasp: Grasp,
    /// Both analytic verdicts.
    pub evaluation: Evaluation,
    /// The four measures (ε in the scenario's `[measures]` frame).
    pub measures: Measures,
    /// [`grasp_margin`](super::grasp_margin): ε in the simulation's wrench metric for force closure, the
    /// exact margin otherwise.
    pub margin: f64,
    /// The wrenches, with their predictions.
    pub wrenches: Vec<PlannedWrench>,
    /// The simulation (one trial per wrench).
    pub sim: GraspSimulation,
    /// With `--regions`: the corners of the grasp's regions, simulated (none without the
    /// flag, or when the grasp has no regions).
    pub corners: Vec<super::CornerRecord>,
}

impl GraspRecord {
    /// The grasp's simulated outcome: `slipped_settling` when it did not settle, `held`
    /// when it held under every wrench, else `slipped`.
    pub fn outcome(&self) -> TrialOutcome {
        if self.sim.error().is_some() {
            TrialOutcome::SimError
        } else if !self.sim.settled {
            TrialOutcome::SlippedSettling
        } else if self.sim.trials.iter().all(|(o, _)| o.held()) {
            TrialOutcome::Held
        } else {
            TrialOutcome::Slipped
        }
    }

    /// Whether a method's verdict disagrees with the simulation: force closure that
    /// slipped, or not force closure that held (never when the simulation failed).
    pub fn disagrees(&self, verdict: Verdict) -> bool {
        self.outcome() != TrialOutcome::SimError
            && verdict.is_force_closure() != self.outcome().held()
    }

    /// Simulated trials whose exact prediction disagrees with their outcome (none when the
    /// grasp did not settle: its trials were never run).
    pub fn wrench_disagreements(&self) -> usize {
        if !self.sim.settled {
            return 0;
        }
        self.wrenches
            .iter()
            .zip(&self.sim.trials)
            .filter(|(w, (o, _))| *o != TrialOutcome::SimError && w.resistible != o.held())
            .count()
    }

    /// The trials whose capacity prediction is a true disagreement with the simulation
    /// (predicted to hold and slipped, or predicted to slip and held), with their
    /// prediction; none when the grasp did not settle.
    pub fn capacity_disagreements<'a>(
        &'a self,
        config: &ValidateConfig,
    ) -> impl Iterator<Item = (usize, Prediction)> + 'a {
        let load = config.sim.load_ratio * self.sim.force_limit;
        let band = config.band;
        let settled = self.sim.settled;
        self.wrenches
            .iter()
            .zip(&self.sim.trials)
            .enumerate()
            .filter_map(move |(k, (w, (o, _)))| {
                let p = w.prediction(load, band);
                let wrong = match p {
                    Prediction::Hold => !o.held(),
                    Prediction::Slip => o.held(),
                    Prediction::Borderline => false,
                };
                (settled && *o != TrialOutcome::SimError && wrong).then_some((k, p))
            })
    }

    /// What disagreed, as `paper`, `wrench`, `per_wrench`, `capacity` joined by `+`
    /// (`capacity`: some trial's capacity prediction, see
    /// [`GraspRecord::capacity_disagreements`]); `none` if nothing.
    pub fn disagreement(&self, config: &ValidateConfig) -> String {
        let mut parts = Vec::new();
        if self.disagrees(self.evaluation.paper) {
            parts.push("paper");
        }
        if self.disagrees(self.evaluation.wrench) {
            parts.push("wrench");
        }
        if self.wrench_disagreements() > 0 {
            parts.push("per_wrench");
        }
        if self.capacity_disagreements(config).next().is_some() {
            parts.push("capacity");
        }
        if parts.is_empty() {
            "none".into()
        } else {
            parts.join("+")
        }
    }
}

/// The columns of `trials.csv`.
pub const TRIAL_COLUMNS: [&str; 31] = [
    "grasp_id",
    "trial",
    "kind",
    "dir_fx",
    "dir_fy",
    "dir_torque",
    "force_x",
    "force_y",
    "torque",
    "predicted",
    "outcome",
    "agrees",
    "displacement",
    "rotation",
    "steps",
    "normal1",
    "tangent1",
    "normal2",
    "tangent2",
    "normal3",
    "tangent3",
    "cone_ratio",
    "in_cones",
    "extra_contacts",
    "sim_margin",
    "paper",
    "error",
    "capacity",
    "load_over_capacity",
    "capacity_prediction",
    "capacity_agrees",
];

pub(super) fn write_rows(
    out: &mut ValidateOutput,
    r: &GraspRecord,
    config: &ValidateConfig,
    torque: &trigrasp_core::TorqueFrame,
) -> Result<(), Error> {
    let outcome = r.outcome();
    let worst = |f: fn(&crate::sim::Motion) -> f64| {
        r.sim
            .trials
            .iter()
            .map(|(_, m)| f(m))
            .fold(f(&r.sim.settle), f64::max)
    };
    let mut row = vec![r.id.clone()];
    row.extend(grasp_fields(&r.grasp));
    // The frame of the measures: `analyze` of this file reproduces them.
    row.extend(frame_fields(torque));
    row.extend([
        r.evaluation.paper.to_string(),
        r.evaluation.wrench.to_string(),
        r.margin.to_string(),
    ]);
    row.extend(r.measures.fields());
    row.extend([
        outcome.as_str().to_string(),
        r.sim.trials.len().to_string(),
        r.sim
            .trials
            .iter()
            .filter(|(o, _)| o.held())
            .count()
            .to_string(),
        worst(|m| m.displacement).to_string(),
        worst(|m| m.rotation).to_string(),
        r.sim.mean_normal.to_string(),
        r.sim
            .fingers
            .iter()
            .map(|f| f.clearance)
            .fold(f64::INFINITY, f64::min)
            .to_string(),
        r.sim
            .trials
            .iter()
            .map(|(_, m)| m.extra_contacts())
            .fold(r.sim.settle.extra_contacts(), u32::max)
            .to_string(),
        r.disagreement(config),
        r.sim.error().unwrap_or("").to_string(),
    ]);
    out.grasp_row(&row)?;
    for row in trial_fields(r, config) {
        out.trial_row(&row)?;
    }
    if out.has_regions() {
        let load = config.sim.load_ratio * r.sim.force_limit;
        for row in super::corner_fields(r, config.band, load) {
            out.corner_row(&row)?;
        }
    }
    Ok(())
}

/// The rows of `trials.csv` for one grasp, in [`TRIAL_COLUMNS`] order: one per trial,
/// as text that reads back bit for bit (an empty field where a trial was never
/// simulated: `agrees`, `capacity_agrees`).
pub fn trial_fields(r: &GraspRecord, config: &ValidateConfig) -> Vec<[String; 31]> {
    let (sim, band) = (&config.sim, config.band);
    let mu = r.grasp.friction.mu();
    let scale = sim.load_ratio * r.sim.force_limit;
    r.wrenches
        .iter()
        .zip(&r.sim.trials)
        .enumerate()
        .map(|(k, (w, (o, m)))| {
            let f = &m.forces;
            let prediction = w.prediction(scale, band);
            [
                r.id.clone(),
                k.to_string(),
                w.kind.as_str().to_string(),
                w.dir.x.to_string(),
                w.dir.y.to_string(),
                w.dir.z.to_string(),
                (w.dir.x * scale).to_string(),
                (w.dir.y * scale).to_string(),
                (w.dir.z * scale * r.sim.rho).to_string(),
                if w.resistible {
                    "resistible"
                } else {
                    "unresistible"
                }
                .to_string(),
                o.as_str().to_string(),
                // Trials that were never simulated agree or disagree with nothing.
                match o {
                    TrialOutcome::SlippedSettling | TrialOutcome::SimError => String::new(),
                    _ => (w.resistible == o.held()).to_string(),
                },
                m.displacement.to_string(),
                m.rotation.to_string(),
                m.steps.to_string(),
                f[0].normal.to_string(),
                f[0].tangent.to_string(),
                f[1].normal.to_string(),
                f[1].tangent.to_string(),
                f[2].normal.to_string(),
                f[2].tangent.to_string(),
                m.cone_ratio(mu).to_string(),
                m.in_cones(mu).to_string(),
                m.extra_contacts().to_string(),
                r.margin.to_string(),
                r.evaluation.paper.to_string(),
                r.sim.errors.get(k).cloned().flatten().unwrap_or_default(),
                w.capacity.to_string(),
                (scale / w.capacity).to_string(),
                prediction.as_str().to_string(),
                match (prediction, o) {
                    (_, TrialOutcome::SlippedSettling | TrialOutcome::SimError) => String::new(),
                    (Prediction::Borderline, _) => "borderline".to_string(),
                    (Prediction::Hold, _) => o.held().to_string(),
                    (Prediction::Slip, _) => (!o.held()).to_string(),
                },
            ]
        })
        .collect()
}
