//! `[simulation]`: every physical parameter of the rapier2d hold trials.

use serde::{Deserialize, Serialize};

/// The physical set-up of a simulated grasp and its hold trials: the grip model.
///
/// Lengths are **relative to the object's characteristic length** `ρ` (the largest
/// distance from the area centroid to a vertex) and forces to `mass·ρ` per s², so one
/// configuration fits objects of any size and mass; times are in seconds.
///
/// **The grip.** Each finger is a ball on a prismatic joint along its contact normal (it
/// can only move towards or away from the object), driven by the joint's motor, whose
/// force is capped at `F`. This is the grip of the per-finger capacity
/// ([`trigrasp_core::ForceLimit::PerFinger`]): every normal force stays in `[0, F]`, and
/// the fingers are commanded the forces that balance the load (a grasp-force
/// controller), so the grasp can resist exactly what some contact forces inside the cones
/// with `N ≤ F` can resist. A passive grip (the squeeze alone, held in position) cannot:
/// its forces are set by its stiffness, and on trapezoid grasps it broke at a median 0.49
/// of the per-finger capacity (120 grasp-direction pairs, breaking loads by bisection as
/// `trigrasp calibrate` finds them).
///
/// ```text
/// force limit        F = force_limit · mass · ρ
/// finger ball i      radius r = finger_radius·ρ, touching C_i, mass finger_mass·mass
/// squeeze            N_i = squeeze_fraction · F · ŝ_i,  ŝ the squeeze of largest margin
///                    (sim::ForceDistribution::squeeze: balanced, strictly inside the
///                    cones, max ŝ_i = 1)
/// settle             the motors press with exactly N_i (force mode) for settle_time
/// hold               then each finger is held where it is by a spring of stiffness
///                    k = F / (finger_deflection·ρ), damping 2·finger_damping_ratio·
///                    sqrt(k·finger mass), force capped at F, whose force there is
///                    commanded (GraspWorld::track_forces); the settle goes on until
///                    the object is at rest and every read-back N_i is within
///                    sim::PRELOAD_TOLERANCE · max N_i of its command (at most
///                    hold_time), its forces tracked while they are not
/// load               |(f, τ/ρ)| = load_ratio · F, ramped linearly over ramp_time, the
///                    commanded forces going from the squeeze to the most robust ones
///                    that balance the full load with N ≤ F (ForceDistribution::balancing)
/// at rest            |v| ≤ rest_speed·ρ and |ω|·ρ ≤ rest_speed·ρ for dwell_time after
///                    the ramp, their change over it ≤ rest_acceleration·ρ·dwell_time
/// held               at rest, moved at most hold_tolerance·ρ from the settled pose
/// shifted            at rest with every finger in contact, moved more than that
///                    (but at most slip_tolerance·ρ)
/// slipped            moved more than slip_tolerance·ρ, or not at rest by hold_time,
///                    or at rest with a finger off the object beyond hold_tolerance
/// settled            moved at most settle_tolerance·ρ while settling, and every finger
///                    presses with at least min_finger_force_fraction of its own N_i
/// ```
///
/// Edge cases: every value is checked by [`SimConfig::validate`]; a value out of range is
/// reported with its key (`simulation.<key>`).
///
/// ```
/// let c = trigrasp::sim::SimConfig::default();
/// assert!(c.validate().is_ok());
/// assert_eq!(c.force_limit(2.0), 800.0); // F = 400 · mass 1 · ρ 2
/// let bad = trigrasp::sim::SimConfig { dt: 0.0, ..c.clone() };
/// assert_eq!(bad.validate().unwrap_err().key, "simulation.dt");
/// assert_eq!(c.stabilization_iterations(), 4); // 16 friction passes over 4 substeps
/// let one = trigrasp::sim::SimConfig { substeps: 1, ..c.clone() };
/// assert_eq!(one.stabilization_iterations(), 16);
/// let three = trigrasp::sim::SimConfig { substeps: 3, ..c.clone() };
/// assert_eq!(three.stabilization_iterations(), 6); // at least 16: 18 passes
/// let bad = trigrasp::sim::SimConfig { friction_passes: 0, ..c };
/// assert_eq!(bad.validate().unwrap_err().key, "simulation.friction_passes");
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// The object's mass (its density is `mass / area`). Default 1.
    pub mass: f64,
    /// Finger ball radius, as a fraction of `ρ`. Default 0.02: small against the edges
    /// of the shipped objects, so that a ball touches one edge only (checked per grasp).
    pub finger_radius: f64,
    /// Each finger's mass, as a fraction of the object's. Default 1.
    pub finger_mass: f64,
    /// The fingers' normal-force limit `F`, in units of `mass·ρ` per s². Default 400.
    pub force_limit: f64,
    /// The largest commanded squeeze force, as a fraction of `F`. Default 0.5.
    pub squeeze_fraction: f64,
    /// How far a finger held in position gives way when its force rises by `F` (its
    /// spring alone, the contact not counted), as a fraction of `ρ`: sets the hold
    /// stiffness. Default 0.002.
    pub finger_deflection: f64,
    /// Damping ratio of the fingers' hold springs. Default 1 (critical).
    pub finger_damping_ratio: f64,
    /// Natural frequency of the soft contact constraint, Hz (rapier's
    /// `contact_softness`). Default 240: stiff enough that a finger pressing with `F`
    /// sinks about 0.001·ρ into the object, so that the contact geometry is the
    /// analysis' (at rapier's default 30 Hz it sank 0.025·ρ, more than the ball's
    /// radius, and breaking loads fell to 0.5 of the capacity).
    pub contact_frequency_hz: f64,
    /// Damping ratio of the soft contact constraint. Default 1 (critical).
    pub contact_damping_ratio: f64,
    /// Time step, s. Default 1/240.
    pub dt: f64,
    /// Solver substeps per step (rapier's `num_solver_iterations`). Default 4.
    pub substeps: usize,
    /// Friction passes per step: rapier solves friction in the stabilization (relax)
    /// iterations of each substep (`num_internal_stabilization_iterations`, not in the
    /// biased pass), and each substep runs enough of them for at least this many passes
    /// in a step. Default 16 (4 substeps × 4 iterations).
    ///
    /// ```text
    /// stabilization iterations per substep = ⌈friction_passes / substeps⌉
    /// ```
    ///
    /// The outcomes follow the passes per step, not the substeps: at a fixed 4
    /// iterations per substep (4 passes a step), one substep held 0.90% of trials that
    /// four substeps let slip (3,000 trapezoid grasps, load 0.1); at 16 passes, 0.50%
    /// (README, "Stability"). Edge cases: 1..=256.
    pub friction_passes: usize,
    /// How long the fingers squeeze (force mode) before they are held in place, s.
    /// Default 0.1. Soft contacts are still taking their force then; held in place, the
    /// fingers' forces are then tracked back to their commands before the settle ends
    /// (see [`PRELOAD_TOLERANCE`](super::PRELOAD_TOLERANCE)).
    pub settle_time: f64,
    /// How long the load takes to rise from 0 to its full size, s. Default 0.1.
    pub ramp_time: f64,
    /// How long the object must stay at rest, after the ramp, to be at rest, s.
    /// Default 0.05.
    pub dwell_time: f64,
    /// The longest a hold trial runs (ramp included) before an object not yet at rest
    /// counts as slipped, s. Default 1.
    pub hold_time: f64,
    /// The external wrench's size relative to `F`. Default 0.1.
    pub load_ratio: f64,
    /// Largest motion while settling, as a fraction of `ρ` (translation, and rotation
    /// times `ρ`). Default 0.02.
    pub settle_tolerance: f64,
    /// Largest motion under load of a trial that held, as a fraction of `ρ`. Default
    /// 0.01.
    pub hold_tolerance: f64,
    /// Motion under load beyond which the object has slipped (escaped), as a fraction of
    /// `ρ`. Default 0.02: an object that moved further and stuck again holds in another
    /// grasp (on nearly degenerate grasps of the triangle, shifts of 0.03·ρ turned into
    /// holds at 5–25 times the capacity).
    pub slip_tolerance: f64,
    /// Speed below which the object is at rest, in `ρ` per second (linear, and angular
    /// times `ρ`). Default 0.02.
    pub rest_speed: f64,
    /// The most the object's speed may change per second over the dwell for it to be at
    /// rest, in `ρ` per s² (linear, and angular times `ρ`): an object that slides under a
    /// load slightly above what the grip resists is slow at first, but speeds up.
    /// Default 0.1.
    pub rest_acceleration: f64,
    /// The least force each finger must keep, as a fraction of its own commanded
    /// squeeze, for the grasp to have settled. Default 0.5. (The settle's force tracking
    /// brings each finger within 1% of the largest command, so only a finger commanded
    /// a small part of the squeeze, or one whose force the tracking could not restore by
    /// `hold_time`, can end below it.)
    pub min_finger_force_fraction: f64,
    /// The most steps one phase (settle, or one hold trial) may take; a phase that needs
    /// more stops there and is recorded as `sim_error`. Default
    /// [`SimConfig::MAX_STEPS`] (never reached by a valid configuration: it bounds the
    /// work of a trial, whatever happens inside the engine).
    pub step_budget: u64,
    /// A fault forced into one trial of every grasp, to test that faults are recorded
    /// and the run goes on. For tests only; absent in real scenarios.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inject_fault: Option<InjectedFault>,
}

/// A fault forced into hold trial number `trial` (0-based) of every grasp: `[simulation]
/// inject_fault = { kind = "panic", trial = 1 }`. Testing only.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InjectedFault {
    /// What happens.
    pub kind: FaultKind,
    /// Which trial of each grasp.
    pub trial: usize,
}

/// The kinds of [`InjectedFault`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// The trial panics.
    Panic,
    /// The trial's load is NaN, so the object's state becomes non-finite.
    NonFinite,
    /// The trial is recorded as slipped without being simulated: a disagreement with
    /// any prediction that it holds.
    Slip,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            mass: 1.0,
            finger_radius: 0.02,
            finger_mass: 1.0,
            force_limit: 400.0,
            squeeze_fraction: 0.5,
            finger_deflection: 0.002,
            finger_damping_ratio: 1.0,
            contact_frequency_hz: 240.0,
            contact_damping_ratio: 1.0,
            dt: 1.0 / 240.0,
            substeps: 4,
            friction_passes: 16,
            settle_time: 0.1,
            ramp_time: 0.1,
            dwell_time: 0.05,
            hold_time: 1.0,
            load_ratio: 0.1,
            settle_tolerance: 0.02,
            hold_tolerance: 0.01,
            slip_tolerance: 0.02,
            rest_speed: 0.02,
            rest_acceleration: 0.1,
            min_finger_force_fraction: 0.5,
            step_budget: Self::MAX_STEPS as u64,
            inject_fault: None,
        }
    }
}

/// A `[simulation]` value out of range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{key}: {problem}")]
pub struct SimConfigError {
    /// The key, `simulation.<field>`.
    pub key: &'static str,
    /// What is wrong.
    pub problem: String,
}

impl SimConfig {
    /// The largest number of steps one phase may take (settle or hold); bounds the work of
    /// a trial.
    pub const MAX_STEPS: f64 = 1e6;

    /// Checks every value.
    ///
    /// Edge cases: non-finite values, zero or negative sizes, forces and times, fractions
    /// above 1, a slip tolerance not above the hold tolerance, a hold time shorter than
    /// the ramp and the dwell, and phases longer than [`SimConfig::MAX_STEPS`] steps are
    /// all rejected.
    pub fn validate(&self) -> Result<(), SimConfigError> {
        let err = |key, problem: String| Err(SimConfigError { key, problem });
        let positive = [
            ("simulation.mass", self.mass),
            ("simulation.finger_radius", self.finger_radius),
            ("simulation.finger_mass", self.finger_mass),
            ("simulation.force_limit", self.force_limit),
            ("simulation.squeeze_fraction", self.squeeze_fraction),
            ("simulation.finger_deflection", self.finger_deflection),
            ("simulation.finger_damping_ratio", self.finger_damping_ratio),
            ("simulation.contact_frequency_hz", self.contact_frequency_hz),
            (
                "simulation.contact_damping_ratio",
                self.contact_damping_ratio,
            ),
            ("simulation.dt", self.dt),
            ("simulation.settle_time", self.settle_time),
            ("simulation.ramp_time", self.ramp_time),
            ("simulation.dwell_time", self.dwell_time),
            ("simulation.hold_time", self.hold_time),
            ("simulation.load_ratio", self.load_ratio),
            ("simulation.settle_tolerance", self.settle_tolerance),
            ("simulation.hold_tolerance", self.hold_tolerance),
            ("simulation.slip_tolerance", self.slip_tolerance),
            ("simulation.rest_speed", self.rest_speed),
            ("simulation.rest_acceleration", self.rest_acceleration),
            (
                "simulation.min_finger_force_fraction",
                self.min_finger_force_fraction,
            ),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return err(key, format!("must be a positive finite number, got {v}"));
            }
        }
        if self.finger_radius > 0.5 {
            return err(
                "simulation.finger_radius",
                format!(
                    "must be at most 0.5 (of the object's size), got {}",
                    self.finger_radius
                ),
            );
        }
        for (key, v) in [
            ("simulation.squeeze_fraction", self.squeeze_fraction),
            (
                "simulation.min_finger_force_fraction",
                self.min_finger_force_fraction,
            ),
        ] {
            if v > 1.0 {
                return err(key, format!("must be at most 1, got {v}"));
            }
        }
        if self.slip_tolerance <= self.hold_tolerance {
            return err(
                "simulation.slip_tolerance",
                format!(
                    "must be above simulation.hold_tolerance ({}), got {}",
                    self.hold_tolerance, self.slip_tolerance
                ),
            );
        }
        if self.ramp_time + self.dwell_time > self.hold_time {
            return err(
                "simulation.hold_time",
                format!(
                    "must be at least ramp_time + dwell_time ({} s), got {}",
                    self.ramp_time + self.dwell_time,
                    self.hold_time
                ),
            );
        }
        if self.step_budget == 0 {
            return err("simulation.step_budget", "must be at least 1".into());
        }
        if !(1..=64).contains(&self.substeps) {
            return err(
                "simulation.substeps",
                format!("must be in 1..=64, got {}", self.substeps),
            );
        }
        if !(1..=256).contains(&self.friction_passes) {
            return err(
                "simulation.friction_passes",
                format!("must be in 1..=256, got {}", self.friction_passes),
            );
        }
        if self.dt > 0.1 {
            return err(
                "simulation.dt",
                format!("must be at most 0.1 s, got {}", self.dt),
            );
        }
        for (key, t) in [
            ("simulation.settle_time", self.settle_time),
            ("simulation.hold_time", self.hold_time),
        ] {
            if t / self.dt > Self::MAX_STEPS {
                return err(
                    key,
                    format!("{t} s is more than {} steps of dt", Self::MAX_STEPS),
                );
            }
        }
        if self.load_ratio > 100.0 {
            return err(
                "simulation.load_ratio",
                format!("must be at most 100, got {}", self.load_ratio),
            );
        }
        for (key, t) in [
            ("simulation.settle_tolerance", self.settle_tolerance),
            ("simulation.hold_tolerance", self.hold_tolerance),
            ("simulation.slip_tolerance", self.slip_tolerance),
        ] {
            if t > 1.0 {
                return err(
                    key,
                    format!("must be at most 1 (the object's size), got {t}"),
                );
            }
        }
        Ok(())
    }

    /// Steps in the settle phase (at least 1).
    pub fn settle_steps(&self) -> u64 {
        ((self.settle_time / self.dt).round() as u64).max(1)
    }

    /// The most steps of a hold trial (at least 1).
    pub fn hold_steps(&self) -> u64 {
        ((self.hold_time / self.dt).round() as u64).max(1)
    }

    /// Steps of the load's ramp (at least 1).
    pub fn ramp_steps(&self) -> u64 {
        ((self.ramp_time / self.dt).round() as u64).max(1)
    }

    /// Consecutive steps at rest that make the object at rest (at least 1).
    pub fn dwell_steps(&self) -> u64 {
        ((self.dwell_time / self.dt).round() as u64).max(1)
    }

    /// Rapier's stabilization iterations per substep, `⌈friction_passes / substeps⌉`
    /// (at least 1).
    pub fn stabilization_iterations(&self) -> usize {
        self.friction_passes.div_ceil(self.substeps.max(1)).max(1)
    }

    /// The fingers' force limit `F` for an object of size `rho`.
    pub fn force_limit(&self, rho: f64) -> f64 {
        self.force_limit * self.mass * rho
    }

    /// The hold springs' stiffness and damping for an object of size `rho`.
    pub fn hold_spring(&self, rho: f64) -> (f64, f64) {
        let k = self.force_limit(rho) / (self.finger_deflection * rho);
        let m = self.finger_mass * self.mass;
        (k, 2.0 * self.finger_damping_ratio * (k * m).sqrt())
    }
}
