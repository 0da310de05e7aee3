//! `trigrasp calibrate`: parses, opens the run directory, runs the library, prints.

use trigrasp::{campaign::calibrate::CalibrateConfig, output::Progress, Error};

use crate::args::CalibrateArgs;
use crate::helpers::*;
use crate::Outcome;

pub(crate) fn run_calibrate(a: CalibrateArgs) -> anyhow::Result<Outcome> {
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
