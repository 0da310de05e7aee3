//! What makes two `sweep` runs the same run, for `--resume` and `merge`.

use super::SweepConfig;
use crate::output::journal::{fnv1a64, RunIdentity};

/// The identity of a `sweep` run: the scenario file's bytes (as a hash), the
/// half-angles (as text, so they compare exactly), the counts, the seed, the `--sim`
/// settings (`simulation`, the name the scenario file and the other commands' identities
/// give the physics; `null` without `--sim`), `explicit` (absent for random grasps), the
/// `--regions` settings (`regions`, absent without the flag, so that older runs resume), and
/// the shard (absent for the whole run). `--json` and the thread count change nothing
/// written and are not part of it.
///
/// ```
/// let c = trigrasp::campaign::sweep::SweepConfig::default();
/// let a = trigrasp::campaign::sweep::sweep_identity(b"name = 'x'", &c);
/// let b = trigrasp::campaign::sweep::sweep_identity(b"name = 'x'", &trigrasp::campaign::sweep::SweepConfig { seed: 2, ..c.clone() });
/// assert_ne!(a, b);
/// assert!(a.params.get("shard").is_none());
/// assert_eq!(a.params["simulation"], serde_json::Value::Null); // no --sim
/// assert!(a.params.get("regions").is_none()); // no --regions
/// let r = trigrasp::campaign::sweep::SweepConfig { regions: Some(Default::default()), ..c.clone() };
/// assert_eq!(trigrasp::campaign::sweep::sweep_identity(b"name = 'x'", &r).params["regions"]["grasps"], 1000);
/// ```
pub fn sweep_identity(scenario_source: &[u8], config: &SweepConfig) -> RunIdentity {
    let mut params = serde_json::json!({
        "scenario_fnv1a64": format!("{:016x}", fnv1a64(scenario_source)),
        "half_angles": config.half_angles.iter().map(f64::to_string).collect::<Vec<_>>(),
        "grasps": config.grasps,
        "seed": config.seed,
        "simulation": serde_json::to_value(&config.sim).unwrap_or_default(),
    });
    if config.explicit {
        params["explicit"] = serde_json::Value::Bool(true);
    }
    if let Some(r) = &config.regions {
        params["regions"] = serde_json::to_value(r).unwrap_or_default();
    }
    crate::output::shard::add_to_params(&mut params, config.shard);
    RunIdentity::new("sweep", params)
}
