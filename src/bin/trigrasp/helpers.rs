//! Small pieces the commands share: overrides, signals, the resume hint.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use anyhow::Context;
use trigrasp::{input::Scenario, Error};
use trigrasp_core::Friction;

/// `Mode::Resume` with `--resume`, `Mode::Force` with `--force`, else `Mode::Fresh`.
pub(crate) fn mode(resume: bool, force: bool) -> trigrasp::output::journal::Mode {
    use trigrasp::output::journal::Mode;
    match (resume, force) {
        (true, _) => Mode::Resume,
        (false, true) => Mode::Force,
        (false, false) => Mode::Fresh,
    }
}

/// What SIGINT (Ctrl-C) and SIGTERM (what Slurm and Kubernetes send on preemption) do,
/// from the first instruction of `main` on:
///
/// ```text
/// before a resumable run asks for them (stop_on_signal), or in any other command:
///     exit at once, 130 (SIGINT) or 143 (SIGTERM): nothing was written that a next
///     start cannot clean up (temporary files, a staging directory)
/// during a resumable run (validate, sweep, calibrate):
///     first signal:  finish and commit the unit under way, say how to --resume,
///                    exit 130 or 143
///     second signal: exit at once (what is committed stays committed)
/// ```
///
/// The handlers only set atomic flags or exit (signal-hook's async-signal-safe
/// actions); there is no `unsafe` code here.
struct Signals {
    /// Set by either signal: the run stops after the unit under way.
    stop: Arc<AtomicBool>,
    /// Set by SIGTERM: the exit code is 143 rather than 130.
    term: Arc<AtomicBool>,
    /// Whether a first signal ends the process at once (no run is committing).
    immediate: Arc<AtomicBool>,
}

static SIGNALS: OnceLock<Signals> = OnceLock::new();

/// Installs the handlers (see [`Signals`]); called first thing in `main`.
pub(crate) fn install_signal_handlers() -> anyhow::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    use signal_hook::flag;
    let s = Signals {
        stop: Arc::new(AtomicBool::new(false)),
        term: Arc::new(AtomicBool::new(false)),
        immediate: Arc::new(AtomicBool::new(true)),
    };
    for (signal, code) in [(SIGINT, 130), (SIGTERM, 143)] {
        // Actions run in the order registered: the two exits look at the flags as they
        // were before this signal set `stop`.
        flag::register_conditional_shutdown(signal, code, s.immediate.clone())
            .and_then(|_| flag::register_conditional_shutdown(signal, code, s.stop.clone()))
            .and_then(|_| flag::register(signal, s.stop.clone()))
            .context("installing the SIGINT/SIGTERM handlers")?;
    }
    flag::register(SIGTERM, s.term.clone()).context("installing the SIGTERM handler")?;
    let _ = SIGNALS.set(s);
    Ok(())
}

/// The flag a resumable run polls between units: from now on a first SIGINT or SIGTERM
/// asks the run to commit and stop instead of ending the process. A signal that came
/// before is kept (the run stops at its first check).
pub(crate) fn stop_on_signal() -> Arc<AtomicBool> {
    match SIGNALS.get() {
        Some(s) => {
            s.immediate.store(false, Ordering::SeqCst);
            s.stop.clone()
        }
        None => Arc::new(AtomicBool::new(false)),
    }
}

/// 143 after SIGTERM, else 130 (SIGINT): 128 + the signal, the shell convention.
pub(crate) fn interrupted_exit_code() -> u8 {
    match SIGNALS.get() {
        Some(s) if s.term.load(Ordering::SeqCst) => 143,
        _ => 130,
    }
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
) -> Result<trigrasp::sim::SimConfig, Error> {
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

/// `--wrenches`, 1 to 65536 (0 would simulate no trial at all).
pub(crate) fn checked_wrenches(wrenches: usize) -> Result<usize, Error> {
    if wrenches == 0 || wrenches > 1 << 16 {
        return Err(Error::Usage {
            option: "--wrenches".into(),
            problem: format!("must be in 1..=65536, got {wrenches}"),
        });
    }
    Ok(wrenches)
}

/// The `--half-angle` or `--mu` override, validated, or `default` (the scenario's or the
/// row's friction). A half-angle below 1° is accepted with a warning: it looks like a
/// friction coefficient given as degrees.
pub(crate) fn friction_or(
    args: crate::args::FrictionArgs,
    default: Friction,
) -> Result<Friction, Error> {
    let usage = |option: &str, e: trigrasp_core::FrictionError| Error::Usage {
        option: option.into(),
        problem: e.to_string(),
    };
    match (args.half_angle, args.mu) {
        (Some(d), _) => {
            let f = Friction::from_half_angle_deg(d).map_err(|e| usage("--half-angle", e))?;
            warn_small_half_angle("--half-angle", d);
            Ok(f)
        }
        (None, Some(mu)) => Friction::from_mu(mu).map_err(|e| usage("--mu", e)),
        (None, None) => Ok(default),
    }
}

/// The half-angle below which a value given in degrees looks like a friction coefficient.
pub(crate) const SMALL_HALF_ANGLE_DEG: f64 = 1.0;

/// Warns on standard error when a half-angle given in degrees (`what`) is below
/// [`SMALL_HALF_ANGLE_DEG`]: `0.5` is more likely mu = 0.5 (26.6°) than half a degree.
pub(crate) fn warn_small_half_angle(what: &str, degrees: f64) {
    if degrees > 0.0 && degrees < SMALL_HALF_ANGLE_DEG {
        eprintln!(
            "warning: {what} {degrees} is a half-angle in degrees, below 1°; if it is a \
             friction coefficient, give mu = {degrees} (a half-angle of {}°) instead",
            trigrasp::output::short(degrees.atan().to_degrees())
        );
    }
}

/// Loads a scenario, warning when its `[friction] half_angle_deg` is below 1° (see
/// [`warn_small_half_angle`]).
pub(crate) fn load_scenario(path: &std::path::Path) -> Result<(Scenario, String), Error> {
    let source = trigrasp::output::io::read_bounded(path, trigrasp::input::MAX_SCENARIO_BYTES)?;
    let sc = Scenario::parse(&source, &path.display().to_string())?;
    let given = source
        .parse::<toml::Table>()
        .ok()
        .and_then(|t| t.get("friction")?.get("half_angle_deg")?.as_float());
    if let Some(d) = given {
        warn_small_half_angle(&format!("{}: [friction] half_angle_deg", path.display()), d);
    }
    Ok((sc, source))
}

/// The shard asked for, or the whole run.
pub(crate) fn shard_of(choice: &Option<trigrasp::output::ShardChoice>) -> trigrasp::output::Shard {
    choice
        .as_ref()
        .map_or(trigrasp::output::Shard::WHOLE, |c| c.shard)
}

/// Says on standard error that the run is one shard (which, how it was chosen, how many
/// of the run's `total` grasps it runs); nothing for an unsharded run. Called once the
/// output is open, so that a refused run prints its one error line only.
pub(crate) fn announce_shard(choice: &Option<trigrasp::output::ShardChoice>, total: u64) {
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
    shard: trigrasp::output::Shard,
    mode: trigrasp::output::journal::Mode,
) -> anyhow::Result<()> {
    let path = dir
        .join(trigrasp::output::journal::JOURNAL_DIR)
        .join("command.json");
    if shard.is_whole() || (mode == trigrasp::output::journal::Mode::Resume && path.is_file()) {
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
    trigrasp::output::journal::write_file_atomic(&path, text.as_bytes())?;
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
pub(crate) fn gate_outcome(
    gate: Option<&trigrasp::campaign::GateReport>,
    what: &str,
) -> crate::Outcome {
    match gate {
        Some(g) if !g.passed => {
            eprintln!("error: the [expect] gate of {what} failed (--no-expect turns it off)");
            crate::Outcome::GateFailed
        }
        _ => crate::Outcome::Ok,
    }
}

/// Writes `text` to standard output and flushes it; a failure (a full disk, a closed
/// pipe) is an error naming `<stdout>`, never a panic.
pub(crate) fn print_out(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|source| Error::Io {
            path: "<stdout>".into(),
            source,
        })?;
    Ok(())
}

/// Whether the error is a write to a pipe whose reader has gone (EPIPE).
pub(crate) fn is_broken_pipe(e: &anyhow::Error) -> bool {
    fn csv_pipe(e: &csv::Error) -> bool {
        matches!(e.kind(), csv::ErrorKind::Io(io) if io_pipe(io))
    }
    // A CSV writer's error arrives wrapped in an io::Error of kind Other.
    fn io_pipe(e: &std::io::Error) -> bool {
        e.kind() == std::io::ErrorKind::BrokenPipe
            || e.get_ref()
                .and_then(|inner| inner.downcast_ref::<csv::Error>())
                .is_some_and(csv_pipe)
    }
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>().is_some_and(io_pipe)
            || c.downcast_ref::<csv::Error>().is_some_and(csv_pipe)
    })
}

/// The longest error line printed, in bytes: a message that quotes a field of a hostile
/// input (a megabyte of one CSV field) is cut there, saying how much was left out.
pub(crate) const MAX_ERROR_BYTES: usize = 400;

/// `msg` cut to at most [`MAX_ERROR_BYTES`] (on a character boundary), with the number of
/// bytes left out.
pub(crate) fn cut_message(msg: String) -> String {
    if msg.len() <= MAX_ERROR_BYTES {
        return msg;
    }
    let mut end = MAX_ERROR_BYTES;
    while !msg.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… ({} more bytes)", &msg[..end], msg.len() - end)
}

/// The error as one line: its causes joined by `: `, each said once (an I/O error's
/// cause is already part of its message), cut to [`MAX_ERROR_BYTES`].
pub(crate) fn one_line(e: &anyhow::Error) -> String {
    cut_message(joined(e))
}

fn joined(e: &anyhow::Error) -> String {
    let mut msg = String::new();
    for cause in e.chain() {
        let s = cause.to_string();
        if msg.contains(&s) {
            continue;
        }
        if !msg.is_empty() {
            msg.push_str(": ");
        }
        msg.push_str(&s);
    }
    msg
}

/// The `[expect]` keys `sample` (and a merged sample) checks.
pub(crate) const SAMPLE_GATE_KEYS: [&str; 3] =
    ["fc_fraction", "wrench_fc_fraction", "max_disagreements"];

/// The `[expect]` keys `validate` (and a merged validate run) checks.
pub(crate) const VALIDATE_GATE_KEYS: [&str; 3] = [
    "max_disagreement_rate",
    "max_wrench_disagreement_rate",
    "max_capacity_disagreement_rate",
];

/// Explains on standard error what `--grasps N` means beside a scenario's explicit
/// `[[grasps]]` (the README's "The CLI" section states the rule): `validate` and `sweep
/// --explicit` run the first `N` of them (all of them when `N` is larger), `sample` and
/// `sweep` draw `N` random grasps and leave them out. Silent without `--grasps`, without
/// explicit grasps, and when the explicit grasps are asked for exactly as many as there
/// are.
pub(crate) fn note_grasps_beside_explicit(
    command: &str,
    grasps: Option<u64>,
    sc: &trigrasp::input::Scenario,
) {
    let (Some(n), m) = (grasps, sc.grasps.len() as u64) else {
        return;
    };
    if m == 0 {
        return;
    }
    let takes_explicit = matches!(command, "validate" | "sweep --explicit");
    match command {
        _ if takes_explicit && n < m => eprintln!(
            "note: --grasps {n}: {command} runs the first {n} of the scenario's {m} explicit [[grasps]]"
        ),
        _ if takes_explicit && n > m => eprintln!(
            "note: --grasps {n}: the scenario has {m} explicit [[grasps]]; {command} runs those {m} \
             (--grasps draws random grasps only for a scenario without [[grasps]])"
        ),
        _ if takes_explicit => {}
        _ => eprintln!(
            "note: --grasps {n}: {command} draws {n} random grasps; the scenario's {m} explicit \
             [[grasps]] are not among them (check and validate take them)"
        ),
    }
}

/// How many explicit grasps `sweep --explicit` runs: `--grasps N` (at least 1), at most
/// the scenario's explicit grasps, all of them by default; a usage error naming
/// `--explicit` when the scenario has none.
pub(crate) fn explicit_count(
    sc: &trigrasp::input::Scenario,
    grasps: Option<u64>,
) -> Result<u64, Error> {
    let m = sc.grasps.len() as u64;
    if m == 0 {
        return Err(Error::Usage {
            option: "--explicit".into(),
            problem: "the scenario has no [[grasps]] to sweep".into(),
        });
    }
    note_grasps_beside_explicit("sweep --explicit", grasps, sc);
    Ok(checked_grasps(grasps.unwrap_or(m))?.min(m))
}

/// Says on standard error which of the scenario's `[expect]` keys `command` does not
/// check (those not in `checked`), so that a gate is never silently ignored.
pub(crate) fn note_unchecked(expect: &trigrasp::input::Expect, checked: &[&str], command: &str) {
    let Ok(serde_json::Value::Object(set)) = serde_json::to_value(expect) else {
        return;
    };
    let unchecked: Vec<&str> = set
        .keys()
        .map(String::as_str)
        .filter(|k| !checked.contains(k))
        .collect();
    if unchecked.is_empty() {
        return;
    }
    let list: Vec<String> = unchecked
        .iter()
        .map(|k| {
            let owner = if SAMPLE_GATE_KEYS.contains(k) {
                "sample"
            } else {
                "validate"
            };
            format!("{k} ({owner}'s gate)")
        })
        .collect();
    eprintln!(
        "note: {command} does not check [expect] {}",
        list.join(", ")
    );
}

/// `--grasps` (or the scenario's `[sampling] grasps`), at least 1: a run of no grasps
/// has no fraction to report and would pass any gate.
pub(crate) fn checked_grasps(grasps: u64) -> Result<u64, Error> {
    if grasps == 0 {
        return Err(Error::Usage {
            option: "--grasps".into(),
            problem: "must be at least 1".into(),
        });
    }
    Ok(grasps)
}

/// `--drop-journal` with a shard is a usage error: `merge` needs each shard's journal.
pub(crate) fn refuse_dropped_shard_journal(
    drop_journal: bool,
    shard: trigrasp::output::Shard,
) -> Result<(), Error> {
    if drop_journal && !shard.is_whole() {
        return Err(Error::Usage {
            option: "--drop-journal".into(),
            problem: "not with a shard: merge needs each shard's journal".into(),
        });
    }
    Ok(())
}
