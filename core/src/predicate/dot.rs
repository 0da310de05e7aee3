//! Dot products of wrenches with an exact sign and a value to a known relative accuracy,
//! and the exact scalings by powers of two they use.

use nalgebra::Vector3;

use super::expansion::two_sum;
use super::{product_error, Sign, EPSILON};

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
/// [`TWO_PRODUCT_MIN`](super::TWO_PRODUCT_MIN) (components within 1e-135 of their
/// vector's largest, which is far beyond what the grasps of this crate produce); inputs
/// must be finite.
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
pub(super) fn pow2(x: f64, k: i32) -> f64 {
    let factor = |j: i32| f64::from_bits(((j + 1023) as u64) << 52);
    let half = k / 2;
    x * factor(half) * factor(k - half)
}
