//! The output directory of `sweep`: the journal of the grasps as they finish, then
//! `sweep.csv`, `critical.csv` and the charts.

use std::path::Path;

use super::{SweepReport, SweepRow, SweepUnit, CRITICAL_COLUMNS};
use crate::output::journal::{Journal, Mode, RunIdentity};
use crate::{
    evaluate::Distribution, picture::disagreement_svg, picture::fc_fraction_svg,
    picture::measures_svg, picture::PlotConfig, Error,
};

/// Every file a sweep may write (`disagreement.svg` only with `--sim`).
pub const SWEEP_FILES: [&str; 5] = [
    "sweep.csv",
    "critical.csv",
    "fc_fraction.svg",
    "measures.svg",
    "disagreement.svg",
];

/// The columns `--regions` adds to `sweep.csv`, after all the others: how many grasps'
/// regions were certified at the half-angle (the first [`super::SweepRegions::grasps`]
/// that the exact test calls force closure there), and the mean and median of their
/// size ([`super::region_size`]); empty over no grasp.
pub const SWEEP_REGIONS_COLUMNS: [&str; 3] = [
    "regions_grasps",
    "mean_regions_min_fraction",
    "median_regions_min_fraction",
];

/// The columns of `sweep.csv` (the simulation's only with `--sim`; those of `--regions`,
/// [`SWEEP_REGIONS_COLUMNS`], follow them).
///
/// ```
/// assert_eq!(trigrasp::campaign::sweep::sweep_columns(false)[..3], ["half_angle_deg", "grasps", "fc_fraction_paper"]);
/// assert_eq!(trigrasp::campaign::sweep::sweep_columns(true).len(), 15);
/// ```
pub fn sweep_columns(sim: bool) -> Vec<&'static str> {
    let mut c = vec![
        "half_angle_deg",
        "grasps",
        "fc_fraction_paper",
        "fc_fraction_wrench",
        "disagreements",
        "mean_measure_deg",
        "median_measure_deg",
        "mean_epsilon",
        "median_epsilon",
    ];
    if sim {
        c.extend([
            "sim_grasps",
            "sim_held_fraction",
            "sim_disagreements",
            "disagreement_rate",
            "disagreement_rate_lo",
            "disagreement_rate_hi",
        ]);
    }
    c
}

impl SweepRow {
    /// The row's fields in [`sweep_columns`] order; numbers read back bit for bit, and a
    /// mean or median over no grasp is empty.
    pub fn fields(&self) -> Vec<String> {
        let stat = |d: &Distribution, v: f64| {
            if d.count > 0 {
                v.to_string()
            } else {
                String::new()
            }
        };
        let mut f = vec![
            self.half_angle_deg.to_string(),
            self.grasps().to_string(),
            self.fc_fraction_paper().to_string(),
            self.fc_fraction_wrench().to_string(),
            self.tally.disagreements().to_string(),
            stat(&self.measure_deg, self.measure_deg.mean),
            stat(&self.measure_deg, self.measure_deg.median),
            stat(&self.epsilon, self.epsilon.mean),
            stat(&self.epsilon, self.epsilon.median),
        ];
        if let Some(s) = &self.sim {
            f.extend([
                s.grasps.to_string(),
                s.held_fraction.to_string(),
                s.disagreements.to_string(),
                s.disagreement_rate.to_string(),
                s.disagreement_rate_lo.to_string(),
                s.disagreement_rate_hi.to_string(),
            ]);
        }
        if let Some(r) = &self.regions {
            f.extend([r.count.to_string(), stat(r, r.mean), stat(r, r.median)]);
        }
        f
    }
}

/// A sweep's output directory, written through a [`Journal`]: the per-grasp state goes
/// to `.trigrasp-run/records.jsonl` as grasps finish (committed every batch), and
/// `sweep.csv`, `critical.csv` and the charts are written atomically by
/// [`SweepOutput::finish`], each from the whole run. Open it before the run, so that a
/// bad `--output` fails at once.
///
/// ```
/// use trigrasp::output::journal::Mode;
/// let path = std::path::Path::new("scenarios/paper-trapezoid.toml");
/// let source = std::fs::read(path)?;
/// let sc = trigrasp::input::Scenario::load(path)?;
/// let parent = tempfile::tempdir()?;
/// let config = trigrasp::campaign::sweep::SweepConfig { grasps: 100, ..Default::default() };
/// let id = trigrasp::campaign::sweep::sweep_identity(&source, &config);
/// let mut out = trigrasp::campaign::sweep::SweepOutput::open(&parent.path().join("sweep"), &id, &source, Mode::Fresh)?;
/// let stop = std::sync::atomic::AtomicBool::new(false);
/// let r = trigrasp::campaign::sweep::sweep_with(&sc, &config, Some(&mut out), &trigrasp::output::Progress::hidden(), &stop)?;
/// let names = out.finish(&r, &trigrasp::picture::PlotConfig::default())?;
/// assert_eq!(names, ["sweep.csv", "critical.csv", "fc_fraction.svg", "measures.svg"]);
/// assert!(parent.path().join("sweep/critical.csv").is_file());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct SweepOutput {
    journal: Journal,
}

impl SweepOutput {
    /// Drops the journal's records file when the run finishes (see
    /// [`Journal::drop_records_at_finish`]): a finished run that cannot be resumed or
    /// merged, without its largest file.
    pub fn drop_journal_at_finish(&mut self) {
        self.journal.drop_records_at_finish();
    }

    /// Writes no journal records at all (see [`Journal::skip_records`]): for a merge,
    /// written in one go into a staging directory.
    pub fn skip_journal(&mut self) {
        self.journal.skip_records();
    }

    /// Opens the output directory `dir` for the run `identity` (created if absent; see
    /// [`crate::output::journal::claim`] for the directories refused; a replaced run's results
    /// are removed at once, other files kept), and
    /// keeps a copy of the scenario's `source` in the journal (for `merge`).
    ///
    /// Edge cases: see [`Journal::open`].
    pub fn open(
        dir: &Path,
        identity: &RunIdentity,
        source: &[u8],
        mode: Mode,
    ) -> Result<Self, Error> {
        let mut journal = Journal::open(dir, identity, &[], mode)?;
        journal.save_scenario(source)?;
        if mode != Mode::Resume {
            // A replaced run's results must not stand beside the new, unfinished one.
            for name in SWEEP_FILES {
                let p = dir.join(name);
                if p.is_file() {
                    std::fs::remove_file(&p).map_err(|e| Error::io(&p, e))?;
                }
            }
        }
        Ok(Self { journal })
    }

    /// The committed units, in order.
    pub(super) fn records(&self) -> Result<Vec<SweepUnit>, Error> {
        self.journal.records()
    }

    /// The records file, for error messages.
    pub(super) fn records_path(&self) -> String {
        self.journal.records_path().display().to_string()
    }

    pub(crate) fn record(&mut self, unit: &SweepUnit) -> Result<(), Error> {
        self.journal.record(unit)
    }

    pub(crate) fn commit(&mut self, units_done: u64) -> Result<(), Error> {
        self.journal.commit(units_done, serde_json::Value::Null)
    }

    /// Writes the CSVs and the charts (each atomically), removes a chart of an earlier
    /// run that this one does not draw, and marks the run complete; returns the names
    /// written.
    pub fn finish(
        mut self,
        report: &SweepReport,
        plot: &PlotConfig,
    ) -> Result<Vec<&'static str>, Error> {
        let names = write_results(&mut self.journal, report, plot)?;
        let done = self.journal.units_done();
        self.journal.finish(done, serde_json::Value::Null)?;
        Ok(names)
    }
}

/// Writes `sweep.csv`, `critical.csv` and the charts of `report` into `dir`, each
/// atomically, and removes the charts of an earlier run that this one does not draw.
pub(crate) fn write_results(
    journal: &mut Journal,
    report: &SweepReport,
    plot: &PlotConfig,
) -> Result<Vec<&'static str>, Error> {
    let dir = &journal.dir().to_path_buf();
    let sim = report.rows.iter().all(|r| r.sim.is_some()) && !report.rows.is_empty();
    let mut columns = sweep_columns(sim);
    if report.rows.iter().any(|r| r.regions.is_some()) {
        columns.extend(SWEEP_REGIONS_COLUMNS);
    }
    let mut files: Vec<(&'static str, Vec<u8>)> = vec![
        (
            "sweep.csv",
            csv_bytes(&columns, report.rows.iter().map(SweepRow::fields), dir)?,
        ),
        (
            "critical.csv",
            csv_bytes(&CRITICAL_COLUMNS, report.critical.csv_rows(), dir)?,
        ),
        (
            "fc_fraction.svg",
            fc_fraction_svg(report, plot)?.into_bytes(),
        ),
        ("measures.svg", measures_svg(report, plot)?.into_bytes()),
    ];
    if let Some(svg) = disagreement_svg(report, plot)? {
        files.push(("disagreement.svg", svg.into_bytes()));
    }
    for (name, bytes) in &files {
        journal.write_side(name, bytes)?;
    }
    let names: Vec<&'static str> = files.iter().map(|(n, _)| *n).collect();
    for stale in SWEEP_FILES.iter().filter(|n| !names.contains(n)) {
        let p = dir.join(stale);
        if p.is_file() {
            std::fs::remove_file(&p).map_err(|e| Error::io(&p, e))?;
        }
        journal.forget(stale);
    }
    Ok(names)
}

fn csv_bytes<R: AsRef<[String]>>(
    header: &[&str],
    rows: impl Iterator<Item = R>,
    target: &Path,
) -> Result<Vec<u8>, Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let io = |e: csv::Error| Error::io(target, e.into());
    w.write_record(header).map_err(io)?;
    for r in rows {
        w.write_record(r.as_ref()).map_err(io)?;
    }
    w.into_inner()
        .map_err(|e| Error::io(target, std::io::Error::other(e.to_string())))
}
