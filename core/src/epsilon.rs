//! Ferrari–Canny ε: the largest origin-centred ball in the grasp wrench space, L1 and L∞.

use nalgebra::{Point2, Vector3};

use crate::{primitive_wrenches, wrench_verdict, Grasp, TorqueFrameError, Verdict};

/// Where torques are taken and what divides them: `τ = ((C − reference) × f) / scale`.
///
/// `scale` is a length: with scale 1 (the paper's Fig. 9, "1:1") a unit torque weighs as
/// much as a unit force.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::TorqueFrame;
/// assert!(TorqueFrame::new(Point2::new(3.0, 1.0), 2.0).is_ok());
/// assert!(TorqueFrame::new(Point2::origin(), 0.0).is_err());
/// assert_eq!(TorqueFrame::default().scale, 1.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TorqueFrame {
    /// The torque reference point.
    pub reference: Point2<f64>,
    /// The torque divisor, a positive length.
    pub scale: f64,
}

impl Default for TorqueFrame {
    /// The origin, scale 1.
    fn default() -> Self {
        Self {
            reference: Point2::origin(),
            scale: 1.0,
        }
    }
}

impl TorqueFrame {
    /// A validated frame: reference within [`crate::MAX_COORDINATE`], scale in
    /// [[`crate::MIN_EXTENT`], [`crate::MAX_COORDINATE`]].
    pub fn new(reference: Point2<f64>, scale: f64) -> Result<Self, TorqueFrameError> {
        if !(reference.x.is_finite() && reference.y.is_finite()) {
            return Err(TorqueFrameError::NonFiniteReference);
        }
        if !(crate::coordinate_in_range(reference.x) && crate::coordinate_in_range(reference.y)) {
            return Err(TorqueFrameError::ReferenceOutOfRange);
        }
        if !(scale.is_finite() && (crate::MIN_EXTENT..=crate::MAX_COORDINATE).contains(&scale)) {
            return Err(TorqueFrameError::BadScale { scale });
        }
        Ok(Self { reference, scale })
    }
}

/// Both Ferrari–Canny measures of a grasp.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Epsilon {
    /// L1: the finger forces' edge components sum to at most 1, `conv{w_ib}`.
    pub l1: f64,
    /// L∞: each finger's edge components sum to at most 1,
    /// `conv{0, w_11, w_12} ⊕ … ⊕ conv{0, w_31, w_32}`.
    pub linf: f64,
}

/// The Ferrari–Canny measures: the radius of the largest origin-centred ball inside the
/// grasp wrench space, built from unit cone-edge forces, with torques in `torque`.
///
/// ```text
/// ε = min over unit u of h(u),  h the support function of the wrench space P:
///   L1:  P = conv{w_ib}                      h(u) = max_ib u·w_ib
///   L∞:  P = ⊕_i conv{0, w_i1, w_i2}         h(u) = Σ_i max(0, u·w_i1, u·w_i2)
/// ```
///
/// When the origin is inside P the minimum of h over the unit sphere is attained at the
/// outer normal of a facet of P, and h(u) ≥ ε for every other u. So ε is the minimum of h
/// over a finite set of candidate normals that contains every facet normal:
/// - L1: ±(w_b − w_a) × (w_c − w_a) for the 20 triples of wrenches;
/// - L∞ (facets of a Minkowski sum of triangles): ±(w_i1 × w_i2) for each finger, and
///   ±(g × g') for an edge g of one finger's triangle and g' of another's, the edges
///   being w_i1, w_i2 and w_i2 − w_i1.
///
/// No side test is needed; a wrongly rounded candidate can only raise its h(u), never
/// lower the minimum below ε.
///
/// Edge cases: both are 0 unless the exact test says force closure, and then both are
/// **positive**: ε is computed in floating point, and where its rounded value is not
/// positive (the true ε, positive since the verdict is exact, is then below the
/// rounding of the computation, about `1e-16` of the wrenches' size) it is reported as
/// [`EPSILON_BELOW_ROUNDING`]. ε depends on the reference point and the scale, while the
/// verdict does not. ε is invariant under rigid motion when the reference moves with
/// the grasp.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{ferrari_canny, Contact, Friction, Grasp, TorqueFrame};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// // The paper's Fig. 8(a), torque about the trapezoid's centroid, 1:1: ε = sin 10°.
/// let frame = TorqueFrame::new(Point2::new(3.0, 4.0 * h / 9.0), 1.0).unwrap();
/// let e = ferrari_canny(&g, &frame);
/// assert!((e.l1 - 10f64.to_radians().sin()).abs() < 1e-12);
/// ```
pub fn ferrari_canny(grasp: &Grasp, torque: &TorqueFrame) -> Epsilon {
    ferrari_canny_with_verdict(grasp, torque, wrench_verdict(grasp))
}

/// [`ferrari_canny`] for a caller that has already run the exact test: `verdict` must be
/// the exact test's verdict on `grasp` (from [`crate::wrench_verdict`] or
/// [`crate::wrench_test`]), so that it is not computed twice.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::*;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// // The paper's Fig. 8(a) about the trapezoid's centroid: ε = sin 10°.
/// let frame = TorqueFrame::new(Point2::new(3.0, 4.0 * h / 9.0), 1.0).unwrap();
/// let v = wrench_test(&g).verdict;
/// assert_eq!(v, Verdict::ForceClosure);
/// let e = ferrari_canny_with_verdict(&g, &frame, v);
/// assert!((e.l1 - 10f64.to_radians().sin()).abs() < 1e-12);
/// // A verdict other than force closure means no ball: ε = 0, nothing computed.
/// assert_eq!(ferrari_canny_with_verdict(&g, &frame, Verdict::None).l1, 0.0);
/// ```
pub fn ferrari_canny_with_verdict(
    grasp: &Grasp,
    torque: &TorqueFrame,
    verdict: Verdict,
) -> Epsilon {
    if verdict != Verdict::ForceClosure {
        return Epsilon::default();
    }
    let w = primitive_wrenches(grasp, torque.reference, torque.scale);
    let positive = |e: f64| if e > 0.0 { e } else { EPSILON_BELOW_ROUNDING };
    Epsilon {
        l1: positive(epsilon_l1(&w)),
        linf: positive(epsilon_linf(&w)),
    }
}

/// The ε reported for a force-closure grasp whose rounded ε is not positive: the
/// smallest normal double, standing for "positive, below the rounding of the
/// computation" (not a proved lower bound: the exact verdict proves only ε > 0).
///
/// ```text
/// verdict = force closure,  fl(ε) ≤ 0   →   ε := EPSILON_BELOW_ROUNDING = 2^-1022
/// ```
///
/// ```
/// assert_eq!(trigrasp_core::EPSILON_BELOW_ROUNDING, 2f64.powi(-1022));
/// ```
pub const EPSILON_BELOW_ROUNDING: f64 = f64::MIN_POSITIVE;

/// min over candidate normals of the L1 support function.
fn epsilon_l1(w: &[Vector3<f64>; 6]) -> f64 {
    let mut normals = Normals::<20>::default();
    let mut m = 0;
    for a in 0..6 {
        for b in a + 1..6 {
            for c in b + 1..6 {
                normals.set(m, w[b] - w[a], w[c] - w[a]);
                m += 1;
            }
        }
    }
    // h(û) = max_k û·w_k and h(−û) = max_k (−û)·w_k = −min_k û·w_k, bit for bit: negation
    // is exact and commutes with every rounded product and sum.
    normals.min_support(w, |d| {
        let (hi, lo) = d
            .iter()
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(hi, lo), &x| {
                (hi.max(x), lo.min(x))
            });
        hi.min(-lo)
    })
}

/// min over candidate normals of the L∞ support function.
fn epsilon_linf(w: &[Vector3<f64>; 6]) -> f64 {
    let edges = |i: usize| [w[2 * i], w[2 * i + 1], w[2 * i + 1] - w[2 * i]];
    let mut normals = Normals::<30>::default();
    let mut m = 0;
    for i in 0..3 {
        normals.set(m, w[2 * i], w[2 * i + 1]);
        m += 1;
        for j in i + 1..3 {
            for g in edges(i) {
                for g2 in edges(j) {
                    normals.set(m, g, g2);
                    m += 1;
                }
            }
        }
    }
    // As in `epsilon_l1`, h(−û) from the same six products, negated.
    normals.min_support(w, |d| {
        let (mut up, mut down) = (0.0, 0.0);
        for i in 0..3 {
            up += 0f64.max(d[2 * i]).max(d[2 * i + 1]);
            down += 0f64.max(-d[2 * i]).max(-d[2 * i + 1]);
        }
        f64::min(up, down)
    })
}

/// `N` candidate normals `a × b`, structure of arrays, so that their normalisation and
/// support values are computed side by side (the same IEEE operations, in the same
/// order, as nalgebra's `cross`, `norm`, `/` and `dot` on each one).
struct Normals<const N: usize> {
    x: [f64; N],
    y: [f64; N],
    z: [f64; N],
}

impl<const N: usize> Default for Normals<N> {
    fn default() -> Self {
        Self {
            x: [0.0; N],
            y: [0.0; N],
            z: [0.0; N],
        }
    }
}

impl<const N: usize> Normals<N> {
    /// Stores `a × b` as the `m`-th normal.
    #[inline(always)]
    fn set(&mut self, m: usize, a: Vector3<f64>, b: Vector3<f64>) {
        self.x[m] = a.y * b.z - a.z * b.y;
        self.y[m] = a.z * b.x - a.x * b.z;
        self.z[m] = a.x * b.y - a.y * b.x;
    }

    /// min over the normals of `min(h(n̂), h(−n̂))`, given by `both` from the six
    /// products `n̂·w_k`; a zero (or non-finite) normal counts as +∞.
    #[inline(always)]
    fn min_support(&self, w: &[Vector3<f64>; 6], both: impl Fn([f64; 6]) -> f64) -> f64 {
        let mut values = [f64::INFINITY; N];
        for (m, value) in values.iter_mut().enumerate() {
            let (x, y, z) = (self.x[m], self.y[m], self.z[m]);
            let len = (x * x + y * y + z * z).sqrt();
            let (ux, uy, uz) = (x / len, y / len, z / len);
            let h = both(w.map(|w| ux * w.x + uy * w.y + uz * w.z));
            *value = if len.is_finite() && len > 0.0 {
                h
            } else {
                f64::INFINITY
            };
        }
        values.iter().fold(f64::INFINITY, |best, &v| best.min(v))
    }
}
