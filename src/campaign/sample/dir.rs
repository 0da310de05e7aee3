//! The directory form of `sample`'s output (`--shard … --output DIR`): `grasps.csv`,
//! `summary.json` and the run's journal manifest, for `merge`.

use std::path::Path;

use crate::output::journal::{fnv1a64, Journal, Mode, RunIdentity};
use crate::{campaign::sample::SampleSummary, output::Shard, Error};

/// The CSV of a sample directory.
pub const SAMPLE_CSV: &str = "grasps.csv";

/// The summary of a sample directory (`sample --json`'s object).
pub const SAMPLE_SUMMARY: &str = "summary.json";

/// The identity of a `sample` run: the scenario's bytes (as a hash), the count, the seed,
/// the half-angle (as text), `--verdicts-only`, and the shard (absent for the whole run).
///
/// ```
/// let s = trigrasp::output::Shard::WHOLE;
/// let a = trigrasp::campaign::sample::sample_identity(b"x", 10, 1, 10.0, false, s);
/// assert_ne!(a, trigrasp::campaign::sample::sample_identity(b"x", 10, 2, 10.0, false, s));
/// ```
pub fn sample_identity(
    source: &[u8],
    grasps: u64,
    seed: u64,
    half_angle_deg: f64,
    verdicts_only: bool,
    shard: Shard,
) -> RunIdentity {
    let mut params = serde_json::json!({
        "scenario_fnv1a64": format!("{:016x}", fnv1a64(source)),
        "grasps": grasps,
        "seed": seed,
        "half_angle_deg": half_angle_deg.to_string(),
        "verdicts_only": verdicts_only,
    });
    crate::output::shard::add_to_params(&mut params, shard);
    RunIdentity::new("sample", params)
}

/// The identity key of `p_fc`'s noise in a sample run (absent without it, so that runs
/// without `p_fc` keep their identities).
pub const ROBUSTNESS_KEY: &str = "robustness";

/// Records `p_fc`'s noise (`--placement-sigma`, `--friction-sigma`, `--robust-samples`) in
/// a sample run's identity, under [`ROBUSTNESS_KEY`]; nothing when `None`.
///
/// ```
/// use trigrasp::campaign::sample::{add_robustness, sample_identity};
/// let s = trigrasp::output::Shard::WHOLE;
/// let plain = sample_identity(b"x", 10, 1, 10.0, false, s);
/// let mut id = plain.clone();
/// add_robustness(&mut id, None);
/// assert_eq!(id, plain);
/// add_robustness(&mut id, Some(&trigrasp::evaluate::RobustnessConfig { placement_sigma: 0.01, ..Default::default() }));
/// assert_ne!(id, plain);
/// ```
pub fn add_robustness(
    identity: &mut RunIdentity,
    robustness: Option<&crate::evaluate::RobustnessConfig>,
) {
    if let (Some(r), Some(params)) = (robustness, identity.params.as_object_mut()) {
        params.insert(ROBUSTNESS_KEY.into(), r.identity());
    }
}

/// Completes a sample directory being written in `dir` (its `grasps.csv` already
/// there): writes `summary.json` and the journal (manifest, scenario copy) marking the
/// run complete with `units` grasps, the length and checksum of `grasps.csv` and
/// `summary.json` recorded in the manifest.
///
/// Edge cases: a missing `grasps.csv` is an [`Error::Io`].
///
/// ```
/// let d = tempfile::tempdir()?;
/// let sc = trigrasp::input::Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml"))?;
/// let mut csv = Vec::new();
/// let out = Some(&mut csv as &mut dyn std::io::Write);
/// let s = trigrasp::campaign::sample::sample(&sc, sc.friction, 4, 1, true, out, &trigrasp::output::Progress::hidden())?;
/// std::fs::write(d.path().join("grasps.csv"), &csv)?;
/// let id = trigrasp::campaign::sample::sample_identity(b"x", 4, 1, 10.0, true, trigrasp::output::Shard::WHOLE);
/// trigrasp::campaign::sample::finish_sample_dir(d.path(), &id, b"x", &s, 4)?;
/// assert!(d.path().join("summary.json").is_file());
/// let m = trigrasp::output::journal::Manifest::read(d.path())?.unwrap();
/// assert_eq!(m.files["grasps.csv"].len, csv.len() as u64);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn finish_sample_dir(
    dir: &Path,
    identity: &RunIdentity,
    source: &[u8],
    summary: &SampleSummary,
    units: u64,
) -> Result<(), Error> {
    let path = dir.join(SAMPLE_SUMMARY);
    let text = serde_json::to_string_pretty(summary)
        .map_err(|e| Error::io(&path, std::io::Error::other(e)))?
        + "\n";
    let mut journal = Journal::open(dir, identity, &[], Mode::Fresh)?;
    journal.seal(SAMPLE_CSV)?;
    journal.write_side(SAMPLE_SUMMARY, text.as_bytes())?;
    journal.save_scenario(source)?;
    journal.finish(units, serde_json::Value::Null)
}
