//! Small pieces the commands share: overrides, Ctrl-C, the resume hint.

use anyhow::Context;
use trigrasp::{Error, Scenario};
use trigrasp_core::Friction;

/// `Mode::Resume` with `--resume`, `Mode::Force` with `--force`, else `Mode::Fresh`.
pub(crate) fn mode(resume: bool, force: bool) -> trigrasp::journal::Mode {
    use trigrasp::journal::Mode;
    match (resume, force) {
        (true, _) => Mode::Resume,
        (false, true) => Mode::Force,
        (false, false) => Mode::Fresh,
    }
}

/// A flag that Ctrl-C sets: the run stops after the unit under way, which is committed.
pub(crate) fn stop_on_ctrl_c() -> anyhow::Result<std::sync::Arc<std::sync::atomic::AtomicBool>> {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::SeqCst))
        .context("installing the Ctrl-C handler")?;
    Ok(stop)
}

/// Says what an interrupted run kept and how to continue it (the same command line with
/// `--resume`).
pub(crate) fn interrupted(done: u64, total: u64, resume: bool, kept: bool) {
    let mut again: Vec<String> = std::env::args().collect();
    if !resume {
        again.push("--resume".into());
    }
    if kept {
        eprintln!(
            "interrupted: {done} of {total} units of the run are committed; to continue, run\n  {}",
            again.join(" ")
        );
    } else {
        eprintln!(
            "interrupted after {done} of {total} units of the run (no --output: nothing kept)"
        );
    }
}

/// The scenario's physics with the `--load-ratio` override, validated.
pub(crate) fn sim_config(
    sc: &Scenario,
    load_ratio: Option<f64>,
) -> Result<trigrasp::SimConfig, Error> {
    let mut sim = sc.simulation.clone();
    if let Some(r) = load_ratio {
        sim.load_ratio = r;
        sim.validate().map_err(|e| Error::Usage {
            option: "--load-ratio".into(),
            problem: e.problem,
        })?;
    }
    Ok(sim)
}

/// `--wrenches`, at most 65536.
pub(crate) fn checked_wrenches(wrenches: usize) -> Result<usize, Error> {
    if wrenches > 1 << 16 {
        return Err(Error::Usage {
            option: "--wrenches".into(),
            problem: format!("at most 65536, got {wrenches}"),
        });
    }
    Ok(wrenches)
}

/// The `--half-angle` override, validated, or the scenario's friction.
pub(crate) fn friction_or(half_angle: Option<f64>, default: Friction) -> Result<Friction, Error> {
    match half_angle {
        Some(d) => Friction::from_half_angle_deg(d).map_err(|e| Error::Usage {
            option: "--half-angle".into(),
            problem: e.to_string(),
        }),
        None => Ok(default),
    }
}

/// The shard asked for, or the whole run.
pub(crate) fn shard_of(choice: &Option<trigrasp::ShardChoice>) -> trigrasp::Shard {
    choice.as_ref().map_or(trigrasp::Shard::WHOLE, |c| c.shard)
}

/// Says on standard error that the run is one shard (which, how it was chosen, how many
/// of the run's `total` grasps it runs); nothing for an unsharded run. Called once the
/// output is open, so that a refused run prints its one error line only.
pub(crate) fn announce_shard(choice: &Option<trigrasp::ShardChoice>, total: u64) {
    let Some(c) = choice else {
        return;
    };
    let s = c.shard;
    if s.is_whole() {
        eprintln!("shard {s} ({}): the whole run of {total} grasps", c.source);
    } else {
        eprintln!(
            "shard {s} ({}): {} of the run's {total} grasps (global index {} mod {}); \
             `trigrasp merge` combines the {} shards and checks the [expect] gate",
            c.source,
            s.len(total),
            s.index,
            s.count,
            s.count
        );
    }
}

/// A sharded run records its command line and shard in DIR/.trigrasp-run/command.json
/// (the journal manifest holds the version, the scenario hash and every parameter),
/// without `--resume`. A resumed run keeps the file of the run it continues, so that its
/// directory is byte for byte that of an uninterrupted run.
pub(crate) fn record_command(
    dir: &std::path::Path,
    shard: trigrasp::Shard,
    mode: trigrasp::journal::Mode,
) -> anyhow::Result<()> {
    let path = dir
        .join(trigrasp::journal::JOURNAL_DIR)
        .join("command.json");
    if shard.is_whole() || (mode == trigrasp::journal::Mode::Resume && path.is_file()) {
        return Ok(());
    }
    // The command that starts the run: a resume (which writes this file when the run
    // was killed before it) records the same bytes as the uninterrupted run.
    let argv: Vec<String> = std::env::args().filter(|a| a != "--resume").collect();
    let text = serde_json::to_string_pretty(&serde_json::json!({
        "argv": argv,
        "shard": shard.to_string(),
        "version": env!("CARGO_PKG_VERSION"),
    }))? + "\n";
    trigrasp::journal::write_file_atomic(&path, text.as_bytes())?;
    Ok(())
}

/// A run's report as it is printed: one JSON object with `--json`, else its text.
pub(crate) fn report_text<T: serde::Serialize>(
    report: &T,
    text: impl FnOnce(&T) -> String,
    json: bool,
) -> anyhow::Result<String> {
    Ok(if json {
        serde_json::to_string_pretty(report)? + "\n"
    } else {
        text(report)
    })
}

/// How a run with an optional `[expect]` gate ends: a failed gate is said on standard
/// error, naming `what` was gated, and exits 1.
pub(crate) fn gate_outcome(gate: Option<&trigrasp::GateReport>, what: &str) -> crate::Outcome {
    match gate {
        Some(g) if !g.passed => {
            eprintln!("error: the [expect] gate of {what} failed");
            crate::Outcome::GateFailed
        }
        _ => crate::Outcome::Ok,
    }
}
