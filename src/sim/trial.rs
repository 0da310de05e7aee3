//! Settling a grasp under its squeeze, then hold trials: one external wrench each.

use nalgebra::Vector3;
use rapier2d_f64::prelude::PhysicsPipeline;

use trigrasp_core::Grasp;

use super::phase::{HoldPhase, SettlePhase};
use super::{GraspWorld, Motion, SimConfig, TrialOutcome};

/// Relative slack of the friction-cone check on read-back forces: a force is in its cone
/// when `|t| ≤ mu·n·(1 + CONE_SLACK)`, to absorb the solver's rounding.
pub const CONE_SLACK: f64 = 1e-6;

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

/// Runs the settle phase of `world`'s rig 0 (a world from [`GraspWorld::new`]; other rigs
/// step along untouched): the fingers press with exactly `commanded` (force mode) for
/// [`SimConfig::settle_time`], then (when `balanced`: the squeeze balances the object
/// strictly inside the cones) are held where they are pressing with the same forces,
/// until the object is at rest (speeds below [`SimConfig::rest_speed`] for
/// [`SimConfig::dwell_time`]) and every finger's read-back force is off its command by at
/// most [`PRELOAD_TOLERANCE`](super::PRELOAD_TOLERANCE) times the largest command (while
/// it is not, [`GraspWorld::track_forces`] moves the fingers' springs towards the
/// commands each step), for at most [`SimConfig::hold_time`] more (at rest then, the
/// forces it has are judged as below); it stops early once the object has moved beyond
/// [`SimConfig::settle_tolerance`]·ρ (translation, or rotation times ρ) from its initial
/// pose, and has not settled unless it came to rest.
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
    let mut phase = SettlePhase::start(&mut world, 0, (rho, commanded, balanced));
    while phase.before(&mut world, config) {
        world.step(pipeline);
        phase.after(&world, config);
    }
    let end = phase.finish(&mut world, config);
    Settled {
        world,
        grasp: *grasp,
        ok: end.ok,
        motion: end.motion,
        commanded,
        force_limit: config.force_limit(rho),
        mean_normal: end.mean_normal,
        rho,
        error: end.error,
    }
}

/// One hold trial: the external wrench along the unit direction `dir = (f_x, f_y, τ/ρ)`,
/// of size `load_ratio × F`, applied through the centroid and ramped linearly from 0 over
/// [`SimConfig::ramp_time`], while the fingers' commanded normal forces go linearly from
/// the squeeze to [`ForceDistribution::balancing`](super::ForceDistribution::balancing)
/// the full load within `F` (the grip of the per-finger capacity: see [`SimConfig`]); then
/// the trial runs until the object is at rest (speeds below [`SimConfig::rest_speed`] for
/// [`SimConfig::dwell_time`] after the ramp, and their change over that time below
/// [`SimConfig::rest_acceleration`] times it), has moved beyond
/// [`SimConfig::slip_tolerance`]·ρ, or [`SimConfig::hold_time`] is over.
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

/// [`hold`] with the load given directly (on rig 0 of the settled world, as [`settle`]
/// settles): `load = (f_x, f_y, τ/ρ)` in force units (its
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
    let s = settled;
    let mut world = s.world.clone();
    let rig = (&s.grasp, s.rho, s.commanded, s.force_limit);
    let mut phase = HoldPhase::start(&world, 0, rig, load, config);
    while phase.before(&mut world, config) {
        world.step(pipeline);
        phase.after(&world);
    }
    phase.finish(&world, config)
}
