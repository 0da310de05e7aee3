//! The rapier2d validator's physics: a grasp as a simulated object held by three
//! force-limited fingers, settled under a chosen squeeze and then loaded by external
//! wrenches.
//!
//! - [`SimConfig`]: every physical parameter (`[simulation]` in a scenario): the grip.
//! - [`ForceDistribution`]: the contact forces the fingers are commanded to press with.
//! - [`convex_pieces`]: exact convex decomposition for non-convex objects.
//! - [`GraspWorld`]: the rapier2d world of one grasp; cloning it snapshots the state.
//! - [`settle`] and [`hold`]: the settle phase and one hold trial.
//! - [`simulate`]: a grasp's settle phase followed by one hold trial per wrench.

mod batch;
mod bundle;
mod config;
mod decompose;
mod distribution;
mod fingers;
mod outcome;
mod phase;
mod pieces_cache;
mod trial;
mod world;

pub use batch::simulate_many;
pub(crate) use bundle::{Alone, Bundle};
pub use config::{FaultKind, InjectedFault, SimConfig, SimConfigError};
pub use decompose::convex_pieces;
pub use distribution::{ForceDistribution, MIN_SQUEEZE_MARGIN};
pub use fingers::{characteristic_length, place_fingers, FingerForce, FingerPlacement};
pub use outcome::{Motion, TrialOutcome};
pub use phase::PRELOAD_TOLERANCE;
pub use pieces_cache::{check_simulated_polygon, MAX_SIMULATED_VERTICES, SIMULATED_SIZE_RANGE};
pub use trial::{hold, hold_load, settle, Settled, CONE_SLACK};
pub use world::{GraspWorld, EXTRA_CONTACT_ANGLE, FORCE_TRACKING_GAIN, MAX_RIGS};

use nalgebra::Vector3;
use rapier2d_f64::prelude::PhysicsPipeline;
use trigrasp_core::{Grasp, Polygon};

/// The simulation of one grasp: its settle phase and one hold trial per wrench.
#[derive(Clone, Debug)]
pub struct GraspSimulation {
    /// The fingers' placement and clearance.
    pub fingers: [FingerPlacement; 3],
    /// Whether the grasp settled.
    pub settled: bool,
    /// Motion and forces of the settle phase.
    pub settle: Motion,
    /// The squeeze the fingers were commanded to press with (normalised).
    pub squeeze: ForceDistribution,
    /// The commanded squeeze forces, `squeeze_fraction · F · squeeze.normal`.
    pub commanded: [f64; 3],
    /// The fingers' force limit `F`, the load's unit.
    pub force_limit: f64,
    /// The mean settled normal force.
    pub mean_normal: f64,
    /// The object's characteristic length.
    pub rho: f64,
    /// One outcome per wrench, in the order given.
    pub trials: Vec<(TrialOutcome, Motion)>,
    /// Why each trial is [`TrialOutcome::SimError`] (`None` for the others), in the same
    /// order.
    pub errors: Vec<Option<String>>,
}

impl GraspSimulation {
    /// The first simulation error of the grasp, if any.
    pub fn error(&self) -> Option<&str> {
        self.errors.iter().flatten().next().map(String::as_str)
    }
}

thread_local! {
    static IN_TRIAL: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether this thread is inside a simulated trial, where a panic is caught and recorded
/// as `sim_error`: a panic hook can use it to stay quiet about those.
pub fn in_trial() -> bool {
    IN_TRIAL.with(|t| t.get())
}

/// Runs `f`, turning a panic into `Err(message)`.
///
/// Nested calls (a trial run by a rayon task inside another guarded call on the same
/// thread) leave [`in_trial`] as the outer call set it.
fn guarded<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    let outer = IN_TRIAL.with(|t| t.replace(true));
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    IN_TRIAL.with(|t| t.set(outer));
    r.map_err(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        format!("panicked: {msg}")
    })
}

/// Settles the grasp once, then runs one hold trial per unit wrench direction
/// `(f_x, f_y, τ/ρ)` (torque about the area centroid), each from a clone of the settled
/// world.
///
/// The result depends only on its inputs: every world is stepped on this thread, so it is
/// the same whatever the thread count.
///
/// Edge cases: a grasp that slips while settling gives
/// [`TrialOutcome::SlippedSettling`] for every wrench without simulating them. A fault
/// (non-finite state, step budget, a panic inside the engine) is caught and gives
/// [`TrialOutcome::SimError`] with its reason: for the one trial, or for every trial
/// when it happened while building or settling the world. Never panics.
pub fn simulate(
    polygon: &Polygon,
    grasp: &Grasp,
    config: &SimConfig,
    wrenches: &[Vector3<f64>],
) -> GraspSimulation {
    let (s, sim) = settled(polygon, grasp, config, wrenches.len());
    let Some(s) = s else { return sim };
    let mut pipeline = PhysicsPipeline::new();
    let mut trials = Vec::with_capacity(wrenches.len());
    let mut errors = Vec::with_capacity(wrenches.len());
    for (k, &w) in wrenches.iter().enumerate() {
        let fault = config
            .inject_fault
            .as_ref()
            .filter(|f| f.trial == k && s.ok)
            .map(|f| f.kind);
        let w = if fault == Some(FaultKind::NonFinite) {
            Vector3::new(f64::NAN, 0.0, 0.0)
        } else {
            w
        };
        if fault == Some(FaultKind::Slip) {
            trials.push((TrialOutcome::Slipped, s.motion));
            errors.push(None);
            continue;
        }
        let r = guarded(|| {
            if fault == Some(FaultKind::Panic) {
                panic!("fault injected into trial {k}");
            }
            hold(&s, w, config, &mut pipeline)
        });
        match r {
            Ok((o, m, e)) => {
                trials.push((o, m));
                errors.push(e);
            }
            Err(e) => {
                // The pipeline may be half-way through a step: start a new one.
                pipeline = PhysicsPipeline::new();
                trials.push((TrialOutcome::SimError, s.motion));
                errors.push(Some(e));
            }
        }
    }
    GraspSimulation {
        trials,
        errors,
        ..sim
    }
}

/// Builds and settles the world of a grasp: the settled grasp (`None` when building or
/// settling panicked) and its simulation record with no trials yet (or, on a panic, with
/// `trials` [`TrialOutcome::SimError`] trials carrying the reason).
pub fn settled(
    polygon: &Polygon,
    grasp: &Grasp,
    config: &SimConfig,
    trials: usize,
) -> (Option<Settled>, GraspSimulation) {
    let (mut sim, ready) = record(polygon, grasp, config, trials);
    if !ready {
        return (None, sim);
    }
    let (rho, fingers, commanded) = (sim.rho, sim.fingers, sim.commanded);
    let balanced = sim.squeeze.balanced();
    let r = guarded(|| {
        let world = GraspWorld::new(polygon, grasp, &fingers, config);
        let mut pipeline = PhysicsPipeline::new();
        settle(
            world,
            grasp,
            rho,
            commanded,
            balanced,
            config,
            &mut pipeline,
        )
    });
    match r {
        Ok(s) => {
            sim.settled = s.ok;
            sim.settle = s.motion;
            sim.mean_normal = s.mean_normal;
            (Some(s), sim)
        }
        Err(e) => {
            sim.trials = vec![(TrialOutcome::SimError, phase::no_motion()); trials];
            sim.errors = vec![Some(e); trials];
            (None, sim)
        }
    }
}

/// A grasp's simulation record before any step, and `true`: its fingers, squeeze and grip,
/// no trials yet. Or, when a finger touches another edge of the object (the simulated
/// grasp would not be the analysed one), the finished record, with `trials`
/// [`TrialOutcome::SimError`] trials carrying the reason, and `false`.
fn record(
    polygon: &Polygon,
    grasp: &Grasp,
    config: &SimConfig,
    trials: usize,
) -> (GraspSimulation, bool) {
    let rho = characteristic_length(polygon);
    let fingers = place_fingers(polygon, grasp, config);
    let squeeze = ForceDistribution::squeeze(grasp, polygon.centroid(), rho);
    let force_limit = config.force_limit(rho);
    let commanded = squeeze
        .normal
        .map(|n| n * config.squeeze_fraction * force_limit);
    let mut sim = GraspSimulation {
        fingers,
        settled: false,
        settle: phase::no_motion(),
        squeeze,
        commanded,
        force_limit,
        mean_normal: 0.0,
        rho,
        trials: Vec::new(),
        errors: Vec::new(),
    };
    if let Some(k) = fingers.iter().position(|f| f.touches_another_edge) {
        let e = format!(
            "finger {} touches another edge of the object (clearance {:.4} of its size): the simulated grasp would not be the analysed one",
            k + 1,
            fingers[k].clearance
        );
        sim.trials = vec![(TrialOutcome::SimError, phase::no_motion()); trials];
        sim.errors = vec![Some(e); trials];
        return (sim, false);
    }
    (sim, true)
}

/// Runs `f` as a simulated trial of a command that drives [`hold_load`] itself (such as
/// `calibrate`): a panic inside it is caught and returned as `Err("panicked: …")`, and
/// [`in_trial`] is true meanwhile, so that the binary's panic hook stays quiet. After an
/// `Err`, the [`PhysicsPipeline`] the trial used may be half-way through a step: start a
/// new one.
///
/// ```
/// assert_eq!(trigrasp::sim::catch_trial(|| 2 + 2), Ok(4));
/// assert!(trigrasp::sim::catch_trial(|| -> u8 { panic!("boom") }).is_err());
/// ```
pub fn catch_trial<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    guarded(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trial guarded inside another on the same thread (a calibration bundle's rayon
    /// task run by the thread that waits for it) leaves the outer one in a trial, so that
    /// a panic after it is still a quiet `sim_error`.
    #[test]
    fn a_nested_trial_leaves_the_outer_one_in_a_trial() {
        assert!(!in_trial());
        let r = catch_trial(|| {
            assert!(in_trial());
            assert!(catch_trial(in_trial).unwrap());
            assert!(catch_trial(|| -> u8 { panic!("inner") }).is_err());
            in_trial()
        });
        assert_eq!(r, Ok(true));
        assert!(!in_trial());
    }
}
