//! What SIGINT and SIGTERM do, and the hint an interrupted run prints (how to
//! `--resume` it).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use anyhow::Context;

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
