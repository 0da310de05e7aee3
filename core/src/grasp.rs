//! A three-finger grasp.

use crate::{cross_sign, Contact, Friction, FrictionCone, Sign};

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
        let [a, b, c] = &self.contacts;
        let f = &self.friction;
        [
            FrictionCone::new(a, f),
            FrictionCone::new(b, f),
            FrictionCone::new(c, f),
        ]
    }

    /// The same grasp with another friction.
    pub fn with_friction(&self, friction: Friction) -> Self {
        Self { friction, ..*self }
    }

    /// Whether the six cone-edge directions positively span the plane, decided exactly.
    ///
    /// This is a necessary condition for force closure (Proposition 2 of the paper): if
    /// every edge lies in one closed half-plane, no positive combination of contact forces
    /// sums to zero with all of them non-zero. The paper's method does not check it, which
    /// is one of the two ways it can call a grasp force closure wrongly.
    ///
    /// ```text
    /// span ⇔ for every edge e_k there are edges strictly on both sides of it:
    ///        ∃ j: e_k × e_j > 0  and  ∃ j': e_k × e_j' < 0
    /// ```
    /// (if all edges lie in a closed half-plane, an extreme edge of their cone has every
    /// other edge on one closed side; conversely such an edge exhibits the half-plane.)
    ///
    /// Edge cases: antipodal edges alone (a line) do not span the plane.
    ///
    /// ```
    /// use nalgebra::{Point2, Vector2};
    /// use trigrasp_core::{Contact, Friction, Grasp};
    /// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
    /// let f = Friction::from_half_angle_deg(10.0).unwrap();
    /// let fig8a = Grasp::new([c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, 2.6, 0.0, -1.0)], f);
    /// assert!(fig8a.edges_span_plane());
    /// let same_side = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.1, 1.0), c(2.0, 0.0, -0.1, 1.0)], f);
    /// assert!(!same_side.edges_span_plane());
    /// ```
    pub fn edges_span_plane(&self) -> bool {
        let edges = self.cones().map(|c| c.edges.map(|e| e.dir));
        let edges = edges.as_flattened();
        edges.iter().all(|&k| {
            let signs = edges.iter().map(|&j| cross_sign(k, j));
            let (mut left, mut right) = (false, false);
            for s in signs {
                left |= s == Sign::Positive;
                right |= s == Sign::Negative;
            }
            left && right
        })
    }
}
