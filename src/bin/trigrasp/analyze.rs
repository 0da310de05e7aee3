//! `trigrasp analyze`: the verdicts of every grasp of a CSV file.

use trigrasp::output::io::{open_input, refuse_output_over_input, Output};
use trigrasp::output::Progress;
use trigrasp::Setting;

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
}

/// Streams `--input` through the verdicts into `--output` (committed atomically).
pub(crate) fn run(a: AnalyzeArgs) -> anyhow::Result<Outcome> {
    let AnalyzeArgs { input, output } = a;
    refuse_output_over_input(&output, Setting::Output, &[(Setting::Input, &input)])?;
    let (reader, label) = open_input(&input)?;
    let mut out = Output::create(&output)?;
    let progress = Progress::new(None, "analyze");
    trigrasp::evaluate::analyze(reader, &label, &mut out, &progress)?;
    progress.finish();
    out.commit()?;
    Ok(Outcome::Ok)
}
