//! The lane forms of the predicates, for the batch path ([`crate::paper_verdicts`]):
//! plain, branch-free functions of `f64`s, inlined into loops over lanes so that the
//! compiler vectorises them.
//!
//! Each returns a **lane sign**: a double whose sign is the exact sign of the determinant
//! when the floating-point filter decides it (then it is never zero), and `NaN` when the
//! filter cannot decide (the caller then falls back to the exact scalar code), or the
//! same answer as a [`Flag`] (decided, positive: the first stage's form, no NaN to
//! test). `side` and
//! `orient` use the scalar predicates' filters and bounds; `edge_moments` and
//! `trim_orientation` compute their signs another way, each with its own proved bound
//! ([`EDGE_MOMENT_BOUND`], [`TRIM_ORIENTATION_MARGIN`]). Either way a
//! decided lane sign never differs from the scalar code's answer; the bounds only choose
//! when to fall back.
//!
//! ```text
//! det, bound as in `side` / `orient`;   |det| > bound → det,   otherwise → NaN
//! ```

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
pub(crate) fn trim_orientation_flags(ax: f64, ay: f64, bx: f64, by: f64, cx: f64, cy: f64) -> Flag {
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
fn edge_moment_terms(dx: f64, dy: f64, nx: f64, ny: f64, cos: f64, sin: f64) -> ([f64; 2], f64) {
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
