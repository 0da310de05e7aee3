//! `[simulation]`: every physical parameter of the rapier2d hold trials.

use serde::{Deserialize, Serialize};

/// The physical set-up of a simulated grasp and its hold trials.
///
/// Lengths are **relative to the object's characteristic length** `ρ` (the largest
/// distance from the area centroid to a vertex), so one configuration fits objects of any
/// size; times are in seconds; the mass is in the scene's mass unit (it cancels: the
/// preload is proportional to it and the load is a ratio of the preload).
///
/// ```text
/// finger ball i:  radius r = finger_radius·ρ, centre  C_i − (r − d)·n_i,
///                 d = preload_depth·ρ  (overlap with the object along the inward normal n_i)
/// preload:        the mean settled normal force N̄ that the soft contacts give for d
/// load:           |(f, τ/ρ)| = load_ratio · N̄
/// held:           max |Δx| ≤ hold_tolerance·ρ  and  max |Δθ|·ρ ≤ hold_tolerance·ρ
///                 over the hold, from the settled pose
/// settled:        the same with settle_tolerance, from the initial pose
/// ```
///
/// Edge cases: every value is checked by [`SimConfig::validate`]; a value out of range is
/// reported with its key (`simulation.<key>`).
///
/// ```
/// let c = trigrasp::SimConfig::default();
/// assert!(c.validate().is_ok());
/// let bad = trigrasp::SimConfig { dt: 0.0, ..c };
/// assert_eq!(bad.validate().unwrap_err().key, "simulation.dt");
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// The object's mass (its density is `mass / area`). Default 1.
    pub mass: f64,
    /// Finger ball radius, as a fraction of `ρ`. Default 0.02: small against the edges
    /// of the shipped objects, so that a ball touches one edge only (checked per grasp).
    pub finger_radius: f64,
    /// How deep each finger overlaps the object, as a fraction of `ρ`: this sets the
    /// preload through rapier's soft contacts (linear in the depth). Default 0.005.
    pub preload_depth: f64,
    /// Natural frequency of the soft contact constraint, Hz (rapier's
    /// `contact_softness`, also used for contacts with the kinematic fingers). Default 30.
    pub contact_frequency_hz: f64,
    /// Damping ratio of the soft contact constraint. Default 1 (critical).
    pub contact_damping_ratio: f64,
    /// Time step, s. Default 1/240.
    pub dt: f64,
    /// Solver substeps per step (rapier's `num_solver_iterations`). Default 4.
    pub substeps: usize,
    /// How long the fingers squeeze before any load, s. Default 0.1.
    pub settle_time: f64,
    /// How long each external wrench is applied, s. Default 0.3.
    pub hold_time: f64,
    /// The external wrench's size relative to the mean settled normal force. Default 0.1.
    pub load_ratio: f64,
    /// Largest motion while settling, as a fraction of `ρ` (translation, and rotation
    /// times `ρ`). Default 0.02 (four preload depths).
    pub settle_tolerance: f64,
    /// Largest motion under load, as a fraction of `ρ`. Default 0.01 (two preload depths).
    pub hold_tolerance: f64,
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
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            mass: 1.0,
            finger_radius: 0.02,
            preload_depth: 0.005,
            contact_frequency_hz: 30.0,
            contact_damping_ratio: 1.0,
            dt: 1.0 / 240.0,
            substeps: 4,
            settle_time: 0.1,
            hold_time: 0.3,
            load_ratio: 0.1,
            settle_tolerance: 0.02,
            hold_tolerance: 0.01,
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
    /// Edge cases: non-finite values, zero or negative sizes and times, a preload depth
    /// not below the finger radius, tolerances not above the preload depth's scale, and
    /// phases longer than [`SimConfig::MAX_STEPS`] steps are all rejected.
    pub fn validate(&self) -> Result<(), SimConfigError> {
        let err = |key, problem: String| Err(SimConfigError { key, problem });
        let positive = [
            ("simulation.mass", self.mass),
            ("simulation.finger_radius", self.finger_radius),
            ("simulation.preload_depth", self.preload_depth),
            ("simulation.contact_frequency_hz", self.contact_frequency_hz),
            (
                "simulation.contact_damping_ratio",
                self.contact_damping_ratio,
            ),
            ("simulation.dt", self.dt),
            ("simulation.settle_time", self.settle_time),
            ("simulation.hold_time", self.hold_time),
            ("simulation.load_ratio", self.load_ratio),
            ("simulation.settle_tolerance", self.settle_tolerance),
            ("simulation.hold_tolerance", self.hold_tolerance),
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
        if self.preload_depth >= self.finger_radius {
            return err(
                "simulation.preload_depth",
                format!(
                    "must be below simulation.finger_radius ({}), got {}",
                    self.finger_radius, self.preload_depth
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

    /// Steps in a hold trial (at least 1).
    pub fn hold_steps(&self) -> u64 {
        ((self.hold_time / self.dt).round() as u64).max(1)
    }
}
