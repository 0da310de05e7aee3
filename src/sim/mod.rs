//! The rapier2d validator's physics: a grasp as a simulated object held by three
//! kinematic finger balls, settled under a preload and then loaded by external wrenches.
//!
//! - [`SimConfig`]: every physical parameter (`[simulation]` in a scenario).
//! - [`convex_pieces`]: exact convex decomposition for non-convex objects.
//! - [`GraspWorld`]: the rapier2d world of one grasp; cloning it snapshots the state.
//! - [`settle`] and [`hold`]: the settle phase and one hold trial.
//! - [`simulate`]: a grasp's settle phase followed by one hold trial per wrench.

mod config;
mod decompose;
mod trial;
mod world;

pub use config::{FaultKind, InjectedFault, SimConfig, SimConfigError};
pub use decompose::convex_pieces;
pub use trial::{
    hold, settle, Motion, Settled, TrialOutcome, CONE_SLACK, MIN_SETTLED_FORCE_FRACTION,
};
pub use world::{
    characteristic_length, place_fingers, FingerForce, FingerPlacement, GraspWorld,
    EXTRA_CONTACT_ANGLE,
};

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
    /// The preload: mean settled normal force.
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
fn guarded<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    IN_TRIAL.with(|t| t.set(true));
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    IN_TRIAL.with(|t| t.set(false));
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
    let rho = characteristic_length(polygon);
    let fingers = place_fingers(polygon, grasp, config);
    let settled = guarded(|| {
        let world = GraspWorld::new(polygon, grasp, &fingers, config);
        let mut pipeline = PhysicsPipeline::new();
        settle(world, rho, config, &mut pipeline)
    });
    let s = match settled {
        Ok(s) => s,
        Err(e) => {
            let none = Motion {
                displacement: 0.0,
                rotation: 0.0,
                steps: 0,
                forces: [FingerForce::default(); 3],
            };
            return GraspSimulation {
                fingers,
                settled: false,
                settle: none,
                mean_normal: 0.0,
                rho,
                trials: vec![(TrialOutcome::SimError, none); wrenches.len()],
                errors: vec![Some(e); wrenches.len()],
            };
        }
    };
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
        fingers,
        settled: s.ok,
        settle: s.motion,
        mean_normal: s.mean_normal,
        rho,
        trials,
        errors,
    }
}
