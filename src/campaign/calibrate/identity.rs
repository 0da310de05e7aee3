//! What makes two `calibrate` runs the same run, for `--resume`.

use super::{CalibrateConfig, BISECTION_STEPS, CAP_FACTOR, START_FACTOR};
use crate::campaign::validate::DEFAULT_SLIDE;
use crate::output::journal::{fnv1a64, RunIdentity};

/// The identity of a `calibrate` run: the scenario file's bytes (as a hash), the grasps,
/// directions, seed and physics, and the search's constants (start, cap, steps) and the
/// capacity range's slide. `--json` and the thread count change nothing written and are
/// not part of it.
///
/// ```
/// let c = trigrasp::campaign::calibrate::CalibrateConfig { grasps: 8, directions: 2, seed: 1, sim: Default::default() };
/// let a = trigrasp::campaign::calibrate::calibrate_identity(b"name = 'x'", &c);
/// let b = trigrasp::campaign::calibrate::calibrate_identity(b"name = 'x'", &trigrasp::campaign::calibrate::CalibrateConfig { directions: 3, ..c.clone() });
/// assert_ne!(a, b);
/// assert_eq!(a.command, "calibrate");
/// ```
pub fn calibrate_identity(scenario_source: &[u8], config: &CalibrateConfig) -> RunIdentity {
    let params = serde_json::json!({
        "scenario_fnv1a64": format!("{:016x}", fnv1a64(scenario_source)),
        "grasps": config.grasps,
        "directions": config.directions,
        "seed": config.seed,
        "simulation": serde_json::to_value(&config.sim).unwrap_or_default(),
        "bisection": { "start": START_FACTOR, "cap": CAP_FACTOR, "steps": BISECTION_STEPS },
        "slide": DEFAULT_SLIDE,
    });
    RunIdentity::new("calibrate", params)
}
