//! `trigrasp validate`: both analytic methods against rapier2d hold trials, grasp by
//! grasp and wrench by wrench.

mod bins;
mod convergence;
mod corner_rows;
mod corners;
mod files;
mod gate;
mod identity;
mod margin;
mod matrix;
mod record;
mod replay;
mod report;
mod text;
mod wrenches;

use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rayon::prelude::*;
use trigrasp_core::Grasp;

use crate::sim::{simulate_many, SimConfig, MAX_RIGS};
use crate::{
    evaluate::Evaluation, grasps::random_grasp, input::Scenario, output::Progress, output::Shard,
    Error,
};

pub use bins::{MarginBin, SummaryEntry};
pub use convergence::{convergence, Convergence, CONVERGENCE_GRASPS};
pub use corner_rows::{corner_fields, REGION_CORNER_COLUMNS};
pub use corners::{
    region_corners, CornerCounts, CornerRecord, RegionCorner, RegionsSummary, CORNERS, CORNER_INSET,
};
pub use files::{disagreement_file_name, ValidateOutput, REGIONS_CSV};
pub use gate::check_validate_expect;
pub use identity::validate_identity;
pub use margin::grasp_margin;
pub use matrix::{CapacityMatrix, CapacityReport, GraspMatrix, MethodReport, WrenchMatrix};
use record::write_rows;
pub use record::{trial_fields, GraspRecord, TRIAL_COLUMNS};
pub use replay::disagreement_scenario;
pub use report::ValidateSummary;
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
    /// Also simulate the 8 corners of each force-closure grasp's independent contact
    /// regions ([`region_corners`]), with the grasp's wrench directions (`--regions`).
    pub regions: bool,
}

impl ValidateConfig {
    /// The wrench plan of this run on `polygon` ([`WrenchPlan::new`]).
    pub fn wrench_plan(&self, polygon: &trigrasp_core::Polygon) -> WrenchPlan {
        WrenchPlan::new(self.seed, self.wrenches, polygon, &self.sim, self.slide)
    }
}

/// Runs the validation: for each grasp (explicit, else sampled as `sample` does), both
/// verdicts, the wrenches, and the simulation, on all cores; writes one row per grasp and
/// per trial in grasp order when `out` is given, committing after each batch of
/// [`VALIDATE_BATCH`] grasps, and returns the summary.
///
/// Byte-identical output for the same inputs whatever the thread count: every grasp has
/// its own streams, each chunk of grasps simulated together is stepped on one thread (and
/// gives each grasp the bits it gets alone: [`simulate_many`]), and rows are written in
/// order.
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
        // Grasps go to the threads in chunks that are simulated together
        // (`simulate_many`: the same bits as one at a time, several times faster).
        let chunks = sim_chunks(start..end, |j| shard.global(j));
        let done: Vec<GraspRecord> =
            crate::campaign::stop::until_stopped(chunks.into_par_iter(), stop, |c| {
                validate_records(scenario, config, &plan, &c)
            })
            .into_iter()
            .flatten()
            .collect();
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

/// The positions `range` of a batch cut into the chunks that go to the threads, each
/// chunk's grasps simulated together in one world ([`validate_records`]), as grasp
/// indices (`index` of each position: a shard's [`Shard::global`], or the position
/// itself). A chunk holds up to [`MAX_RIGS`] grasps, fewer when that would leave a thread
/// of this machine without work. The records do not depend on the cut.
///
/// ```
/// use trigrasp::campaign::validate::sim_chunks;
/// let chunks = sim_chunks(0..40, |j| 100 + j);
/// assert_eq!(chunks.concat(), (100..140).collect::<Vec<u64>>());
/// assert!(chunks.iter().all(|c| !c.is_empty() && c.len() <= trigrasp::sim::MAX_RIGS));
/// assert!(sim_chunks(5..5, |j| j).is_empty());
/// ```
pub fn sim_chunks(range: Range<u64>, index: impl Fn(u64) -> u64) -> Vec<Vec<u64>> {
    let per_thread = (range.end.saturating_sub(range.start)) as usize
        / (2 * rayon::current_num_threads()).max(1);
    let chunk = per_thread.clamp(1, MAX_RIGS) as u64;
    let end = range.end;
    range
        .step_by(chunk as usize)
        .map(|c| (c..(c + chunk).min(end)).map(&index).collect())
        .collect()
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
    validate_records(scenario, config, plan, &[i]).remove(0)
}

/// [`validate_record`] of each grasp index, in order, their grasps simulated together
/// ([`simulate_many`], up to [`MAX_RIGS`] to a world): the same records, bit for bit,
/// faster. For callers that keep the records (the Python module), one chunk of
/// [`sim_chunks`] a task.
///
/// Edge cases: no indices give no records; an index past the scenario's explicit grasps
/// is a sampled grasp, as in [`validate_grasp`].
///
/// ```
/// use trigrasp::campaign::validate::*;
/// use trigrasp::{input::Scenario, output::Shard, sim::SimConfig};
/// let sc = Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml")).unwrap();
/// let config = ValidateConfig {
///     grasps: 3,
///     wrenches: 2,
///     seed: 1,
///     sim: SimConfig::default(),
///     band: DEFAULT_BAND,
///     slide: DEFAULT_SLIDE,
///     shard: Shard::WHOLE,
///     regions: false,
/// };
/// let plan = config.wrench_plan(&sc.polygon);
/// let both = validate_records(&sc, &config, &plan, &[0, 1, 2]);
/// let one = validate_record(&sc, &config, &plan, 2);
/// assert_eq!(format!("{:?}", both[2].sim), format!("{:?}", one.sim));
/// ```
pub fn validate_records(
    scenario: &Scenario,
    config: &ValidateConfig,
    plan: &WrenchPlan,
    indices: &[u64],
) -> Vec<GraspRecord> {
    let grasps = indices
        .iter()
        .map(|&i| {
            let (id, grasp) = validate_grasp(scenario, config, i);
            planned(scenario, plan, id, grasp)
        })
        .collect();
    let mut records = simulated(scenario, config, plan, grasps);
    for r in &mut records {
        if config.regions && r.evaluation.wrench.is_force_closure() {
            let corners = region_corners(&scenario.polygon, &r.grasp).unwrap_or_default();
            let grasps = corners
                .iter()
                .map(|c| planned(scenario, plan, r.id.clone(), c.grasp))
                .collect();
            r.corners = simulated(scenario, config, plan, grasps)
                .into_iter()
                .zip(corners)
                .map(|(record, corner)| CornerRecord { record, corner })
                .collect();
        }
    }
    records
}

/// A grasp evaluated and its wrenches planned, not simulated yet.
type Planned = (
    String,
    Grasp,
    Evaluation,
    crate::evaluate::Measures,
    Vec<PlannedWrench>,
);

/// One grasp evaluated and its wrenches planned (from `id`'s streams).
fn planned(scenario: &Scenario, plan: &WrenchPlan, id: String, grasp: Grasp) -> Planned {
    let (evaluation, measures) = Evaluation::measured(&grasp, &scenario.torque);
    let fc = evaluation.wrench.is_force_closure();
    let wrenches = plan_wrenches(&grasp, &id, fc, plan);
    (id, grasp, evaluation, measures, wrenches)
}

/// The planned grasps' records, all simulated together.
fn simulated(
    scenario: &Scenario,
    config: &ValidateConfig,
    plan: &WrenchPlan,
    planned: Vec<Planned>,
) -> Vec<GraspRecord> {
    let dirs: Vec<Vec<_>> = planned
        .iter()
        .map(|p| p.4.iter().map(|w| w.dir).collect())
        .collect();
    let jobs: Vec<_> = planned
        .iter()
        .zip(&dirs)
        .map(|(p, d)| (&p.1, &d[..]))
        .collect();
    let sims = simulate_many(&scenario.polygon, &config.sim, &jobs);
    planned
        .into_iter()
        .zip(sims)
        .map(
            |((id, grasp, evaluation, measures, wrenches), sim)| GraspRecord {
                id,
                grasp,
                margin: grasp_margin(&evaluation, &grasp, &plan.frame),
                evaluation,
                measures,
                wrenches,
                sim,
                corners: Vec::new(),
            },
        )
        .collect()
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
