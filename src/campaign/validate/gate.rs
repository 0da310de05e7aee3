//! `validate`'s reading of the scenario's `[expect]` table.

use super::report::ValidateSummary;
use crate::campaign::{GateCheck, GateReport};

/// Checks the summary against the validate keys of `[expect]`
/// (`max_disagreement_rate`, `max_wrench_disagreement_rate`,
/// `max_capacity_disagreement_rate`); `None` when none is set.
pub fn check_validate_expect(
    expect: &crate::input::Expect,
    s: &ValidateSummary,
) -> Option<GateReport> {
    let mut checks = Vec::new();
    for (key, bound, value) in [
        (
            "max_disagreement_rate",
            expect.max_disagreement_rate,
            s.disagreement_rate,
        ),
        (
            "max_wrench_disagreement_rate",
            expect.max_wrench_disagreement_rate,
            s.wrench_disagreement_rate,
        ),
        (
            "max_capacity_disagreement_rate",
            expect.max_capacity_disagreement_rate,
            s.methods.capacity.disagreement_rate,
        ),
    ] {
        if let Some(max) = bound {
            checks.push(GateCheck {
                key: key.into(),
                bound: format!("<= {max}"),
                value,
                passed: value <= max,
            });
        }
    }
    if checks.is_empty() {
        return None;
    }
    Some(GateReport {
        passed: checks.iter().all(|c| c.passed),
        checks,
    })
}
