//! Settling a grasp under its squeeze, then hold trials: one external wrench each.

use nalgebra::{Vector2, Vector3};
use rapier2d_f64::prelude::PhysicsPipeline;

use trigrasp_core::Grasp;

use super::{FingerForce, ForceDistribution, GraspWorld, Motion, SimConfig, TrialOutcome};

/// Relative slack of the friction-cone check on read-back forces: a force is in its cone
/// when `|t| ≤ mu·n·(1 + CONE_SLACK)`, to absorb the solver's rounding.
pub const CONE_SLACK: f64 = 1e-6;

/// Decides when the object is at rest: its speeds below [`SimConfig::rest_speed`]·ρ
/// (linear, and angular times ρ) for [`SimConfig::dwell_time`], and their change over
/// that time at most [`SimConfig::rest_acceleration`]·ρ·dwell (an object sliding under a
/// small unbalanced force is slow at first, but speeds up).
struct RestDetector {
    rest: f64,
    accel: f64,
    dwell: u64,
    rho: f64,
    still: u64,
    window: (Vector2<f64>, f64),
}

impl RestDetector {
    fn new(config: &SimConfig, rho: f64) -> Self {
        Self {
            rest: config.rest_speed * rho,
            accel: config.rest_acceleration * rho * config.dwell_time,
            dwell: config.dwell_steps(),
            rho,
            still: 0,
            window: (Vector2::zeros(), 0.0),
        }
    }

    /// Counts one step with the object's velocities; true once it is at rest.
    fn at_rest(&mut self, (v, w): (Vector2<f64>, f64)) -> bool {
        if v.norm() > self.rest || w.abs() * self.rho > self.rest {
            self.still = 0;
            return false;
        }
        if self.still == 0 {
            self.window = (v, w);
        }
        self.still += 1;
        if self.still < self.dwell {
            return false;
        }
        let dv = (v - self.window.0)
            .norm()
            .max((w - self.window.1).abs() * self.rho);
        if dv <= self.accel {
            return true;
        }
        self.still = 0;
        false
    }
}

/// A grasp after its settle phase.
#[derive(Clone)]
pub struct Settled {
    /// The world in its settled state (cloned for each hold trial).
    pub world: GraspWorld,
    /// The grasp.
    pub grasp: Grasp,
    /// Whether it settled: within the settle tolerance, every finger pressing with at
    /// least [`SimConfig::min_finger_force_fraction`] of its own commanded force.
    pub ok: bool,
    /// Motion during the settle phase.
    pub motion: Motion,
    /// The commanded squeeze force of each finger.
    pub commanded: [f64; 3],
    /// The fingers' force limit `F`: the load's unit.
    pub force_limit: f64,
    /// The mean normal force of the three fingers at the end of settling.
    pub mean_normal: f64,
    /// The object's characteristic length `ρ`.
    pub rho: f64,
    /// Why the settle phase failed (non-finite state, step budget, collapsed preload),
    /// if it did: such a grasp is a `sim_error`, never held.
    pub error: Option<String>,
}

/// Runs the settle phase: the fingers press with exactly `commanded` (force mode) for
/// [`SimConfig::settle_time`], then (when `balanced`: the squeeze balances the object
/// strictly inside the cones) are held where they are pressing with the same forces,
/// until the object is at rest (speeds below [`SimConfig::rest_speed`] for
/// [`SimConfig::dwell_time`]; at most [`SimConfig::hold_time`] more); it stops early once
/// the object has moved beyond [`SimConfig::settle_tolerance`]·ρ (translation, or rotation
/// times ρ) from its initial pose, and has not settled unless it came to rest.
///
/// The grasp has settled when its squeeze is balanced, it stayed within the tolerance and
/// came to rest, and every finger presses with at least
/// [`SimConfig::min_finger_force_fraction`] of its own commanded force. A grasp whose
/// squeeze is not balanced (it is not force closure) is simulated while settling but
/// never settles: the commanded forces have no equilibrium, so coming to rest would mean
/// sliding into another grasp.
/// When it stayed within the tolerance but a finger's force collapsed below that, the
/// settle phase is an error (`sim_error`, with the finger and its force): a collapsed
/// preload is never counted as held, and never scales a load.
pub fn settle(
    mut world: GraspWorld,
    grasp: &Grasp,
    rho: f64,
    commanded: [f64; 3],
    balanced: bool,
    config: &SimConfig,
    pipeline: &mut PhysicsPipeline,
) -> Settled {
    let limit = config.settle_tolerance * rho;
    let origin = (Vector2::zeros(), 0.0);
    let (mut m, mut error, mut within) = (no_motion(), None, true);
    world.press(commanded, rho);
    for _ in 0..config.settle_steps() {
        match advance(
            &mut world,
            pipeline,
            &mut m,
            origin,
            (limit, rho),
            config.step_budget,
        ) {
            Ok(true) => {}
            Ok(false) => {
                within = false;
                break;
            }
            Err(e) => {
                error = Some(e);
                break;
            }
        }
    }
    // Then, when the squeeze balances the object, held in position where they are,
    // pressing with the same forces: the object must come to rest (a force-controlled
    // finger would let it roll wherever two contacts share an edge line). An unbalanced
    // squeeze stays force-controlled: held in position, the fingers would wedge the
    // object into a passive rest with other forces than the commanded ones.
    let (k, c) = config.hold_spring(rho);
    if balanced {
        world.hold_fingers(commanded, k, c, config.force_limit(rho));
    }
    let mut at_rest = false;
    if error.is_none() && within {
        let rest = until_rest(
            &mut world,
            pipeline,
            &mut m,
            (origin, limit, rho),
            config,
            0,
            |_, _| {},
        );
        match rest {
            Ok(r) => at_rest = r,
            Err(e) => error = Some(e),
        }
    }
    m.forces = world.finger_forces();
    let mean_normal = m.forces.iter().map(|f| f.normal).sum::<f64>() / 3.0;
    let still = at_rest;
    if error.is_none() && still {
        let weak = (0..3).find(|&k| {
            let n = m.forces[k].normal;
            n.is_nan() || n < config.min_finger_force_fraction * commanded[k]
        });
        if let Some(k) = weak {
            error = Some(format!(
                "preload collapsed while settling: finger {} presses with {:.4e}, below {} of its commanded {:.4e}",
                k + 1,
                m.forces[k].normal,
                config.min_finger_force_fraction,
                commanded[k]
            ));
        }
    }
    // Without a balanced squeeze there is no equilibrium of the commanded forces: an
    // object that comes to rest anyway has slid into another grasp than the analysed one
    // (on the triangle, such grasps rested after turning by 0.01 rad, then slipped under
    // loads far below the capacity of the grasp they had been).
    let ok = error.is_none() && still && balanced;
    if !balanced {
        world.hold_fingers(commanded, k, c, config.force_limit(rho));
    }
    Settled {
        world,
        grasp: *grasp,
        ok,
        motion: m,
        commanded,
        force_limit: config.force_limit(rho),
        mean_normal,
        rho,
        error,
    }
}

/// One hold trial: the external wrench along the unit direction `dir = (f_x, f_y, τ/ρ)`,
/// of size `load_ratio × F`, applied through the centroid and ramped linearly from 0 over
/// [`SimConfig::ramp_time`], while the fingers' commanded normal forces go linearly from
/// the squeeze to [`ForceDistribution::balancing`] the full load within `F` (the grip of
/// the per-finger capacity: see [`SimConfig`]); then the trial runs until the object is at
/// rest (speeds below [`SimConfig::rest_speed`] for [`SimConfig::dwell_time`] after the
/// ramp, and their change over that time below [`SimConfig::rest_acceleration`] times
/// it), has
/// moved beyond [`SimConfig::slip_tolerance`]·ρ, or [`SimConfig::hold_time`] is over.
///
/// ```text
/// load(t) = λ(t) · load_ratio · F · (dir.x, dir.y, ρ·dir.z),   λ(t) = min(1, t / ramp_time)
/// N_i(t)  = (1 − λ(t)) · squeeze_i + λ(t) · balancing_i
/// held     at rest, max motion ≤ hold_tolerance·ρ
/// shifted  at rest, every finger in contact, hold_tolerance·ρ < max motion ≤ slip_tolerance·ρ
/// slipped  otherwise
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
    hold_load(
        settled,
        dir * config.load_ratio * settled.force_limit,
        config,
        pipeline,
    )
}

/// [`hold`] with the load given directly: `load = (f_x, f_y, τ/ρ)` in force units (its
/// size is not scaled; the torque applied is `ρ·load.z`).
pub fn hold_load(
    settled: &Settled,
    load: Vector3<f64>,
    config: &SimConfig,
    pipeline: &mut PhysicsPipeline,
) -> (TrialOutcome, Motion, Option<String>) {
    if let Some(e) = &settled.error {
        return (TrialOutcome::SimError, settled.motion, Some(e.clone()));
    }
    if !settled.ok {
        return (TrialOutcome::SlippedSettling, settled.motion, None);
    }
    if !load.iter().all(|x| x.is_finite()) {
        // rapier does not propagate a NaN force into the pose: the trial would "hold"
        // with zero contact forces. A non-finite load is never simulated.
        let e = format!(
            "the load ({}, {}, {}) is not finite",
            load.x, load.y, load.z
        );
        return (TrialOutcome::SimError, settled.motion, Some(e));
    }
    let rho = settled.rho;
    let centre = settled.world.origin();
    let plan = ForceDistribution::balancing(&settled.grasp, centre, rho, load, settled.force_limit);
    let mut world = settled.world.clone();
    let start = world.displacement();
    let fine = config.hold_tolerance * rho;
    let gross = config.slip_tolerance * rho;
    let ramp = config.ramp_steps();
    let mut m = no_motion();
    // Rest is counted only once the load is complete.
    let (at_rest, error) = match until_rest(
        &mut world,
        pipeline,
        &mut m,
        (start, gross, rho),
        config,
        ramp,
        |world, step| {
            let f = (step as f64 / ramp as f64).min(1.0);
            world.set_load(Vector2::new(load.x, load.y) * f, load.z * rho * f);
            let press =
                std::array::from_fn(|k| (1.0 - f) * settled.commanded[k] + f * plan.normal[k]);
            world.track_forces(press);
        },
    ) {
        Ok(r) => (r, None),
        Err(e) => (false, Some(e)),
    };
    m.forces = world.finger_forces();
    let error = error.or_else(|| {
        let finite = m
            .forces
            .iter()
            .all(|f| f.normal.is_finite() && f.tangent.is_finite());
        (!finite).then(|| "the contact forces read back are not finite".to_string())
    });
    let moved = m.displacement.max(m.rotation * rho);
    let touching = m.forces.iter().all(|f| f.normal > 0.0);
    let outcome = if error.is_some() {
        TrialOutcome::SimError
    } else if !at_rest {
        TrialOutcome::Slipped
    } else if moved <= fine {
        TrialOutcome::Held
    } else if touching {
        TrialOutcome::Shifted
    } else {
        TrialOutcome::Slipped
    };
    (outcome, m, error)
}

/// One step of a phase: the step budget, the step itself, the check that the state is
/// finite, and the largest motion from `from` (translation of the centroid; rotation).
/// `Ok(true)` while the motion stays within `limit` (translation, and rotation times
/// `rho`), `Ok(false)` right after the step that exceeds it, `Err` with the reason when the
/// budget is spent or the state became non-finite.
fn advance(
    world: &mut GraspWorld,
    pipeline: &mut PhysicsPipeline,
    m: &mut Motion,
    (t0, r0): (Vector2<f64>, f64),
    (limit, rho): (f64, f64),
    budget: u64,
) -> Result<bool, String> {
    if m.steps >= budget {
        return Err(format!("exceeded the step budget of {budget} steps"));
    }
    world.step(pipeline);
    m.steps += 1;
    if !world.state_is_finite() {
        return Err(format!(
            "the object's state became non-finite at step {}",
            m.steps
        ));
    }
    let (t, r) = world.displacement();
    m.displacement = m.displacement.max((t - t0).norm());
    m.rotation = m.rotation.max((r - r0).abs());
    Ok(m.displacement <= limit && m.rotation * rho <= limit)
}

/// Steps (at most [`SimConfig::hold_steps`] times, calling `before(world, step)` before
/// step `step` = 1, 2, …) until the object is at rest ([`RestDetector`], counted only
/// after step `rest_after`), has moved beyond `limit` from `from` (`Ok(false)` for both
/// that and running out of steps), or the phase failed (`Err`, see [`advance`]).
fn until_rest(
    world: &mut GraspWorld,
    pipeline: &mut PhysicsPipeline,
    m: &mut Motion,
    (from, limit, rho): ((Vector2<f64>, f64), f64, f64),
    config: &SimConfig,
    rest_after: u64,
    mut before: impl FnMut(&mut GraspWorld, u64),
) -> Result<bool, String> {
    let mut detector = RestDetector::new(config, rho);
    for step in 1..=config.hold_steps() {
        before(world, step);
        if !advance(world, pipeline, m, from, (limit, rho), config.step_budget)? {
            return Ok(false);
        }
        if step > rest_after && detector.at_rest(world.velocity()) {
            return Ok(true);
        }
    }
    Ok(false)
}

/// A phase's motion before its first step.
fn no_motion() -> Motion {
    Motion {
        displacement: 0.0,
        rotation: 0.0,
        steps: 0,
        forces: [FingerForce::default(); 3],
    }
}
