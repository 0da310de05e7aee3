//! Settling a grasp under its preload, then hold trials: one external wrench each.

use nalgebra::{Vector2, Vector3};
use rapier2d_f64::prelude::PhysicsPipeline;
use serde::Serialize;

use super::{FingerForce, GraspWorld, SimConfig};

/// Relative slack of the friction-cone check on read-back forces: a force is in its cone
/// when `|t| ≤ mu·n·(1 + CONE_SLACK)`, to absorb the solver's rounding.
pub const CONE_SLACK: f64 = 1e-6;

/// A finger whose settled normal force is below this fraction of the mean settled normal
/// force has lost contact: the grasp did not settle (the squeeze pushed the object off).
pub const MIN_SETTLED_FORCE_FRACTION: f64 = 0.01;

/// How a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrialOutcome {
    /// The object stayed within the hold tolerance for the whole hold time.
    Held,
    /// It moved beyond the hold tolerance under the load.
    Slipped,
    /// It moved beyond the settle tolerance under the preload alone, before any load: the
    /// trial was never run.
    SlippedSettling,
    /// The simulation failed: its state became non-finite, it exceeded
    /// [`SimConfig::step_budget`], or it panicked. Neither held nor slipped; the reason
    /// is in [`super::GraspSimulation::errors`].
    SimError,
}

impl TrialOutcome {
    /// The word used in CSV: `held`, `slipped` or `slipped_settling`.
    pub fn as_str(self) -> &'static str {
        match self {
            TrialOutcome::Held => "held",
            TrialOutcome::Slipped => "slipped",
            TrialOutcome::SlippedSettling => "slipped_settling",
            TrialOutcome::SimError => "sim_error",
        }
    }

    /// Whether the object held.
    pub fn held(self) -> bool {
        self == TrialOutcome::Held
    }
}

/// The largest motion seen in a phase, and the forces at its last step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Largest translation of the centroid, in scene length units.
    pub displacement: f64,
    /// Largest rotation, radians (absolute).
    pub rotation: f64,
    /// Steps simulated.
    pub steps: u64,
    /// Finger forces at the last step.
    pub forces: [FingerForce; 3],
}

impl Motion {
    /// The largest `|t| / (mu·n)` over the fingers at the last step (≤ 1 inside the
    /// cones).
    pub fn cone_ratio(&self, mu: f64) -> f64 {
        self.forces
            .iter()
            .map(|f| f.cone_ratio(mu))
            .fold(0.0, f64::max)
    }

    /// Whether every finger force lies in its friction cone (with [`CONE_SLACK`]).
    pub fn in_cones(&self, mu: f64) -> bool {
        self.cone_ratio(mu) <= 1.0 + CONE_SLACK
    }

    /// Extra contacts at the last step, over the three fingers.
    pub fn extra_contacts(&self) -> u32 {
        self.forces.iter().map(|f| f.extra_contacts).sum()
    }
}

/// A grasp after its settle phase.
#[derive(Clone)]
pub struct Settled {
    /// The world in its settled state (cloned for each hold trial).
    pub world: GraspWorld,
    /// Whether it settled (stayed within the settle tolerance).
    pub ok: bool,
    /// Motion during the settle phase.
    pub motion: Motion,
    /// The mean normal force of the three fingers at the end of settling: the preload.
    pub mean_normal: f64,
    /// The object's characteristic length `ρ`.
    pub rho: f64,
    /// Why the settle phase failed (non-finite state, step budget), if it did.
    pub error: Option<String>,
}

/// Runs the settle phase: the fingers squeeze for [`SimConfig::settle_time`]; stops early
/// once the object has moved beyond [`SimConfig::settle_tolerance`]·ρ (translation, or
/// rotation times ρ) from its initial pose. The grasp has settled when it stayed within
/// that tolerance and every finger still presses with at least
/// [`MIN_SETTLED_FORCE_FRACTION`] of the mean normal force.
pub fn settle(
    mut world: GraspWorld,
    rho: f64,
    config: &SimConfig,
    pipeline: &mut PhysicsPipeline,
) -> Settled {
    let limit = config.settle_tolerance * rho;
    let (mut m, error) = run(
        &mut world,
        config.settle_steps(),
        limit,
        rho,
        pipeline,
        None,
        config.step_budget,
    );
    m.forces = world.finger_forces();
    let mean_normal = m.forces.iter().map(|f| f.normal).sum::<f64>() / 3.0;
    let touching = mean_normal > 0.0
        && m.forces
            .iter()
            .all(|f| f.normal >= MIN_SETTLED_FORCE_FRACTION * mean_normal);
    let ok = error.is_none() && touching && m.displacement <= limit && m.rotation * rho <= limit;
    Settled {
        world,
        ok,
        motion: m,
        mean_normal,
        rho,
        error,
    }
}

/// One hold trial: the external wrench along the unit direction `dir = (f_x, f_y, τ/ρ)`,
/// scaled to `load_ratio × mean_normal`, applied through the centroid for
/// [`SimConfig::hold_time`]; the verdict is [`TrialOutcome::Slipped`] as soon as the
/// object moves beyond [`SimConfig::hold_tolerance`]·ρ from its settled pose, else
/// [`TrialOutcome::Held`].
///
/// ```text
/// force = load_ratio · N̄ · (dir.x, dir.y),    torque = load_ratio · N̄ · ρ · dir.z
/// ```
///
/// Edge cases: a grasp that did not settle gives [`TrialOutcome::SlippedSettling`]
/// without simulating (or [`TrialOutcome::SimError`] when the settle phase failed); a
/// non-finite state or more than [`SimConfig::step_budget`] steps gives
/// [`TrialOutcome::SimError`] with the reason.
pub fn hold(
    settled: &Settled,
    dir: Vector3<f64>,
    config: &SimConfig,
    pipeline: &mut PhysicsPipeline,
) -> (TrialOutcome, Motion, Option<String>) {
    if let Some(e) = &settled.error {
        return (TrialOutcome::SimError, settled.motion, Some(e.clone()));
    }
    if !settled.ok {
        return (TrialOutcome::SlippedSettling, settled.motion, None);
    }
    let scale = config.load_ratio * settled.mean_normal;
    let load = [dir.x * scale, dir.y * scale, dir.z * scale * settled.rho];
    if !load.iter().all(|x| x.is_finite()) {
        // rapier does not propagate a NaN force into the pose: the trial would "hold"
        // with zero contact forces. A non-finite load is never simulated.
        let e = format!(
            "the load ({}, {}, {}) is not finite",
            load[0], load[1], load[2]
        );
        return (TrialOutcome::SimError, settled.motion, Some(e));
    }
    let mut world = settled.world.clone();
    world.set_load(
        Vector2::new(dir.x, dir.y) * scale,
        dir.z * scale * settled.rho,
    );
    let limit = config.hold_tolerance * settled.rho;
    let start = world.displacement();
    let (mut m, error) = run(
        &mut world,
        config.hold_steps(),
        limit,
        settled.rho,
        pipeline,
        Some(start),
        config.step_budget,
    );
    m.forces = world.finger_forces();
    let error = error.or_else(|| {
        let finite = m
            .forces
            .iter()
            .all(|f| f.normal.is_finite() && f.tangent.is_finite());
        (!finite).then(|| "the contact forces read back are not finite".to_string())
    });
    let held = m.displacement <= limit && m.rotation * settled.rho <= limit;
    let outcome = if error.is_some() {
        TrialOutcome::SimError
    } else if held {
        TrialOutcome::Held
    } else {
        TrialOutcome::Slipped
    };
    (outcome, m, error)
}

/// Steps up to `steps` times, tracking the largest motion from `from` (the initial pose
/// when `None`); stops right after the step that exceeds `limit`.
///
/// Edge cases: stops with a reason when the pose becomes non-finite, or before a step
/// beyond `budget`.
fn run(
    world: &mut GraspWorld,
    steps: u64,
    limit: f64,
    rho: f64,
    pipeline: &mut PhysicsPipeline,
    from: Option<(Vector2<f64>, f64)>,
    budget: u64,
) -> (Motion, Option<String>) {
    let (t0, r0) = from.unwrap_or((Vector2::zeros(), 0.0));
    let mut m = Motion {
        displacement: 0.0,
        rotation: 0.0,
        steps: 0,
        forces: [FingerForce::default(); 3],
    };
    for _ in 0..steps {
        if m.steps >= budget {
            let e = format!("exceeded the step budget of {budget} steps ({steps} planned)");
            return (m, Some(e));
        }
        world.step(pipeline);
        m.steps += 1;
        let (t, r) = world.displacement();
        if !world.state_is_finite() {
            let e = format!("the object's state became non-finite at step {}", m.steps);
            return (m, Some(e));
        }
        m.displacement = m.displacement.max((t - t0).norm());
        m.rotation = m.rotation.max((r - r0).abs());
        if m.displacement > limit || m.rotation * rho > limit {
            break;
        }
    }
    (m, None)
}
