//! A three-finger grasp.

use crate::{Contact, Friction, FrictionCone};

/// Three point contacts with Coulomb friction: the input of both force-closure tests.
///
/// Edge cases: coincident contacts and contacts with parallel normals are allowed; the
/// tests decide what they mean.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, 2.598, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// assert_eq!(g.cones()[2].apex, Point2::new(3.0, 2.598));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Grasp {
    /// The three contacts (finger order matters to no verdict).
    pub contacts: [Contact; 3],
    /// The friction at every contact.
    pub friction: Friction,
}

impl Grasp {
    /// A grasp from its contacts and friction.
    pub fn new(contacts: [Contact; 3], friction: Friction) -> Self {
        Self { contacts, friction }
    }

    /// The three untrimmed friction cones.
    pub fn cones(&self) -> [FrictionCone; 3] {
        self.contacts.map(|c| FrictionCone::new(&c, &self.friction))
    }

    /// The same grasp with another friction.
    pub fn with_friction(&self, friction: Friction) -> Self {
        Self { friction, ..*self }
    }
}
