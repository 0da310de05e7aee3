//! `trigrasp best`: the best grasp of a scenario's polygon.

use std::path::PathBuf;

use anyhow::Context;
use std::io::Write;
use trigrasp::evaluate::{best, BestConfig, Objective};

use trigrasp::input::Scenario;
use trigrasp::output::io::Output;
use trigrasp::{Error, Setting};

use crate::args::{FrictionArgs, RobustArgs};
use crate::overrides::friction_or;
use crate::print::{print_out, report_text};
use crate::Outcome;

/// The objectives as the command line names them.
#[derive(Clone, Copy, clap::ValueEnum)]
pub(crate) enum ObjectiveArg {
    /// Ferrari–Canny ε at the scenario's friction.
    Epsilon,
    /// The smallest critical friction half-angle.
    Critical,
    /// The largest independent contact regions.
    Region,
    /// The largest p_fc under --placement-sigma / --friction-sigma.
    #[value(name = "p_fc")]
    PFc,
}

/// `trigrasp best`'s flags.
#[derive(clap::Args)]
pub(crate) struct BestArgs {
    /// The scenario file (TOML): its polygon, friction and [measures] torque frame.
    pub(crate) scenario: PathBuf,
    /// What the grasp maximises.
    #[arg(long, value_enum, default_value = "epsilon")]
    pub(crate) objective: ObjectiveArg,
    /// The friction: --half-angle DEG or --mu MU, overriding the scenario's.
    #[command(flatten)]
    pub(crate) half_angle: FrictionArgs,
    /// Grid points per edge of the first stage (GRID^3 grasps per edge triple), at least 1.
    #[arg(long, default_value_t = BestConfig::default().grid)]
    pub(crate) grid: usize,
    /// Grid points refined per triple, best first, at least 1.
    #[arg(long, default_value_t = BestConfig::default().starts)]
    pub(crate) starts: usize,
    /// The pattern search's final step, as a fraction of each edge, in (0, 0.5).
    #[arg(long, default_value_t = BestConfig::default().tolerance, allow_negative_numbers = true)]
    pub(crate) tolerance: f64,
    /// The noise of p_fc (the p_fc objective needs one; with any objective, the grasp
    /// found is reported with its p_fc).
    #[command(flatten)]
    pub(crate) robust: RobustArgs,
    /// Also write the best grasp as a scenario file (the scenario's object, friction,
    /// [measures], seed and [simulation], the grasp as its only [[grasps]], id
    /// best-OBJECTIVE), written atomically, for `calibrate FILE` (its simulated breaking
    /// loads), `validate FILE` or `check FILE`. Exit 2, nothing written, when no grasp
    /// is force closure.
    #[arg(long, value_name = "FILE")]
    pub(crate) scenario_out: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Searches and prints the report.
pub(crate) fn run(a: BestArgs) -> anyhow::Result<Outcome> {
    let BestArgs {
        scenario,
        objective,
        half_angle,
        grid,
        starts,
        tolerance,
        robust,
        scenario_out,
        json,
    } = a;
    // Flags of this command alone: worded here (exit 2 like every usage error).
    if grid == 0 {
        anyhow::bail!("--grid: must be at least 1, got 0");
    }
    if starts == 0 {
        anyhow::bail!("--starts: must be at least 1, got 0");
    }
    if !(tolerance > 0.0 && tolerance < 0.5) {
        anyhow::bail!("--tolerance: must be in (0, 0.5), got {tolerance}");
    }
    let sc = Scenario::load(&scenario)?;
    let friction = friction_or(half_angle, sc.friction)?;
    let config = BestConfig {
        objective: match objective {
            ObjectiveArg::Epsilon => Objective::Epsilon,
            ObjectiveArg::Critical => Objective::Critical,
            ObjectiveArg::Region => Objective::Region,
            ObjectiveArg::PFc => Objective::PFc,
        },
        grid,
        starts,
        tolerance,
        robustness: robust.config()?,
    };
    // Opened before the search, so that a bad path fails at once; dropped without a
    // commit, it leaves nothing.
    let out = scenario_out
        .as_deref()
        .map(|p| Output::create_for(&p.display().to_string(), Setting::ScenarioOut))
        .transpose()?;
    let n = sc.polygon.len() as u64;
    let progress = trigrasp::output::Progress::new(Some(n * (n + 1) * (n + 2) / 6), "best");
    let report = best(&sc, friction, &config, &progress)?;
    progress.finish();
    if let Some(mut out) = out {
        let Some(toml) = report.scenario_toml(&sc) else {
            return Err(Error::Usage {
                setting: Setting::ScenarioOut,
                problem: "no force-closure grasp was found: no scenario to write".into(),
            }
            .into());
        };
        let label = out.label();
        out.write_all(toml.as_bytes())
            .with_context(|| format!("writing {label}"))?;
        out.commit()?;
        eprintln!("wrote {label}");
    }
    let text = report_text(&report, |r| r.to_text(), json).context("formatting the report")?;
    print_out(&text)?;
    Ok(Outcome::Ok)
}
