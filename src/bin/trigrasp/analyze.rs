//! `trigrasp analyze`: the verdicts of every grasp of a CSV file.

use std::path::PathBuf;

use trigrasp::evaluate::{ColumnSelection, RobustEvaluator};
use trigrasp::output::io::{open_input, refuse_output_over_input, Output};
use trigrasp::output::Progress;
use trigrasp::Setting;

use crate::args::RobustArgs;
use crate::overrides::load_scenario;
use crate::Outcome;

/// `trigrasp analyze`'s flags.
#[derive(clap::Args)]
pub(crate) struct AnalyzeArgs {
    /// Input CSV (`-` for standard input).
    #[arg(long, short, default_value = "-")]
    pub(crate) input: String,
    /// Output CSV (`-` for standard output); written atomically.
    #[arg(long, short, default_value = "-")]
    pub(crate) output: String,
    /// The scenario (TOML) whose polygon the contacts lie on: needed by p_fc
    /// (--placement-sigma, --friction-sigma), which also takes its [sampling] seed (1
    /// without one). Data row k (0-based) draws from stream k.
    #[arg(long, value_name = "SCENARIO")]
    pub(crate) scenario: Option<PathBuf>,
    /// The seed of p_fc's perturbation streams (default: the --scenario's [sampling]
    /// seed, 1 without one; use sample's --seed to reproduce its p_fc).
    #[arg(long, value_name = "S")]
    pub(crate) seed: Option<u64>,
    /// The noise of p_fc.
    #[command(flatten)]
    pub(crate) robust: RobustArgs,
    /// Only the two verdicts: the columns id,paper,wrench, no measure computed (about
    /// 20 times faster than all of them).
    #[arg(long, conflicts_with = "columns")]
    pub(crate) verdicts_only: bool,
    /// The output columns, comma-separated, in this order: any of id, paper, wrench,
    /// wrench_margin, measure_deg, epsilon, epsilon_linf, critical_half_angle_deg. Only
    /// what they need is computed (the critical half-angle is most of the cost); each
    /// value is bit for bit the full row's. Default: all of them.
    #[arg(long, value_name = "LIST")]
    pub(crate) columns: Option<String>,
}

/// Streams `--input` through the verdicts into `--output` (committed atomically).
pub(crate) fn run(a: AnalyzeArgs) -> anyhow::Result<Outcome> {
    let AnalyzeArgs {
        input,
        output,
        scenario,
        seed,
        robust,
        verdicts_only,
        columns,
    } = a;
    let selection = match (verdicts_only, columns) {
        (true, _) => ColumnSelection::verdicts_only(),
        (false, Some(list)) => ColumnSelection::parse(&list)?,
        (false, None) => ColumnSelection::all(),
    };
    let config = robust.config()?;
    if config.is_none() && seed.is_some() {
        anyhow::bail!("--seed: is used by p_fc only: give --placement-sigma or --friction-sigma");
    }
    let sc = match (&config, &scenario) {
        (Some(_), Some(path)) => Some(load_scenario(path)?.0),
        (Some(_), None) => {
            let flag = if robust.placement_sigma.is_some() {
                "--placement-sigma"
            } else {
                "--friction-sigma"
            };
            anyhow::bail!(
                "{flag}: analyze needs --scenario FILE for p_fc: the polygon the contacts slide along"
            );
        }
        (None, Some(_)) => {
            anyhow::bail!(
                "--scenario: is used by p_fc only: give --placement-sigma or --friction-sigma"
            )
        }
        (None, None) => None,
    };
    let evaluator = match (&sc, config) {
        (Some(sc), Some(c)) => Some(RobustEvaluator::new(
            &sc.polygon,
            c,
            seed.unwrap_or(sc.sampling.seed),
        )),
        _ => None,
    };
    let mut inputs = vec![(Setting::Input, input.as_str())];
    if let Some(p) = scenario.as_deref().and_then(|p| p.to_str()) {
        inputs.push((Setting::ScenarioOption, p));
    }
    refuse_output_over_input(&output, Setting::Output, &inputs)?;
    let (reader, label) = open_input(&input)?;
    let mut out = Output::create(&output)?;
    let progress = Progress::new(None, "analyze");
    trigrasp::evaluate::analyze_selected(
        reader,
        &label,
        &mut out,
        &progress,
        &selection,
        evaluator.as_ref(),
    )?;
    progress.finish();
    out.commit()?;
    Ok(Outcome::Ok)
}
