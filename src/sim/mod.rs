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

pub use config::{SimConfig, SimConfigError};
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
}

/// Settles the grasp once, then runs one hold trial per unit wrench direction
/// `(f_x, f_y, τ/ρ)` (torque about the area centroid), each from a clone of the settled
/// world.
///
/// The result depends only on its inputs: every world is stepped on this thread, so it is
/// the same whatever the thread count.
///
/// Edge cases: a grasp that slips while settling gives
/// [`TrialOutcome::SlippedSettling`] for every wrench without simulating them.
pub fn simulate(
    polygon: &Polygon,
    grasp: &Grasp,
    config: &SimConfig,
    wrenches: &[Vector3<f64>],
) -> GraspSimulation {
    let fingers = place_fingers(polygon, grasp, config);
    let world = GraspWorld::new(polygon, grasp, &fingers, config);
    let rho = characteristic_length(polygon);
    let mut pipeline = PhysicsPipeline::new();
    let s = settle(world, rho, config, &mut pipeline);
    let trials = wrenches
        .iter()
        .map(|&w| hold(&s, w, config, &mut pipeline))
        .collect();
    GraspSimulation {
        fingers,
        settled: s.ok,
        settle: s.motion,
        mean_normal: s.mean_normal,
        rho,
        trials,
    }
}
