//! `trigrasp merge`: the shards of one run combined into the unsharded output.

use std::path::PathBuf;

use trigrasp::output::Merged;

use crate::gates::gate_outcome;
use crate::print::{print_out, report_text};
use crate::run_dir::mode;
use crate::Outcome;

/// `trigrasp merge`'s flags.
#[derive(clap::Args)]
pub(crate) struct MergeArgs {
    /// The shard output directories (any order).
    #[arg(required = true, value_name = "DIR")]
    pub(crate) dirs: Vec<PathBuf>,
    /// The merged output directory (written atomically).
    #[arg(long, short, value_name = "DIR")]
    pub(crate) output: PathBuf,
    /// Replace the merged run already in --output DIR (without it such a directory
    /// is refused, exit 2).
    #[arg(long)]
    pub(crate) force: bool,
    /// Also write the merged run's journal (the shards' records interleaved), so that
    /// the merged directory is the unsharded run's, byte for byte, and can itself be
    /// resumed or merged. Without it a merged sweep or validate run has no records
    /// file: the shards keep theirs, and the journal is not duplicated.
    #[arg(long)]
    pub(crate) keep_journal: bool,
    /// Do not check the run's [expect] gate (exit 0 whatever it says).
    #[arg(long)]
    pub(crate) no_expect: bool,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Merges, prints the merged run's summary; exit 1 when its gate fails.
pub(crate) fn run(a: MergeArgs) -> anyhow::Result<Outcome> {
    let MergeArgs {
        dirs,
        output,
        force,
        keep_journal,
        no_expect,
        json,
    } = a;
    let merged = trigrasp::output::merge(&dirs, &output, mode(false, force), keep_journal)?;
    match merged {
        Merged::Sample(mut s) => {
            if no_expect {
                s.expect = None;
            }
            print_out(&report_text(&s, |r| r.to_text(), json)?)?;
            Ok(gate_outcome(s.expect.as_ref(), "the merged run"))
        }
        Merged::Sweep(r) => {
            print_out(&report_text(&r, |r| r.to_text(), json)?)?;
            Ok(Outcome::Ok)
        }
        Merged::Validate(mut s) => {
            if no_expect {
                s.expect = None;
            }
            print_out(&report_text(&s, |r| r.to_text(), json)?)?;
            Ok(gate_outcome(s.expect.as_ref(), "the merged run"))
        }
    }
}
