//! `trigrasp sweep`: force closure and the measures against friction, with plots.

use std::path::PathBuf;

use trigrasp::campaign::sweep::{
    sweep_identity, sweep_with, HalfAngles, SweepConfig, SweepOutput, SweepRegions, SweepSim,
    DEFAULT_REGIONS_GRASPS,
};
use trigrasp::output::Progress;
use trigrasp::{Error, Setting};

use crate::args::ShardArgs;
use crate::gates::note_unchecked;
use crate::overrides::{
    checked_wrenches, explicit_count, load_scenario, sim_config, warn_small_half_angle,
};
use crate::print::{print_out, report_text};
use crate::run_dir::{
    announce_shard, mode, record_command, refuse_dropped_shard_journal, shard_of,
};
use crate::signals::{interrupted, stop_on_signal};
use crate::Outcome;

/// `trigrasp sweep`'s flags.
#[derive(clap::Args)]
pub(crate) struct SweepArgs {
    /// The scenario file (TOML).
    pub(crate) scenario: PathBuf,
    /// The half-angles, degrees: FROM:TO:STEP with 0 < FROM <= TO < 90 (e.g. 1:45:1),
    /// or a strictly ascending list A,B,C (e.g. 5,10,30).
    #[arg(
        long,
        value_name = "FROM:TO:STEP|A,B,C",
        allow_hyphen_values = true,
        required_unless_present = "mu"
    )]
    pub(crate) half_angles: Option<String>,
    /// Or the friction coefficients mu = tan(half-angle), FROM:TO:STEP or A,B,C.
    #[arg(
        long,
        value_name = "FROM:TO:STEP|A,B,C",
        allow_hyphen_values = true,
        conflicts_with = "half_angles"
    )]
    pub(crate) mu: Option<String>,
    /// Grasps per half-angle (default: the scenario's [sampling] grasps, 10000 without
    /// one; with --explicit, all the explicit grasps).
    #[arg(long)]
    pub(crate) grasps: Option<u64>,
    /// Sweep the scenario's explicit [[grasps]] instead of random ones (the first N
    /// with --grasps N, all of them when N is larger); with --sim they are the
    /// simulated ones too, as `validate` takes them. Exit 2 when the scenario has none.
    #[arg(long)]
    pub(crate) explicit: bool,
    /// The seed (default: the scenario's [sampling] seed; with --explicit it seeds
    /// the simulated wrenches only).
    #[arg(long)]
    pub(crate) seed: Option<u64>,
    /// Also run the rapier2d validator at each half-angle.
    #[arg(long)]
    pub(crate) sim: bool,
    /// With --sim: how many of the grasps to simulate (the first ones; default all).
    #[arg(long, requires = "sim")]
    pub(crate) sim_grasps: Option<u64>,
    /// With --sim: random wrenches per grasp.
    #[arg(long, default_value_t = 16, requires = "sim")]
    pub(crate) wrenches: usize,
    /// With --sim: the load as a fraction of the fingers' force limit F,
    /// overriding [simulation] load_ratio (default 0.1).
    #[arg(
        long,
        value_name = "RATIO",
        requires = "sim",
        allow_negative_numbers = true
    )]
    pub(crate) load_ratio: Option<f64>,
    /// Also certify the independent contact regions of the first --regions-grasps
    /// grasps at each half-angle where the exact test calls them force closure, and add
    /// their size (smallest interval as a fraction of its edge: count, mean, median) to
    /// sweep.csv. Costly: about 1 ms of CPU per force-closure grasp at 5°, 7 ms at 30°,
    /// 17 ms on average over 1:45:1 (the default 1000 grasps there: about 4 CPU minutes).
    #[arg(long)]
    pub(crate) regions: bool,
    /// With --regions: how many of the grasps (the first ones, by global index; default
    /// 1000, at most --grasps).
    #[arg(long, value_name = "M", requires = "regions")]
    pub(crate) regions_grasps: Option<u64>,
    /// The output directory.
    #[arg(long, short, value_name = "DIR")]
    pub(crate) output: PathBuf,
    /// Continue the interrupted run in --output DIR (same command, same scenario
    /// file): completed grasps and half-angles are skipped, and the result is byte for
    /// byte that of an uninterrupted run.
    #[arg(long)]
    pub(crate) resume: bool,
    /// Replace the finished (or unfinished) run of this command in --output DIR;
    /// without it such a directory is refused (exit 2).
    #[arg(long, conflicts_with = "resume")]
    pub(crate) force: bool,
    /// When the run finishes, drop its journal's records (DIR/.trigrasp-run/records.jsonl,
    /// about 15 bytes a grasp and half-angle): the results stay, but the run can be
    /// neither resumed nor merged. Not with a shard (merge needs its journal).
    #[arg(long)]
    pub(crate) drop_journal: bool,
    /// Sharding (see `ShardArgs`).
    #[command(flatten)]
    pub(crate) shard: ShardArgs,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Sweeps the half-angles (journalled grasp by grasp, resumable), writes the tables and
/// charts, prints the report; 130 / 143 when stopped.
pub(crate) fn run(a: SweepArgs) -> anyhow::Result<Outcome> {
    let SweepArgs {
        scenario,
        half_angles,
        mu,
        grasps,
        explicit,
        seed,
        sim,
        sim_grasps,
        wrenches,
        load_ratio,
        regions,
        regions_grasps,
        output,
        resume,
        force,
        drop_journal,
        shard,
        json,
    } = a;
    let shard = shard.resolve()?;
    let half_angles = match (half_angles, mu) {
        (Some(spec), _) => {
            let h = HalfAngles::parse(&spec)?;
            warn_small_half_angle("--half-angles", h.values()[0]);
            h
        }
        (None, Some(spec)) => HalfAngles::parse_mu(&spec)?,
        (None, None) => {
            return Err(Error::Usage {
                setting: Setting::HalfAngles,
                problem: "give --half-angles or --mu".into(),
            }
            .into())
        }
    };
    let (sc, source) = load_scenario(&scenario)?;
    let grasps = if explicit {
        explicit_count(&sc, grasps)?
    } else {
        grasps.unwrap_or(sc.sampling.grasps)
    };
    let choice = shard;
    let shard = shard_of(&choice);
    refuse_dropped_shard_journal(drop_journal, shard)?;
    let sim = if sim {
        Some(SweepSim {
            grasps: sim_grasps.unwrap_or(grasps).min(grasps),
            wrenches: checked_wrenches(wrenches)?,
            sim: sim_config(&sc, load_ratio)?,
        })
    } else {
        None
    };
    let regions = match (regions, regions_grasps) {
        (false, _) => None,
        (true, Some(0)) => {
            return Err(Error::Usage {
                setting: Setting::RegionsGrasps,
                problem: "must be at least 1, got 0".into(),
            }
            .into())
        }
        (true, m) => Some(SweepRegions {
            grasps: m.unwrap_or(DEFAULT_REGIONS_GRASPS).min(grasps),
        }),
    };
    let config = SweepConfig {
        half_angles: half_angles.values().to_vec(),
        grasps,
        seed: seed.unwrap_or(sc.sampling.seed),
        explicit,
        sim,
        regions,
        shard,
    };
    config.check()?;
    if config.sim.is_some() {
        trigrasp::sim::check_simulated_polygon(&sc.polygon)?;
    }
    let identity = sweep_identity(source.as_bytes(), &config);
    let stop = stop_on_signal();
    let mut out = SweepOutput::open(&output, &identity, source.as_bytes(), mode(resume, force))?;
    record_command(&output, shard, mode(resume, force))?;
    if drop_journal {
        out.drop_journal_at_finish();
    }
    announce_shard(&choice, grasps);
    note_unchecked(&sc.expect, &[], "sweep");
    if !sc.grasps.is_empty() && !explicit {
        eprintln!(
            "note: sweep runs random grasps (as sample draws them), with --sim too; \
             the scenario's {} explicit [[grasps]] are not swept (--explicit sweeps \
             them)",
            sc.grasps.len()
        );
    }
    let angles = config.half_angles.len() as u64;
    let shard_grasps = config.shard.len(grasps);
    let sim_total = config
        .sim
        .as_ref()
        .map_or(0, |s| config.shard.len(s.grasps) * angles);
    let progress = Progress::new(Some(shard_grasps + sim_total), "sweep");
    let result = sweep_with(&sc, &config, Some(&mut out), &progress, &stop);
    progress.finish();
    let report = match result {
        Err(Error::Interrupted { done, total }) => {
            interrupted(done, total, resume, true);
            return Ok(Outcome::Interrupted);
        }
        r => r?,
    };
    out.finish(&report, &trigrasp::picture::PlotConfig::default())?;
    print_out(&report_text(&report, |r| r.to_text(), json)?)?;
    Ok(Outcome::Ok)
}
