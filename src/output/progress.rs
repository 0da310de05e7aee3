//! Progress on standard error: a bar on a terminal, heartbeat lines in logs.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressState, ProgressStyle};

/// Seconds between two heartbeat lines when standard error is not a terminal (CI logs,
/// Slurm `.out` files); the environment variable `TRIGRASP_HEARTBEAT_SECS` overrides it.
pub(crate) const HEARTBEAT_SECS: u64 = 10;

/// Progress for a long run. On a terminal, a bar (rates with 3 significant digits);
/// otherwise, at most one line every `HEARTBEAT_SECS` (10) seconds,
///
/// ```text
/// validate: 1200/5000 grasps (24%), 310 /s, eta 12 s
/// ```
///
/// and nothing at all for a run shorter than that, so logs stay short.
pub struct Progress {
    bar: ProgressBar,
    heartbeat: Option<Heartbeat>,
}

struct Heartbeat {
    what: String,
    total: Option<u64>,
    done: AtomicU64,
    started: Instant,
    last: Mutex<Instant>,
    every: Duration,
}

impl Progress {
    /// Progress counting to `total` items (a count without a bar when `total` is
    /// unknown).
    pub fn new(total: Option<u64>, what: &str) -> Self {
        if !std::io::stderr().is_terminal() {
            let secs = std::env::var("TRIGRASP_HEARTBEAT_SECS")
                .ok()
                .and_then(|s| s.parse::<u64>().ok())
                .unwrap_or(HEARTBEAT_SECS);
            let now = Instant::now();
            return Self {
                bar: ProgressBar::hidden(),
                heartbeat: Some(Heartbeat {
                    what: what.to_string(),
                    total,
                    done: AtomicU64::new(0),
                    started: now,
                    last: Mutex::new(now),
                    every: Duration::from_secs(secs),
                }),
            };
        }
        let rate = |s: &ProgressState, w: &mut dyn std::fmt::Write| {
            let _ = write!(w, "{}/s", rate_text(s.per_sec()));
        };
        let bar = match total {
            Some(n) => ProgressBar::new(n).with_style(
                ProgressStyle::with_template(
                    "{msg:>10} [{bar:40}] {human_pos}/{human_len} ({rate}, eta {eta})",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .with_key("rate", rate)
                .progress_chars("=> "),
            ),
            None => ProgressBar::new_spinner().with_style(
                ProgressStyle::with_template("{msg:>10} {spinner} {human_pos} rows ({rate})")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner())
                    .with_key("rate", rate),
            ),
        };
        bar.set_message(what.to_string());
        Self {
            bar,
            heartbeat: None,
        }
    }

    /// Progress that says nothing.
    pub fn hidden() -> Self {
        Self {
            bar: ProgressBar::hidden(),
            heartbeat: None,
        }
    }

    /// Advances by `n`.
    pub fn inc(&self, n: u64) {
        self.bar.inc(n);
        if let Some(h) = &self.heartbeat {
            let done = h.done.fetch_add(n, Ordering::Relaxed) + n;
            let now = Instant::now();
            let Ok(mut last) = h.last.lock() else {
                return;
            };
            if now.duration_since(*last) >= h.every && h.total != Some(done) {
                *last = now;
                eprintln!("{}", h.line(done, now));
            }
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Heartbeat {
    fn line(&self, done: u64, now: Instant) -> String {
        let secs = now.duration_since(self.started).as_secs_f64();
        let rate = if secs > 0.0 { done as f64 / secs } else { 0.0 };
        match self.total {
            Some(total) => {
                let eta = if rate > 0.0 {
                    format!("{} s", rate_text(total.saturating_sub(done) as f64 / rate))
                } else {
                    "unknown".into()
                };
                format!(
                    "{}: {done}/{total} ({}%), {} /s, eta {eta}",
                    self.what,
                    rate_text(100.0 * done as f64 / total.max(1) as f64),
                    rate_text(rate)
                )
            }
            None => format!("{}: {done}, {} /s", self.what, rate_text(rate)),
        }
    }
}

/// A rate with 3 significant digits (`24105.33` as `24100`, `3.14159` as `3.14`).
fn rate_text(x: f64) -> String {
    if !(x.is_finite() && x > 0.0) {
        return "0".into();
    }
    let digits = 3 - 1 - x.log10().floor() as i32;
    let scale = 10f64.powi(digits);
    crate::output::short((x * scale).round() / scale)
}
