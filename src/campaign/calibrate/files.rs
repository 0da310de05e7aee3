//! The output directory of `calibrate`: `calibration.csv`, written grasp by grasp through
//! a [`Journal`] (so that a killed run resumes to the bytes of an uninterrupted one), and
//! `calibration.svg`, written atomically when the run finishes.

use std::path::Path;

use super::grasp::GraspCalibration;
use super::report::{CalibrateSummary, GraspEntry};
use crate::output::journal::{Journal, Mode, RunIdentity};
use crate::{picture::PlotConfig, Error};

/// The result file written as the run goes.
pub const CALIBRATION_CSV: &str = "calibration.csv";

/// The chart written when it finishes.
pub const CALIBRATION_SVG: &str = "calibration.svg";

/// The columns of `calibration.csv`, one row per (grasp, direction). Loads are in force
/// units (`force_limit` is `F`).
///
/// ```text
/// grasp, direction            the grasp's id (sample index or explicit id), validate's trial k
/// dir_fx, dir_fy, dir_torque  the unit direction (f_x, f_y, τ/ρ)
/// force_limit                 F
/// capacity                    the bounded-force (per-finger) capacity c along it
/// capacity_lo, capacity_hi    its range over contacts slid by validate's default slide
/// breaking_load               the middle of the final bracket (the cap 8c when capped;
///                             empty when not measured)
/// ratio                       breaking_load / capacity
/// bracket_lo, bracket_hi      the largest load that held (0 if none), the smallest that
///                             broke (empty when capped)
/// flag                        ok, capped, unsettled, sim_error or no_capacity
/// trials                      hold trials simulated
/// steps                       every trial in order, `load:outcome` joined by `;`
///                             (outcome held, shifted, slipped or sim_error)
/// error                       why the pair was not measured (empty otherwise)
/// ```
pub const CALIBRATION_COLUMNS: [&str; 17] = [
    "grasp",
    "direction",
    "dir_fx",
    "dir_fy",
    "dir_torque",
    "force_limit",
    "capacity",
    "capacity_lo",
    "capacity_hi",
    "breaking_load",
    "ratio",
    "bracket_lo",
    "bracket_hi",
    "flag",
    "trials",
    "steps",
    "error",
];

/// The output directory of a `calibrate` run (see the module docs and
/// [`crate::output::journal`]).
pub struct CalibrateOutput {
    journal: Journal,
    row: Vec<u8>,
}

impl CalibrateOutput {
    /// Opens `dir` for the run `identity`, keeping a copy of the scenario's `source` in
    /// the journal: [`Mode::Fresh`] starts it, [`Mode::Force`] replaces the calibrate run
    /// there, [`Mode::Resume`] continues the one left there.
    ///
    /// Edge cases: see [`Journal::open`] (a finished run, or another command's, is
    /// refused through [`crate::output::journal::claim`]); a run started from nothing removes
    /// the chart of the run it replaces.
    pub fn open(
        dir: &Path,
        identity: &RunIdentity,
        source: &[u8],
        mode: Mode,
    ) -> Result<Self, Error> {
        let mut journal = Journal::open(dir, identity, &[CALIBRATION_CSV], mode)?;
        journal.save_scenario(source)?;
        let mut out = Self {
            journal,
            row: Vec::new(),
        };
        if out.journal.started() {
            let svg = dir.join(CALIBRATION_SVG);
            if svg.exists() {
                std::fs::remove_file(&svg).map_err(|e| Error::io(&svg, e))?;
            }
            out.write_row(&CALIBRATION_COLUMNS)?;
            out.journal.commit(0, serde_json::Value::Null)?;
        }
        Ok(out)
    }

    /// Grasps already committed (where a resumed run continues).
    pub fn grasps_done(&self) -> u64 {
        self.journal.units_done()
    }

    /// The summary contributions of the committed grasps, in order.
    pub(super) fn entries(&self) -> Result<Vec<GraspEntry>, Error> {
        self.journal.records()
    }

    fn write_row<S: AsRef<[u8]>>(&mut self, row: &[S]) -> Result<(), Error> {
        self.row.clear();
        {
            let mut w = csv::Writer::from_writer(&mut self.row);
            w.write_record(row)
                .map_err(|e| Error::io(CALIBRATION_CSV, e.into()))?;
            w.flush().map_err(|e| Error::io(CALIBRATION_CSV, e))?;
        }
        let path = self.journal.dir().join(CALIBRATION_CSV);
        let bytes = std::mem::take(&mut self.row);
        let r = self.journal.writer(CALIBRATION_CSV)?.write_all(&bytes);
        self.row = bytes;
        r.map_err(|e| Error::io(path, e))
    }

    /// Appends a grasp's rows and its journal record.
    pub(super) fn add(&mut self, g: &GraspCalibration, force_limit: f64) -> Result<(), Error> {
        for (k, p) in g.pairs.iter().enumerate() {
            let w = &p.wrench;
            let b = p.bisection.as_ref();
            let breaking = p.breaking_load();
            let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
            let steps: Vec<String> = b
                .map(|b| {
                    b.steps
                        .iter()
                        .map(|s| format!("{}:{}", s.load, s.outcome.as_str()))
                        .collect()
                })
                .unwrap_or_default();
            let capped = p.flag == super::PairFlag::Capped;
            let row = [
                g.id.clone(),
                k.to_string(),
                w.dir.x.to_string(),
                w.dir.y.to_string(),
                w.dir.z.to_string(),
                force_limit.to_string(),
                w.capacity.to_string(),
                w.capacity_range.0.to_string(),
                w.capacity_range.1.to_string(),
                opt(breaking),
                opt(breaking.map(|v| v / w.capacity)),
                opt(b.map(|b| b.lo)),
                opt(b.filter(|_| !capped).map(|b| b.hi)),
                p.flag.as_str().to_string(),
                p.trials().to_string(),
                steps.join(";"),
                p.error.clone(),
            ];
            self.write_row(&row)?;
        }
        self.journal.record(&GraspEntry::of(g))
    }

    /// Makes the rows of the first `grasps_done` grasps durable.
    pub(super) fn commit(&mut self, grasps_done: u64) -> Result<(), Error> {
        self.journal.commit(grasps_done, serde_json::Value::Null)
    }

    /// The last step: writes `calibration.svg` (atomically) from the whole run's
    /// `summary`, then marks the run complete.
    pub fn finish(mut self, summary: &CalibrateSummary, plot: &PlotConfig) -> Result<(), Error> {
        let svg = super::chart::calibration_svg(summary, plot)?;
        self.journal.write_side(CALIBRATION_SVG, svg.as_bytes())?;
        let done = self.journal.units_done();
        self.journal.finish(done, serde_json::Value::Null)
    }
}
