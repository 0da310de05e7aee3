//! `trigrasp check`: the verdicts and measures of a scenario's explicit grasps.

use std::path::PathBuf;

use crate::args::{FrictionArgs, RobustArgs};
use crate::gates::note_unchecked;
use crate::overrides::{friction_or, load_scenario};
use crate::print::print_out;
use crate::Outcome;

/// `trigrasp check`'s flags.
#[derive(clap::Args)]
pub(crate) struct CheckArgs {
    /// The scenario file (TOML), with [[grasps]].
    pub(crate) scenario: PathBuf,
    /// The friction: --half-angle DEG or --mu MU, overriding the scenario's.
    #[command(flatten)]
    pub(crate) half_angle: FrictionArgs,
    /// Print CSV (the `analyze` input columns with the torque frame, verdicts and
    /// measures: `analyze` of it gives the same verdicts and measures).
    #[arg(long, conflicts_with = "json")]
    pub(crate) csv: bool,
    /// Print one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
    /// Do not check the grasps' `expect` verdicts (exit 0 whatever they say).
    #[arg(long)]
    pub(crate) no_expect: bool,
    /// The seed of p_fc's perturbation streams (default: the scenario's [sampling] seed,
    /// 1 without one; the [[grasps]] entry at position k draws from stream k).
    #[arg(long, value_name = "S")]
    pub(crate) seed: Option<u64>,
    /// The noise of p_fc.
    #[command(flatten)]
    pub(crate) robust: RobustArgs,
}

/// Prints the report (text, CSV or JSON); exit 1 when a grasp's `expect` fails.
pub(crate) fn run(a: CheckArgs) -> anyhow::Result<Outcome> {
    let CheckArgs {
        scenario,
        half_angle,
        csv,
        json,
        no_expect,
        seed,
        robust,
    } = a;
    let config = robust.config()?;
    if config.is_none() && seed.is_some() {
        anyhow::bail!("--seed: is used by p_fc only: give --placement-sigma or --friction-sigma");
    }
    let (sc, _) = load_scenario(&scenario)?;
    let friction = friction_or(half_angle, sc.friction)?;
    let evaluator = config.map(|c| {
        trigrasp::evaluate::RobustEvaluator::new(&sc.polygon, c, seed.unwrap_or(sc.sampling.seed))
    });
    let with = config.zip(evaluator.as_ref());
    let mut report =
        trigrasp::evaluate::check_with(&sc, friction, &scenario.display().to_string(), with)?;
    if no_expect {
        report.expect = None;
    } else {
        note_unchecked(&sc.expect, &[], "check");
    }
    if json {
        print_out(&(serde_json::to_string_pretty(&report)? + "\n"))?;
    } else if csv {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(report.columns())?;
        for row in report.csv_rows() {
            w.write_record(&row)?;
        }
        print_out(&String::from_utf8(w.into_inner()?)?)?;
    } else {
        print_out(&report.to_text())?;
    }
    Ok(match &report.expect {
        Some(g) if !g.passed => {
            eprintln!(
                "error: the expected verdicts of {} failed (--no-expect turns them off)",
                scenario.display()
            );
            Outcome::GateFailed
        }
        _ => Outcome::Ok,
    })
}
