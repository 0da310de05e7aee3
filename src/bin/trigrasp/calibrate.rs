//! `trigrasp calibrate`: parses, opens the run directory, runs the library, prints.

use trigrasp::{campaign::calibrate::CalibrateConfig, output::Progress, Error};

use std::path::PathBuf;

use crate::overrides::load_scenario;
use crate::print::{print_out, report_text};
use crate::run_dir::mode;
use crate::signals::{interrupted, stop_on_signal};
use crate::Outcome;

/// `trigrasp calibrate`'s flags.
#[derive(clap::Args)]
pub(crate) struct CalibrateArgs {
    /// The scenario file (TOML).
    pub(crate) scenario: PathBuf,
    /// How many force-closure grasps (the first ones).
    #[arg(long, default_value_t = 200)]
    pub(crate) grasps: u64,
    /// Directions per grasp (validate's first K random wrenches of each grasp).
    #[arg(long, default_value_t = 8)]
    pub(crate) directions: usize,
    /// The seed of the sampling and of the wrench streams (default: the scenario's
    /// [sampling] seed).
    #[arg(long)]
    pub(crate) seed: Option<u64>,
    /// Write calibration.csv and calibration.svg into this directory (committed in
    /// .trigrasp-run/manifest.json batch by batch).
    #[arg(long, short, value_name = "DIR")]
    pub(crate) output: Option<PathBuf>,
    /// Continue the interrupted run in --output DIR (same command, same scenario file):
    /// completed grasps are skipped, and the result is byte for byte that of an
    /// uninterrupted run.
    #[arg(long, requires = "output")]
    pub(crate) resume: bool,
    /// Replace the finished (or unfinished) run of this command in --output DIR;
    /// without it such a directory is refused (exit 2).
    #[arg(long, requires = "output", conflicts_with = "resume")]
    pub(crate) force: bool,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Bisects the breaking loads (committed batch by batch, resumable) and prints the
/// summary; 130 / 143 when stopped.
pub(crate) fn run(a: CalibrateArgs) -> anyhow::Result<Outcome> {
    let (sc, source) = load_scenario(&a.scenario)?;
    let config = CalibrateConfig {
        grasps: a.grasps,
        directions: a.directions,
        seed: a.seed.unwrap_or(sc.sampling.seed),
        sim: sc.simulation.clone(),
    };
    config.check()?;
    trigrasp::sim::check_simulated_polygon(&sc.polygon)?;
    // Refused before anything is written: a scenario without a force-closure grasp.
    let (grasps, _) = trigrasp::campaign::calibrate::calibration_grasps(&sc, &config)?;
    let mode = mode(a.resume, a.force);
    let identity = trigrasp::campaign::calibrate::calibrate_identity(source.as_bytes(), &config);
    let stop = stop_on_signal();
    let mut out = a
        .output
        .as_deref()
        .map(|dir| {
            trigrasp::campaign::calibrate::CalibrateOutput::open(
                dir,
                &identity,
                source.as_bytes(),
                mode,
            )
        })
        .transpose()?;
    let progress = Progress::new(Some(grasps.len() as u64), "calibrate");
    let result =
        trigrasp::campaign::calibrate::calibrate(&sc, &config, out.as_mut(), &progress, &stop);
    progress.finish();
    let summary = match result {
        Err(Error::Interrupted { done, total }) => {
            interrupted(done, total, a.resume, out.is_some());
            return Ok(Outcome::Interrupted);
        }
        r => r?,
    };
    if let Some(o) = out {
        o.finish(&summary, &trigrasp::picture::PlotConfig::default())?;
    }
    print_out(&report_text(&summary, |r| r.to_text(), a.json)?)?;
    Ok(Outcome::Ok)
}
