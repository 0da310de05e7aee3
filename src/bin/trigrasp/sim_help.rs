//! The `[simulation]` keys and their defaults in `validate --help` and `calibrate
//! --help`, generated from `SimConfig::default()` so that the help cannot fall behind it.

use clap::{CommandFactory, FromArgMatches};

use crate::args::{Cli, CONVENTION};

/// The commands whose physics come from the scenario's `[simulation]` table.
const SIMULATING: [&str; 2] = ["validate", "calibrate"];

/// Every `[simulation]` key with its default, one `key = value` a line (TOML, as the
/// scenario file writes it), in `SimConfig`'s field order. The testing-only
/// `inject_fault` has no default and is left out.
pub(crate) fn simulation_defaults() -> String {
    let table = toml::to_string(&trigrasp::sim::SimConfig::default())
        .expect("SimConfig's default is plain numbers, always TOML");
    let mut s = String::from(
        "[simulation] keys and their defaults (lengths in units of ρ, the largest \
         centroid-vertex distance; forces in mass·ρ/s²; times in s; each documented in \
         src/sim/config.rs):\n",
    );
    for line in table.lines().filter(|l| !l.trim().is_empty()) {
        s += "  ";
        s += line;
        s.push('\n');
    }
    s
}

/// Parses the command line as `Cli::parse` does, with the `[simulation]` defaults after
/// the help of the commands that simulate.
pub(crate) fn parse_cli() -> Cli {
    let footer = format!("{}\n\n{CONVENTION}", simulation_defaults().trim_end());
    let mut cmd = Cli::command();
    for name in SIMULATING {
        cmd = cmd.mut_subcommand(name, |c| c.after_help(footer.clone()));
    }
    let matches = cmd.get_matches();
    Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}
