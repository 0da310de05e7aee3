//! Random grasps: contacts uniform by arc length, one random stream per grasp, the
//! draws of `sample`, `sweep`, `validate`, `calibrate`, `bench`, `render` and the families.

use trigrasp_core::{Contact, Friction, Grasp, Polygon};

use super::{GraspRng, StreamKey};

/// A contact drawn uniformly by arc length on the polygon's boundary. Vertices (where
/// the normal is undefined) are never returned: a draw that lands exactly on one is
/// drawn again.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp::{grasps::random_contact, grasps::GraspRng};
/// use trigrasp_core::Polygon;
/// let sq = Polygon::new(vec![
///     Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(1.0, 1.0), Point2::new(0.0, 1.0),
/// ]).unwrap();
/// let c = random_contact(&sq, &mut GraspRng::new(1, 0));
/// assert!(sq.contact_at_point(c.point).is_ok());
/// ```
pub fn random_contact(polygon: &Polygon, rng: &mut GraspRng) -> Contact {
    loop {
        if let Ok(c) = polygon.contact_at_arc(rng.uniform() * polygon.perimeter()) {
            return c;
        }
    }
}

/// Grasp number `index` of a campaign: three independent uniform contacts, from the
/// grasp's own random stream.
///
/// ```
/// use trigrasp::grasps::random_grasp;
/// use trigrasp_core::{paper_trapezoid, Friction};
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// let g = random_grasp(&paper_trapezoid(), f, 3, 9);
/// // Grasp 9 of seed 3, on every machine: its third contact is on the bottom edge.
/// assert_eq!((g.contacts[2].point.x, g.contacts[2].point.y), (4.092680294311879, 0.0));
/// assert_eq!(g.friction, f);
/// assert_ne!(g, random_grasp(&paper_trapezoid(), f, 3, 10)); // another index
/// ```
pub fn random_grasp(polygon: &Polygon, friction: Friction, seed: u64, index: u64) -> Grasp {
    random_grasp_keyed(polygon, friction, &StreamKey::new(seed), index)
}

/// [`random_grasp`] with the campaign's key derived once ([`StreamKey::new`]`(seed)`):
/// the same grasp, cheaper when drawing many.
///
/// ```
/// use trigrasp::grasps::{random_grasp, random_grasp_keyed, StreamKey};
/// use trigrasp_core::paper_trapezoid;
/// use trigrasp_core::Friction;
/// let (p, f) = (paper_trapezoid(), Friction::from_half_angle_deg(10.0).unwrap());
/// let g = random_grasp_keyed(&p, f, &StreamKey::new(3), 9);
/// // Grasp 9 of seed 3: on the top edge, the right leg and the bottom edge.
/// let at = |i: usize| (g.contacts[i].point.x, g.contacts[i].point.y);
/// assert_eq!(at(0), (3.2964802721854145, 2.598076211353316));
/// assert_eq!(at(1), (5.159786919610552, 1.455291744418479));
/// assert_eq!(at(2), (4.092680294311879, 0.0));
/// // The key derived once or per grasp ([`random_grasp`]): the same stream.
/// assert_eq!(random_grasp(&p, f, 3, 9).contacts[0].point.x, 3.2964802721854145);
/// ```
pub fn random_grasp_keyed(
    polygon: &Polygon,
    friction: Friction,
    key: &StreamKey,
    index: u64,
) -> Grasp {
    let mut rng = GraspRng::with_key(key, index);
    let contacts = [(); 3].map(|_| random_contact(polygon, &mut rng));
    Grasp::new(contacts, friction)
}
