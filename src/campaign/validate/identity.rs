//! What makes two `validate` runs the same run, for `--resume`.

use crate::campaign::validate::ValidateConfig;
use crate::output::journal::{fnv1a64, RunIdentity};

/// The identity of a `validate` run: the scenario file's bytes (as a hash), and every
/// setting that changes what is written (grasps, wrenches, seed, the physics, the
/// capacity's band; `"regions": true` with `--regions`, absent without it).
/// `--json` and the thread count change nothing written and are not part of it. A
/// shard of several adds `"shard": {"index": K, "count": N}`.
///
/// ```
/// let c = trigrasp::campaign::validate::ValidateConfig { grasps: 8, wrenches: 2, seed: 1, sim: Default::default(), band: 0.1, slide: 0.003, shard: Default::default(), regions: false };
/// let a = trigrasp::campaign::validate::validate_identity(b"name = 'x'", &c);
/// let b = trigrasp::campaign::validate::validate_identity(b"name = 'x'", &trigrasp::campaign::validate::ValidateConfig { seed: 2, ..c.clone() });
/// assert_ne!(a, b);
/// ```
pub fn validate_identity(scenario_source: &[u8], config: &ValidateConfig) -> RunIdentity {
    let mut params = serde_json::json!({
        "scenario_fnv1a64": format!("{:016x}", fnv1a64(scenario_source)),
        "grasps": config.grasps,
        "wrenches": config.wrenches,
        "seed": config.seed,
        "simulation": serde_json::to_value(&config.sim).unwrap_or_default(),
        "band": config.band,
        "slide": config.slide,
    });
    if config.regions {
        params["regions"] = serde_json::Value::Bool(true);
    }
    crate::output::shard::add_to_params(&mut params, config.shard);
    RunIdentity::new("validate", params)
}
