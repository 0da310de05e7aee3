//! The `[expect]` gate of a scenario: one check per bound, and `sample`'s reading of the
//! table (validate's keys are checked by `campaign::validate::check_validate_expect`).

use serde::Serialize;

use crate::campaign::sample::SampleSummary;
use crate::input::Expect;

/// One `[expect]` bound and whether it held.
#[derive(Clone, Debug, Serialize)]
pub struct GateCheck {
    /// The key.
    pub key: String,
    /// The bound, as written.
    pub bound: String,
    /// The measured value.
    pub value: f64,
    /// Whether the bound held.
    pub passed: bool,
}

/// The result of a scenario's `[expect]` table.
#[derive(Clone, Debug, Serialize)]
pub struct GateReport {
    /// Whether every check passed.
    pub passed: bool,
    /// The checks.
    pub checks: Vec<GateCheck>,
}

impl GateReport {
    /// One line per check.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        for c in &self.checks {
            s += &format!(
                "  expect {} {}: {} ({})\n",
                c.key,
                c.bound,
                crate::output::short(c.value),
                if c.passed { "ok" } else { "FAILED" }
            );
        }
        s
    }
}

/// Checks the summary against `[expect]`; `None` when the table sets nothing.
pub fn check_expect(expect: &Expect, s: &SampleSummary) -> Option<GateReport> {
    let mut checks = Vec::new();
    let mut interval = |key: &str, b: Option<[f64; 2]>, v: f64| {
        if let Some([lo, hi]) = b {
            checks.push(GateCheck {
                key: key.into(),
                bound: format!("in [{lo}, {hi}]"),
                value: v,
                passed: v >= lo && v <= hi,
            });
        }
    };
    interval("fc_fraction", expect.fc_fraction, s.fc_fraction);
    interval(
        "wrench_fc_fraction",
        expect.wrench_fc_fraction,
        s.wrench_fc_fraction,
    );
    if let Some(max) = expect.max_disagreements {
        checks.push(GateCheck {
            key: "max_disagreements".into(),
            bound: format!("<= {max}"),
            value: s.disagreements as f64,
            passed: s.disagreements <= max,
        });
    }
    if checks.is_empty() {
        return None;
    }
    Some(GateReport {
        passed: checks.iter().all(|c| c.passed),
        checks,
    })
}
