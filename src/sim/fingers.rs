//! Where the fingers go: the object's size ρ, each finger ball placed on its contact
//! normal, and the force a finger exerts as the solver reports it.

use nalgebra::{Point2, Vector2};
use trigrasp_core::{Grasp, Polygon};

use super::SimConfig;

/// The characteristic length `ρ` of a polygon: the largest distance from its area
/// centroid to a vertex. Every length of [`SimConfig`] is relative to it, and torques are
/// divided by it to compare them with forces.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::Polygon;
/// let sq = Polygon::new(vec![
///     Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), Point2::new(2.0, 2.0), Point2::new(0.0, 2.0),
/// ]).unwrap();
/// assert!((trigrasp::sim::characteristic_length(&sq) - 2f64.sqrt()).abs() < 1e-15);
/// ```
pub fn characteristic_length(polygon: &Polygon) -> f64 {
    let c = polygon.centroid();
    polygon
        .vertices()
        .iter()
        .map(|v| (v - c).norm())
        .fold(0.0, f64::max)
}

/// Where a finger ball sits, and how close it comes to any other feature of the object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FingerPlacement {
    /// The ball's centre (world frame) when it just touches the contact: `C − r·n`.
    pub centre: Point2<f64>,
    /// The intended inward normal: the finger's joint axis.
    pub normal: Vector2<f64>,
    /// The smallest gap between the ball and any other edge, or between the contact and
    /// the ends of its own edge less the hold tolerance, relative to `ρ`; at most 0 means
    /// an extra contact, or the contact sliding off its edge, is possible.
    pub clearance: f64,
    /// Whether the ball, touching its contact, already touches another edge of the object
    /// (at a reflex vertex, or across a thin part): then the simulated grasp has more
    /// contacts than the analysed one, and is not simulated.
    pub touches_another_edge: bool,
}

/// Places the three finger balls of a grasp, touching their contacts, and measures
/// their clearance.
///
/// ```text
/// centre_i = C_i − r·n_i
/// clearance_i = min( min over other edges e of dist(centre_i, e) − r,
///                    dist(C_i, ends of its own edge) − hold_tolerance·ρ ) / ρ
/// touches another edge ⇔ min over other edges e of dist(centre_i, e) ≤ r
/// ```
///
/// The own edge is the edge nearest to the contact whose inward normal is the contact's.
pub fn place_fingers(polygon: &Polygon, grasp: &Grasp, config: &SimConfig) -> [FingerPlacement; 3] {
    let rho = characteristic_length(polygon);
    let r = config.finger_radius * rho;
    grasp.contacts.map(|c| {
        let centre = c.point - c.normal * r;
        let own = (0..polygon.len())
            .filter(|&i| polygon.inward_normal(i).dot(&c.normal) > 1.0 - 1e-9)
            .min_by(|&i, &j| {
                let (a, b) = polygon.edge(i);
                let (p, q) = polygon.edge(j);
                segment_distance(c.point, a, b).total_cmp(&segment_distance(c.point, p, q))
            });
        let slide = config.hold_tolerance * rho;
        let (mut ends, mut others) = (f64::INFINITY, f64::INFINITY);
        for i in 0..polygon.len() {
            let (a, b) = polygon.edge(i);
            if Some(i) == own {
                ends = ends.min((c.point - a).norm().min((c.point - b).norm()) - slide);
            } else {
                others = others.min(segment_distance(centre, a, b) - r);
            }
        }
        FingerPlacement {
            centre,
            normal: c.normal,
            clearance: ends.min(others) / rho,
            touches_another_edge: others <= 0.0,
        }
    })
}

fn segment_distance(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let d = b - a;
    let t = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
    (p - (a + d * t)).norm()
}

/// The force one finger exerts on the object during the last step, read back from the
/// solver's impulses: `force = impulse / dt`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FingerForce {
    /// Normal force (along the solver's contact normal, into the object), ≥ 0.
    pub normal: f64,
    /// Tangential (friction) force, signed along the normal turned by +90°.
    pub tangent: f64,
    /// Touching contact manifolds of this finger whose normal is more than
    /// [`EXTRA_CONTACT_ANGLE`](super::EXTRA_CONTACT_ANGLE) from the intended one
    /// (speculative contacts across a gap, with no impulse, are not counted).
    pub extra_contacts: u32,
}

impl FingerForce {
    /// `|tangent| / (mu · normal)`: at most 1 inside the friction cone; 0 for no force.
    pub fn cone_ratio(&self, mu: f64) -> f64 {
        if self.normal > 0.0 {
            self.tangent.abs() / (mu * self.normal)
        } else if self.tangent == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }
}
