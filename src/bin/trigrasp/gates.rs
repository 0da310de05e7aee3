//! The `[expect]` gate as the binary words it: the keys each command checks, the note
//! on those it does not, and the exit code of a failed gate.

use crate::Outcome;

/// The `[expect]` keys `sample` (and a merged sample) checks.
pub(crate) const SAMPLE_GATE_KEYS: [&str; 3] =
    ["fc_fraction", "wrench_fc_fraction", "max_disagreements"];

/// The `[expect]` keys `validate` (and a merged validate run) checks.
pub(crate) const VALIDATE_GATE_KEYS: [&str; 3] = [
    "max_disagreement_rate",
    "max_wrench_disagreement_rate",
    "max_capacity_disagreement_rate",
];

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

/// How a run with an optional `[expect]` gate ends: a failed gate is said on standard
/// error, naming `what` was gated, and exits 1.
pub(crate) fn gate_outcome(gate: Option<&trigrasp::campaign::GateReport>, what: &str) -> Outcome {
    match gate {
        Some(g) if !g.passed => {
            eprintln!("error: the [expect] gate of {what} failed (--no-expect turns it off)");
            Outcome::GateFailed
        }
        _ => Outcome::Ok,
    }
}
