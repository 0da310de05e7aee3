//! Bounded-force wrench resistance ("capacity"): how large an external wrench a grasp
//! resists in a given direction when the contact forces are bounded.
//!
//! An external wrench `w` is *resisted* when contact forces, each in its friction cone and
//! within the model's normal-force bound, sum (as wrenches) to `−w`. With
//! `ŵ_ib = w_ib / cos a` the primitive wrenches of [`crate::primitive_wrenches`] rescaled
//! to unit normal component, the resisted wrenches are `−P`:
//!
//! ```text
//! TotalNormal{B}:  Σ N_i ≤ B     P = B·conv(0, ŵ_11, …, ŵ_32)
//! PerFinger{F}:    N_i ≤ F       P = F·(conv(0, ŵ_11, ŵ_12) ⊕ conv(0, ŵ_21, ŵ_22) ⊕ conv(0, ŵ_31, ŵ_32))
//! capacity(û) = max{ s ≥ 0 : −s·û ∈ P }      (the ray −û from 0 leaves P at s·|û|)
//! ```
//!
//! `P = (bound / cos a)·Q` with `Q` the unit wrench space of Ferrari–Canny ε
//! ([`crate::ferrari_canny`]: L1 for the total budget, L∞ per finger), so the worst
//! direction's capacity is ε rescaled.

use nalgebra::Vector3;

use crate::facets::{Facet, Facets, Space, MAX_FACETS};
use crate::predicate::{dot3, dot3_filtered, pow2_normalised, Sign};
use crate::wrench_cone::Cone;
use crate::{
    escape_wrench, primitive_wrenches, wrench_verdict, CapacityError, Grasp, TorqueFrame, Verdict,
};

/// The relative rounding by which [`WrenchCapacity::along`] may fall below the exact
/// capacity of the stored primitive wrenches: `1e-12`.
///
/// ```text
/// along(û) ≥ (1 − CAPACITY_ROUNDING) · capacity(û)
/// ```
///
/// The derivation: the candidate used is chosen with exact signs, so its exact ratio is
/// at least the capacity; its support value and dot product are each within
/// `2⁻⁴⁴ + 2ε` relative (the exact-sign dot product of the predicate kernel), and the
/// division, the norm of the direction and the factor `bound / cos a` add about `8ε`:
/// `2·2⁻⁴⁴ + 10ε ≈ 1.2e-13`, below this bound by a factor 8.
///
/// The other side is not bounded by a constant: a candidate normal is a rounded cross
/// product, so the facet that stops the ray may be represented by a slightly tilted
/// plane, which can only overestimate; the tilt is about `ε / sin θ` (θ the angle between
/// the facet's spanning edges) and matters only for facets nearly through 0 or nearly
/// parallel to the ray. The root crate's `tests/capacity.rs` measures it against a face
/// enumeration: at most 3e-12 relative over 19,418 positive pairs per model.
pub const CAPACITY_ROUNDING: f64 = 1e-12;

/// The force model: what bounds the contact forces.
///
/// A normal force `N_i` is the component of finger `i`'s force along its inward normal;
/// the friction cone bounds the tangential part by `N_i·tan a`.
///
/// ```
/// use trigrasp_core::ForceLimit;
/// let total = ForceLimit::TotalNormal { budget: 10.0 };
/// assert_ne!(total, ForceLimit::PerFinger { limit: 10.0 });
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(tag = "model", rename_all = "snake_case"))]
pub enum ForceLimit {
    /// Σ N_i ≤ budget (total normal-force budget)
    TotalNormal {
        /// The budget `B`, a positive force.
        budget: f64,
    },
    /// N_i ≤ limit on every finger (per-finger normal-force limit)
    PerFinger {
        /// The limit `F`, a positive force.
        limit: f64,
    },
}

/// The worst direction of a grasp under a [`ForceLimit`]: the least capacity over all
/// directions, and a unit direction that has it. See [`WrenchCapacity::worst`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WorstCapacity {
    /// The least capacity (0 unless the grasp is force closure).
    pub capacity: f64,
    /// A unit external-wrench direction `û` with that capacity.
    pub direction: Vector3<f64>,
}

/// The set of wrenches a grasp resists under a [`ForceLimit`], prepared once per grasp:
/// [`along`](Self::along) then answers for any direction at the cost of a few dozen
/// floating-point dot products and exact side tests.
///
/// Coordinates are those of [`crate::primitive_wrenches`]: `(f_x, f_y, τ / scale)`, the
/// torque about `frame.reference` divided by `frame.scale`.
///
/// ```
/// use nalgebra::{Point2, Vector2, Vector3};
/// use trigrasp_core::{Contact, ForceLimit, Friction, Grasp, TorqueFrame, WrenchCapacity};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// // The paper's Fig. 8(a), torques about the trapezoid's centroid, 1:1.
/// let frame = TorqueFrame::new(Point2::new(3.0, 4.0 * h / 9.0), 1.0).unwrap();
/// let cap = WrenchCapacity::new(&g, &frame, ForceLimit::TotalNormal { budget: 2.0 })?;
/// // Pulled straight up: only the top finger holds, with its whole budget.
/// assert!((cap.along(Vector3::new(0.0, 1.0, 0.0)) - 2.0).abs() < 1e-12);
/// // ε_L1 = sin 10°, so the worst direction resists B·tan 10°.
/// let worst = cap.worst();
/// assert!((worst.capacity - 2.0 * 10f64.to_radians().tan()).abs() < 1e-12);
/// # Ok::<(), trigrasp_core::CapacityError>(())
/// ```
#[derive(Clone, Debug)]
pub struct WrenchCapacity {
    grasp: Grasp,
    frame: TorqueFrame,
    space: Space,
    /// The primitive wrenches `w_ib` in the frame.
    w: [Vector3<f64>; 6],
    /// `bound / cos a`: `P = factor·Q`.
    factor: f64,
    /// The cone of the primitive wrenches, for the exact membership test.
    cone: Cone,
    /// The candidate normals of `Q` with their support values.
    facets: Facets,
}

impl WrenchCapacity {
    /// Prepares the capacity of `grasp` under `limit`, torques in `frame`: the six
    /// primitive wrenches, whether they positively span R³ (exactly), and the candidate
    /// facet normals of the unit wrench space `Q` with their support values
    /// (20 for [`ForceLimit::TotalNormal`], 30 for [`ForceLimit::PerFinger`]; 21 more,
    /// in-plane, when the six wrenches lie exactly in one plane through 0).
    ///
    /// Edge cases: a budget or limit that is not positive and finite is
    /// [`CapacityError::BadBudget`] / [`CapacityError::BadLimit`]; a frame outside
    /// [`TorqueFrame::new`]'s range is [`CapacityError::Frame`]; a contact with a
    /// non-finite field is [`CapacityError::NonFiniteWrench`]. Grasps that are not force
    /// closure are accepted (they resist some directions).
    ///
    /// ```
    /// use nalgebra::{Point2, Vector2};
    /// use trigrasp_core::{CapacityError, Contact, ForceLimit, Friction, Grasp, TorqueFrame, WrenchCapacity};
    /// let c = |x, nx: f64| Contact::new(Point2::new(x, 0.0), Vector2::new(nx, 1.0)).unwrap();
    /// let g = Grasp::new([c(0.0, 0.0), c(1.0, 0.1), c(2.0, -0.1)], Friction::from_mu(0.3).unwrap());
    /// let frame = TorqueFrame::default();
    /// assert!(WrenchCapacity::new(&g, &frame, ForceLimit::PerFinger { limit: 5.0 }).is_ok());
    /// assert_eq!(
    ///     WrenchCapacity::new(&g, &frame, ForceLimit::TotalNormal { budget: -1.0 }).unwrap_err(),
    ///     CapacityError::BadBudget { budget: -1.0 },
    /// );
    /// ```
    pub fn new(
        grasp: &Grasp,
        frame: &TorqueFrame,
        limit: ForceLimit,
    ) -> Result<Self, CapacityError> {
        let frame = TorqueFrame::new(frame.reference, frame.scale)?;
        let (bound, space, bad) = match limit {
            ForceLimit::TotalNormal { budget } => {
                (budget, Space::Sum, CapacityError::BadBudget { budget })
            }
            ForceLimit::PerFinger { limit } => {
                (limit, Space::PerFinger, CapacityError::BadLimit { limit })
            }
        };
        let (_, cos) = grasp.friction.sin_cos();
        let factor = bound / cos;
        if !(bound.is_finite() && bound > 0.0 && factor.is_finite()) {
            return Err(bad);
        }
        let w = primitive_wrenches(grasp, frame.reference, frame.scale);
        if !w.iter().all(|x| x.iter().all(|c| c.is_finite())) {
            return Err(CapacityError::NonFiniteWrench);
        }
        Ok(Self {
            grasp: *grasp,
            frame,
            space,
            w,
            factor,
            cone: Cone::new(&w),
            facets: space.facets(&w),
        })
    }

    /// The capacity along `direction`: the largest `s ≥ 0` such that the external wrench
    /// `s·û` (`û = direction / |direction|`) is resisted.
    ///
    /// ```text
    /// d = −û:   0                                  if d is outside cone(w_ib)  (exact)
    ///           (bound/cos a) · min  h(u) / (u·d)   otherwise
    ///                          u ∈ U, u·d > 0      (sign exact)
    /// U = the candidate normals of Q, h = the support function of Q (see the module docs)
    /// ```
    ///
    /// Why the minimum is the capacity: the ray `t·d` leaves `Q` through a facet with
    /// normal `u_f`, `h(u_f) = t*·(u_f·d)`, and `u_f ∈ U`; and for **any** `u` with
    /// `u·d > 0`, `t*·d ∈ Q` gives `t*·(u·d) ≤ h(u)`. So every candidate is an upper
    /// bound, a wrongly rounded candidate cannot lower the result below the true value,
    /// and since the sign of `u·d` and the cone membership are exact, nothing but the
    /// final arithmetic can: `along(û) ≥ (1 − `[`CAPACITY_ROUNDING`]`)·capacity(û)` for the
    /// stored wrenches. (The facets of `Q` through 0 never stop the ray: `d` in the cone
    /// has `u·d ≤ 0` on them. If rounding left no candidate with `u·d > 0`, which only a
    /// nearly flat `Q` can do, the bound `h(d)/|d|` is returned.)
    ///
    /// Cost: the cone test is one exact side per supporting plane of the cone (none for
    /// force closure); then one floating-point dot product per candidate (20 or 30), the
    /// few that the filter leaves undecided (`u` nearly orthogonal to `d`) taken exactly
    /// only if their smallest possible ratio could beat the best. No allocation.
    ///
    /// Edge cases:
    /// - a zero or non-finite `direction` gives 0;
    /// - zero exactly when `−direction` is outside the closed cone of the primitive
    ///   wrenches, decided exactly (the answers of [`crate::resists`]) on `−direction`
    ///   scaled by a power of two (so on the direction as given, not on a rounded `û`),
    ///   and positive otherwise;
    /// - a direction exactly on the cone's boundary is resisted (the cone is closed), with
    ///   the positive capacity of the boundary face (up to the rounding above);
    /// - a degenerate, flat `P` (all three contacts at one point, whose torques are then
    ///   exact only about that point): directions in its plane get the capacity of the
    ///   polygon, through in-plane candidates; when rounding tilts the wrenches off the
    ///   plane, `P` is a sliver whose capacity is decided by rounding, positive only in a
    ///   wedge as thin as the rounding (use [`crate::check_grasp_range`] to keep contacts
    ///   apart).
    ///
    /// ```
    /// use nalgebra::{Point2, Vector2, Vector3};
    /// use trigrasp_core::{Contact, ForceLimit, Friction, Grasp, TorqueFrame, WrenchCapacity};
    /// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
    /// let f = Friction::from_half_angle_deg(10.0).unwrap();
    /// // Three fingers pushing up from below: not force closure.
    /// let below = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)], f);
    /// let frame = TorqueFrame::new(Point2::new(1.0, 0.5), 1.0).unwrap();
    /// let cap = WrenchCapacity::new(&below, &frame, ForceLimit::PerFinger { limit: 3.0 }).unwrap();
    /// // Pressed straight down: all three fingers push, 3 each.
    /// assert!((cap.along(Vector3::new(0.0, -1.0, 0.0)) - 9.0).abs() < 1e-12);
    /// assert!((cap.along(Vector3::new(0.0, -7.0, 0.0)) - 9.0).abs() < 1e-12);
    /// assert_eq!(cap.along(Vector3::new(0.0, 1.0, 0.0)), 0.0); // pulled up: lost
    /// assert_eq!(cap.along(Vector3::zeros()), 0.0);
    /// assert_eq!(cap.along(Vector3::new(f64::NAN, 0.0, 0.0)), 0.0);
    /// ```
    pub fn along(&self, direction: Vector3<f64>) -> f64 {
        let Some((d, _)) = pow2_normalised(-direction) else {
            return 0.0;
        };
        if !self.cone.contains(&self.w, d) {
            return 0.0;
        }
        // First pass: the candidates whose u·d the filter gives to 2⁻⁴⁴ (sign exact);
        // the others (u nearly orthogonal to d) wait.
        let mut best = f64::INFINITY;
        let mut pending = [(0usize, 0.0); MAX_FACETS];
        let mut waiting = 0;
        let facets = self.facets.as_slice();
        for (k, f) in facets.iter().enumerate() {
            match dot3_filtered(f.normal, d) {
                Ok((sign, p)) => best = best.min(self.ratio(f, sign, p)),
                Err(reach) => {
                    pending[waiting] = (k, reach);
                    waiting += 1;
                }
            }
        }
        // Second pass: a waiting candidate can only matter if even the smallest ratio its
        // bound allows, h / reach (reach ≥ |u·d|), is below the best so far; then its u·d
        // is taken exactly.
        for &(k, reach) in &pending[..waiting] {
            let f = &facets[k];
            // A support that is not accurate may be anything down to 0.
            let least = |h: f64, accurate: bool| if accurate { h } else { 0.0 };
            let h = least(f.plus, f.accurate[0]).min(least(f.minus, f.accurate[1]));
            if h * (1.0 - SKIP_MARGIN) >= best * reach {
                continue;
            }
            let (sign, p) = dot3(f.normal, d);
            best = best.min(self.ratio(f, sign, p));
        }
        let len = d.norm();
        if !best.is_finite() {
            best = self.space.support(&self.w, d) / (len * len);
        }
        self.factor * (best * len)
    }

    /// `h(±u) / |u·d|` for the side of `u` that `d` is on (`p = u·d` with its exact
    /// sign), the support accurate; infinite (no bound) when `u·d = 0`.
    #[inline]
    fn ratio(&self, f: &Facet, sign: Sign, p: f64) -> f64 {
        match sign {
            Sign::Zero => f64::INFINITY,
            _ => self.space.side_support(&self.w, f, sign) / p.abs(),
        }
    }

    /// The direction of least capacity, and that capacity.
    ///
    /// For a force-closure grasp (by the exact test, [`crate::wrench_verdict`]) this is
    /// the bounded-force analogue of Ferrari–Canny ε, and exactly a rescaling of it, in the
    /// same frame:
    ///
    /// ```text
    /// TotalNormal{B}.worst().capacity = B·ε_L1 / cos a
    /// PerFinger{F}.worst().capacity   = F·ε_L∞ / cos a
    /// min over unit d of max{t : t·d ∈ Q} = the radius of the largest ball in Q
    ///                                     = min over u ∈ U of h(u) = ε   (at u*)
    /// direction = −u*   (the ray d = u* meets the ball where it touches the facet)
    /// ```
    ///
    /// Edge cases: a grasp that is not force closure has capacity 0, and the direction is
    /// [`crate::escape_wrench`]'s (a unit wrench that provably is not resisted, so
    /// `along(direction) == 0`); when that finds none, the first candidate direction
    /// `−u` that provably is not resisted; when none is (the exact test says "not force
    /// closure" while the wrenches in this frame positively span R³ by rounding), the
    /// least-support direction `−u*`, whose [`along`](Self::along) is then positive but
    /// at the level of that rounding.
    ///
    /// ```
    /// use nalgebra::{Point2, Vector2};
    /// use trigrasp_core::{Contact, ForceLimit, Friction, Grasp, TorqueFrame, WrenchCapacity};
    /// let h = 3.0 * 3f64.sqrt() / 2.0;
    /// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
    /// let f = Friction::from_half_angle_deg(10.0).unwrap();
    /// let fig8a = Grasp::new([c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)], f);
    /// let frame = TorqueFrame::new(Point2::new(3.0, 4.0 * h / 9.0), 1.0).unwrap();
    /// let per = WrenchCapacity::new(&fig8a, &frame, ForceLimit::PerFinger { limit: 1.0 }).unwrap();
    /// let worst = per.worst();
    /// // ε_L∞ = 2 sin 10° cos 10°: each finger's limit, rescaled, gives 2 sin 10°.
    /// assert!((worst.capacity - 2.0 * 10f64.to_radians().sin()).abs() < 1e-12);
    /// assert!((per.along(worst.direction) - worst.capacity).abs() < 1e-12);
    /// assert!((worst.direction.norm() - 1.0).abs() < 1e-15);
    ///
    /// let below = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)], f);
    /// let cap = WrenchCapacity::new(&below, &frame, ForceLimit::PerFinger { limit: 1.0 }).unwrap();
    /// assert_eq!(cap.worst().capacity, 0.0);
    /// assert_eq!(cap.along(cap.worst().direction), 0.0);
    /// ```
    pub fn worst(&self) -> WorstCapacity {
        let least = self
            .facets
            .as_slice()
            .iter()
            .flat_map(|f| {
                let h = |sign| self.space.side_support(&self.w, f, sign);
                [
                    (h(Sign::Positive), f.normal),
                    (h(Sign::Negative), -f.normal),
                ]
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if wrench_verdict(&self.grasp) == Verdict::ForceClosure {
            if let Some((h, u)) = least.filter(|(h, _)| h.is_finite()) {
                return WorstCapacity {
                    capacity: self.factor * h,
                    direction: -u,
                };
            }
        }
        let unresisted = || {
            self.facets
                .as_slice()
                .iter()
                .flat_map(|f| [f.normal, -f.normal])
                .find(|&u| !self.cone.contains(&self.w, u))
                .map(|u| -u)
        };
        let direction = escape_wrench(&self.grasp, self.frame.reference, self.frame.scale)
            .or_else(unresisted)
            .or(least.map(|(_, u)| -u))
            .unwrap_or_else(|| -self.w[0] / self.w[0].norm());
        WorstCapacity {
            capacity: 0.0,
            direction,
        }
    }
}

/// The relative margin by which a waiting candidate's smallest possible ratio must clear
/// the best one to be skipped: it covers the rounding of that bound itself.
const SKIP_MARGIN: f64 = 1e-9;
