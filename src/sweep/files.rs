//! The output directory of `sweep`: `sweep.csv`, `critical.csv` and the charts, all
//! appearing at once.

use std::path::Path;

use super::{SweepReport, SweepRow, CRITICAL_COLUMNS};
use crate::{
    disagreement_svg, fc_fraction_svg, measures_svg, Distribution, Error, OutputDir, PlotConfig,
};

/// Every file a sweep may write (`disagreement.svg` only with `--sim`).
pub const SWEEP_FILES: [&str; 5] = [
    "sweep.csv",
    "critical.csv",
    "fc_fraction.svg",
    "measures.svg",
    "disagreement.svg",
];

/// The columns of `sweep.csv` (the simulation's only with `--sim`).
///
/// ```
/// assert_eq!(trigrasp::sweep_columns(false)[..3], ["half_angle_deg", "grasps", "fc_fraction_paper"]);
/// assert_eq!(trigrasp::sweep_columns(true).len(), 15);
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
        f
    }
}

/// Writes a sweep's directory atomically ([`OutputDir`]): open it before the run, so
/// that a bad `--output` fails at once, and [`SweepOutput::finish`] it with the report.
///
/// ```
/// let sc = trigrasp::Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml"))?;
/// let parent = tempfile::tempdir()?;
/// let out = trigrasp::SweepOutput::create(&parent.path().join("sweep"))?;
/// let config = trigrasp::SweepConfig { grasps: 100, ..Default::default() };
/// let r = trigrasp::sweep(&sc, &config, &trigrasp::Progress::hidden())?;
/// let names = out.finish(&r, &trigrasp::PlotConfig::default())?;
/// assert_eq!(names, ["sweep.csv", "critical.csv", "fc_fraction.svg", "measures.svg"]);
/// assert!(parent.path().join("sweep/critical.csv").is_file());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct SweepOutput {
    dir: OutputDir,
}

impl SweepOutput {
    /// Opens the output directory `dir` (created if absent; in an existing one, the
    /// sweep's files are replaced and the others kept).
    pub fn create(dir: &Path) -> Result<Self, Error> {
        Ok(Self {
            dir: OutputDir::create(dir, "sweep")?,
        })
    }

    /// Writes the CSVs and the charts and moves them into place; returns the names
    /// written.
    pub fn finish(
        self,
        report: &SweepReport,
        plot: &PlotConfig,
    ) -> Result<Vec<&'static str>, Error> {
        let sim = report.rows.iter().all(|r| r.sim.is_some()) && !report.rows.is_empty();
        let mut names = vec![
            "sweep.csv",
            "critical.csv",
            "fc_fraction.svg",
            "measures.svg",
        ];
        self.dir.write(
            "sweep.csv",
            &csv_bytes(
                &sweep_columns(sim),
                report.rows.iter().map(SweepRow::fields),
                self.dir.target(),
            )?,
        )?;
        self.dir.write(
            "critical.csv",
            &csv_bytes(
                &CRITICAL_COLUMNS,
                report.critical.csv_rows(),
                self.dir.target(),
            )?,
        )?;
        self.dir
            .write("fc_fraction.svg", fc_fraction_svg(report, plot)?.as_bytes())?;
        self.dir
            .write("measures.svg", measures_svg(report, plot)?.as_bytes())?;
        if let Some(svg) = disagreement_svg(report, plot)? {
            self.dir.write("disagreement.svg", svg.as_bytes())?;
            names.push("disagreement.svg");
        }
        let target = self.dir.target().to_path_buf();
        self.dir.commit(&names)?;
        // A chart of an earlier run that this one does not draw would mislead: remove it.
        for stale in SWEEP_FILES.iter().filter(|n| !names.contains(n)) {
            let p = target.join(stale);
            if p.is_file() {
                std::fs::remove_file(&p).map_err(|e| Error::io(&p, e))?;
            }
        }
        Ok(names)
    }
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
