//! A second filter for the sign of a wrench determinant: double-double arithmetic from
//! error-free products, between the floating-point filter and the exact expansions.
//!
//! Near a critical half-angle the exact test is probed at `f64`s within units in the
//! last place of a root, where the critical determinant is within the first filter's
//! bound every time; this stage decides nearly all of those without expansions, and
//! returns no sign where it cannot prove one (exact zeros, ties), so the signs are the
//! exact ones either way.

use nalgebra::{Point2, Vector2};

use super::expansion::{two_product, two_sum};
use super::{Sign, EPSILON};

/// The stage's error bound, relative to `ε²·P` with `P = Σ M_τ·M_×` (each `M` the sum of
/// the two rounded products' magnitudes):
///
/// ```text
/// a·b − c·d ≈ s + t:   (h1, l1), (h2, l2) = TwoProduct;  s + e = h1 − h2 (TwoSum);
///                      t = fl(fl(e + l1) − l2)            |error| ≤ 5ε²·M,  |t| ≤ 2ε(1+3ε)·M
/// τ·X ≈ h + lo:        h + l = s1·s2 (TwoProduct); lo = fl(l + fl(fl(s1·t2) + fl(t1·s2)))
///                      dropped t1·t2, s1·δ2, δ1·s2, rounding:   |error| ≤ 29ε²·M1·M2
/// Σ of three terms:    TwoSum of the highs, the four lows added in order: ≤ 29ε²·P more
/// |det − (w + low)| ≤ 58ε²·P + O(ε³·P)
/// ```
///
/// `64` covers the second-order terms and the rounding of the bound itself (`P` computed
/// in floating point is within `5ε` of its value).
const WRENCH_DD_BOUND: f64 = 64.0 * EPSILON * EPSILON;

/// An absolute term for products that underflow (each then off by at most `2^-1074`,
/// multiplied by at most `2·MAX_COORDINATE`, a few dozen times): as the first filter's.
const UNDERFLOW_GUARD: f64 = 1e-200;

/// `a·b − c·d` as a double-double `(s, t)`, and `M = |fl(a·b)| + |fl(c·d)|`.
#[inline]
fn product_difference(a: f64, b: f64, c: f64, d: f64) -> (f64, f64, f64) {
    let (h1, l1) = two_product(a, b);
    let (h2, l2) = two_product(c, d);
    let (s, e) = two_sum(h1, -h2);
    (s, (e + l1) - l2, h1.abs() + h2.abs())
}

/// The sign of `det[a; b; c] = Σ τ_z·(f_u × f_v)` over the cyclic `(z, u, v)` of the three
/// wrenches (forces `f`, acting at `p`, torques `p × f` about the origin), when this
/// stage proves it; `None` otherwise.
#[inline]
pub(super) fn det_sign(p: [Point2<f64>; 3], f: [Vector2<f64>; 3]) -> Option<Sign> {
    let mut high = [0.0; 3];
    let mut low = [0.0; 3];
    let mut permanent = 0.0;
    for (k, (z, u, v)) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)].into_iter().enumerate() {
        let (s1, t1, m1) = product_difference(p[z].x, f[z].y, p[z].y, f[z].x);
        let (s2, t2, m2) = product_difference(f[u].x, f[v].y, f[u].y, f[v].x);
        let (h, l) = two_product(s1, s2);
        high[k] = h;
        low[k] = l + (s1 * t2 + t1 * s2);
        permanent += m1 * m2;
    }
    let (u, e1) = two_sum(high[0], high[1]);
    let (w, e2) = two_sum(u, high[2]);
    let rest = (((e1 + e2) + low[0]) + low[1]) + low[2];
    let value = w + rest;
    let bound = WRENCH_DD_BOUND * permanent + UNDERFLOW_GUARD;
    if value > bound {
        Some(Sign::Positive)
    } else if value < -bound {
        Some(Sign::Negative)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicate::expansion::{self, Expansion};

    /// The exact sign, by expansions, as the exact stage computes it.
    fn exact(p: [Point2<f64>; 3], f: [Vector2<f64>; 3]) -> Sign {
        let mut det = Expansion::<96>::zero();
        for (z, u, v) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
            let tau = expansion::product_difference(p[z].x, f[z].y, p[z].y, f[z].x);
            let cross = expansion::product_difference(f[u].x, f[v].y, f[u].y, f[v].x);
            det.add(&expansion::multiply::<4, 4, 32>(&tau, &cross));
        }
        expansion::sign(&det)
    }

    /// Near-singular triples: the third wrench a combination of the other two, nudged by
    /// a few units in the last place; the stage never contradicts the expansions, and
    /// decides most of them.
    #[test]
    fn never_contradicts_the_exact_sign_on_near_singular_triples() {
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut uniform = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut decided, total) = (0, 200_000);
        for n in 0..total {
            let scale = [1.0, 1e3, 1e-3, 1e8][n % 4];
            let mut unit = || {
                let t = uniform() * std::f64::consts::TAU;
                Vector2::new(t.cos(), t.sin())
            };
            let (fa, fb) = (unit(), unit());
            let mut point = || Point2::new(scale * (uniform() - 0.5), scale * (uniform() - 0.5));
            let (pa, pb) = (point(), point());
            // A third force at a point chosen so that its torque nearly matches.
            let (x, y) = (uniform(), uniform());
            let fc = (fa * x + fb * y).normalize();
            let nudge = (uniform() - 0.5) * 1e-15;
            let fc = Vector2::new(fc.x + nudge, fc.y);
            let pc = if n % 3 == 0 {
                pa
            } else {
                Point2::from((pa.coords + pb.coords) / 2.0)
            };
            // Every fifth an exactly singular triple: a repeated wrench, never decided.
            let (pc, fc) = if n % 5 == 0 { (pa, fa) } else { (pc, fc) };
            let (p, f) = ([pa, pb, pc], [fa, fb, fc]);
            let want = exact(p, f);
            if n % 5 == 0 {
                assert_eq!((want, det_sign(p, f)), (Sign::Zero, None));
            }
            if let Some(got) = det_sign(p, f) {
                assert_eq!(got, want, "{p:?} {f:?}");
                decided += 1;
            }
        }
        assert!(decided > total / 2, "{decided} of {total}");
    }
}
