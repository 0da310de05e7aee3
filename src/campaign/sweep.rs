//! `trigrasp sweep`: force closure and the measures against friction, on the same grasps
//! at every half-angle.

mod critical;
mod files;
mod identity;
mod record;
mod regions;
mod sim;
mod spec;
mod text;

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use trigrasp_core::{
    critical_half_angle_deg, ferrari_canny_with_verdict, paper_measure, paper_test,
    paper_trapezoid, paper_verdict, wrench_verdict, Friction, Grasp, Verdict,
};

use crate::{
    campaign::Tally, evaluate::Distribution, grasps::random_grasp, input::Scenario,
    output::Progress, output::Shard, Error, Setting,
};

pub use critical::{CriticalRow, CriticalTable, CRITICAL_COLUMNS};
pub use files::{sweep_columns, SweepOutput, SWEEP_FILES, SWEEP_REGIONS_COLUMNS};
pub use identity::sweep_identity;
pub(crate) use record::Accumulator;
pub use record::{GraspUnit, SweepUnit};
pub use regions::{region_size, SweepRegions, DEFAULT_REGIONS_GRASPS};
pub use sim::{SimCounts, SimPoint, SweepSim};
pub use spec::{HalfAngles, MAX_HALF_ANGLES};

/// Grasps evaluated in parallel per batch.
pub const SWEEP_BATCH: u64 = 4096;

/// The most grasp × half-angle evaluations one sweep makes (its memory grows with them:
/// the measures are kept for the medians).
pub const MAX_SWEEP_EVALUATIONS: u64 = 250_000_000;

/// What to sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweepConfig {
    /// The half-angles, degrees (see [`HalfAngles`] for the `FROM:TO:STEP` form).
    pub half_angles: Vec<f64>,
    /// Grasps drawn (the same ones at every half-angle).
    pub grasps: u64,
    /// The campaign seed: grasp i is `sample`'s grasp i (with [`SweepConfig::explicit`],
    /// it seeds the simulated wrenches only).
    pub seed: u64,
    /// Sweep the scenario's explicit `[[grasps]]` (the first [`SweepConfig::grasps`] of
    /// them, which must be at most their number) instead of random ones; with `sim`, they
    /// are also the simulated ones. Default false.
    pub explicit: bool,
    /// The validator at each half-angle (`--sim`), if wanted.
    pub sim: Option<SweepSim>,
    /// The size of the independent contact regions at each half-angle (`--regions`), if
    /// wanted.
    pub regions: Option<SweepRegions>,
    /// The grasps of this shard only (`--shard K/N`; the whole run by default).
    pub shard: Shard,
}

impl Default for SweepConfig {
    fn default() -> Self {
        Self {
            half_angles: vec![10.0],
            grasps: 10_000,
            seed: 1,
            explicit: false,
            sim: None,
            regions: None,
            shard: Shard::WHOLE,
        }
    }
}

/// One half-angle of a sweep (a row of `sweep.csv`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepRow {
    /// The half-angle, degrees.
    pub half_angle_deg: f64,
    /// Both verdicts, counted.
    pub tally: Tally,
    /// α over the grasps the paper's method calls force closure.
    pub measure_deg: Distribution,
    /// ε (L1) over the grasps the exact test calls force closure.
    pub epsilon: Distribution,
    /// The simulation, with `--sim`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sim: Option<SimPoint>,
    /// With `--regions`: the regions' size ([`region_size`]) over the first
    /// [`SweepRegions::grasps`] grasps that the exact test calls force closure here.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub regions: Option<Distribution>,
}

impl SweepRow {
    /// Grasps evaluated.
    pub fn grasps(&self) -> u64 {
        self.tally.grasps()
    }

    /// The paper method's force-closure fraction.
    pub fn fc_fraction_paper(&self) -> f64 {
        crate::campaign::fraction(self.tally.paper(Verdict::ForceClosure), self.grasps()).0
    }

    /// The exact test's force-closure fraction.
    pub fn fc_fraction_wrench(&self) -> f64 {
        crate::campaign::fraction(self.tally.wrench(Verdict::ForceClosure), self.grasps()).0
    }
}

/// What a sweep found.
#[derive(Clone, Debug, Serialize)]
pub struct SweepReport {
    /// The scenario's name.
    pub scenario: String,
    /// Grasps per half-angle.
    pub grasps: u64,
    /// The seed.
    pub seed: u64,
    /// Whether the grasps are the scenario's explicit `[[grasps]]` (else random ones).
    pub explicit: bool,
    /// The torque reference point of ε, `[x, y]`.
    pub torque_reference: [f64; 2],
    /// The torque scale of ε.
    pub torque_scale: f64,
    /// Whether the object is the paper's trapezoid (the plot then marks the paper's
    /// 1,394 of 10,000 at 10°).
    pub paper_trapezoid: bool,
    /// One row per half-angle, ascending as given.
    pub rows: Vec<SweepRow>,
    /// The critical half-angles of all the grasps.
    #[serde(skip)]
    pub critical: CriticalTable,
    /// Grasps that close with any friction (critical angle 0).
    pub critical_zero: u64,
    /// Grasps that no half-angle below 90° closes.
    pub critical_infinite: u64,
    /// Wall time, seconds.
    pub elapsed_s: f64,
}

/// Sweeps the scenario's random grasps (as `sample` draws them), or with
/// [`SweepConfig::explicit`] its explicit `[[grasps]]`, over the half-angles, on all cores.
///
/// ```text
/// grasp i: contacts from random_grasp(polygon, ·, seed, i), drawn once
///          (explicit: the contacts of the scenario's [[grasps]] entry i)
/// at each half-angle a: paper_test, wrench_test, α (paper fc), ε (exact fc)
/// once per grasp: the critical half-angle, for critical.csv
/// ```
///
/// The contacts do not depend on friction, so grasp i is the same at every half-angle
/// (common random numbers) and is `sample`'s grasp i: the row at 10° is what `sample
/// --half-angle 10` reports. The result is identical whatever the thread count (each
/// grasp has its own stream; results are merged in index order).
///
/// ```
/// let sc = trigrasp::input::Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml"))?;
/// let config = trigrasp::campaign::sweep::SweepConfig { half_angles: vec![5.0, 10.0], grasps: 200, ..Default::default() };
/// let r = trigrasp::campaign::sweep::sweep(&sc, &config, &trigrasp::output::Progress::hidden())?;
/// assert_eq!(r.rows.len(), 2);
/// assert!(r.rows[0].fc_fraction_wrench() <= r.rows[1].fc_fraction_wrench());
/// assert_eq!(r.critical.fc_count_at(10.0), r.rows[1].tally.wrench(trigrasp_core::Verdict::ForceClosure));
/// // More explicit grasps than the scenario has (here none) is an error.
/// let explicit = trigrasp::campaign::sweep::SweepConfig { explicit: true, ..config };
/// assert!(trigrasp::campaign::sweep::sweep(&sc, &explicit, &trigrasp::output::Progress::hidden()).is_err());
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn sweep(
    scenario: &Scenario,
    config: &SweepConfig,
    progress: &Progress,
) -> Result<SweepReport, Error> {
    sweep_with(scenario, config, None, progress, &AtomicBool::new(false))
}

/// [`sweep`], writing its output directory through `out` as it goes: one journal record
/// per grasp (committed every [`SWEEP_BATCH`] grasps), then, with `--sim`, one per
/// simulated half-angle; `out` opened with [`crate::output::journal::Mode::Resume`] skips the
/// committed units (they are read back from the journal) and ends with the same bytes.
/// Only the grasps of `config.shard` are run (global indices `K, K+N, …`: each grasp is
/// the same whatever N).
///
/// Edge cases: when `stop` becomes true (Ctrl-C), the unit under way is finished and
/// committed and the run returns [`Error::Interrupted`].
///
/// ```
/// let sc = trigrasp::input::Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml"))?;
/// let config = trigrasp::campaign::sweep::SweepConfig { grasps: 30, shard: trigrasp::output::Shard::parse("1/3")?, ..Default::default() };
/// let stop = std::sync::atomic::AtomicBool::new(false);
/// let r = trigrasp::campaign::sweep::sweep_with(&sc, &config, None, &trigrasp::output::Progress::hidden(), &stop)?;
/// assert_eq!(r.grasps, 10);
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn sweep_with(
    scenario: &Scenario,
    config: &SweepConfig,
    mut out: Option<&mut SweepOutput>,
    progress: &Progress,
    stop: &AtomicBool,
) -> Result<SweepReport, Error> {
    let started = Instant::now();
    let frictions = frictions(config)?;
    if config.explicit && config.grasps > scenario.grasps.len() as u64 {
        return Err(Error::Usage {
            setting: Setting::Grasps,
            problem: format!(
                "{} explicit grasps asked for, the scenario has {}",
                config.grasps,
                scenario.grasps.len()
            ),
        });
    }
    if config.sim.is_some() {
        crate::sim::check_simulated_polygon(&scenario.polygon)?;
    }
    let angles = frictions.len();
    let shard = config.shard;
    let n = shard.len(config.grasps);
    let total = n + config.sim.as_ref().map_or(0, |_| angles as u64);
    let mut acc = Accumulator::new(angles);
    if let Some(o) = out.as_deref() {
        let file = o.records_path();
        for u in o.records()? {
            acc.add(&u, &file)?;
        }
        progress.inc(acc.grasps());
    }
    let torque = scenario.torque;
    while acc.grasps() < n {
        let start = acc.grasps();
        if stop.load(Ordering::SeqCst) {
            return Err(Error::Interrupted { done: start, total });
        }
        let end = (start + SWEEP_BATCH).min(n);
        let batch: Vec<SweepUnit> = (start..end)
            .into_par_iter()
            .map(|j| {
                let i = shard.global(j);
                let g = if config.explicit {
                    Grasp::new(scenario.grasps[i as usize].contacts, frictions[0])
                } else {
                    random_grasp(&scenario.polygon, frictions[0], config.seed, i)
                };
                let points: Vec<_> = frictions
                    .iter()
                    .map(|&f| evaluate(&g.with_friction(f), &torque))
                    .collect();
                let mut unit = GraspUnit::new(critical_half_angle_deg(&g), &points);
                if config.regions.as_ref().is_some_and(|r| i < r.grasps) {
                    unit.r = frictions
                        .iter()
                        .zip(&points)
                        .filter(|(_, p)| p.1 == Verdict::ForceClosure)
                        .map(|(&f, _)| {
                            region_size(&scenario.polygon, &g.with_friction(f)).to_bits()
                        })
                        .collect();
                }
                SweepUnit::Grasp(unit)
            })
            .collect();
        for u in &batch {
            acc.add(u, "<sweep>")?;
        }
        if let Some(o) = out.as_deref_mut() {
            for u in &batch {
                o.record(u)?;
            }
            o.commit(end)?;
        }
        progress.inc(end - start);
    }
    if let Some(s) = &config.sim {
        while acc.sims() < angles {
            let k = acc.sims();
            if stop.load(Ordering::SeqCst) {
                return Err(Error::Interrupted {
                    done: n + k as u64,
                    total,
                });
            }
            let counts = match sim::simulate_at(scenario, frictions[k], config, s, progress, stop) {
                Err(Error::Interrupted { .. }) => {
                    return Err(Error::Interrupted {
                        done: n + k as u64,
                        total,
                    })
                }
                r => r?,
            };
            let u = SweepUnit::Sim(counts);
            acc.add(&u, "<sweep>")?;
            let done = n + k as u64 + 1;
            if let Some(o) = out.as_deref_mut() {
                o.record(&u)?;
                o.commit(done)?;
            }
        }
    }
    Ok(acc.report(
        scenario,
        config,
        &frictions,
        started.elapsed().as_secs_f64(),
    ))
}

impl SweepConfig {
    /// Checks the half-angles and the counts, before any output is opened (the errors
    /// [`sweep`] would give, naming [`Setting::HalfAngles`] and [`Setting::Grasps`]).
    pub fn check(&self) -> Result<(), Error> {
        frictions(self).map(|_| ())
    }
}

/// The validated frictions of the half-angles; errors name [`Setting::HalfAngles`] and
/// [`Setting::Grasps`].
pub(crate) fn frictions(config: &SweepConfig) -> Result<Vec<Friction>, Error> {
    let usage = |setting: Setting, problem: String| Error::Usage { setting, problem };
    if config.half_angles.is_empty() || config.half_angles.len() > MAX_HALF_ANGLES {
        return Err(usage(
            Setting::HalfAngles,
            format!("need 1 to {MAX_HALF_ANGLES} half-angles"),
        ));
    }
    if config.grasps == 0 {
        return Err(usage(Setting::Grasps, "must be at least 1".into()));
    }
    let evaluations = config
        .grasps
        .saturating_mul(config.half_angles.len() as u64);
    if evaluations > MAX_SWEEP_EVALUATIONS {
        return Err(usage(
            Setting::Grasps,
            format!(
                "{} grasps × {} half-angles is more than {MAX_SWEEP_EVALUATIONS} evaluations",
                config.grasps,
                config.half_angles.len()
            ),
        ));
    }
    config
        .half_angles
        .iter()
        .map(|&d| {
            Friction::from_half_angle_deg(d)
                .map_err(|e| usage(Setting::HalfAngles, format!("{d}: {e}")))
        })
        .collect()
}

/// Both verdicts and the two plotted measures of one grasp (α only when the paper says
/// force closure, ε only when the exact test does: they are 0 otherwise). The verdicts
/// come from the verdict-only fast paths; the paper's trace is built only for α.
fn evaluate(g: &Grasp, torque: &trigrasp_core::TorqueFrame) -> (Verdict, Verdict, f64, f64) {
    let paper = paper_verdict(g);
    let w = wrench_verdict(g);
    let alpha = if paper == Verdict::ForceClosure {
        paper_measure(g, &paper_test(g)).alpha_deg
    } else {
        0.0
    };
    // 0 unless the exact test says force closure (`ferrari_canny_with_verdict` checks).
    let epsilon = ferrari_canny_with_verdict(g, torque, w).l1;
    (paper, w, alpha, epsilon)
}

/// Whether the scenario's object is the paper's trapezoid (same vertices, to 1e-9).
fn is_paper_trapezoid(scenario: &Scenario) -> bool {
    let t = paper_trapezoid();
    let (a, b) = (scenario.polygon.vertices(), t.vertices());
    a.len() == b.len()
        && (0..a.len()).any(|s| (0..a.len()).all(|k| (a[(k + s) % a.len()] - b[k]).norm() < 1e-9))
}
