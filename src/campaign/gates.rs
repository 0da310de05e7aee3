//! The `[expect]` gate of a scenario, as every campaign reports it: one check per bound
//! (`sample`'s keys are read by `campaign::sample::check_expect`, validate's by
//! `campaign::validate::check_validate_expect`).

use serde::Serialize;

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
