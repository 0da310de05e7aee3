//! `trigrasp bench`: what each test and measure costs per grasp here.

use trigrasp::campaign::bench::{bench, BenchConfig};
use trigrasp::{Error, Setting};

use crate::print::{print_out, report_text};
use crate::Outcome;

/// The most pre-generated grasps `--grasps` takes.
const MAX_BENCH_GRASPS: u64 = 10_000_000;

/// `trigrasp bench`'s flags.
#[derive(clap::Args)]
pub(crate) struct BenchArgs {
    /// Pre-generated trapezoid grasps to time each method on.
    #[arg(long, default_value_t = BenchConfig::default().grasps)]
    pub(crate) grasps: u64,
    /// The LP test runs on at most this many of them.
    #[arg(long, default_value_t = BenchConfig::default().lp_grasps)]
    pub(crate) lp_grasps: u64,
    /// Print the report as one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Times the methods and prints the report.
pub(crate) fn run(a: BenchArgs) -> anyhow::Result<Outcome> {
    let BenchArgs {
        grasps,
        lp_grasps,
        json,
    } = a;
    if grasps == 0 || grasps > MAX_BENCH_GRASPS {
        return Err(Error::Usage {
            setting: Setting::Grasps,
            problem: format!("must be in 1..={MAX_BENCH_GRASPS}, got {grasps}"),
        }
        .into());
    }
    let config = BenchConfig {
        grasps,
        lp_grasps,
        ..BenchConfig::default()
    };
    let report = bench(&config);
    print_out(&report_text(&report, |r| r.to_text(), json)?)?;
    Ok(Outcome::Ok)
}
