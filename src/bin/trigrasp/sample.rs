//! `trigrasp sample`: random grasps, both verdicts, the measures and a summary; with a
//! shard, the directory form that `merge` combines.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use trigrasp::campaign::sample::{
    add_robustness, check_expect, check_sample_grasps, finish_sample_dir, sample_identity,
    sample_shard, SampleDraw, SAMPLE_CSV, SAMPLE_SUMMARY,
};
use trigrasp::output::io::{refuse_output_over_input, Output};
use trigrasp::output::journal::{Mode, JOURNAL_DIR};
use trigrasp::output::{OutputDir, Progress, ShardChoice};
use trigrasp::{Error, Setting};

use crate::args::{FrictionArgs, RobustArgs, ShardArgs};
use crate::gates::{gate_outcome, note_unchecked, SAMPLE_GATE_KEYS};
use crate::overrides::{checked_grasps, friction_or, load_scenario, note_grasps_beside_explicit};
use crate::print::{print_out, report_text};
use crate::run_dir::{announce_shard, mode, record_command, shard_of};
use crate::Outcome;

/// `trigrasp sample`'s flags.
#[derive(clap::Args)]
pub(crate) struct SampleArgs {
    /// The scenario file (TOML).
    pub(crate) scenario: PathBuf,
    /// How many grasps (default: the scenario's [sampling] grasps, 10000 without one).
    #[arg(long)]
    pub(crate) grasps: Option<u64>,
    /// The seed (default: the scenario's [sampling] seed, 1 without one).
    #[arg(long)]
    pub(crate) seed: Option<u64>,
    /// The friction: --half-angle DEG or --mu MU, overriding the scenario's.
    #[command(flatten)]
    pub(crate) half_angle: FrictionArgs,
    /// Write the grasps with their verdicts to this CSV (`-` for standard output, in
    /// which case the summary goes to standard error). With --shard or --shards it
    /// names a directory (grasps.csv, summary.json and the run manifest).
    #[arg(long, short)]
    pub(crate) output: Option<String>,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
    /// Compute the two verdicts only (no margin, no measures): the fastest mode.
    #[arg(long)]
    pub(crate) verdicts_only: bool,
    /// Do not check the scenario's [expect] gate (exit 0 whatever it says): for runs
    /// whose overrides (--half-angle, --grasps, --seed…) the gate was not written for.
    #[arg(long)]
    pub(crate) no_expect: bool,
    /// With a shard: replace the finished sample run in --output DIR (without it
    /// such a directory is refused, exit 2).
    #[arg(long)]
    pub(crate) force: bool,
    /// Sharding; with a shard, --output names a directory: DIR/grasps.csv,
    /// DIR/summary.json and the run manifest, for `merge`.
    #[command(flatten)]
    pub(crate) shard: ShardArgs,
    /// The noise of p_fc (needs --output; grasp i draws from stream i of the seed's
    /// perturbation streams; recorded in a sharded run's identity).
    #[command(flatten)]
    pub(crate) robust: RobustArgs,
}

/// The whole run to a CSV (or none) and the summary; with `--shard`/`--shards`, one
/// shard's directory ([`run_dir`]). Exit 1 when the `[expect]` gate fails.
pub(crate) fn run(a: SampleArgs) -> anyhow::Result<Outcome> {
    if let Some(shard) = a.shard.resolve()? {
        let mode = mode(false, a.force);
        return run_dir(a, shard, mode);
    }
    let SampleArgs {
        scenario,
        grasps,
        seed,
        half_angle,
        output,
        json,
        verdicts_only,
        no_expect,
        robust,
        ..
    } = a;
    let robustness = robust.config()?;
    if robustness.is_some() && output.is_none() {
        anyhow::bail!(
            "--output: p_fc (--placement-sigma, --friction-sigma) is a column of the grasps' \
             CSV: give --output FILE"
        );
    }
    let (sc, _) = load_scenario(&scenario)?;
    let friction = friction_or(half_angle, sc.friction)?;
    note_grasps_beside_explicit("sample", grasps, &sc);
    let grasps = checked_grasps(grasps.unwrap_or(sc.sampling.grasps))?;
    let seed = seed.unwrap_or(sc.sampling.seed);
    check_sample_grasps(grasps, verdicts_only)?;
    if let (Some(o), Some(sc)) = (output.as_deref(), scenario.to_str()) {
        refuse_output_over_input(o, Setting::Output, &[(Setting::Scenario, sc)])?;
    }
    let mut out = output.as_deref().map(Output::create).transpose()?;
    let to_stdout = output.as_deref() == Some("-");
    let progress = Progress::new(Some(grasps), "sample");
    let draw = SampleDraw {
        friction,
        grasps,
        seed,
        verdicts_only,
        shard: trigrasp::output::Shard::WHOLE,
        robustness,
    };
    let mut summary = sample_shard(
        &sc,
        &draw,
        out.as_mut().map(|o| o as &mut dyn Write),
        &progress,
    )?;
    progress.finish();
    if let Some(o) = out {
        o.commit()?;
    }
    if !no_expect {
        summary.expect = check_expect(&sc.expect, &summary);
        note_unchecked(&sc.expect, &SAMPLE_GATE_KEYS, "sample");
    }
    let text = report_text(&summary, |s| s.to_text(), json)?;
    if to_stdout {
        eprint!("{text}");
    } else {
        print_out(&text)?;
    }
    Ok(gate_outcome(
        summary.expect.as_ref(),
        &scenario.display().to_string(),
    ))
}

/// `sample --shard K/N --output DIR`: the directory form (grasps.csv, summary.json, the
/// run manifest), written atomically. The [expect] gate is checked only for the whole
/// run (`--shard 0/1`); `merge` checks it for a sharded one.
fn run_dir(a: SampleArgs, shard: ShardChoice, mode: Mode) -> anyhow::Result<Outcome> {
    let SampleArgs {
        scenario,
        grasps,
        seed,
        half_angle,
        output,
        json,
        verdicts_only,
        no_expect,
        robust,
        ..
    } = a;
    let robustness = robust.config()?;
    let dir = match output.as_deref() {
        Some(d) if d != "-" => PathBuf::from(d),
        _ => {
            return Err(Error::Usage {
                setting: Setting::Shard,
                problem: "a sharded sample needs --output DIR (a directory, for merge)".into(),
            }
            .into())
        }
    };
    let (sc, source) = load_scenario(&scenario)?;
    let friction = friction_or(half_angle, sc.friction)?;
    note_grasps_beside_explicit("sample", grasps, &sc);
    let grasps = checked_grasps(grasps.unwrap_or(sc.sampling.grasps))?;
    let seed = seed.unwrap_or(sc.sampling.seed);
    let choice = Some(shard);
    let shard = shard_of(&choice);
    check_sample_grasps(shard.len(grasps), verdicts_only)?;
    let mut identity = sample_identity(
        source.as_bytes(),
        grasps,
        seed,
        friction.half_angle_deg(),
        verdicts_only,
        shard,
    );
    add_robustness(&mut identity, robustness.as_ref());
    let out = OutputDir::create(&dir, "sample", mode)?;
    announce_shard(&choice, grasps);
    let csv_path = out.path(SAMPLE_CSV);
    let mut file = std::io::BufWriter::new(
        std::fs::File::create(&csv_path).with_context(|| format!("creating {}", dir.display()))?,
    );
    let progress = Progress::new(Some(shard.len(grasps)), "sample");
    let draw = SampleDraw {
        friction,
        grasps,
        seed,
        verdicts_only,
        shard,
        robustness,
    };
    let mut summary = sample_shard(&sc, &draw, Some(&mut file as &mut dyn Write), &progress)?;
    progress.finish();
    file.flush()
        .with_context(|| format!("writing {}", dir.display()))?;
    drop(file);
    if shard.is_whole() && !no_expect {
        summary.expect = check_expect(&sc.expect, &summary);
        note_unchecked(&sc.expect, &SAMPLE_GATE_KEYS, "sample");
    }
    let staging = out.path("");
    finish_sample_dir(
        &staging,
        &identity,
        source.as_bytes(),
        &summary,
        shard.len(grasps),
    )?;
    record_command(&staging, shard, mode)?;
    out.commit(&[SAMPLE_CSV, SAMPLE_SUMMARY, JOURNAL_DIR])?;
    print_out(&report_text(&summary, |r| r.to_text(), json)?)?;
    Ok(gate_outcome(
        summary.expect.as_ref(),
        &scenario.display().to_string(),
    ))
}
