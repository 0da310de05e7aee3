//! The noise model of `p_fc` (robustness to placement and friction error): where a
//! contact is on the boundary, how it slides, and one perturbed grasp.
//!
//! ```text
//! contact i:   s_i' = s_i + δ_i   (arc length),   δ_i ~ U[−w, w],   w = √3 · σ · ρ
//! friction:    a'   = clamp(a + η, MIN_PERTURBED_HALF_ANGLE_DEG, MAX_…),   η ~ U[−w_a, w_a],
//!              w_a = √3 · σ_a                                        (degrees)
//! p_fc = P(the exact test says force closure at the perturbed grasp)
//! ```
//!
//! Each uniform has standard deviation `w / √3`, so `σ·ρ` and `σ_a` are the standard
//! deviations. The support is bounded, which makes `p_fc = 1` provable (see
//! [`crate::support_certified`]). The three `δ_i` and `η` are independent.

use nalgebra::Point2;

use crate::{Contact, Friction, Grasp, Polygon, BOUNDARY_TOLERANCE};

/// `√3`: a uniform on `[−√3·σ, √3·σ]` has standard deviation `σ`.
pub const UNIFORM_SD_TO_HALF_WIDTH: f64 = 1.732_050_807_568_877_2;

/// The smallest perturbed half-angle, degrees: a friction error that would take the
/// half-angle to 0° or below is clamped here (a cone of 0° is no friction cone).
pub const MIN_PERTURBED_HALF_ANGLE_DEG: f64 = 1e-3;

/// The largest perturbed half-angle, degrees: an error taking it to 90° or beyond is
/// clamped here (a cone of 90° is unbounded).
pub const MAX_PERTURBED_HALF_ANGLE_DEG: f64 = 90.0 - 1e-3;

/// The noise of [`crate::robust_fc`], as the half-widths of its uniform distributions.
///
/// ```
/// use trigrasp_core::Perturbation;
/// let p = Perturbation::from_sds(0.01, 2.0);
/// assert!((p.placement_half_width - 0.01 * 3f64.sqrt()).abs() < 1e-15);
/// assert!(!p.is_zero() && Perturbation::default().is_zero());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Perturbation {
    /// `w`: each contact moves by arc length `δ ~ U[−w, w]` (a length, ≥ 0).
    pub placement_half_width: f64,
    /// `w_a`: the half-angle moves by `η ~ U[−w_a, w_a]` degrees (≥ 0).
    pub friction_half_width_deg: f64,
}

impl Perturbation {
    /// The uniforms with standard deviations `placement_sd` (a length) and
    /// `friction_sd_deg` (degrees).
    pub fn from_sds(placement_sd: f64, friction_sd_deg: f64) -> Self {
        Self {
            placement_half_width: UNIFORM_SD_TO_HALF_WIDTH * placement_sd,
            friction_half_width_deg: UNIFORM_SD_TO_HALF_WIDTH * friction_sd_deg,
        }
    }

    /// Whether there is no noise at all (every perturbed grasp is the grasp itself).
    pub fn is_zero(&self) -> bool {
        self.placement_half_width == 0.0 && self.friction_half_width_deg == 0.0
    }

    /// The perturbed half-angle for a uniform draw `v ∈ [0, 1)`: `a + w_a·(2v − 1)`,
    /// clamped to [[`MIN_PERTURBED_HALF_ANGLE_DEG`], [`MAX_PERTURBED_HALF_ANGLE_DEG`]].
    /// Monotone in `v`, so `v = 0` gives the support's lower end exactly.
    ///
    /// ```
    /// use trigrasp_core::Perturbation;
    /// let p = Perturbation { placement_half_width: 0.0, friction_half_width_deg: 2.0 };
    /// assert_eq!(p.half_angle_deg(10.0, 0.0), 8.0);
    /// assert_eq!(p.half_angle_deg(1.0, 0.0), trigrasp_core::MIN_PERTURBED_HALF_ANGLE_DEG);
    /// // Both ends of the clamp are valid frictions, so no draw keeps the unperturbed one.
    /// use trigrasp_core::Friction;
    /// let wide = Perturbation { placement_half_width: 0.0, friction_half_width_deg: 5.0 };
    /// for (a, v) in [(89.0, 0.999_999), (1.0, 0.0)] {
    ///     assert!(Friction::from_half_angle_deg(wide.half_angle_deg(a, v)).is_ok());
    /// }
    /// ```
    pub fn half_angle_deg(&self, a_deg: f64, v: f64) -> f64 {
        (a_deg + self.friction_half_width_deg * (2.0 * v - 1.0))
            .clamp(MIN_PERTURBED_HALF_ANGLE_DEG, MAX_PERTURBED_HALF_ANGLE_DEG)
    }
}

/// Where a contact is on the boundary: edge `edge` (vertex `edge` to `edge + 1`) at
/// parameter `u ∈ [0, 1]` (`point = a + u·(b − a)`).
///
/// ```
/// use trigrasp_core::{slide, BoundaryPosition, paper_trapezoid};
/// let t = paper_trapezoid();
/// let c = slide(&t, BoundaryPosition { edge: 0, u: 0.25 }, 0.0); // a quarter along the bottom
/// assert_eq!(c.point.x, 1.5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryPosition {
    /// The edge, 0-based.
    pub edge: usize,
    /// The parameter along it.
    pub u: f64,
}

/// The position of `point` on the nearest edge (the projection, clamped to the edge), or
/// `None` when it is farther than [`BOUNDARY_TOLERANCE`] × [`Polygon::extent`] from the
/// boundary or not finite. The parameter is computed as the contact regions compute it,
/// so a box of [`crate::EdgeGrasp`] parameters and a perturbed position agree bit for bit.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::{boundary_position, Polygon};
/// let sq = Polygon::new(vec![
///     Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), Point2::new(2.0, 2.0), Point2::new(0.0, 2.0),
/// ]).unwrap();
/// let b = boundary_position(&sq, Point2::new(2.0, 0.5)).unwrap();
/// assert_eq!((b.edge, b.u), (1, 0.25));
/// assert!(boundary_position(&sq, Point2::new(1.0, 1.0)).is_none());
/// ```
pub fn boundary_position(polygon: &Polygon, point: Point2<f64>) -> Option<BoundaryPosition> {
    if !(point.x.is_finite() && point.y.is_finite()) {
        return None;
    }
    let (mut best, mut best_distance) = (None, f64::INFINITY);
    for i in 0..polygon.len() {
        let (a, b) = polygon.edge(i);
        let d = b - a;
        let p = point - a;
        let u = (p.dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        let distance = (p - d * u).norm();
        if distance < best_distance {
            (best, best_distance) = (Some(BoundaryPosition { edge: i, u }), distance);
        }
    }
    best.filter(|_| best_distance <= BOUNDARY_TOLERANCE * polygon.extent())
}

/// The contact reached from `from` by moving `delta` along the boundary (positive:
/// counter-clockwise, the edges' direction), with the inward normal of the edge it ends
/// on.
///
/// ```text
/// u' = u + delta / |b − a|        on the own edge while 0 ≤ u' ≤ 1 (ends included)
/// ```
///
/// beyond an end it continues on the next (or previous) edge, as many edges as it takes;
/// `delta` is first reduced modulo the perimeter. A contact stopping exactly at a vertex
/// keeps the normal of the edge it arrived along.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{slide, BoundaryPosition, Polygon};
/// let sq = Polygon::new(vec![
///     Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), Point2::new(2.0, 2.0), Point2::new(0.0, 2.0),
/// ]).unwrap();
/// let c = slide(&sq, BoundaryPosition { edge: 0, u: 0.5 }, 1.5); // past vertex 1
/// assert_eq!(c.point, Point2::new(2.0, 0.5));
/// assert_eq!(c.normal, Vector2::new(-1.0, 0.0));
/// let back = slide(&sq, BoundaryPosition { edge: 0, u: 0.5 }, -1.5); // past vertex 0
/// assert_eq!(back.point, Point2::new(0.0, 0.5));
/// ```
pub fn slide(polygon: &Polygon, from: BoundaryPosition, delta: f64) -> Contact {
    let n = polygon.len();
    let at = |e: usize, u: f64| {
        let (a, b) = polygon.edge(e);
        Contact {
            point: a + (b - a) * u,
            normal: polygon.inward_normal(e),
        }
    };
    let length = |e: usize| {
        let (a, b) = polygon.edge(e);
        (b - a).norm()
    };
    let delta = delta % polygon.perimeter();
    let mut e = from.edge % n;
    let u = from.u + delta / length(e);
    if (0.0..=1.0).contains(&u) {
        return at(e, u);
    }
    // The length still to go beyond the edge's end (> 0) or before its start (< 0).
    let mut rest = if u > 1.0 {
        (u - 1.0) * length(e)
    } else {
        u * length(e)
    };
    // |delta| < perimeter: at most one lap, plus one edge for rounding.
    for _ in 0..=n + 1 {
        if rest > 0.0 {
            e = (e + 1) % n;
            let l = length(e);
            if rest <= l {
                return at(e, rest / l);
            }
            rest -= l;
        } else {
            e = (e + n - 1) % n;
            let l = length(e);
            if -rest <= l {
                return at(e, 1.0 + rest / l);
            }
            rest += l;
        }
    }
    at(e, if rest > 0.0 { 1.0 } else { 0.0 })
}

/// The grasp perturbed by one draw `v` of four uniforms in `[0, 1)`: contact `i` moved by
/// `δ_i = w·(2v_i − 1)` along the boundary from `positions[i]` ([`slide`]), the
/// half-angle by [`Perturbation::half_angle_deg`]`(a, v_3)`.
///
/// Edge cases: with `w = 0` the contacts are the grasp's own, exactly; with `w_a = 0` the
/// friction is the grasp's own. So with no noise the perturbed grasp is the grasp.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::{boundary_position, perturbed_grasp, Friction, Grasp, Perturbation, Polygon};
/// let sq = Polygon::new(vec![
///     Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), Point2::new(2.0, 2.0), Point2::new(0.0, 2.0),
/// ]).unwrap();
/// let at = |x, y| sq.contact_at_point(Point2::new(x, y)).unwrap();
/// let g = Grasp::new([at(1.0, 0.0), at(2.0, 1.0), at(0.0, 1.5)], Friction::from_half_angle_deg(20.0).unwrap());
/// let pos = g.contacts.map(|c| boundary_position(&sq, c.point).unwrap());
/// assert_eq!(perturbed_grasp(&sq, &g, &pos, &Perturbation::default(), [0.9; 4]), g);
/// let p = Perturbation { placement_half_width: 0.2, friction_half_width_deg: 0.0 };
/// let moved = perturbed_grasp(&sq, &g, &pos, &p, [1.0, 0.5, 0.0, 0.3]);
/// assert_eq!(moved.contacts[0].point, Point2::new(1.2, 0.0));
/// ```
pub fn perturbed_grasp(
    polygon: &Polygon,
    grasp: &Grasp,
    positions: &[BoundaryPosition; 3],
    noise: &Perturbation,
    v: [f64; 4],
) -> Grasp {
    let mut g = *grasp;
    let w = noise.placement_half_width;
    if w != 0.0 {
        for (i, c) in g.contacts.iter_mut().enumerate() {
            *c = slide(polygon, positions[i], w * (2.0 * v[i] - 1.0));
        }
    }
    if noise.friction_half_width_deg != 0.0 {
        let a = noise.half_angle_deg(grasp.friction.half_angle_deg(), v[3]);
        if let Ok(f) = Friction::from_half_angle_deg(a) {
            g.friction = f;
        }
    }
    g
}
