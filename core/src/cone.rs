//! Friction cones and their edges.

use nalgebra::{Point2, Vector2};

use crate::predicate::{side, Sign};
use crate::{Contact, Friction};

/// One bounding edge of a friction cone: a unit direction, and, once disposition H has
/// moved it onto the line from its contact to another contact, the index of that contact.
///
/// The tag makes ties exact by construction: an edge moved onto the line `C_j C_k` has
/// moment exactly zero about `C_k`, whatever the rounding of its stored direction.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ConeEdge {
    /// Unit direction of the edge.
    pub dir: Vector2<f64>,
    /// `Some(k)` when the edge lies on the line through its own contact and contact `k`.
    pub along: Option<usize>,
}

/// A friction cone at a contact, bounded by two edges in counter-clockwise order.
///
/// ```text
/// e1 = R(−a)·n,   e2 = R(+a)·n,   cone = { λ1·e1 + λ2·e2 : λ1, λ2 ≥ 0 }
/// ```
///
/// After disposition H the edges may have been moved inwards (see
/// [`crate::dispose`]); they stay in counter-clockwise order, and the cone may shrink to
/// a single ray (both edges equal).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{Contact, Friction, FrictionCone};
/// let c = Contact::new(Point2::origin(), Vector2::y())?;
/// let cone = FrictionCone::new(&c, &Friction::from_half_angle_deg(45.0).unwrap());
/// let s = std::f64::consts::FRAC_1_SQRT_2;
/// assert!((cone.edges[0].dir - Vector2::new(s, s)).norm() < 1e-15);
/// assert!((cone.edges[1].dir - Vector2::new(-s, s)).norm() < 1e-15);
/// # Ok::<(), trigrasp_core::ContactError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FrictionCone {
    /// The apex: the contact point.
    pub apex: Point2<f64>,
    /// `[e1, e2]`, counter-clockwise.
    pub edges: [ConeEdge; 2],
}

impl FrictionCone {
    /// The untrimmed cone of half-angle `a` about the contact's inward normal.
    pub fn new(contact: &Contact, friction: &Friction) -> Self {
        let (s, c) = friction.sin_cos();
        let n = contact.normal;
        let rot = |s: f64| {
            let (x, y) = rotated(n.x, n.y, c, s);
            Vector2::new(x, y)
        };
        let edge = |dir| ConeEdge { dir, along: None };
        Self {
            apex: contact.point,
            edges: [edge(rot(-s)), edge(rot(s))],
        }
    }

    /// Sign of the moment about `pivot` of edge `b` acting at this cone's apex: the sign
    /// of `(apex − pivot) × e_b`, exactly zero when the edge is tagged as lying on the line
    /// to the contact with index `pivot_index`. For an edge moved by disposition H this
    /// signs its stored (rounded) unit direction; the paper's test itself signs the exact
    /// difference of the two contacts instead (`docs/spec.md` §2.2).
    pub fn moment_sign(&self, b: usize, pivot: Point2<f64>, pivot_index: usize) -> Sign {
        let e = self.edges[b];
        if e.along == Some(pivot_index) {
            return Sign::Zero;
        }
        side(self.apex, pivot, e.dir)
    }

    /// Whether both edges are the same ray.
    pub fn is_ray(&self) -> bool {
        self.edges[0].dir == self.edges[1].dir
    }
}

/// `R(θ)·n` for `cos θ = cos`, `sin θ = sin`: a cone edge from its normal, as
/// [`FrictionCone::new`] and the batch path's lanes both compute it (one formula, so the
/// same bits).
///
/// ```text
/// R(θ)·n = (n.x·cos − n.y·sin, n.x·sin + n.y·cos)
/// ```
#[inline(always)]
pub(crate) fn rotated(nx: f64, ny: f64, cos: f64, sin: f64) -> (f64, f64) {
    (nx * cos - ny * sin, nx * sin + ny * cos)
}
