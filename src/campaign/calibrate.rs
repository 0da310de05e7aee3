//! `trigrasp calibrate`: the simulated breaking load of force-closure grasps along
//! validate's wrench directions, against the bounded-force capacity that predicts it.

mod bisect;
mod chart;
mod files;
mod grasp;
mod identity;
mod report;
mod together;

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use trigrasp_core::{wrench_verdict, Grasp};

use crate::sim::{characteristic_length, SimConfig};
use crate::{
    campaign::validate::WrenchPlan, campaign::validate::DEFAULT_SLIDE, grasps::random_grasp_keyed,
    grasps::StreamKey, input::Scenario, output::Progress, Error, Setting,
};

pub use bisect::{
    bisect, Bisection, BisectionEnd, Search, Step, BISECTION_STEPS, CAP_FACTOR, START_FACTOR,
};
pub use chart::calibration_svg;
pub use files::{CalibrateOutput, CALIBRATION_COLUMNS, CALIBRATION_CSV, CALIBRATION_SVG};
pub use grasp::{calibrate_grasp, GraspCalibration, PairFlag, PairRecord, SettleStatus};
pub use identity::calibrate_identity;
pub use report::{
    BisectionSettings, CalibrateSummary, CalibrateTiming, GraspEntry, PairEntry, WorstPair,
    ABOVE_CAPACITY, BELOW_CAPACITY, WORST_LISTED,
};
pub use together::calibrate_grasps;

/// Grasps calibrated together per batch ([`calibrate_grasps`]: one world for up to
/// [`MAX_RIGS`](crate::sim::MAX_RIGS) of them; rows are written in order after each batch,
/// then committed): what Ctrl-C waits for.
pub const CALIBRATE_BATCH: usize = crate::sim::MAX_RIGS;

/// Sampled grasps looked at per force-closure grasp asked for, at most, before giving up
/// on finding more (the paper's trapezoid needs about 7).
pub const MAX_DRAWS_PER_GRASP: u64 = 1000;

/// The most grasps (`--grasps`) a run may ask for.
pub const MAX_CALIBRATE_GRASPS: u64 = 1_000_000;

/// The most directions per grasp (`--directions`).
pub const MAX_DIRECTIONS: usize = 1 << 16;

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct CalibrateConfig {
    /// How many force-closure grasps (the first ones, explicit or sampled).
    pub grasps: u64,
    /// Directions per grasp: validate's first random wrenches of each grasp.
    pub directions: usize,
    /// Seed of the sampling and of the wrench streams (validate's).
    pub seed: u64,
    /// The physics.
    pub sim: SimConfig,
}

impl CalibrateConfig {
    /// Checks the counts: at least 1, at most [`MAX_CALIBRATE_GRASPS`] grasps and
    /// [`MAX_DIRECTIONS`] directions.
    ///
    /// ```
    /// let c = trigrasp::campaign::calibrate::CalibrateConfig { grasps: 0, directions: 8, seed: 1, sim: Default::default() };
    /// assert_eq!(c.check().unwrap_err().to_string(), "grasps: must be at least 1, got 0");
    /// ```
    pub fn check(&self) -> Result<(), Error> {
        let bad = |setting: Setting, problem: String| Err(Error::Usage { setting, problem });
        if self.grasps == 0 || self.grasps > MAX_CALIBRATE_GRASPS {
            let what = if self.grasps == 0 {
                "must be at least 1".to_string()
            } else {
                format!("at most {MAX_CALIBRATE_GRASPS}")
            };
            return bad(Setting::Grasps, format!("{what}, got {}", self.grasps));
        }
        if self.directions == 0 || self.directions > MAX_DIRECTIONS {
            let what = if self.directions == 0 {
                "must be at least 1".to_string()
            } else {
                format!("at most {MAX_DIRECTIONS}")
            };
            return bad(
                Setting::Directions,
                format!("{what}, got {}", self.directions),
            );
        }
        Ok(())
    }

    /// Validate's wrench plan on `polygon` with `directions` wrenches and the default
    /// slide: direction `k` of a grasp is validate's trial `k`.
    pub fn wrench_plan(&self, polygon: &trigrasp_core::Polygon) -> WrenchPlan {
        WrenchPlan::new(
            self.seed,
            self.directions,
            polygon,
            &self.sim,
            DEFAULT_SLIDE,
        )
    }
}

/// The grasps of a run: the first `config.grasps` force-closure grasps (exact test,
/// [`wrench_verdict`]) of the scenario's explicit `[[grasps]]`, if any, else of the
/// sampled stream exactly as `validate` draws it (`random_grasp(polygon, friction, seed,
/// i)` for `i = 0, 1, …`, id `i`). Returns them as `(id, grasp)` with the number of
/// grasps looked at.
///
/// Edge cases: at most [`MAX_DRAWS_PER_GRASP`] × `grasps` sampled grasps are looked at;
/// fewer force-closure grasps than asked are returned as found; none at all is an
/// [`Error::Usage`] naming [`Setting::Scenario`] (exit 2).
pub fn calibration_grasps(
    scenario: &Scenario,
    config: &CalibrateConfig,
) -> Result<(Vec<(String, Grasp)>, u64), Error> {
    let want = config.grasps as usize;
    let (found, drawn) = if scenario.grasps.is_empty() {
        let key = StreamKey::new(config.seed);
        let limit = config.grasps.saturating_mul(MAX_DRAWS_PER_GRASP);
        first_force_closure(
            want,
            (0..limit).map(|i| {
                let g = random_grasp_keyed(&scenario.polygon, scenario.friction, &key, i);
                (i.to_string(), g)
            }),
        )
    } else {
        first_force_closure(
            want,
            scenario
                .grasps
                .iter()
                .map(|e| (e.id.clone(), Grasp::new(e.contacts, scenario.friction))),
        )
    };
    if found.is_empty() {
        let source = if scenario.grasps.is_empty() {
            format!("the first {drawn} sampled grasps (seed {})", config.seed)
        } else {
            format!("its {drawn} explicit grasps")
        };
        return Err(Error::Usage {
            setting: Setting::Scenario,
            problem: format!(
                "{}: no force-closure grasp among {source}: nothing to calibrate",
                scenario.name
            ),
        });
    }
    Ok((found, drawn))
}

/// The first `want` force-closure grasps of `grasps`, and how many were looked at.
fn first_force_closure(
    want: usize,
    grasps: impl Iterator<Item = (String, Grasp)>,
) -> (Vec<(String, Grasp)>, u64) {
    let mut found = Vec::new();
    let mut drawn = 0;
    for (id, g) in grasps {
        if found.len() >= want {
            break;
        }
        drawn += 1;
        if wrench_verdict(&g).is_force_closure() {
            found.push((id, g));
        }
    }
    (found, drawn)
}

/// Runs the calibration: for each grasp of [`calibration_grasps`], [`calibrate_grasp`]'s
/// record, by [`calibrate_grasps`] on all cores in batches of [`CALIBRATE_BATCH`]; writes
/// its rows in grasp order when `out` is given, committing after each batch, and returns
/// the summary.
///
/// Byte-identical output for the same inputs whatever the thread count. When `out` was
/// opened with [`crate::output::journal::Mode::Resume`], the committed grasps are read back from
/// the journal and the run goes on from there, to the same bytes.
///
/// Edge cases: when `stop` becomes true (SIGINT, SIGTERM), the grasps of the batch under
/// way finished by then (up to the first one not finished: [`calibrate_grasps`] abandons
/// a bundle at its next round) are committed with those before them, the rest left for a
/// resume, and the run returns [`Error::Interrupted`] with the grasps done (none when
/// `stop` is already true).
pub fn calibrate(
    scenario: &Scenario,
    config: &CalibrateConfig,
    mut out: Option<&mut CalibrateOutput>,
    progress: &Progress,
    stop: &AtomicBool,
) -> Result<CalibrateSummary, Error> {
    config.check()?;
    crate::sim::check_simulated_polygon(&scenario.polygon)?;
    let started = Instant::now();
    let (grasps, drawn) = calibration_grasps(scenario, config)?;
    let polygon = &scenario.polygon;
    let force_limit = config.sim.force_limit(characteristic_length(polygon));
    let plan = config.wrench_plan(polygon);
    let mut summary = CalibrateSummary::new(scenario, config, force_limit, drawn);
    let total = grasps.len() as u64;
    let mut start = 0;
    if let Some(o) = out.as_deref() {
        for e in o.entries()? {
            summary.add(e);
        }
        start = o.grasps_done().min(total);
        progress.inc(start);
    }
    let mut trials = 0;
    while start < total {
        // A signal that came while the output was opened, or during the last batch,
        // stops the run with everything before it committed.
        if stop.load(Ordering::SeqCst) {
            return Err(Error::Interrupted { done: start, total });
        }
        let end = (start + CALIBRATE_BATCH as u64).min(total);
        // The batch's grasps are calibrated together ([`calibrate_grasps`]: the same
        // bits as one at a time); a stop during it keeps those before the first one not
        // finished, and leaves the rest for a resume.
        let batch = calibrate_grasps(
            polygon,
            &grasps[start as usize..end as usize],
            &plan,
            &config.sim,
            stop,
        );
        progress.inc(batch.len() as u64);
        let end = start + batch.len() as u64;
        for g in &batch {
            trials += g.pairs.iter().map(PairRecord::trials).sum::<u64>();
            if let Some(o) = out.as_deref_mut() {
                o.add(g, force_limit)?;
            }
            summary.add(GraspEntry::of(g));
        }
        if let Some(o) = out.as_deref_mut() {
            o.commit(end)?;
        }
        start = end;
    }
    summary.finish(started.elapsed().as_secs_f64(), trials);
    Ok(summary)
}
