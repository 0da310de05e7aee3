//! The external wrenches a grasp is loaded with: random unit directions from the grasp's
//! own stream, and an escape wrench for every grasp that is not force closure.

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};
use trigrasp_core::{
    escape_wrench, resists, ForceLimit, Grasp, Polygon, TorqueFrame, WrenchCapacity,
};

use crate::sim::SimConfig;

use crate::grasps::GraspRng;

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
    /// The bounded-force capacity along `dir` ([`trigrasp_core::WrenchCapacity`], the
    /// per-finger limit model with the simulation's force limit): the largest load along
    /// `dir` that contact forces inside the cones with every normal force at most `F`
    /// resist. 0 when the wrench is unresistible.
    pub capacity: f64,
    /// The least and the largest capacity along `dir` over the grasps whose contacts have
    /// slid along their edges by at most the slide tolerance (see [`plan_wrenches`]):
    /// what the simulation, whose held object may move that much, can be expected to
    /// resist at least and at most.
    pub capacity_range: (f64, f64),
}

impl PlannedWrench {
    /// The capacity's prediction for this wrench at a load of size `load`
    /// ([`Prediction::of_range`] on [`PlannedWrench::capacity_range`]).
    pub fn prediction(&self, load: f64, band: f64) -> Prediction {
        Prediction::of_range(load, self.capacity_range, band)
    }
}

/// What the bounded-force capacity predicts for a trial: the load against the capacity
/// with a relative band on either side.
///
/// ```text
/// hold        load < capacity · (1 − band)
/// slip        load > capacity · (1 + band)   (every load when capacity = 0)
/// borderline  otherwise
/// ```
///
/// ```
/// use trigrasp::campaign::validate::Prediction;
/// assert_eq!(Prediction::of(0.5, 1.0, 0.1), Prediction::Hold);
/// assert_eq!(Prediction::of(0.95, 1.0, 0.1), Prediction::Borderline);
/// assert_eq!(Prediction::of(1.2, 1.0, 0.1), Prediction::Slip);
/// assert_eq!(Prediction::of(1e-9, 0.0, 0.1), Prediction::Slip);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Prediction {
    /// Well below the capacity: the object should hold.
    Hold,
    /// Above it (or unresistible): the object should slip.
    Slip,
    /// Within the band: either outcome is expected.
    Borderline,
}

impl Prediction {
    /// The prediction for a load of size `load` against `capacity`, with a relative
    /// `band` in `[0, 1)`.
    pub fn of(load: f64, capacity: f64, band: f64) -> Self {
        Self::of_range(load, (capacity, capacity), band)
    }

    /// The prediction against a range of capacities `(lo, hi)`: hold below `lo·(1 −
    /// band)`, slip above `hi·(1 + band)` (every load when `hi = 0`), borderline between.
    pub fn of_range(load: f64, (lo, hi): (f64, f64), band: f64) -> Self {
        if hi <= 0.0 || load > hi * (1.0 + band) {
            Prediction::Slip
        } else if load < lo * (1.0 - band) {
            Prediction::Hold
        } else {
            Prediction::Borderline
        }
    }

    /// `hold`, `slip` or `borderline`.
    pub fn as_str(self) -> &'static str {
        match self {
            Prediction::Hold => "hold",
            Prediction::Slip => "slip",
            Prediction::Borderline => "borderline",
        }
    }
}

/// FNV-1a (64 bit) of a grasp id: the number of its wrench stream, so that a grasp
/// replayed from a disagreement file (same id, same seed) gets the same wrenches.
///
/// ```
/// use trigrasp::campaign::validate::id_stream;
/// assert_eq!(id_stream(""), 0xcbf2_9ce4_8422_2325); // FNV-1a's offset basis
/// assert_eq!(id_stream("a"), 0xaf63_dc4c_8601_ec8c);
/// assert_ne!(id_stream("17"), id_stream("71")); // the order of the bytes counts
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

/// How the wrenches of a campaign's grasps are drawn and predicted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrenchPlan {
    /// The campaign seed (the wrench streams use `seed ^ WRENCH_SEED_SALT`).
    pub seed: u64,
    /// Random wrenches per grasp.
    pub count: usize,
    /// Where torques are taken (the area centroid) and what divides them (`ρ`): the
    /// coordinates `(f_x, f_y, τ/ρ)` of the directions.
    pub frame: TorqueFrame,
    /// The force model of the capacity (the simulation's grip).
    pub limit: ForceLimit,
    /// How far each contact may slide along its edge in the capacity range, in scene
    /// length units.
    pub slide: f64,
}

impl WrenchPlan {
    /// The plan of a campaign on `polygon`: torques about its area centroid divided by
    /// its size `ρ`, the per-finger capacity with `sim`'s force limit, contacts slid by
    /// `slide·ρ`.
    pub fn new(seed: u64, count: usize, polygon: &Polygon, sim: &SimConfig, slide: f64) -> Self {
        let rho = crate::sim::characteristic_length(polygon);
        Self {
            seed,
            count,
            frame: TorqueFrame {
                reference: polygon.centroid(),
                scale: rho,
            },
            limit: ForceLimit::PerFinger {
                limit: sim.force_limit(rho),
            },
            slide: slide * rho,
        }
    }
}

/// The wrenches of one grasp: `plan.count` random unit directions from the stream
/// `(seed ^ WRENCH_SEED_SALT, id_stream(id))`, then, when `force_closure` is false, the
/// escape wrench of [`trigrasp_core::escape_wrench`] (when one is found). Every wrench is
/// predicted with the exact [`trigrasp_core::resists`] and given its capacity under
/// `plan.limit` and its capacity range over the grasps whose contacts have slid by
/// `±plan.slide` along their edges (the eight corners of that box, and the grasp itself).
///
/// Reproducible and independent of the thread count: the stream depends only on the seed
/// and the grasp's id.
pub fn plan_wrenches(
    grasp: &Grasp,
    id: &str,
    force_closure: bool,
    plan: &WrenchPlan,
) -> Vec<PlannedWrench> {
    let (centroid, rho) = (plan.frame.reference, plan.frame.scale);
    let capacity = WrenchCapacity::new(grasp, &plan.frame, plan.limit).ok();
    let cap = |dir: Vector3<f64>| capacity.as_ref().map_or(0.0, |c| c.along(dir));
    let slid: Vec<WrenchCapacity> = slid_grasps(grasp, plan.slide)
        .iter()
        .filter_map(|g| WrenchCapacity::new(g, &plan.frame, plan.limit).ok())
        .collect();
    let planned = |kind, dir: Vector3<f64>, resistible| {
        let c = cap(dir);
        let capacity_range = slid
            .iter()
            .map(|s| s.along(dir))
            .fold((c, c), |(lo, hi), x| (lo.min(x), hi.max(x)));
        PlannedWrench {
            kind,
            dir,
            resistible,
            capacity: c,
            capacity_range,
        }
    };
    let mut rng = GraspRng::new(plan.seed ^ WRENCH_SEED_SALT, id_stream(id));
    let mut out: Vec<PlannedWrench> = (0..plan.count)
        .map(|_| {
            let dir = sphere(&mut rng);
            planned(WrenchKind::Random, dir, resists(grasp, centroid, rho, dir))
        })
        .collect();
    if !force_closure {
        if let Some(dir) = escape_wrench(grasp, centroid, rho) {
            out.push(planned(WrenchKind::Escape, dir, false));
        }
    }
    out
}

/// The eight grasps whose contacts have each slid by `±slide` along their edge (the
/// tangent `n` turned by +90°), normals unchanged: the corners of the box of slides.
fn slid_grasps(grasp: &Grasp, slide: f64) -> Vec<Grasp> {
    if slide == 0.0 {
        return Vec::new();
    }
    (0..8)
        .map(|corner: usize| {
            let mut g = *grasp;
            for (k, c) in g.contacts.iter_mut().enumerate() {
                let s = if corner >> k & 1 == 1 { slide } else { -slide };
                c.point += Vector2::new(-c.normal.y, c.normal.x) * s;
            }
            g
        })
        .collect()
}
