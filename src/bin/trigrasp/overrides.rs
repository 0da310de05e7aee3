//! The scenario as a command reads it, and the flags that override it: friction,
//! load ratio, grasp and wrench counts, with the notes and warnings they call for.

use trigrasp::{input::Scenario, Error, Setting};
use trigrasp_core::Friction;

use crate::args::FrictionArgs;

/// Loads a scenario, warning when its `[friction] half_angle_deg` is below 1° (see
/// [`warn_small_half_angle`]).
pub(crate) fn load_scenario(path: &std::path::Path) -> Result<(Scenario, String), Error> {
    let source = trigrasp::output::io::read_bounded(path, trigrasp::input::MAX_SCENARIO_BYTES)?;
    let sc = Scenario::parse(&source, &path.display().to_string())?;
    let given = source
        .parse::<toml::Table>()
        .ok()
        .and_then(|t| t.get("friction")?.get("half_angle_deg")?.as_float());
    if let Some(d) = given {
        warn_small_half_angle(&format!("{}: [friction] half_angle_deg", path.display()), d);
    }
    Ok((sc, source))
}

/// The `--half-angle` or `--mu` override, validated, or `default` (the scenario's or the
/// row's friction). A half-angle below 1° is accepted with a warning: it looks like a
/// friction coefficient given as degrees.
pub(crate) fn friction_or(args: FrictionArgs, default: Friction) -> Result<Friction, Error> {
    let usage = |setting: Setting, e: trigrasp_core::FrictionError| Error::Usage {
        setting,
        problem: e.to_string(),
    };
    match (args.half_angle, args.mu) {
        (Some(d), _) => {
            let f = Friction::from_half_angle_deg(d).map_err(|e| usage(Setting::HalfAngle, e))?;
            warn_small_half_angle("--half-angle", d);
            Ok(f)
        }
        (None, Some(mu)) => Friction::from_mu(mu).map_err(|e| usage(Setting::Mu, e)),
        (None, None) => Ok(default),
    }
}

/// The half-angle below which a value given in degrees looks like a friction coefficient.
pub(crate) const SMALL_HALF_ANGLE_DEG: f64 = 1.0;

/// Warns on standard error when a half-angle given in degrees (`what`) is below
/// [`SMALL_HALF_ANGLE_DEG`]: `0.5` is more likely mu = 0.5 (26.6°) than half a degree.
pub(crate) fn warn_small_half_angle(what: &str, degrees: f64) {
    if degrees > 0.0 && degrees < SMALL_HALF_ANGLE_DEG {
        eprintln!(
            "warning: {what} {degrees} is a half-angle in degrees, below 1°; if it is a \
             friction coefficient, give mu = {degrees} (a half-angle of {}°) instead",
            trigrasp::output::short(degrees.atan().to_degrees())
        );
    }
}

/// The scenario's physics with the `--load-ratio` override, validated.
pub(crate) fn sim_config(
    sc: &Scenario,
    load_ratio: Option<f64>,
) -> Result<trigrasp::sim::SimConfig, Error> {
    let mut sim = sc.simulation.clone();
    if let Some(r) = load_ratio {
        sim.load_ratio = r;
        sim.validate().map_err(|e| Error::Usage {
            setting: Setting::LoadRatio,
            problem: e.problem,
        })?;
    }
    Ok(sim)
}

/// `--wrenches`, 1 to 65536 (0 would simulate no trial at all).
pub(crate) fn checked_wrenches(wrenches: usize) -> Result<usize, Error> {
    if wrenches == 0 || wrenches > 1 << 16 {
        return Err(Error::Usage {
            setting: Setting::Wrenches,
            problem: format!("must be in 1..=65536, got {wrenches}"),
        });
    }
    Ok(wrenches)
}

/// `--grasps` (or the scenario's `[sampling] grasps`), at least 1: a run of no grasps
/// has no fraction to report and would pass any gate.
pub(crate) fn checked_grasps(grasps: u64) -> Result<u64, Error> {
    if grasps == 0 {
        return Err(Error::Usage {
            setting: Setting::Grasps,
            problem: "must be at least 1".into(),
        });
    }
    Ok(grasps)
}

/// Explains on standard error what `--grasps N` means beside a scenario's explicit
/// `[[grasps]]` (the README's "The CLI" section states the rule): `validate` and `sweep
/// --explicit` run the first `N` of them (all of them when `N` is larger), `sample` and
/// `sweep` draw `N` random grasps and leave them out. Silent without `--grasps`, without
/// explicit grasps, and when the explicit grasps are asked for exactly as many as there
/// are.
pub(crate) fn note_grasps_beside_explicit(command: &str, grasps: Option<u64>, sc: &Scenario) {
    let (Some(n), m) = (grasps, sc.grasps.len() as u64) else {
        return;
    };
    if m == 0 {
        return;
    }
    let takes_explicit = matches!(command, "validate" | "sweep --explicit");
    match command {
        _ if takes_explicit && n < m => eprintln!(
            "note: --grasps {n}: {command} runs the first {n} of the scenario's {m} explicit [[grasps]]"
        ),
        _ if takes_explicit && n > m => eprintln!(
            "note: --grasps {n}: the scenario has {m} explicit [[grasps]]; {command} runs those {m} \
             (--grasps draws random grasps only for a scenario without [[grasps]])"
        ),
        _ if takes_explicit => {}
        _ => eprintln!(
            "note: --grasps {n}: {command} draws {n} random grasps; the scenario's {m} explicit \
             [[grasps]] are not among them (check and validate take them)"
        ),
    }
}

/// How many explicit grasps `sweep --explicit` runs: `--grasps N` (at least 1), at most
/// the scenario's explicit grasps, all of them by default; a usage error naming
/// `--explicit` when the scenario has none.
pub(crate) fn explicit_count(sc: &Scenario, grasps: Option<u64>) -> Result<u64, Error> {
    let m = sc.grasps.len() as u64;
    if m == 0 {
        return Err(Error::Usage {
            setting: Setting::Explicit,
            problem: "the scenario has no [[grasps]] to sweep".into(),
        });
    }
    note_grasps_beside_explicit("sweep --explicit", grasps, sc);
    Ok(checked_grasps(grasps.unwrap_or(m))?.min(m))
}
