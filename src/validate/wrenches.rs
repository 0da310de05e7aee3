//! The external wrenches a grasp is loaded with: random unit directions from the grasp's
//! own stream, and an escape wrench for every grasp that is not force closure.

use nalgebra::{Point2, Vector3};
use trigrasp_core::{escape_wrench, resists, Grasp};

use crate::GraspRng;

/// Mixed into the campaign seed for the wrench streams, so that they are independent of
/// the sampling streams (which use the seed itself).
pub const WRENCH_SEED_SALT: u64 = 0x5752_454e_4348_5f31; // "WRENCH_1"

/// Where a trial's wrench came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrenchKind {
    /// Uniform on the unit sphere of `(f_x, f_y, τ/ρ)`.
    Random,
    /// The escape wrench of a grasp that is not force closure.
    Escape,
}

impl WrenchKind {
    /// `random` or `escape`.
    pub fn as_str(self) -> &'static str {
        match self {
            WrenchKind::Random => "random",
            WrenchKind::Escape => "escape",
        }
    }
}

/// One wrench to apply, with the exact prediction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannedWrench {
    /// Its origin.
    pub kind: WrenchKind,
    /// The unit direction `(f_x, f_y, τ/ρ)`, torque about the area centroid.
    pub dir: Vector3<f64>,
    /// Whether `−dir` is in the cone of the six primitive wrenches (exact).
    pub resistible: bool,
}

/// FNV-1a (64 bit) of a grasp id: the number of its wrench stream, so that a grasp
/// replayed from a disagreement file (same id, same seed) gets the same wrenches.
///
/// ```
/// assert_eq!(trigrasp::id_stream("17"), trigrasp::id_stream("17"));
/// assert_ne!(trigrasp::id_stream("17"), trigrasp::id_stream("71"));
/// ```
pub fn id_stream(id: &str) -> u64 {
    id.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// A uniform direction on the unit sphere (Archimedes: `z` uniform in `[−1, 1)`).
fn sphere(rng: &mut GraspRng) -> Vector3<f64> {
    let z = rng.range(-1.0, 1.0);
    let phi = rng.range(0.0, std::f64::consts::TAU);
    let s = (1.0 - z * z).max(0.0).sqrt();
    Vector3::new(s * phi.cos(), s * phi.sin(), z)
}

/// The wrenches of one grasp: `k` random unit directions from the stream
/// `(seed ^ WRENCH_SEED_SALT, id_stream(id))`, then, when `force_closure` is false, the
/// escape wrench of [`trigrasp_core::escape_wrench`] (when one is found). Every wrench is
/// predicted with the exact [`trigrasp_core::resists`], torques about `centroid` divided
/// by `rho`.
///
/// Reproducible and independent of the thread count: the stream depends only on the seed
/// and the grasp's id.
pub fn plan_wrenches(
    grasp: &Grasp,
    id: &str,
    seed: u64,
    k: usize,
    force_closure: bool,
    centroid: Point2<f64>,
    rho: f64,
) -> Vec<PlannedWrench> {
    let mut rng = GraspRng::new(seed ^ WRENCH_SEED_SALT, id_stream(id));
    let mut out: Vec<PlannedWrench> = (0..k)
        .map(|_| {
            let dir = sphere(&mut rng);
            PlannedWrench {
                kind: WrenchKind::Random,
                dir,
                resistible: resists(grasp, centroid, rho, dir),
            }
        })
        .collect();
    if !force_closure {
        if let Some(dir) = escape_wrench(grasp, centroid, rho) {
            out.push(PlannedWrench {
                kind: WrenchKind::Escape,
                dir,
                resistible: false,
            });
        }
    }
    out
}
