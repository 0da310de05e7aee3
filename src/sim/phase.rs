//! The settle phase and a hold trial as state machines over the steps of one rig, so
//! that the rigs of one [`GraspWorld`] step together: each rig's phase is asked before
//! every step whether it wants one ([`SettlePhase::before`], [`HoldPhase::before`]) and
//! told after it what happened (`after`); the world steps while any rig wants to.
//!
//! Alone in its world, a phase run this way is the plain loop that [`super::settle`] and
//! [`super::hold_load`] document, call for call.

use nalgebra::{Vector2, Vector3};
use trigrasp_core::Grasp;

use super::{FingerForce, ForceDistribution, GraspWorld, Motion, SimConfig, TrialOutcome};

/// Decides when the object is at rest: its speeds below [`SimConfig::rest_speed`]·ρ
/// (linear, and angular times ρ) for [`SimConfig::dwell_time`], and their change over
/// that time at most [`SimConfig::rest_acceleration`]·ρ·dwell (an object sliding under a
/// small unbalanced force is slow at first, but speeds up).
#[derive(Clone, Debug)]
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

/// A phase's motion before its first step.
pub(super) fn no_motion() -> Motion {
    Motion {
        displacement: 0.0,
        rotation: 0.0,
        steps: 0,
        forces: [FingerForce::default(); 3],
    }
}

/// Before a step: `Err` with the reason when the phase has spent its step budget.
fn budget(m: &Motion, budget: u64) -> Result<(), String> {
    if m.steps >= budget {
        return Err(format!("exceeded the step budget of {budget} steps"));
    }
    Ok(())
}

/// After a step of rig `r`: counts it, checks that the state is finite, and tracks the
/// largest motion from `(t0, r0)`. `Ok(true)` while the motion stays within `limit`
/// (translation, and rotation times `rho`), `Ok(false)` right after the step that
/// exceeds it, `Err` when the state became non-finite.
fn moved(
    world: &GraspWorld,
    r: usize,
    m: &mut Motion,
    (t0, r0): (Vector2<f64>, f64),
    (limit, rho): (f64, f64),
) -> Result<bool, String> {
    m.steps += 1;
    if !world.state_is_finite(r) {
        return Err(format!(
            "the object's state became non-finite at step {}",
            m.steps
        ));
    }
    let (t, a) = world.displacement(r);
    m.displacement = m.displacement.max((t - t0).norm());
    m.rotation = m.rotation.max((a - r0).abs());
    Ok(m.displacement <= limit && m.rotation * rho <= limit)
}

/// Steps (at most [`SimConfig::hold_steps`], numbered 1, 2, …) until the object is at
/// rest (counted only after step `rest_after`) or has moved beyond `limit` from `from`.
#[derive(Clone, Debug)]
struct UntilRest {
    step: u64,
    rest_after: u64,
    detector: RestDetector,
    from: (Vector2<f64>, f64),
    limit: f64,
    rho: f64,
}

impl UntilRest {
    fn new(
        config: &SimConfig,
        (from, limit, rho): ((Vector2<f64>, f64), f64, f64),
        rest_after: u64,
    ) -> Self {
        Self {
            step: 1,
            rest_after,
            detector: RestDetector::new(config, rho),
            from,
            limit,
            rho,
        }
    }

    /// The number of the next step, or `None` when the phase has run its steps.
    fn next(&self, config: &SimConfig) -> Option<u64> {
        (self.step <= config.hold_steps()).then_some(self.step)
    }

    /// After the step: `Some(Ok(true))` at rest, `Some(Ok(false))` moved beyond the limit,
    /// `Some(Err)` non-finite, `None` to go on.
    fn after(
        &mut self,
        world: &GraspWorld,
        r: usize,
        m: &mut Motion,
    ) -> Option<Result<bool, String>> {
        match moved(world, r, m, self.from, (self.limit, self.rho)) {
            Err(e) => return Some(Err(e)),
            Ok(false) => return Some(Ok(false)),
            Ok(true) => {}
        }
        if self.step > self.rest_after && self.detector.at_rest(world.velocity(r)) {
            return Some(Ok(true));
        }
        self.step += 1;
        None
    }
}

/// How close to their commands the fingers' read-back normal forces must come before a
/// balanced squeeze's settle ends, relative to the largest command (the grip's scale):
///
/// ```text
/// the settle ends at rest only once  max_k |N_k − N_k*| ≤ PRELOAD_TOLERANCE · max_k N_k*
/// ```
///
/// Until then the fingers, held in place, have their forces tracked
/// ([`GraspWorld::track_forces`]) towards the commands each step, for at most
/// [`SimConfig::hold_time`]. rapier's soft contacts (`contact_frequency_hz`) need it:
/// pressing with `N*` (force mode), a finger reads back `N*` while its penetration still
/// creeps towards the contact spring's equilibrium, and held in place before it is there
/// its force falls to what that penetration carries (trapezoid grasp 3 at rest: read back
/// over penetration 17,343 at 30 Hz and 4,373 at 15 Hz, where the spring of the contact's
/// reduced mass, `0.5·(2π·f)²`, is 17,765 and 4,441). With the 0.1 s press alone, the
/// force-closure grasps that settle at 240 Hz among `trapezoid-validate`'s first 40 (6)
/// ended their settle with 65–78% of their commanded mean force at 30 Hz (95–99% with a
/// 0.3 s press, 99.7–100% with 0.6 s), and at 15 Hz with 26–35%, all `sim_error`s;
/// tracked, with 99.0–99.2% at 30 Hz, and at 15 Hz five with 96.8–98.8% (the sixth slid
/// beyond `settle_tolerance`). At the default 240 Hz the forces read back at their
/// commands when the press ends: `validate` of the bundled scenarios at full size
/// (18,000 grasps) changed 6 of them (4 distinct trapezoid grasps), each settling with a
/// mean force within 0.4% of the untracked one, and no outcome.
pub const PRELOAD_TOLERANCE: f64 = 0.01;

#[derive(Clone, Debug)]
enum SettleStage {
    /// Pressing in force mode: `done` of [`SimConfig::settle_steps`] steps taken.
    Press { done: u64 },
    /// Pressing ended (its steps taken, the object moved too far, or an error).
    Pressed,
    /// Held in position, until the object is at rest.
    Rest(UntilRest),
    /// Over: whether the object came to rest.
    Over(bool),
}

/// How a rig's settle phase ended (see [`super::settle`]).
#[derive(Clone, Debug)]
pub(crate) struct SettleEnd {
    pub ok: bool,
    pub motion: Motion,
    pub mean_normal: f64,
    pub error: Option<String>,
}

/// Rig `r`'s settle phase (see [`super::settle`] for what it does).
#[derive(Clone, Debug)]
pub(super) struct SettlePhase {
    r: usize,
    rho: f64,
    commanded: [f64; 3],
    balanced: bool,
    m: Motion,
    error: Option<String>,
    within: bool,
    stage: SettleStage,
    /// The forces read back after the last step are off their commands: track them
    /// before the next (once, however often that step is asked for).
    track: bool,
    /// Whether the object was at rest after the last step.
    rested: bool,
}

impl SettlePhase {
    /// Starts it: the fingers press with exactly `commanded`.
    pub fn start(
        world: &mut GraspWorld,
        r: usize,
        (rho, commanded, balanced): (f64, [f64; 3], bool),
    ) -> Self {
        world.press(r, commanded, rho);
        Self {
            r,
            rho,
            commanded,
            balanced,
            m: no_motion(),
            error: None,
            within: true,
            stage: SettleStage::Press { done: 0 },
            track: false,
            rested: false,
        }
    }

    /// Before a step: true when the phase wants one; false once it is over (then call
    /// [`SettlePhase::finish`] before the world steps again). Asked again before the step
    /// it wanted, it wants the same step and changes nothing (its changes to the world,
    /// the fingers held in place, come once, on the way from pressing to resting).
    pub fn before(&mut self, world: &mut GraspWorld, config: &SimConfig) -> bool {
        loop {
            match &self.stage {
                SettleStage::Press { done } if *done < config.settle_steps() => {
                    match budget(&self.m, config.step_budget) {
                        Ok(()) => return true,
                        Err(e) => {
                            self.error = Some(e);
                            self.stage = SettleStage::Pressed;
                        }
                    }
                }
                SettleStage::Press { .. } => self.stage = SettleStage::Pressed,
                SettleStage::Pressed => {
                    // When the squeeze balances the object, held in position where they
                    // are, pressing with the same forces: the object must come to rest (a
                    // force-controlled finger would let it roll wherever two contacts
                    // share an edge line). An unbalanced squeeze stays force-controlled:
                    // held in position, the fingers would wedge the object into a passive
                    // rest with other forces than the commanded ones.
                    if self.balanced {
                        let (k, c) = config.hold_spring(self.rho);
                        let limit = config.force_limit(self.rho);
                        world.hold_fingers(self.r, self.commanded, k, c, limit);
                    }
                    self.stage = if self.error.is_none() && self.within {
                        let limit = config.settle_tolerance * self.rho;
                        let origin = (Vector2::zeros(), 0.0);
                        SettleStage::Rest(UntilRest::new(config, (origin, limit, self.rho), 0))
                    } else {
                        SettleStage::Over(false)
                    };
                }
                SettleStage::Rest(u) => match u.next(config) {
                    None => self.stage = SettleStage::Over(self.rested),
                    Some(_) => match budget(&self.m, config.step_budget) {
                        Ok(()) => {
                            if std::mem::take(&mut self.track) {
                                world.track_forces(self.r, self.commanded);
                            }
                            return true;
                        }
                        Err(e) => {
                            self.error = Some(e);
                            self.stage = SettleStage::Over(false);
                        }
                    },
                },
                SettleStage::Over(_) => return false,
            }
        }
    }

    /// Whether every finger's read-back normal force is within [`PRELOAD_TOLERANCE`] of
    /// its command (relative to the largest command).
    fn preloaded(&self, world: &GraspWorld) -> bool {
        let scale = PRELOAD_TOLERANCE * self.commanded.iter().fold(0.0, |a: f64, &c| a.max(c));
        let forces = world.finger_forces(self.r);
        (0..3).all(|k| (forces[k].normal - self.commanded[k]).abs() <= scale)
    }

    /// After a step the phase wanted.
    pub fn after(&mut self, world: &GraspWorld, config: &SimConfig) {
        let limit = config.settle_tolerance * self.rho;
        let short =
            self.balanced && matches!(self.stage, SettleStage::Rest(_)) && !self.preloaded(world);
        match &mut self.stage {
            SettleStage::Press { done } => {
                let origin = (Vector2::zeros(), 0.0);
                match moved(world, self.r, &mut self.m, origin, (limit, self.rho)) {
                    Ok(true) => *done += 1,
                    Ok(false) => {
                        self.within = false;
                        self.stage = SettleStage::Pressed;
                    }
                    Err(e) => {
                        self.error = Some(e);
                        self.stage = SettleStage::Pressed;
                    }
                }
            }
            SettleStage::Rest(u) => match u.after(world, self.r, &mut self.m) {
                None => {
                    self.rested = false;
                    self.track = short;
                }
                Some(Ok(true)) if short => {
                    // At rest, but not yet with the commanded grip: on, tracking it.
                    u.step += 1;
                    self.rested = true;
                    self.track = true;
                }
                Some(Ok(rest)) => self.stage = SettleStage::Over(rest),
                Some(Err(e)) => {
                    self.error = Some(e);
                    self.stage = SettleStage::Over(false);
                }
            },
            SettleStage::Pressed | SettleStage::Over(_) => {}
        }
    }

    /// Once [`SettlePhase::before`] said it is over (call it once): the forces at the end,
    /// the preload check, and (for an unbalanced squeeze) the fingers held where they are.
    pub fn finish(&self, world: &mut GraspWorld, config: &SimConfig) -> SettleEnd {
        let still = matches!(self.stage, SettleStage::Over(true));
        let mut m = self.m;
        m.forces = world.finger_forces(self.r);
        let mean_normal = m.forces.iter().map(|f| f.normal).sum::<f64>() / 3.0;
        let mut error = self.error.clone();
        if error.is_none() && still {
            let weak = (0..3).find(|&k| {
                let n = m.forces[k].normal;
                n.is_nan() || n < config.min_finger_force_fraction * self.commanded[k]
            });
            if let Some(k) = weak {
                error = Some(format!(
                    "preload collapsed while settling: finger {} presses with {:.4e}, below {} of its commanded {:.4e}",
                    k + 1,
                    m.forces[k].normal,
                    config.min_finger_force_fraction,
                    self.commanded[k]
                ));
            }
        }
        // Without a balanced squeeze there is no equilibrium of the commanded forces: an
        // object that comes to rest anyway has slid into another grasp than the analysed
        // one (on the triangle, such grasps rested after turning by 0.01 rad, then slipped
        // under loads far below the capacity of the grasp they had been).
        let ok = error.is_none() && still && self.balanced;
        if !self.balanced {
            let (k, c) = config.hold_spring(self.rho);
            let limit = config.force_limit(self.rho);
            world.hold_fingers(self.r, self.commanded, k, c, limit);
        }
        SettleEnd {
            ok,
            motion: m,
            mean_normal,
            error,
        }
    }
}

/// Rig `r`'s hold trial under `load` (see [`super::hold_load`]), from its settled state.
#[derive(Clone, Debug)]
pub(super) struct HoldPhase {
    r: usize,
    load: Vector3<f64>,
    rho: f64,
    commanded: [f64; 3],
    plan: [f64; 3],
    ramp: u64,
    m: Motion,
    until: UntilRest,
    end: Option<Result<bool, String>>,
}

impl HoldPhase {
    /// Starts it, from the rig's state now: the fingers' forces that balance the full
    /// load within `force_limit`, and the pose the motion is measured from.
    pub fn start(
        world: &GraspWorld,
        r: usize,
        (grasp, rho, commanded, force_limit): (&Grasp, f64, [f64; 3], f64),
        load: Vector3<f64>,
        config: &SimConfig,
    ) -> Self {
        let centre = world.origin(r);
        let plan = ForceDistribution::balancing(grasp, centre, rho, load, force_limit);
        let start = world.displacement(r);
        let gross = config.slip_tolerance * rho;
        let ramp = config.ramp_steps();
        Self {
            r,
            load,
            rho,
            commanded,
            plan: plan.normal,
            ramp,
            m: no_motion(),
            // Rest is counted only once the load is complete.
            until: UntilRest::new(config, (start, gross, rho), ramp),
            end: None,
        }
    }

    /// Before a step: the load and the fingers' forces at this step of the ramp; true
    /// when the trial wants the step, false once it is over (then call
    /// [`HoldPhase::finish`] before the world steps again). Call it exactly once per step:
    /// the force tracking integrates its error at each call.
    pub fn before(&mut self, world: &mut GraspWorld, config: &SimConfig) -> bool {
        if self.end.is_some() {
            return false;
        }
        let Some(step) = self.until.next(config) else {
            self.end = Some(Ok(false));
            return false;
        };
        let (load, rho, r) = (self.load, self.rho, self.r);
        let f = (step as f64 / self.ramp as f64).min(1.0);
        world.set_load(r, Vector2::new(load.x, load.y) * f, load.z * rho * f);
        let press = std::array::from_fn(|k| (1.0 - f) * self.commanded[k] + f * self.plan[k]);
        world.track_forces(r, press);
        if let Err(e) = budget(&self.m, config.step_budget) {
            self.end = Some(Err(e));
            return false;
        }
        true
    }

    /// After a step the trial wanted.
    pub fn after(&mut self, world: &GraspWorld) {
        if let Some(end) = self.until.after(world, self.r, &mut self.m) {
            self.end = Some(end);
        }
    }

    /// Once [`HoldPhase::before`] said it is over: the outcome from the forces and the
    /// motion.
    pub fn finish(
        &self,
        world: &GraspWorld,
        config: &SimConfig,
    ) -> (TrialOutcome, Motion, Option<String>) {
        let (at_rest, error) = match &self.end {
            Some(Ok(r)) => (*r, None),
            Some(Err(e)) => (false, Some(e.clone())),
            None => (false, None),
        };
        let mut m = self.m;
        m.forces = world.finger_forces(self.r);
        let error = error.or_else(|| {
            let finite = m
                .forces
                .iter()
                .all(|f| f.normal.is_finite() && f.tangent.is_finite());
            (!finite).then(|| "the contact forces read back are not finite".to_string())
        });
        let rho = self.rho;
        let moved = m.displacement.max(m.rotation * rho);
        let touching = m.forces.iter().all(|f| f.normal > 0.0);
        let outcome = if error.is_some() {
            TrialOutcome::SimError
        } else if !at_rest {
            TrialOutcome::Slipped
        } else if moved <= config.hold_tolerance * rho {
            TrialOutcome::Held
        } else if touching {
            TrialOutcome::Shifted
        } else {
            TrialOutcome::Slipped
        };
        (outcome, m, error)
    }
}
