//! `trigrasp validate`: both methods checked against rapier2d physics.

use std::path::PathBuf;

use trigrasp::campaign::validate::{
    check_validate_expect, convergence, validate, validate_identity, validate_total,
    ValidateConfig, ValidateOutput,
};
use trigrasp::output::Progress;
use trigrasp::{Error, Setting};

use crate::args::{FrictionArgs, ShardArgs};
use crate::gates::{gate_outcome, note_unchecked, VALIDATE_GATE_KEYS};
use crate::overrides::{
    checked_grasps, checked_wrenches, friction_or, load_scenario, note_grasps_beside_explicit,
    sim_config,
};
use crate::print::{print_out, report_text};
use crate::run_dir::{
    announce_shard, mode, record_command, refuse_dropped_shard_journal, shard_of,
};
use crate::signals::{interrupted, stop_on_signal};
use crate::Outcome;

/// `trigrasp validate`'s flags.
#[derive(clap::Args)]
pub(crate) struct ValidateArgs {
    /// The scenario file (TOML).
    pub(crate) scenario: PathBuf,
    /// How many grasps (default: all explicit grasps, else the scenario's [sampling]
    /// grasps).
    #[arg(long)]
    pub(crate) grasps: Option<u64>,
    /// Random wrenches per grasp.
    #[arg(long, default_value_t = 16)]
    pub(crate) wrenches: usize,
    /// The friction: --half-angle DEG or --mu MU, overriding the scenario's (not
    /// with a shard: merge reads the friction from the scenario file).
    #[command(flatten)]
    pub(crate) half_angle: FrictionArgs,
    /// The seed of the sampling and of the wrench streams (default: the scenario's
    /// [sampling] seed).
    #[arg(long)]
    pub(crate) seed: Option<u64>,
    /// The load as a fraction of the fingers' force limit F, overriding [simulation]
    /// load_ratio (default 0.1).
    #[arg(long, value_name = "RATIO", allow_negative_numbers = true)]
    pub(crate) load_ratio: Option<f64>,
    /// The relative band around the capacity whose trials are borderline, in [0, 1).
    #[arg(long, default_value_t = trigrasp::campaign::validate::DEFAULT_BAND, allow_negative_numbers = true)]
    pub(crate) band: f64,
    /// How far each contact may slide along its edge, as a fraction of the object's
    /// size ρ, in the prediction: a trial is predicted to hold only when the grasp
    /// resists its load with its contacts slid anywhere that far, to slip only when
    /// it resists it nowhere.
    #[arg(long, default_value_t = trigrasp::campaign::validate::DEFAULT_SLIDE, allow_negative_numbers = true)]
    pub(crate) slide: f64,
    /// Also simulate the run's first 200 grasps again with half the time step and
    /// twice the substeps, and report how many trial outcomes flip.
    #[arg(long)]
    pub(crate) convergence: bool,
    /// Also simulate the 8 corners of each force-closure grasp's independent contact
    /// regions (each contact at one end of its interval; one at a vertex moved 1% of
    /// its edge inward), with the grasp's wrench directions, and write them to
    /// DIR/regions.csv (one row per corner); needs --output. About 9 times the
    /// simulation of each force-closure grasp.
    #[arg(long, requires = "output")]
    pub(crate) regions: bool,
    /// Do not check the scenario's [expect] gate (exit 0 whatever it says): for runs
    /// whose overrides (--half-angle, --grasps, --seed…) the gate was not written for.
    #[arg(long)]
    pub(crate) no_expect: bool,
    /// Write grasps.csv, trials.csv and disagreements/*.toml into this directory,
    /// batch by batch as grasps finish (committed in .trigrasp-run/manifest.json).
    #[arg(long, short, value_name = "DIR")]
    pub(crate) output: Option<PathBuf>,
    /// Continue the interrupted run in --output DIR (same command, same scenario
    /// file): completed grasps are skipped, and the result is byte for byte that of
    /// an uninterrupted run.
    #[arg(long, requires = "output")]
    pub(crate) resume: bool,
    /// Replace the finished (or unfinished) run of this command in --output DIR;
    /// without it such a directory is refused (exit 2).
    #[arg(long, requires = "output", conflicts_with = "resume")]
    pub(crate) force: bool,
    /// When the run finishes, drop its journal's records (DIR/.trigrasp-run/records.jsonl,
    /// about 560 bytes a grasp with 2 wrenches): the results stay, but the run can be
    /// neither resumed nor merged. Not with a shard (merge needs its journal).
    #[arg(long, requires = "output")]
    pub(crate) drop_journal: bool,
    /// Sharding (see `ShardArgs`).
    #[command(flatten)]
    pub(crate) shard: ShardArgs,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Simulates the grasps' trials, writes `--output DIR` batch by batch, prints the
/// summary; exit 1 when the `[expect]` gate fails, 130 / 143 when stopped.
pub(crate) fn run(a: ValidateArgs) -> anyhow::Result<Outcome> {
    let ValidateArgs {
        scenario,
        grasps,
        wrenches,
        seed,
        half_angle: friction,
        load_ratio,
        band,
        slide,
        convergence: with_convergence,
        regions,
        no_expect,
        output,
        resume,
        force,
        drop_journal,
        shard,
        json,
    } = a;
    let mode = mode(resume, force);
    let shard = shard.resolve()?;
    let (mut sc, source) = load_scenario(&scenario)?;
    sc.friction = friction_or(friction, sc.friction)?;
    if friction.given() && shard.as_ref().is_some_and(|c| !c.shard.is_whole()) {
        return Err(Error::Usage {
            setting: if friction.mu.is_some() {
                Setting::Mu
            } else {
                Setting::HalfAngle
            },
            problem: "not with a shard: merge takes the friction from the scenario file; \
                      put it in the scenario's [friction] instead"
                .into(),
        }
        .into());
    }
    let sim = sim_config(&sc, load_ratio)?;
    trigrasp::sim::check_simulated_polygon(&sc.polygon)?;
    if !(0.0..1.0).contains(&band) {
        return Err(Error::Usage {
            setting: Setting::Band,
            problem: format!("must be in [0, 1), got {band}"),
        }
        .into());
    }
    if !(0.0..=0.1).contains(&slide) {
        return Err(Error::Usage {
            setting: Setting::Slide,
            problem: format!("must be in [0, 0.1] (of the object's size), got {slide}"),
        }
        .into());
    }
    let wrenches = checked_wrenches(wrenches)?;
    note_grasps_beside_explicit("validate", grasps, &sc);
    let default_grasps = if sc.grasps.is_empty() {
        sc.sampling.grasps
    } else {
        sc.grasps.len() as u64
    };
    let choice = shard;
    let shard = shard_of(&choice);
    refuse_dropped_shard_journal(drop_journal, shard)?;
    let config = ValidateConfig {
        grasps: checked_grasps(grasps.unwrap_or(default_grasps))?,
        wrenches,
        seed: seed.unwrap_or(sc.sampling.seed),
        sim,
        band,
        slide,
        shard,
        regions,
    };
    let mut identity = validate_identity(source.as_bytes(), &config);
    if friction.given() {
        // The override is a parameter of the run: a resume with another one is refused.
        identity.params["half_angle_deg_override"] = sc.friction.half_angle_deg().into();
    }
    // From here on a signal commits what is done and stops (nothing is lost by waiting
    // for the output to open).
    let stop = stop_on_signal();
    let mut out = output
        .as_deref()
        .map(|dir| ValidateOutput::open(dir, &identity, source.as_bytes(), mode))
        .transpose()?;
    if let (Some(o), true) = (out.as_mut(), drop_journal) {
        o.drop_journal_at_finish();
    }
    if let Some(dir) = output.as_deref() {
        record_command(dir, shard, mode)?;
    }
    announce_shard(&choice, validate_total(&sc, &config));
    let total = config.shard.len(validate_total(&sc, &config));
    let progress = Progress::new(Some(total), "validate");
    let result = validate(&sc, &config, out.as_mut(), &progress, &stop);
    progress.finish();
    let mut summary = match result {
        Err(Error::Interrupted { done, total }) => {
            interrupted(done, total, resume, out.is_some());
            return Ok(Outcome::Interrupted);
        }
        r => r?,
    };
    if let Some(o) = out {
        o.finish(total)?;
    }
    if with_convergence {
        summary.convergence = Some(convergence(&sc, &config));
    }
    // A shard of several is part of the run: its gate is checked by `merge`.
    if shard.is_whole() && !no_expect {
        summary.expect = check_validate_expect(&sc.expect, &summary);
        note_unchecked(&sc.expect, &VALIDATE_GATE_KEYS, "validate");
    }
    print_out(&report_text(&summary, |r| r.to_text(), json)?)?;
    Ok(gate_outcome(
        summary.expect.as_ref(),
        &scenario.display().to_string(),
    ))
}
