//! The one predicate kernel.
//!
//! Every sign decision in this crate (side of a line, orientation of a wrench triple,
//! parallelism of two directions) goes through the functions of this module. They are
//! **exact** on the floating-point numbers they are given: each is Shewchuk's adaptive
//! predicate (the `robust` crate), so the sign returned is the sign of the real
//! determinant of the stored doubles, never a rounded guess.
//!
//! Exactness is about the inputs as stored. The wrench test's determinants are signed
//! exactly on the user's doubles (contact points, and cone edges as rounded once by
//! [`crate::FrictionCone::new`]): the torque `p × f` enters as an exact product
//! ([`WrenchSigns`], with expansions from [`expansion`]), so that verdict is exact for
//! those inputs. The paper's test signs quantities it has rounded first (line
//! intersections, the directions of trimmed edges), so two grasps that differ by less
//! than a few ulps may still get different paper verdicts; what the kernel guarantees
//! there is that one input always gets one answer, that `side(p, q, v)` and
//! `side(q, p, v)` are exact opposites, and that the fixpoint loops built on it
//! terminate. Expansion arithmetic is exact while no product of two doubles underflows
//! below about `2^-969` (subnormal coordinates or edge components can break that).
//!
//! The one tolerance of the crate, [`BOUNDARY_TOLERANCE`], is not a sign: it decides
//! whether a point given by a user is on a polygon's boundary.

use nalgebra::{Point2, Vector2, Vector3};
use robust::{orient2d, orient3d, Coord, Coord3D};

mod exact_signs;
mod expansion;
mod paper_signs;
mod wrench_dd;
mod wrench_lanes;
mod wrench_signs;

pub(crate) use exact_signs::ExactSigns;
#[cfg(test)]
pub(crate) use paper_signs::line_det;
pub(crate) use paper_signs::{
    cross_terms, edge_cross, edge_cross_filter, edge_moment, line_det_terms, moment_terms,
    underflow_allowance, EdgeKind, ExactEdge, PairDets,
};
pub(crate) use wrench_lanes::{triple_signs, TRIPLES};
pub(crate) use wrench_signs::WrenchSigns;

/// Relative distance within which a user-given point counts as lying on a polygon edge
/// (or at a vertex), as a fraction of the polygon's diameter.
///
/// ```text
/// on edge  <=>  dist(p, edge) <= BOUNDARY_TOLERANCE * diameter
/// ```
///
/// `1e-9` is far above the rounding of coordinates typed with ~15 digits (≈1e-15
/// relative) and far below any contact spacing a user would mean.
pub const BOUNDARY_TOLERANCE: f64 = 1e-9;

/// The sign of a determinant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Sign {
    /// Strictly negative.
    Negative,
    /// Exactly zero.
    Zero,
    /// Strictly positive.
    Positive,
}

impl Sign {
    /// The sign as `-1`, `0` or `1`.
    ///
    /// ```
    /// use trigrasp_core::Sign;
    /// assert_eq!(Sign::Negative.as_i8(), -1);
    /// ```
    pub fn as_i8(self) -> i8 {
        match self {
            Sign::Negative => -1,
            Sign::Zero => 0,
            Sign::Positive => 1,
        }
    }

    /// The opposite sign (`Zero` stays `Zero`).
    ///
    /// ```
    /// use trigrasp_core::Sign;
    /// assert_eq!(Sign::Positive.flip(), Sign::Negative);
    /// ```
    pub const fn flip(self) -> Sign {
        match self {
            Sign::Negative => Sign::Positive,
            Sign::Zero => Sign::Zero,
            Sign::Positive => Sign::Negative,
        }
    }

    /// The sign of a product: `self · other`.
    pub(crate) const fn times(self, other: Sign) -> Sign {
        match (self, other) {
            (Sign::Zero, _) | (_, Sign::Zero) => Sign::Zero,
            (a, b) if a.same_as(b) => Sign::Positive,
            _ => Sign::Negative,
        }
    }

    /// `self == other`, usable in `const` code.
    pub(crate) const fn same_as(self, other: Sign) -> bool {
        matches!(
            (self, other),
            (Sign::Negative, Sign::Negative)
                | (Sign::Zero, Sign::Zero)
                | (Sign::Positive, Sign::Positive)
        )
    }

    fn of(x: f64) -> Sign {
        // `robust` returns a value whose sign is exact; this is the single place where a
        // determinant is compared with zero.
        if x > 0.0 {
            Sign::Positive
        } else if x < 0.0 {
            Sign::Negative
        } else {
            Sign::Zero
        }
    }
}

fn c2(p: Vector2<f64>) -> Coord<f64> {
    Coord { x: p.x, y: p.y }
}

fn c3(p: Vector3<f64>) -> Coord3D<f64> {
    Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// Machine epsilon as Shewchuk defines it: half an ulp of 1, `2^-53`.
const EPSILON: f64 = f64::EPSILON / 2.0;

/// Shewchuk's error bound for the floating-point 2×2 determinant `p·q − r·s` (his
/// `ccwerrboundA`): if `|det| > ORIENT2_BOUND · (|p·q| + |r·s|)` its sign is exact.
const ORIENT2_BOUND: f64 = (3.0 + 16.0 * EPSILON) * EPSILON;

/// Shewchuk's error bound for the floating-point 3×3 determinant (his `o3derrboundA`),
/// relative to its permanent.
const ORIENT3_BOUND: f64 = (7.0 + 56.0 * EPSILON) * EPSILON;

/// The filter in front of the exact predicates: the sign of a determinant computed in
/// floating point when its magnitude exceeds the rounding error bound, else `None` (and
/// the caller asks `robust`, which is exact). Shewchuk's bounds are proved for his
/// predicates, which round more than ours (they subtract a fourth point): they hold here.
///
/// ```text
/// det > bound  → +,   −det > bound → −,   otherwise undecided
/// ```
#[inline(always)]
pub(crate) fn filtered(det: f64, bound: f64) -> Option<Sign> {
    if det > bound {
        Some(Sign::Positive)
    } else if -det > bound {
        Some(Sign::Negative)
    } else {
        None
    }
}

/// Exact sign of the 2D cross product `u × v`.
///
/// ```text
/// u × v = u.x·v.y − u.y·v.x      (> 0: v is counter-clockwise from u)
/// ```
///
/// Zero exactly when `u` and `v` are parallel (or one is zero).
///
/// ```
/// use nalgebra::Vector2;
/// use trigrasp_core::{cross_sign, Sign};
/// assert_eq!(cross_sign(Vector2::x(), Vector2::y()), Sign::Positive);
/// assert_eq!(cross_sign(Vector2::new(1.0, 2.0), Vector2::new(2.0, 4.0)), Sign::Zero);
/// ```
#[inline]
pub fn cross_sign(u: Vector2<f64>, v: Vector2<f64>) -> Sign {
    let (l, r) = (u.x * v.y, u.y * v.x);
    filtered(l - r, ORIENT2_BOUND * (l.abs() + r.abs()))
        .or_else(|| equal_products(u, v, l, r))
        .unwrap_or_else(|| Sign::of(orient2d(c2(u), c2(v), Coord { x: 0.0, y: 0.0 })))
}

/// Smallest product magnitude for which the rounding error of a product is exact.
const TWO_PRODUCT_MIN: f64 = 1e-270;
/// Largest factor magnitude for which Dekker's split cannot overflow.
const TWO_PRODUCT_MAX: f64 = 1e150;

/// The second filter of [`cross_sign`], for the frequent case of two products that round
/// to the same double (parallel directions, equal edges of two contacts on one side):
///
/// ```text
/// fl(u.x·v.y) = fl(u.y·v.x) = x   →   sign(u × v) = sign(err(u.x·v.y) − err(u.y·v.x))
/// ```
///
/// with `err` the exact rounding error of a product (Dekker's TwoProduct, exact when
/// nothing overflows or underflows: products at least [`TWO_PRODUCT_MIN`], factors at
/// most [`TWO_PRODUCT_MAX`]); the rounded difference of two doubles has the sign of the
/// exact one. `None` otherwise (then `robust` decides).
#[inline]
fn equal_products(u: Vector2<f64>, v: Vector2<f64>, l: f64, r: f64) -> Option<Sign> {
    let in_range = l.abs() >= TWO_PRODUCT_MIN
        && u.x.abs().max(u.y.abs()).max(v.x.abs()).max(v.y.abs()) <= TWO_PRODUCT_MAX;
    (l == r && in_range).then(|| Sign::of(product_error(u.x, v.y, l) - product_error(u.y, v.x, r)))
}

/// The exact rounding error of `fl(a·b) = p`: `a·b = p + err` (Dekker's split,
/// Shewchuk's `Two_Product_Tail`), in the range [`equal_products`] checks.
#[inline]
fn product_error(a: f64, b: f64, p: f64) -> f64 {
    const SPLITTER: f64 = 134_217_729.0; // 2^27 + 1
    let split = |x: f64| {
        let c = SPLITTER * x;
        let hi = c - (c - x);
        (hi, x - hi)
    };
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    let e1 = p - ah * bh;
    let e2 = e1 - al * bh;
    let e3 = e2 - ah * bl;
    al * bl - e3
}

/// Exact sign of `(p − q) × v`: on which side of the line through `q` along `v` the point
/// `p` lies, or equivalently the sense of the moment about `q` of a force `v` acting at `p`.
///
/// ```text
/// (p − q) × v = det | q.x  q.y  1 |
///                   | p.x  p.y  1 |   (evaluated exactly, with no rounded difference)
///                   | v.x  v.y  0 |
/// ```
///
/// Positive when `v` turns counter-clockwise about `q` when applied at `p`. Zero when `p`
/// lies on the line through `q` along `v`, or when `v` is zero.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{side, Sign};
/// let q = Point2::new(0.0, 0.0);
/// // A force +y applied at (1, 0) turns counter-clockwise about the origin.
/// assert_eq!(side(Point2::new(1.0, 0.0), q, Vector2::y()), Sign::Positive);
/// assert_eq!(side(Point2::new(0.0, 5.0), q, Vector2::y()), Sign::Zero);
/// ```
#[inline]
pub fn side(p: Point2<f64>, q: Point2<f64>, v: Vector2<f64>) -> Sign {
    let (det, bound) = side_filter(p.x, p.y, q.x, q.y, v.x, v.y);
    if let Some(s) = filtered(det, bound) {
        return s;
    }
    side_exact(p, q, v)
}

/// The floating-point value of `(p − q) × v` and its error bound, for [`side`].
#[inline(always)]
fn side_filter(px: f64, py: f64, qx: f64, qy: f64, vx: f64, vy: f64) -> (f64, f64) {
    let (dx, dy) = (px - qx, py - qy);
    let (l, r) = (dx * vy, dy * vx);
    (l - r, ORIENT2_BOUND * (l.abs() + r.abs()))
}

/// The error bound of [`side_dd`], relative to `u²·M` (`u` = [`EPSILON`]), `M` the sum
/// of the four rounded products' magnitudes:
///
/// ```text
/// (h_i, l_i) = TwoProduct, the four of (p.x·v.y, −p.y·v.x, −q.x·v.y, q.y·v.x)
/// s1 + e1 = h_a + h_b,  s2 + e2 = h_c + h_d,  s + e3 = s1 + s2          (TwoSum, exact)
/// (p − q) × v = s + e1 + e2 + e3 + Σ l_i                                 (exactly)
/// |l_i| ≤ u·|h_i|,  |e1| + |e2| ≤ u·M,  |e3| ≤ u(1 + u)·M   → the seven small terms ≤ (3 + u)·u·M
/// tail = their floating-point sum (depth 3):   |tail − exact| ≤ 3u(1 + 3u)·(3 + u)·u·M ≤ 9.1 u²·M
/// w = fl(s + tail) has the sign of s + tail;  |w| > B ≥ 9.1u²M·(1 + u)  ⇒  sign(w) is exact
/// ```
///
/// `12` covers the factor and the rounding of `M` itself (within `3u`).
const SIDE_DD_BOUND: f64 = 12.0 * EPSILON * EPSILON;

/// An absolute term of [`side_dd`]'s bound: a product that underflows has an inexact
/// TwoProduct error, off by at most `2^-1074` (as the wrench filters' guard).
const SIDE_UNDERFLOW_GUARD: f64 = 1e-200;

/// The second stage of [`side`]: `(p − q) × v` as a double-double of four error-free
/// products, its sign where [`SIDE_DD_BOUND`] proves it. Near a critical half-angle the
/// exact test asks, at `f64`s within units in the last place of the root, whether a
/// cone edge points exactly at another contact; this decides nearly all of those
/// without expansions (exact zeros and ties go on to [`side_exact`]).
#[inline]
fn side_dd(p: Point2<f64>, q: Point2<f64>, v: Vector2<f64>) -> Option<Sign> {
    let (s, tail, bound) = side_dd_parts(p, q, v);
    filtered(s + tail, bound)
}

/// [`side_dd`]'s double-double `s + tail` of `(p − q) × v` and its bound `B`:
/// `|s + tail − exact| ≤ B / (1 + u)`, so `fl(s + tail)`, which has the sign of
/// `s + tail`, has the exact sign where it exceeds `B`.
#[inline(always)]
fn side_dd_parts(p: Point2<f64>, q: Point2<f64>, v: Vector2<f64>) -> (f64, f64, f64) {
    use expansion::{two_product, two_sum};
    let (ha, la) = two_product(p.x, v.y);
    let (hb, lb) = two_product(-p.y, v.x);
    let (hc, lc) = two_product(-q.x, v.y);
    let (hd, ld) = two_product(q.y, v.x);
    let (s1, e1) = two_sum(ha, hb);
    let (s2, e2) = two_sum(hc, hd);
    let (s, e3) = two_sum(s1, s2);
    let tail = ((e1 + e2) + e3) + ((la + lb) + (lc + ld));
    let m = (ha.abs() + hb.abs()) + (hc.abs() + hd.abs());
    (s, tail, SIDE_DD_BOUND * m + SIDE_UNDERFLOW_GUARD)
}

/// The exact sign of `(p − q) × v = (p.x·v.y − p.y·v.x) − (q.x·v.y − q.y·v.x)`: by
/// [`side_dd`], else the four exact products summed as an expansion (no rounded
/// difference), its sign that of its largest component. Exact while no product
/// underflows ([`crate::MAX_COORDINATE`]'s range argument, as for every expansion here).
#[cold]
fn side_exact(p: Point2<f64>, q: Point2<f64>, v: Vector2<f64>) -> Sign {
    side_dd(p, q, v).unwrap_or_else(|| side_expansion(p, q, v))
}

/// [`side_exact`]'s last stage: the four products' expansion.
fn side_expansion(p: Point2<f64>, q: Point2<f64>, v: Vector2<f64>) -> Sign {
    let at_p = expansion::product_difference(p.x, v.y, p.y, v.x);
    let at_q = expansion::product_difference(q.x, v.y, q.y, v.x);
    expansion::sign(&expansion::sum::<4, 4, 8>(&at_p, &expansion::negate(&at_q)))
}

/// Exact orientation of three points: the sign of `(b − a) × (c − a)`.
///
/// Positive when `a, b, c` turn counter-clockwise.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::{orient, Sign};
/// let (a, b, c) = (Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(0.0, 1.0));
/// assert_eq!(orient(a, b, c), Sign::Positive);
/// assert_eq!(orient(a, c, b), Sign::Negative);
/// ```
pub fn orient(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> Sign {
    Sign::of(orient2d(c2(a.coords), c2(b.coords), c2(c.coords)))
}

/// Exact sign of the 3×3 determinant `det[a; b; c] = (a × b) · c`.
///
/// Zero exactly when the three vectors are linearly dependent.
///
/// ```
/// use nalgebra::Vector3;
/// use trigrasp_core::{det3_sign, Sign};
/// assert_eq!(det3_sign(Vector3::x(), Vector3::y(), Vector3::z()), Sign::Positive);
/// assert_eq!(det3_sign(Vector3::x(), Vector3::x(), Vector3::z()), Sign::Zero);
/// ```
#[inline]
pub fn det3_sign(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) -> Sign {
    SpanPlane::new(a, b).side(c)
}

/// The plane through the origin spanned by `a` and `b`, for exact signs of
/// `det[a; b; c] = (a × b) · c` for many `c` at the cost of one dot product each.
///
/// ```text
/// n = a × b (rounded),   P = the per-component sums |a_y b_z| + |a_z b_y|, …
/// det = n · c,  exact sign when |det| > ORIENT3_BOUND · (P · |c|), else `robust`
/// ```
///
/// `P · |c|` is the permanent of the matrix, the quantity Shewchuk's orient3d bound is
/// relative to. Error analysis (ε = 2⁻⁵³): each component of `n` is off by at most
/// `2ε·P_i`, the three-term dot product adds at most `3ε·Σ|n_i c_i|`, so the computed
/// `det` is within `(5ε + O(ε²))·(P · |c|)` of the exact one, below the bound's
/// `(7ε + 56ε²)` times the computed permanent (itself within `5ε` relative).
///
/// ```
/// use nalgebra::Vector3;
/// use trigrasp_core::{det3_sign, SpanPlane, Sign};
/// let (a, b) = (Vector3::new(1.0, 2.0, 0.5), Vector3::new(-0.3, 1.0, 2.0));
/// let plane = SpanPlane::new(a, b);
/// // det(a, b, z) = a.x·b.y − a.y·b.x = 1 + 0.6 > 0.
/// assert_eq!(plane.side(Vector3::z()), Sign::Positive);
/// assert_eq!(plane.side(-Vector3::z()), Sign::Negative);
/// assert_eq!(plane.side(a * 2.0), Sign::Zero); // in the plane
/// assert_eq!(plane.side(Vector3::z()), det3_sign(a, b, Vector3::z()));
/// ```
#[derive(Clone, Copy, Debug)]
pub struct SpanPlane {
    a: Vector3<f64>,
    b: Vector3<f64>,
    n: Vector3<f64>,
    p: Vector3<f64>,
}

impl SpanPlane {
    /// The plane spanned by `a` and `b`.
    #[inline]
    pub fn new(a: Vector3<f64>, b: Vector3<f64>) -> Self {
        let (yz, zy) = (a.y * b.z, a.z * b.y);
        let (zx, xz) = (a.z * b.x, a.x * b.z);
        let (xy, yx) = (a.x * b.y, a.y * b.x);
        Self {
            a,
            b,
            n: Vector3::new(yz - zy, zx - xz, xy - yx),
            p: Vector3::new(
                yz.abs() + zy.abs(),
                zx.abs() + xz.abs(),
                xy.abs() + yx.abs(),
            ),
        }
    }

    /// The exact sign of `det[a; b; c]`.
    #[inline]
    pub fn side(&self, c: Vector3<f64>) -> Sign {
        let det = self.n.dot(&c);
        let permanent = self.p.dot(&c.abs());
        filtered(det, ORIENT3_BOUND * permanent)
            .unwrap_or_else(|| orient4_exact(self.a, self.b, c, Vector3::zeros()))
    }
}

/// Exact sign of `det[a − d; b − d; c − d]`: the orientation of the tetrahedron `abcd`.
///
/// ```
/// use nalgebra::Vector3;
/// use trigrasp_core::{orient4_sign, Sign};
/// let o = Vector3::zeros();
/// assert_eq!(orient4_sign(Vector3::x(), Vector3::y(), Vector3::z(), o), Sign::Positive);
/// ```
#[inline]
pub fn orient4_sign(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, d: Vector3<f64>) -> Sign {
    // Shewchuk's orient3d expanded along the rows of a − d (the transpose of his
    // column expansion: the same rounded entries, the same error analysis).
    let (ad, bd, cd) = (a - d, b - d, c - d);
    let (bc_x, cb_x) = (bd.y * cd.z, bd.z * cd.y);
    let (bc_y, cb_y) = (bd.z * cd.x, bd.x * cd.z);
    let (bc_z, cb_z) = (bd.x * cd.y, bd.y * cd.x);
    let det = ad.x * (bc_x - cb_x) + ad.y * (bc_y - cb_y) + ad.z * (bc_z - cb_z);
    let permanent = (bc_x.abs() + cb_x.abs()) * ad.x.abs()
        + (bc_y.abs() + cb_y.abs()) * ad.y.abs()
        + (bc_z.abs() + cb_z.abs()) * ad.z.abs();
    filtered(det, ORIENT3_BOUND * permanent).unwrap_or_else(|| orient4_exact(a, b, c, d))
}

#[cold]
fn orient4_exact(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, d: Vector3<f64>) -> Sign {
    Sign::of(orient3d(c3(a), c3(b), c3(c), c3(d)))
}

/// The relative accuracy of the value [`dot3`] returns: `2⁻⁴⁴ ≈ 5.7e-14`.
///
/// ```text
/// |dot3(a, b).1 − a·b| ≤ DOT_RELATIVE_ERROR · |a·b|
/// ```
///
/// The floating-point dot product is returned when its rounding bound is below half this
/// fraction of it; otherwise the exact sum is formed and rounded (to a few ulps). A
/// tighter value sends more products to the exact path; this one keeps the bounded-force
/// capacity within its 1e-12 rounding bound while nearly every call stays on the fast
/// path.
pub(crate) const DOT_RELATIVE_ERROR: f64 = 1.0 / 17_592_186_044_416.0; // 2^-44

/// The rounding bound of a three-term dot product, relative to `Σ|a_i b_i|`:
/// `γ₃ = 3ε/(1 − 3ε)`, with room for the rounding of the bound itself.
const DOT3_BOUND: f64 = 4.0 * EPSILON;

/// Smallest `Σ|a_i b_i|` for which [`dot3`]'s fast path trusts its bound (below it, the
/// underflow of a product could exceed the relative bound).
const DOT3_MIN: f64 = 1e-270;

/// The dot product `a·b`: its **exact** sign, and its value to within
/// [`DOT_RELATIVE_ERROR`] relative.
///
/// ```text
/// fast:  d = fl(a·b),  bound = DOT3_BOUND·Σ|fl(a_i b_i)|;   bound ≤ |d|·2⁻⁴⁵ → (sign d, d)
/// exact: a, b scaled by powers of two (exactly) to unit size, each product split into
///        fl(a_i b_i) + err (Dekker), the six doubles summed into a non-overlapping
///        expansion (Shewchuk's Grow-Expansion): its largest component has the exact sign
/// ```
///
/// Edge cases: zero when a vector is zero or the vectors are orthogonal (exactly). The
/// exact path is exact when, after the scaling, no non-zero product is below
/// [`TWO_PRODUCT_MIN`] (components within 1e-135 of their vector's largest, which is far
/// beyond what the grasps of this crate produce); inputs must be finite.
#[inline]
pub(crate) fn dot3(a: Vector3<f64>, b: Vector3<f64>) -> (Sign, f64) {
    // When accurate, dot ≠ 0 and its bound is finite (at most |dot|·2⁻⁴⁵).
    dot3_filtered(a, b).unwrap_or_else(|_| dot3_exact(a, b))
}

/// The floating-point dot product `a·b` and a bound on its error: `|fl(a·b) − a·b| ≤
/// bound`. The bound is infinite when the products are too small for it to hold
/// (underflow) or not finite; [`dot3`] is the exact fallback.
///
/// ```text
/// bound = DOT3_BOUND · Σ|fl(a_i b_i)|      (γ₃ = 3ε/(1 − 3ε), with room to spare)
/// ```
#[inline]
pub(crate) fn dot3_with_bound(a: Vector3<f64>, b: Vector3<f64>) -> (f64, f64) {
    let (x, y, z) = (a.x * b.x, a.y * b.y, a.z * b.z);
    let magnitude = x.abs() + y.abs() + z.abs();
    let bound = if magnitude >= DOT3_MIN && magnitude.is_finite() {
        DOT3_BOUND * magnitude
    } else {
        f64::INFINITY
    };
    (x + y + z, bound)
}

/// A bound on the error of the floating-point dot product `fl(a·b)` (any summation
/// order) from bounds on the norms alone, for many products at the cost of none:
///
/// ```text
/// |fl(a·b) − a·b| ≤ γ₃·Σ|a_i b_i| ≤ γ₃·‖a‖·‖b‖ ≤ DOT3_BOUND·na·nb    (na ≥ ‖a‖, nb ≥ ‖b‖)
/// ```
///
/// (Cauchy–Schwarz). `na`, `nb` need not be upper bounds: computed norms (within 2ε of
/// the true ones), or the `1` of a vector normalised in floating point (within 3ε), are
/// covered, because the bound's 4ε against γ₃ ≈ 3ε leaves room for norms up to 10%
/// short. Infinite when `na·nb` is below [`DOT3_MIN`] (a product could underflow) or not
/// finite.
#[inline]
pub(crate) fn dot3_norm_bound(na: f64, nb: f64) -> f64 {
    let size = na * nb * (1.0 + 8.0 * EPSILON);
    if size >= DOT3_MIN && size.is_finite() {
        DOT3_BOUND * size
    } else {
        f64::INFINITY
    }
}

/// [`dot3`]'s fast path alone: `Ok((sign, value))` when the floating-point dot product is
/// within [`DOT_RELATIVE_ERROR`] (its sign exact), else `Err(reach)` with `reach ≥ |a·b|`
/// an upper bound on the magnitude (infinite when the bound is).
#[inline]
pub(crate) fn dot3_filtered(a: Vector3<f64>, b: Vector3<f64>) -> Result<(Sign, f64), f64> {
    let (dot, bound) = dot3_with_bound(a, b);
    if accurate(dot, bound) {
        Ok((Sign::of(dot), dot))
    } else {
        Err(dot.abs() + bound)
    }
}

/// Whether a value computed with error at most `bound` is within
/// [`DOT_RELATIVE_ERROR`] of the exact one, relative (then its sign is exact too).
#[inline]
pub(crate) fn accurate(value: f64, bound: f64) -> bool {
    bound <= value.abs() * (DOT_RELATIVE_ERROR / 2.0)
}

#[cold]
fn dot3_exact(a: Vector3<f64>, b: Vector3<f64>) -> (Sign, f64) {
    // Scaled only when a vector is so large or small that a split could overflow or every
    // product underflow: scaling cannot rescue a product that is small against the others.
    let in_range = |v: Vector3<f64>| {
        let m = v.x.abs().max(v.y.abs()).max(v.z.abs());
        (1e-100..=1e100).contains(&m)
    };
    let scaled = |v: Vector3<f64>| {
        if in_range(v) {
            Some((v, 0))
        } else {
            pow2_normalised(v)
        }
    };
    let (Some((a, ka)), Some((b, kb))) = (scaled(a), scaled(b)) else {
        return (Sign::Zero, 0.0);
    };
    let mut terms = [0.0; 6];
    for i in 0..3 {
        let p = a[i] * b[i];
        terms[2 * i] = p;
        terms[2 * i + 1] = product_error(a[i], b[i], p);
    }
    // Grow-Expansion with zero elimination: `e[..len]` is non-overlapping, increasing in
    // magnitude, and sums exactly to the terms added so far.
    let mut e = [0.0; 6];
    let mut len = 0;
    for t in terms {
        let mut q = t;
        let mut k = 0;
        for i in 0..len {
            let (s, err) = two_sum(q, e[i]);
            if err != 0.0 {
                e[k] = err;
                k += 1;
            }
            q = s;
        }
        if q != 0.0 {
            e[k] = q;
            k += 1;
        }
        len = k;
    }
    if len == 0 {
        return (Sign::Zero, 0.0);
    }
    // The components below the largest sum to less than it in magnitude: the sign is the
    // largest's, and so is the sign of the rounded sum.
    let sign = Sign::of(e[len - 1]);
    let value = e[..len].iter().sum::<f64>();
    (sign, pow2(value, -(ka + kb)))
}

/// Knuth's TwoSum: `a + b = s + err` exactly.
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bv = s - a;
    let av = s - bv;
    (s, (a - av) + (b - bv))
}

/// `v·2^k` with `k` chosen so that the largest component's magnitude is about 1 (in
/// `[0.5, 4)`), and `k`; `None` for the zero vector or a non-finite one. The scaling is exact (a
/// power of two) unless a component is more than `2^1000` below the largest.
pub(crate) fn pow2_normalised(v: Vector3<f64>) -> Option<(Vector3<f64>, i32)> {
    let m = v.x.abs().max(v.y.abs()).max(v.z.abs());
    if !(v.iter().all(|x| x.is_finite()) && m > 0.0) {
        return None;
    }
    // The binary exponent of m, from its bits (subnormals: from log2).
    let biased = ((m.to_bits() >> 52) & 0x7ff) as i32;
    let exponent = if biased == 0 {
        m.log2().floor() as i32
    } else {
        biased - 1023
    };
    let k = -exponent;
    Some((v.map(|x| pow2(x, k)), k))
}

/// `x·2^k`, exact when the result is a normal double (two steps, so that `2^k` itself
/// need not be representable; each factor `2^j`, |j| ≤ 1022, is built from its bits).
fn pow2(x: f64, k: i32) -> f64 {
    let factor = |j: i32| f64::from_bits(((j + 1023) as u64) << 52);
    let half = k / 2;
    x * factor(half) * factor(k - half)
}

/// The lane forms of the predicates, for the batch path ([`crate::paper_verdicts`]):
/// plain, branch-free functions of `f64`s, inlined into loops over lanes so that the
/// compiler vectorises them.
///
/// Each returns a **lane sign**: a double whose sign is the exact sign of the determinant
/// when the floating-point filter decides it (then it is never zero), and `NaN` when the
/// filter cannot decide (the caller then falls back to the exact scalar code), or the
/// same answer as a [`lanes::Flag`] (decided, positive: the first stage's form, no NaN to
/// test). `side` and
/// `orient` use the scalar predicates' filters and bounds; `edge_moments` and
/// `trim_orientation` compute their signs another way, each with its own proved bound
/// ([`lanes::EDGE_MOMENT_BOUND`], [`lanes::TRIM_ORIENTATION_MARGIN`]). Either way a
/// decided lane sign never differs from the scalar code's answer; the bounds only choose
/// when to fall back.
///
/// ```text
/// det, bound as in `side` / `orient`;   |det| > bound → det,   otherwise → NaN
/// ```
pub(crate) mod lanes {
    use super::{EPSILON, ORIENT2_BOUND};

    /// The margin, relative to `L²` (`L` the largest coordinate difference between three
    /// contacts), by which their orientation must clear zero for [`trim_orientation`]:
    ///
    /// ```text
    /// u = unit(fl(t − q)) is within 8ε of the exact unit vector (one rounded difference,
    /// a scaling, a rounded norm and a division), so
    /// (q − p) × u = orient(p, q, t)/|t − q| + δ,   |δ| ≤ 8ε·|q − p| ≤ 8√2·ε·L
    /// and the sign is the orientation's once |orient| > 8√2·ε·L·|t − q|, ≤ 16ε·L².
    /// ```
    ///
    /// 64ε leaves a factor 4 for the rounding of `L²` and of the bound itself. Scale-free
    /// (both sides are quadratic in the coordinates); three contacts within this margin of
    /// a line (or coincident) go to the scalar test if H trims any of their cones.
    pub(crate) const TRIM_ORIENTATION_MARGIN: f64 = 64.0 * EPSILON;

    /// A lane sign as two flags instead of a double: `decided` when the filter decides
    /// it (`|det| > bound`, exactly when the double form is not NaN), and `positive` when
    /// it is then positive (never zero, so `!positive` is negative). `positive` of an
    /// undecided sign means nothing: the batch path sends such lanes to the scalar test.
    #[derive(Clone, Copy)]
    pub(crate) struct Flag {
        pub(crate) positive: bool,
        pub(crate) decided: bool,
    }

    #[inline(always)]
    fn flag(det: f64, bound: f64) -> Flag {
        Flag {
            positive: det > 0.0,
            decided: det.abs() > bound,
        }
    }

    #[cfg(test)]
    #[inline(always)]
    fn filtered(det: f64, bound: f64) -> f64 {
        if det.abs() > bound {
            det
        } else {
            f64::NAN
        }
    }

    /// `orient2d`'s floating-point determinant and error bound, for
    /// [`trim_orientation`].
    #[inline(always)]
    fn orient_filter(ax: f64, ay: f64, bx: f64, by: f64, cx: f64, cy: f64) -> (f64, f64) {
        let (l, r) = ((ax - cx) * (by - cy), (ay - cy) * (bx - cx));
        (l - r, ORIENT2_BOUND * (l.abs() + r.abs()))
    }

    /// The orientation of three contacts `(b − a) × (c − a)`, as [`super::orient`] (the lane
    /// form), decided only when it also clears [`TRIM_ORIENTATION_MARGIN`]: then, for
    /// every permutation `(p, q, t)` of the three points, the sign of `(q − p) × u` with
    /// `u` the crate's rounded `unit(t − q)` is the sign of the orientation of `(p, q, t)`.
    /// (The batch path's table of disposition H relies on this.) The smallest normal
    /// double is added to the bound: contacts so close that the squares underflow are
    /// left undecided.
    #[cfg(test)]
    #[inline(always)]
    pub(crate) fn trim_orientation(ax: f64, ay: f64, bx: f64, by: f64, cx: f64, cy: f64) -> f64 {
        let (det, bound) = trim_orientation_terms(ax, ay, bx, by, cx, cy);
        filtered(det, bound)
    }

    /// [`trim_orientation`] as flags, for the batch path's first stage: whether its lane
    /// sign is positive and whether it is decided (the same value and bound; `positive`
    /// means something only when decided).
    #[inline(always)]
    pub(crate) fn trim_orientation_flags(
        ax: f64,
        ay: f64,
        bx: f64,
        by: f64,
        cx: f64,
        cy: f64,
    ) -> Flag {
        let (det, bound) = trim_orientation_terms(ax, ay, bx, by, cx, cy);
        flag(det, bound)
    }

    /// The orientation determinant of [`trim_orientation`] and its bound with the margin.
    /// The spread is a maximum taken by comparisons (`f64::max`'s NaN rule costs two more
    /// instructions a lane): the same value for finite coordinates, and with a NaN
    /// difference the determinant is NaN and undecided either way.
    #[inline(always)]
    fn trim_orientation_terms(ax: f64, ay: f64, bx: f64, by: f64, cx: f64, cy: f64) -> (f64, f64) {
        let (det, bound) = orient_filter(ax, ay, bx, by, cx, cy);
        let max = |a: f64, b: f64| if a > b { a } else { b };
        let spread = max(
            max(
                max((ax - bx).abs(), (ay - by).abs()),
                max((ax - cx).abs(), (ay - cy).abs()),
            ),
            max((bx - cx).abs(), (by - cy).abs()),
        );
        let margin = TRIM_ORIENTATION_MARGIN * (spread * spread) + f64::MIN_POSITIVE;
        (det, bound + margin)
    }

    /// The moments about a pivot `q` of both edges of an untrimmed friction cone at `p`:
    /// lane signs of `(p − q) × e_0` and `(p − q) × e_1`, where `e_0, e_1` are the edges
    /// exactly as [`crate::FrictionCone::new`] rounds them from the unit normal `n` and
    /// the half-angle's `cos`, `sin`, computed without forming the edges:
    ///
    /// ```text
    /// e_0,1 = R(∓a)·n   →   d × e_0,1 = cos·(d × n) ∓ sin·(d · n),   d = p − q
    /// ```
    ///
    /// `(dx, dy)` is the rounded difference `fl(p − q)`. Decided when the value clears
    /// [`EDGE_MOMENT_BOUND`]`·(|dx| + |dy|)` (plus the smallest normal double, for
    /// underflow).
    #[cfg(test)]
    #[inline(always)]
    pub(crate) fn edge_moments(dx: f64, dy: f64, nx: f64, ny: f64, cos: f64, sin: f64) -> [f64; 2] {
        let ([m0, m1], bound) = edge_moment_terms(dx, dy, nx, ny, cos, sin);
        [filtered(m0, bound), filtered(m1, bound)]
    }

    /// [`edge_moments`] as flags, for the batch path's first stage: each moment's flag
    /// (the same values and bound).
    #[inline(always)]
    pub(crate) fn edge_moment_flags(
        dx: f64,
        dy: f64,
        nx: f64,
        ny: f64,
        cos: f64,
        sin: f64,
    ) -> [Flag; 2] {
        let ([m0, m1], bound) = edge_moment_terms(dx, dy, nx, ny, cos, sin);
        [flag(m0, bound), flag(m1, bound)]
    }

    /// The two moments of [`edge_moments`] and their common bound.
    #[inline(always)]
    fn edge_moment_terms(
        dx: f64,
        dy: f64,
        nx: f64,
        ny: f64,
        cos: f64,
        sin: f64,
    ) -> ([f64; 2], f64) {
        let (cross, dot) = (dx * ny - dy * nx, dx * nx + dy * ny);
        let (a, b) = (cos * cross, sin * dot);
        let bound = EDGE_MOMENT_BOUND * (dx.abs() + dy.abs()) + f64::MIN_POSITIVE;
        ([a - b, a + b], bound)
    }

    /// The error bound of [`edge_moments`], relative to `|dx| + |dy|` (`ε = 2^-53`;
    /// `|n| = 1`, `cos² + sin² = 1` and the edge components, all within a few ε):
    ///
    /// ```text
    /// rounded edge e~ = e + δ, |δ_x|, |δ_y| ≤ 2ε          → |d × δ| ≤ 2ε·(|dx| + |dy|)
    /// d~ = fl(p − q): |(d~ − d) × n|, |(d~ − d) · n|      ≤ ε·(|dx| + |dy|)
    /// d × n and d · n: two products and a sum each         ≤ 2ε·(|dx| + |dy|)
    /// times cos, sin (|cos| + |sin| ≤ √2), one rounding each, and the last sum
    ///                                                      ≤ (3√2 + √2 + 1)ε·(|dx| + |dy|)
    ///                                                        + ε·|value|
    /// ```
    ///
    /// about 8.7ε in all; 16ε leaves room for the second-order terms and the rounding of
    /// `|dx| + |dy|`. Scale-free; near-zero moments are undecided (the scalar test then
    /// decides the grasp).
    pub(crate) const EDGE_MOMENT_BOUND: f64 = 16.0 * EPSILON;

    /// Lane form of the paper's exact cross product of two edges (`paper_signs`): the
    /// filter forces are the untrimmed edges or `±fl(C_t − C_c)`.
    #[cfg(test)]
    #[inline(always)]
    pub(crate) fn edge_cross(ax: f64, ay: f64, bx: f64, by: f64) -> f64 {
        let (det, bound) = super::edge_cross_filter(ax, ay, bx, by);
        filtered(det, bound)
    }

    /// [`edge_cross`] as a [`Flag`] (the same value and bound).
    #[inline(always)]
    pub(crate) fn edge_cross_flag(ax: f64, ay: f64, bx: f64, by: f64) -> Flag {
        let (det, bound) = super::edge_cross_filter(ax, ay, bx, by);
        flag(det, bound)
    }

    /// Lane form of the paper's determinant of three edge lines (`paper_signs`), by the
    /// scalar predicate's filter and bound (the batch path shares its parts instead:
    /// [`line_det_of`]).
    #[cfg(test)]
    #[inline(always)]
    pub(crate) fn line_det(
        ci: (f64, f64),
        fi: (f64, f64),
        rj: (f64, f64, f64, f64),
        rk: (f64, f64, f64, f64),
    ) -> f64 {
        let (det, bound) = super::paper_signs::line_det_filter(ci, fi, rj, rk);
        filtered(det, bound)
    }

    /// The lane form of `line_det` as a [`Flag`], from the parts the batch path shares
    /// between candidates (`paper_signs::line_det_terms`: the same arithmetic and bound).
    #[inline(always)]
    pub(crate) fn line_det_flag(
        tj: (f64, f64),
        xki: (f64, f64),
        tk: (f64, f64),
        xij: (f64, f64),
        under: f64,
    ) -> Flag {
        let (det, bound) = super::line_det_terms(tj, xki, tk, xij, under);
        flag(det, bound)
    }

    /// Whether a lane sign is decided and positive.
    #[cfg(test)]
    #[inline(always)]
    pub(crate) fn is_positive(s: f64) -> bool {
        s > 0.0
    }

    /// Whether a lane sign is decided and negative.
    #[cfg(test)]
    #[inline(always)]
    pub(crate) fn is_negative(s: f64) -> bool {
        s < 0.0
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A seeded xorshift stream of doubles in `[-1, 1)` for the kernel's tests.
    pub(crate) fn stream(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    #[test]
    fn side_matches_the_cross_product_on_easy_values() {
        let p = Point2::new(3.0, 1.0);
        let q = Point2::new(1.0, 1.0);
        // (p − q) × v = (2, 0) × (0, 1) = 2.
        assert_eq!(side(p, q, Vector2::new(0.0, 1.0)), Sign::Positive);
        assert_eq!(side(q, p, Vector2::new(0.0, 1.0)), Sign::Negative);
        assert_eq!(side(p, q, Vector2::new(1.0, 0.0)), Sign::Zero);
    }

    #[test]
    fn side_is_exact_where_the_rounded_difference_is_not() {
        // p − q rounds to (1, 1), parallel to v, but the exact difference is not.
        let p = Point2::new(1.0, 1.0);
        let q = Point2::new(1e-17, 0.0);
        let v = Vector2::new(1.0, 1.0);
        let rounded = (p - q).perp(&v);
        assert_eq!(rounded, 0.0);
        // (p − q) × v = (1 − 1e-17)·1 − 1·1 = −1e-17.
        assert_eq!(side(p, q, v), Sign::Negative);
    }

    /// Random inputs, many of them nearly degenerate (a third vector built from the first
    /// two, a point nudged onto a line), where the filter must defer to the exact answer.
    #[test]
    fn the_filter_never_changes_an_exact_sign() {
        let mut next = stream(0x9e37_79b9_7f4a_7c15);
        for _ in 0..200_000 {
            let v3 = |n: &mut dyn FnMut() -> f64| Vector3::new(n(), n(), n());
            let (a, b) = (v3(&mut next), v3(&mut next));
            let (s, t) = (next(), next());
            let c = a * s + b * t + v3(&mut next) * 1e-17 * next();
            let d = v3(&mut next) * next();
            let exact = Sign::of(orient3d(c3(a), c3(b), c3(c), c3(d)));
            assert_eq!(orient4_sign(a, b, c, d), exact);
            let exact0 = Sign::of(orient3d(c3(a), c3(b), c3(c), c3(Vector3::zeros())));
            assert_eq!(det3_sign(a, b, c), exact0);
            assert_eq!(SpanPlane::new(b, c).side(a), exact0, "a cyclic permutation");
            let (u, w) = (Vector2::new(a.x, a.y), Vector2::new(b.x, b.y));
            let near = u * s + Vector2::new(next(), next()) * 1e-17;
            let z = Coord { x: 0.0, y: 0.0 };
            assert_eq!(cross_sign(u, near), Sign::of(orient2d(c2(u), c2(near), z)));
            assert_eq!(cross_sign(u, w), Sign::of(orient2d(c2(u), c2(w), z)));
            let (p, q) = (Point2::from(u * 1e3), Point2::from(w));
            let v = (p - q) * (1.0 + 1e-16 * next());
            assert_eq!(side(p, q, v), side_exact(p, q, v));
            assert_eq!(side(p, q, near), side_exact(p, q, near));
        }
    }

    /// `side_exact`'s expansions against two independent oracles: `robust`'s orient3d of
    /// the 3×3 form in `side`'s doc, on random and nearly degenerate doubles (points on
    /// the line nudged by units in the last place, far from the origin), and integer
    /// arithmetic on lattice points and directions scaled by powers of two.
    #[test]
    fn side_exact_is_orient3d_and_integer_arithmetic() {
        let by_orient3d = |p: Point2<f64>, q: Point2<f64>, v: Vector2<f64>| {
            Sign::of(orient3d(
                c3(Vector3::new(q.x, q.y, 1.0)),
                c3(Vector3::new(p.x, p.y, 1.0)),
                c3(Vector3::new(v.x, v.y, 0.0)),
                Coord3D {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                },
            ))
        };
        let mut next = stream(0x2b99_2ddf_a232_49d6);
        let (mut zeros, mut decided) = (0, 0);
        for n in 0..300_000 {
            let far = [1.0, 1e6, 1e-6, 1e90][n % 4];
            let q = Point2::new(next() * far, next() * far);
            let v = Vector2::new(next(), next());
            let t = next() * far;
            let mut p = q + v * t;
            if n % 3 == 0 {
                p.x = f64::from_bits(p.x.to_bits().wrapping_add(n as u64 % 5));
            }
            let exact = by_orient3d(p, q, v);
            assert_eq!(side_exact(p, q, v), exact, "{p:?} {q:?} {v:?}");
            assert_eq!(side_expansion(p, q, v), exact, "{p:?} {q:?} {v:?}");
            decided += usize::from(side_dd(p, q, v).is_some());
            // Lattice: small integers times 2^k (every product exact in i128).
            let i = |n: &mut dyn FnMut() -> f64| (n() * 40.0).round();
            let (k, m) = ([-30, 0, 20][n % 3], [-10, 0, 7][(n / 3) % 3]);
            let (px, py, qx, qy) = (i(&mut next), i(&mut next), i(&mut next), i(&mut next));
            let (mut vx, mut vy) = (i(&mut next), i(&mut next));
            if n % 4 == 1 {
                // Along p − q: exactly zero.
                (vx, vy) = (px - qx, py - qy);
            }
            let s = |x: f64, e: i32| x * 2f64.powi(e);
            let (p, q) = (
                Point2::new(s(px, k), s(py, k)),
                Point2::new(s(qx, k), s(qy, k)),
            );
            let v = Vector2::new(s(vx, m), s(vy, m));
            let exact =
                (px as i128 - qx as i128) * vy as i128 - (py as i128 - qy as i128) * vx as i128;
            zeros += usize::from(exact == 0);
            assert_eq!(
                side_exact(p, q, v).as_i8(),
                exact.signum() as i8,
                "{p:?} {q:?} {v:?}"
            );
            assert_eq!(side_expansion(p, q, v).as_i8(), exact.signum() as i8);
        }
        // Exact zeros whose four products are not doubles (40-bit factors): q = p + 2^j·v
        // exactly, so (p − q) × v = 0 while the products' low parts and the tail's
        // roundings are not; the double-double stage must leave them to the expansion.
        let bits40 =
            |n: &mut dyn FnMut() -> f64| (n() * (1u64 << 40) as f64).round() / (1u64 << 40) as f64;
        for n in 0..100_000 {
            let p = Point2::new(bits40(&mut next), bits40(&mut next));
            let v = Vector2::new(bits40(&mut next), bits40(&mut next));
            let q = p + v * 2f64.powi(n % 5 - 2);
            assert_eq!(q - p, v * 2f64.powi(n % 5 - 2), "q − p exact");
            assert_eq!(side_exact(p, q, v), Sign::Zero, "{p:?} {q:?} {v:?}");
            assert_eq!(side_exact(q, p, v), Sign::Zero, "{p:?} {q:?} {v:?}");
            // Nudged a unit in the last place: not zero, and the stages agree.
            let r = Point2::new(f64::from_bits(q.x.to_bits() + 1), q.y);
            assert_eq!(side_exact(p, r, v), by_orient3d(p, r, v));
        }
        assert!(zeros > 70_000, "{zeros}");
        // The double-double stage decides the nudged points, not only the easy ones.
        assert!(decided > 250_000, "{decided}");
    }

    /// [`SIDE_DD_BOUND`] holds: on integer points and directions up to 2^55, where every
    /// product is exact in i128 (the oracle) and every partial sum of the double-double
    /// stage is an integer, its `s + tail` stays within the bound of the exact value, and
    /// a sign it decides is the exact sign. The points are near the line (`q = p + t·v`,
    /// moved by a few units), so the four products, up to 2^110, cancel far below their
    /// size, and the tail's terms, up to 2^58, round in units: the worst error is about
    /// 1.3·u²·M, and with the bound at `u²·M` (or 0) the test fails.
    #[test]
    fn the_double_double_side_stays_within_its_bound() {
        let mut next = stream(0x51de_dd00_b0d0_0001);
        let big = |n: &mut dyn FnMut() -> f64| (n() * 2f64.powi(55)).round();
        let (mut inexact, mut decided, mut worst) = (0, 0, 0.0f64);
        for n in 0..200_000 {
            let (p, v) = (
                Point2::new(big(&mut next), big(&mut next)),
                Vector2::new(big(&mut next), big(&mut next)),
            );
            let t = [1.0, -1.0, 2.0][n % 3];
            let nudge = |n: &mut dyn FnMut() -> f64| (n() * 4.0).round();
            let q = Point2::new(
                p.x + t * v.x + nudge(&mut next),
                p.y + t * v.y + nudge(&mut next),
            );
            let i = |x: f64| x as i128;
            let exact = (i(p.x) - i(q.x)) * i(v.y) - (i(p.y) - i(q.y)) * i(v.x);
            let (s, tail, bound) = side_dd_parts(p, q, v);
            assert!(
                s == s.round() && tail == tail.round(),
                "an integer-valued stage"
            );
            let error = (i(s) + i(tail) - exact).abs() as f64;
            assert!(
                error <= bound,
                "{p:?} {q:?} {v:?}: error {error}, bound {bound}"
            );
            if let Some(sign) = side_dd(p, q, v) {
                assert_eq!(sign.as_i8(), exact.signum() as i8, "{p:?} {q:?} {v:?}");
                decided += 1;
            }
            inexact += usize::from(error > 0.0);
            worst = worst.max(error / bound);
        }
        // The stage rounds, and decides most of these.
        assert!(
            inexact > 1_000 && decided > 100_000,
            "{inexact} inexact, {decided} decided"
        );
        assert!(worst > 0.05, "the worst error is {worst} of the bound");
    }

    /// The lane forms decide only what is exact: on random and nearly degenerate inputs
    /// every decided lane sign has the exact predicate's sign.
    #[test]
    fn lane_predicates_never_contradict_the_exact_ones() {
        let mut next = stream(0x2545_f491_4f6c_dd1d);
        let check = |lane: f64, exact: Sign| {
            let s = match (lanes::is_positive(lane), lanes::is_negative(lane)) {
                (true, _) => Sign::Positive,
                (_, true) => Sign::Negative,
                _ => return false,
            };
            assert_eq!(s, exact, "{lane}");
            true
        };
        let (mut decided, mut undecided) = (0, 0);
        for n in 0..100_000 {
            let (u, w) = (Vector2::new(next(), next()), Vector2::new(next(), next()));
            let (p, q) = (Point2::from(u * 1e3), Point2::from(w));
            // Nearly parallel, exactly parallel (rounded) and general directions; the
            // trimmed edge `p → q` far from the origin half the time.
            let shift = if n % 2 == 0 { 0.0 } else { 2f64.powi(40) };
            let (p, q) = (p + Vector2::repeat(shift), q + Vector2::repeat(shift));
            let toward = ExactEdge {
                apex: p,
                kind: EdgeKind::Toward {
                    to: q,
                    forward: n % 4 < 2,
                },
            };
            let f = toward.force();
            let dir = match n % 3 {
                0 => f * (1.0 + 1e-16 * next()),
                1 => f + Vector2::new(next(), next()) * 1e-14,
                _ => Vector2::new(next(), next()),
            };
            let c = q + (p - q) * next();
            let given = |at: Point2<f64>, v: Vector2<f64>| ExactEdge {
                apex: at,
                kind: EdgeKind::Given(v),
            };
            let (i, k) = (given(c, Vector2::new(next(), next())), given(q, dir));
            let fi = i.force();
            let cross = lanes::edge_cross(f.x, f.y, dir.x, dir.y);
            let flag = lanes::edge_cross_flag(f.x, f.y, dir.x, dir.y);
            assert_eq!(flag.decided, !cross.is_nan());
            assert!(!flag.decided || flag.positive == lanes::is_positive(cross));
            // The flag of the shared parts says what the whole filter says.
            let (tj, xki) = (
                moment_terms((c.x, c.y), (p.x, p.y), (f.x, f.y)),
                cross_terms((dir.x, dir.y), (fi.x, fi.y)),
            );
            let (tk, xij) = (
                moment_terms((c.x, c.y), (q.x, q.y), (dir.x, dir.y)),
                cross_terms((fi.x, fi.y), (f.x, f.y)),
            );
            let under = underflow_allowance(tj.1 + tk.1 + xki.1 + xij.1);
            let det_flag = lanes::line_det_flag(tj, xki, tk, xij, under);
            let det = lanes::line_det(
                (c.x, c.y),
                (fi.x, fi.y),
                (p.x, p.y, f.x, f.y),
                (q.x, q.y, dir.x, dir.y),
            );
            assert_eq!(det_flag.decided, !det.is_nan());
            assert!(!det_flag.decided || det_flag.positive == lanes::is_positive(det));
            for ok in [
                check(cross, edge_cross(&toward, &k)),
                check(
                    lanes::line_det(
                        (c.x, c.y),
                        (fi.x, fi.y),
                        (p.x, p.y, f.x, f.y),
                        (q.x, q.y, dir.x, dir.y),
                    ),
                    line_det(&i, &toward, &k),
                ),
            ] {
                if ok {
                    decided += 1
                } else {
                    undecided += 1
                }
            }
        }
        // The general cases are decided; the degenerate ones are left to the exact path.
        assert!(
            decided > 60_000 && undecided > 5_000,
            "{decided} {undecided}"
        );
        assert!(
            lanes::edge_cross(1.0, 2.0, 2.0, 4.0).is_nan(),
            "exact zero: undecided"
        );
    }

    /// Where `trim_orientation` decides, the moment of every rounded unit direction
    /// between two of the contacts about the third has the orientation's sign (what the
    /// batch path's table of H assumes), on nearly collinear contacts at several scales.
    #[test]
    fn a_decided_trim_orientation_signs_every_rounded_trim_direction() {
        let mut next = stream(0x51_7cc1_b727_220a);
        let (mut decided, mut close) = (0, 0);
        for n in 0..300_000 {
            let scale = [1.0, 1e-3, 1e6][n % 3];
            let shift = Vector2::new(next(), next()) * [0.0, 1.0, 1e6][n % 3];
            let a = Point2::new(next(), next()) * scale + shift;
            let b = Point2::new(next(), next()) * scale + shift;
            let off = 10f64.powf(-17.0 + 5.0 * (next() + 1.0) / 2.0);
            let c = a + (b - a) * next() + Vector2::new(next(), next()) * off * scale;
            let lane = lanes::trim_orientation(a.x, a.y, b.x, b.y, c.x, c.y);
            // The flags the batch path reads say the same.
            let flag = lanes::trim_orientation_flags(a.x, a.y, b.x, b.y, c.x, c.y);
            assert_eq!(flag.decided, !lane.is_nan());
            assert!(!flag.decided || flag.positive == lanes::is_positive(lane));
            if lane.is_nan() {
                continue;
            }
            decided += 1;
            let o = orient(a, b, c);
            assert_eq!(lanes::is_positive(lane), o == Sign::Positive);
            let pts = [a, b, c];
            for (p, q, t) in [
                (0, 1, 2),
                (1, 2, 0),
                (2, 0, 1),
                (0, 2, 1),
                (2, 1, 0),
                (1, 0, 2),
            ] {
                let u = crate::contact::unit(pts[t] - pts[q]).unwrap();
                let expect = if (p + 1) % 3 == q { o } else { o.flip() };
                assert_eq!(side(pts[q], pts[p], u), expect, "{a} {b} {c}");
                assert_eq!(side(pts[q], pts[p], -u), expect.flip(), "{a} {b} {c}");
            }
            close += usize::from(off < 1e-13);
        }
        assert!(decided > 100_000 && close > 20_000, "{decided} {close}");
    }

    /// `edge_moments` decides only exact signs of the rounded cone edges' moments: on
    /// contacts placed nearly on an edge's line (at several scales and offsets).
    #[test]
    fn edge_moments_never_contradict_side() {
        let mut next = stream(0x3c6e_f372_fe94_f82b);
        let (mut decided, mut undecided) = (0, 0);
        for n in 0..300_000 {
            let scale = [1.0, 1e-4, 1e5][n % 3];
            let shift = Vector2::new(next(), next()) * [0.0, 1.0, 1e6][n % 3];
            let a = next() * std::f64::consts::PI;
            let normal = crate::contact::unit(Vector2::new(a.cos(), a.sin())).unwrap();
            let contact =
                crate::Contact::new(Point2::new(next(), next()) * scale + shift, normal).unwrap();
            let friction =
                crate::Friction::from_half_angle_deg(1.0 + 88.0 * (next() + 1.0) / 2.0).unwrap();
            let cone = crate::FrictionCone::new(&contact, &friction);
            let b = n % 2;
            let off = 10f64.powf(-18.0 + 6.0 * (next() + 1.0) / 2.0);
            let pivot = contact.point
                + cone.edges[b].dir * (next() * scale)
                + Vector2::new(next(), next()) * off * scale;
            let d = contact.point - pivot;
            let (sin, cos) = friction.sin_cos();
            let m = lanes::edge_moments(d.x, d.y, normal.x, normal.y, cos, sin);
            let flags = lanes::edge_moment_flags(d.x, d.y, normal.x, normal.y, cos, sin);
            for (f, lane) in flags.iter().zip(m) {
                assert_eq!(f.decided, !lane.is_nan());
                assert!(!f.decided || f.positive == lanes::is_positive(lane));
            }
            for (e, lane) in cone.edges.iter().zip(m) {
                let exact = side(contact.point, pivot, e.dir);
                if lane.is_nan() {
                    undecided += 1;
                    continue;
                }
                decided += 1;
                let s = if lanes::is_positive(lane) {
                    Sign::Positive
                } else {
                    Sign::Negative
                };
                assert_eq!(s, exact, "{contact:?} {pivot} {friction:?}");
            }
        }
        assert!(
            decided > 300_000 && undecided > 10_000,
            "{decided} {undecided}"
        );
    }

    /// The second filter of `cross_sign` (equal rounded products) against `robust`.
    #[test]
    fn equal_products_are_signed_exactly() {
        let mut next = stream(0x1234_5678_9abc_def1);
        let z = Coord { x: 0.0, y: 0.0 };
        let mut decided = 0;
        for n in 0..200_000 {
            let u = Vector2::new(next(), next());
            // Equal, opposite, and nearly parallel vectors: equal rounded products often.
            let v = match n % 3 {
                0 => u,
                1 => -u * 2.0,
                _ => u * (1.0 + f64::EPSILON * next()),
            };
            let (l, r) = (u.x * v.y, u.y * v.x);
            if let Some(s) = equal_products(u, v, l, r) {
                decided += 1;
                assert_eq!(s, Sign::of(orient2d(c2(u), c2(v), z)), "{u:?} {v:?}");
            }
            assert_eq!(cross_sign(u, v), Sign::of(orient2d(c2(u), c2(v), z)));
        }
        assert!(decided > 100_000, "{decided}");
    }

    #[test]
    fn det3_is_antisymmetric() {
        let a = Vector3::new(0.3, -1.2, 0.7);
        let b = Vector3::new(1.1, 0.4, -0.2);
        let c = Vector3::new(-0.5, 0.9, 1.3);
        assert_eq!(det3_sign(a, b, c), det3_sign(b, a, c).flip());
        assert_eq!(det3_sign(a, b, c), det3_sign(b, c, a));
    }

    #[test]
    fn dot3_agrees_with_integer_arithmetic_even_under_cancellation() {
        // a_i = m_i·2⁻²⁰, b_i = n_i·2⁻²⁵ with integers |m| < 2⁴⁵, |n| < 2²⁰: every double is
        // exact and a·b = (Σ m_i n_i)·2⁻⁴⁵ exactly, Σ m_i n_i in i128.
        let mut next = stream(0x0dd_ba11_5eed);
        let int = |x: f64, bits: i32| (x * 2f64.powi(bits)).trunc() as i128;
        let (mut zero, mut tiny) = (0, 0);
        for n in 0..100_000 {
            let (n1, n2) = (int(next(), 20), int(next(), 20));
            let n3 = int(next(), 20) | 1;
            let (m1, m2, m3) = if n % 4 == 0 {
                // Exactly orthogonal: (k·n2, −k·n1, 0)·(n1, n2, n3) = 0.
                let k = int(next(), 24);
                (k * n2, -k * n1, 0)
            } else {
                // The third product nearly cancels the first two.
                let (m1, m2) = (int(next(), 45), int(next(), 45));
                (m1, m2, -(m1 * n1 + m2 * n2) / n3 + [0, 1, -3][n % 3])
            };
            let exact = m1 * n1 + m2 * n2 + m3 * n3;
            if m3.abs() >= 1 << 53 {
                continue;
            }
            let a = Vector3::new(m1 as f64, m2 as f64, m3 as f64) * 2f64.powi(-20);
            let b = Vector3::new(n1 as f64, n2 as f64, n3 as f64) * 2f64.powi(-25);
            for (scale_a, scale_b) in [(0, 0), (600, -700), (-500, -400)] {
                let (sa, sb) = (a * 2f64.powi(scale_a), b * 2f64.powi(scale_b));
                let (sign, value) = dot3(sa, sb);
                assert_eq!(sign, Sign::of(exact as f64), "{sa:?} {sb:?}");
                let want = exact as f64 * 2f64.powi(-45 + scale_a + scale_b);
                assert!(
                    (value - want).abs() <= (DOT_RELATIVE_ERROR + 4.0 * EPSILON) * want.abs(),
                    "{value:e} vs {want:e}"
                );
                let (neg, neg_value) = dot3(-sa, sb);
                assert_eq!((neg, neg_value), (sign.flip(), -value));
            }
            zero += (exact == 0) as u32;
            tiny += (exact != 0 && exact.abs() < 1 << 30) as u32;
        }
        assert!(
            zero > 1_000 && tiny > 10_000,
            "{zero} exact zeros, {tiny} cancellations"
        );
    }

    #[test]
    fn pow2_normalised_is_exact_and_rejects_zero_and_non_finite() {
        let v = Vector3::new(3e-300, -1e-310, 0.0);
        let (u, k) = pow2_normalised(v).unwrap();
        assert!((0.5..4.0).contains(&u.x.abs().max(u.y.abs())));
        assert_eq!(pow2(u.x, -k), v.x);
        assert_eq!(pow2(u.y, -k), v.y);
        assert_eq!(pow2_normalised(Vector3::zeros()), None);
        assert_eq!(pow2_normalised(Vector3::new(f64::INFINITY, 0.0, 0.0)), None);
        assert_eq!(pow2_normalised(Vector3::new(f64::NAN, 1.0, 0.0)), None);
    }
}
