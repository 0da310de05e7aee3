//! `trigrasp validate`: both analytic methods against rapier2d hold trials, grasp by
//! grasp and wrench by wrench.

mod convergence;
mod files;
mod identity;
mod margin;
mod report;
mod wrenches;

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rayon::prelude::*;
use trigrasp_core::{Grasp, Verdict};

use crate::input::csvrow::{frame_fields, framed_grasp_columns, grasp_fields};
use crate::sim::{simulate, GraspSimulation, SimConfig, TrialOutcome};
use crate::{
    evaluate::Evaluation, evaluate::Measures, evaluate::MEASURE_COLUMNS, grasps::random_grasp,
    input::Scenario, output::Progress, output::Shard, Error,
};

pub use convergence::{convergence, Convergence, CONVERGENCE_GRASPS};
pub use files::{disagreement_file_name, disagreement_scenario, ValidateOutput};
pub use identity::validate_identity;
pub use margin::grasp_margin;
pub use report::{
    check_validate_expect, CapacityMatrix, CapacityReport, GraspMatrix, MarginBin, MethodReport,
    SummaryEntry, ValidateSummary, WrenchMatrix,
};
pub use wrenches::{
    id_stream, plan_wrenches, PlannedWrench, Prediction, WrenchKind, WrenchPlan, WRENCH_SEED_SALT,
};

/// The default relative band around the capacity whose trials are borderline.
pub const DEFAULT_BAND: f64 = 0.1;

/// The default slide of the prediction's contacts, as a fraction of `ρ`.
///
/// A simulated object at rest under a load may have slid a little at a contact that
/// reached its cone's edge, and the slid grasp resists more or less than the given one:
/// by about `F·s/ρ` in a direction whose capacity comes from a couple of two opposed
/// fingers. For directions of small capacity this decides the outcome. Measured on the
/// paper's trapezoid (2,000 grasps × 16 wrenches, loads 0.02 and 0.05): with no slide
/// 0.78% and 0.53% of the decided trials disagree (all of them held above their
/// capacity, on low-margin grasps), with 0.001 0.46% and 0.31%, with 0.003 0.09% and
/// 0.02% (3% of trials borderline).
pub const DEFAULT_SLIDE: f64 = 0.003;

/// Grasps simulated in parallel per batch (rows are written in order after each batch).
pub const VALIDATE_BATCH: usize = 256;

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidateConfig {
    /// How many grasps (the first ones of the explicit list, or sampled).
    pub grasps: u64,
    /// Random wrenches per grasp.
    pub wrenches: usize,
    /// Seed of the sampling and of the wrench streams.
    pub seed: u64,
    /// The physics.
    pub sim: SimConfig,
    /// The relative band around the capacity whose trials are borderline, in `[0, 1)`.
    pub band: f64,
    /// How far, as a fraction of `ρ`, the prediction lets each contact slide along its
    /// edge: a trial is predicted to hold only when every grasp with contacts slid that
    /// much resists its load, to slip only when none does (see
    /// [`PlannedWrench::capacity_range`]).
    pub slide: f64,
    /// The grasps of this shard only (`--shard K/N`; the whole run by default): grasp
    /// `i` keeps its id and its wrench streams whatever N.
    pub shard: Shard,
}

impl ValidateConfig {
    /// The wrench plan of this run on `polygon` ([`WrenchPlan::new`]).
    pub fn wrench_plan(&self, polygon: &trigrasp_core::Polygon) -> WrenchPlan {
        WrenchPlan::new(self.seed, self.wrenches, polygon, &self.sim, self.slide)
    }
}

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
    /// [`grasp_margin`]: ε in the simulation's wrench metric for force closure, the
    /// exact margin otherwise.
    pub margin: f64,
    /// The wrenches, with their predictions.
    pub wrenches: Vec<PlannedWrench>,
    /// The simulation (one trial per wrench).
    pub sim: GraspSimulation,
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

/// The columns of `grasps.csv`.
pub fn grasp_csv_columns() -> Vec<&'static str> {
    let mut c = framed_grasp_columns();
    c.extend(["paper", "wrench", "sim_margin"]);
    c.extend(MEASURE_COLUMNS);
    c.extend([
        "sim",
        "trials",
        "held_trials",
        "worst_displacement",
        "worst_rotation",
        "mean_normal_force",
        "finger_clearance",
        "extra_contacts",
        "disagreement",
        "error",
    ]);
    c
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

/// Runs the validation: for each grasp (explicit, else sampled as `sample` does), both
/// verdicts, the wrenches, and the simulation, on all cores; writes one row per grasp and
/// per trial in grasp order when `out` is given, committing after each batch of
/// [`VALIDATE_BATCH`] grasps, and returns the summary.
///
/// Byte-identical output for the same inputs whatever the thread count: every grasp has
/// its own streams and its own single-threaded worlds, and rows are written in order.
/// When `out` was opened with [`crate::output::journal::Mode::Resume`], the committed grasps are
/// skipped (their summary contributions are read back from the journal) and the run goes
/// on from there, to the same bytes.
///
/// Edge cases: when `stop` becomes true (SIGINT, SIGTERM), the batch under way is
/// finished and committed, up to the grasps under way when `stop` was seen (those not
/// begun are left for a resume), and the run returns [`Error::Interrupted`] with the
/// grasps done (none when `stop` is already true).
pub fn validate(
    scenario: &Scenario,
    config: &ValidateConfig,
    mut out: Option<&mut ValidateOutput>,
    progress: &Progress,
    stop: &AtomicBool,
) -> Result<ValidateSummary, Error> {
    crate::sim::check_simulated_polygon(&scenario.polygon)?;
    let started = Instant::now();
    let polygon = &scenario.polygon;
    let shard = config.shard;
    let total = shard.len(validate_total(scenario, config));
    let plan = config.wrench_plan(polygon);
    let mut summary = ValidateSummary::new(scenario, config);
    let mut start = 0;
    if let Some(o) = out.as_deref() {
        for e in o.entries()? {
            summary.add_entry(&e);
        }
        start = o.grasps_done().min(total);
        progress.inc(start);
    }
    while start < total {
        // Before each batch: a signal that came while the output was being opened, or
        // during the last batch, stops the run with everything before it committed.
        if stop.load(Ordering::SeqCst) {
            return Err(Error::Interrupted { done: start, total });
        }
        let end = (start + VALIDATE_BATCH as u64).min(total);
        // A stop during the batch skips the grasps not begun yet; those done before the
        // first skipped one are written and committed, and the next check ends the run.
        let done = crate::campaign::stop::until_stopped((start..end).into_par_iter(), stop, |j| {
            validate_record(scenario, config, &plan, shard.global(j))
        });
        let end = start + done.len() as u64;
        for r in &done {
            summary.add(r);
            if let Some(o) = out.as_deref_mut() {
                write_rows(o, r, config, &scenario.torque)?;
                o.entry(&SummaryEntry::of(
                    r,
                    config.band,
                    config.sim.load_ratio * r.sim.force_limit,
                ))?;
                if r.capacity_disagreements(config).next().is_some() {
                    o.add_disagreement(r, scenario, config)?;
                }
            }
        }
        if let Some(o) = out.as_deref_mut() {
            o.commit(end)?;
        }
        progress.inc(end - start);
        start = end;
    }
    if let Some(o) = out {
        summary.disagreement_files = o.disagreement_count();
    }
    summary.finish(started.elapsed().as_secs_f64());
    Ok(summary)
}

/// Grasp `i` of a validation ([`validate_grasp`]), evaluated, its wrenches planned
/// (`plan` is [`ValidateConfig::wrench_plan`]) and simulated: one grasp of [`validate`],
/// for callers that keep the records instead of writing files (the Python module).
pub fn validate_record(
    scenario: &Scenario,
    config: &ValidateConfig,
    plan: &WrenchPlan,
    i: u64,
) -> GraspRecord {
    let (id, grasp) = validate_grasp(scenario, config, i);
    let (evaluation, measures) = Evaluation::measured(&grasp, &scenario.torque);
    let fc = evaluation.wrench.is_force_closure();
    let wrenches = plan_wrenches(&grasp, &id, fc, plan);
    let dirs: Vec<_> = wrenches.iter().map(|w| w.dir).collect();
    let sim = simulate(&scenario.polygon, &grasp, &config.sim, &dirs);
    GraspRecord {
        id,
        grasp,
        evaluation,
        margin: grasp_margin(&evaluation, &grasp, &plan.frame),
        measures,
        wrenches,
        sim,
    }
}

/// Grasp `i` of a validation, with its id: the scenario's explicit grasp `i`, else sample
/// grasp `i` of the seed (its id the index).
pub fn validate_grasp(scenario: &Scenario, config: &ValidateConfig, i: u64) -> (String, Grasp) {
    match scenario.grasps.get(i as usize) {
        Some(g) => (g.id.clone(), Grasp::new(g.contacts, scenario.friction)),
        None => (
            i.to_string(),
            random_grasp(&scenario.polygon, scenario.friction, config.seed, i),
        ),
    }
}

/// How many grasps a run validates: `config.grasps`, at most the explicit grasps when the
/// scenario has some (all shards together).
pub fn validate_total(scenario: &Scenario, config: &ValidateConfig) -> u64 {
    if scenario.grasps.is_empty() {
        config.grasps
    } else {
        config.grasps.min(scenario.grasps.len() as u64)
    }
}

fn write_rows(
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
