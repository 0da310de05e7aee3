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

pub(crate) mod dot;
mod exact_signs;
mod expansion;
pub(crate) mod lanes;
mod paper_signs;
mod wrench_dd;
mod wrench_lanes;
mod wrench_signs;

pub(crate) use dot::{accurate, dot3, dot3_filtered, dot3_norm_bound, pow2_normalised};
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

#[cfg(test)]
pub(crate) mod tests;
