//! `sample`'s reading of the scenario's `[expect]` table.

use super::SampleSummary;
use crate::campaign::{GateCheck, GateReport};
use crate::input::Expect;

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
