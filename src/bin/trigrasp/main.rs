//! The `trigrasp` command line: one module per command (its flags and the library
//! calls it composes), and what they share (the grammar, overrides, run directories,
//! gates, printing, signals).

mod agree;
mod analyze;
mod args;
mod bench;
mod best;
mod calibrate;
mod check;
mod gates;
mod merge;
mod message;
mod overrides;
mod print;
mod regions;
mod render;
mod run_dir;
mod sample;
mod signals;
mod sim_help;
mod sweep;
mod validate;

use std::process::ExitCode;

use args::{Cli, Command};
use message::one_line;
use print::is_broken_pipe;
use signals::{install_signal_handlers, interrupted_exit_code};

/// How a run ended.
pub(crate) enum Outcome {
    Ok,
    GateFailed,
    Interrupted,
}

fn main() -> ExitCode {
    if let Err(e) = install_signal_handlers() {
        eprintln!("error: {}", one_line(&e));
        return ExitCode::from(2);
    }
    let cli = sim_help::parse_cli();
    // A panic inside a simulated trial is caught and recorded as sim_error; say nothing
    // about it here. Any other panic is reported as usual.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !trigrasp::sim::in_trial() {
            default_hook(info);
        }
    }));
    match run(cli) {
        Ok(Outcome::Ok) => ExitCode::SUCCESS,
        Ok(Outcome::GateFailed) => ExitCode::from(1),
        Ok(Outcome::Interrupted) => ExitCode::from(interrupted_exit_code()),
        // The reader went away (`trigrasp … | head`): what it read is all it wanted.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::from(2)
        }
    }
}

/// Runs the command.
fn run(cli: Cli) -> anyhow::Result<Outcome> {
    match cli.command {
        Command::Analyze(a) => analyze::run(a),
        Command::Sample(a) => sample::run(a),
        Command::Check(a) => check::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Agree(a) => agree::run(a),
        Command::Validate(a) => validate::run(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Render(a) => render::run(a),
        Command::Regions(a) => regions::run(a),
        Command::Best(a) => best::run(a),
    }
}
