//! Merging `sweep` shards.

use std::time::Instant;

use super::ShardSet;
use crate::campaign::sweep::{frictions, Accumulator};
use crate::output::journal::Mode;
use crate::{
    campaign::sweep::SweepConfig, campaign::sweep::SweepOutput, campaign::sweep::SweepRegions,
    campaign::sweep::SweepReport, campaign::sweep::SweepSim, campaign::sweep::SweepUnit,
    output::OutputDir, picture::PlotConfig, Error,
};

/// Merges the shards of a sweep into `out`: the grasp records interleaved by global
/// index, the simulation counts summed per half-angle, then the report, `sweep.csv`,
/// `critical.csv` and the charts rebuilt from them as the unsharded run builds them.
pub fn merge_sweep(
    set: &ShardSet,
    out: OutputDir,
    keep_journal: bool,
) -> Result<SweepReport, Error> {
    let started = Instant::now();
    let half_angles: Vec<String> = set.param("half_angles")?;
    let half_angles = half_angles
        .iter()
        .map(|a| a.parse::<f64>())
        .collect::<Result<Vec<f64>, _>>()
        .map_err(|e| super::refuse(format!("a half-angle of the run is damaged ({e})")))?;
    let config = SweepConfig {
        half_angles,
        grasps: set.param("grasps")?,
        seed: set.param("seed")?,
        explicit: set.param::<Option<bool>>("explicit")?.unwrap_or(false),
        sim: set.param::<Option<SweepSim>>("simulation")?,
        regions: set.param::<Option<SweepRegions>>("regions")?,
        shard: crate::output::Shard::WHOLE,
    };
    let frictions = frictions(&config)?;
    let target = out.path("");
    let mut merged = SweepOutput::open(&target, &set.identity, set.source.as_bytes(), Mode::Fresh)?;
    if !keep_journal {
        merged.skip_journal();
    }
    let mut acc = Accumulator::new(frictions.len());
    let mut shards = set.records()?;
    for i in 0..config.grasps {
        let r = &mut shards[(i % set.count) as usize];
        let (unit, _): (SweepUnit, _) = r.next_record()?;
        if !matches!(unit, SweepUnit::Grasp(_)) {
            return Err(r.damaged("a simulation record among the grasps"));
        }
        acc.add(&unit, "").map_err(|e| r.here(e))?;
        merged.record(&unit)?;
    }
    let mut units = config.grasps;
    if config.sim.is_some() {
        for _ in &frictions {
            let mut sum = crate::campaign::sweep::SimCounts::default();
            for r in shards.iter_mut() {
                match r.next_record()? {
                    (SweepUnit::Sim(c), _) => {
                        sum.grasps += c.grasps;
                        sum.held += c.held;
                        sum.disagreements += c.disagreements;
                    }
                    _ => return Err(r.damaged("a grasp record among the simulations")),
                }
            }
            let unit = SweepUnit::Sim(sum);
            acc.add(&unit, "").map_err(|e| shards[0].here(e))?;
            merged.record(&unit)?;
            units += 1;
        }
    }
    for r in shards {
        r.end()?;
    }
    merged.commit(units)?;
    let report = acc.report(
        &set.scenario,
        &config,
        &frictions,
        started.elapsed().as_secs_f64(),
    );
    let names = merged.finish(&report, &PlotConfig::default())?;
    let mut entries: Vec<&str> = names;
    entries.push(crate::output::journal::JOURNAL_DIR);
    out.commit(&entries)?;
    Ok(report)
}
