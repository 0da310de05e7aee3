//! The reference's bisection result for a cubic whose rounded sign is monotone, found
//! from its exact root in a few evaluations instead of some sixty bisection steps.

use super::reference::{bisect_piece, horner};

/// The coefficient magnitudes within which [`transition_piece`]'s monotonicity argument
/// holds: no product in Horner's rule underflows to zero on the pieces it searches.
///
/// ```text
/// |c1|, |c2| ∈ [2^-300, 2^300]:  the searched piece starts at the stationary point
///   −c1/(2·c2) ≥ 2^-601;  a nonzero q = fl(fl(c2·t) + c1) has |q| ≥ 2^-301 if
///   |fl(c2·t)| < |c1|/2, else it is a multiple of ulp(fl(c2·t)) ≥ 2^-354;
///   so q·t, |q·t| ≥ 2^-955, rounds to a normal double of q's sign
/// ```
const COEFFICIENT_RANGE: (f64, f64) = (
    f64::from_bits((1023 - 300) << 52),
    f64::from_bits((1023 + 300) << 52),
);

/// Whether the reference's rounded cubic `c` is `τ·(c1 + c2·τ)`: `c0` and `c3` zeros (of
/// either sign; two wrenches of one finger), `c1`, `c2` within [`COEFFICIENT_RANGE`].
///
/// Then the sign of Horner's `((c3·t + c2)·t + c1)·t + c0` for `t > 0` is the sign of
/// `fl(fl(c2·t) + c1)`: `c3·t` is a zero, adding `c2` is exact, multiplying by `t > 0`
/// keeps the sign (no underflow in this range) and adding a zero `c0` changes no sign.
/// Both roundings are monotone, so that sign is a monotone function of `t`.
pub(super) fn is_monotone_quadratic(c: &[f64; 4]) -> bool {
    let (lo, hi) = COEFFICIENT_RANGE;
    let fits = |x: f64| (lo..=hi).contains(&x.abs());
    c[0] == 0.0 && c[3] == 0.0 && fits(c[1]) && fits(c[2])
}

/// What [`bisect_piece`] returns on a piece `[lo, hi]` of a cubic for which
/// [`is_monotone_quadratic`] holds (otherwise it bisects): the least `f64` in `(lo, hi]`
/// on the `rising` side.
///
/// ```text
/// P(t) = (fl(p(t)) > 0) = rising:   false at lo, true at hi, monotone in t
/// bisection keeps P(lo) false, P(hi) true and stops at adjacent doubles   →   hi = min{t : P(t)}
/// here: from the rounded root −c1/c2, steps of 1, 2, 4, … units in the last place to
///       bracket the transition, then bisection on the bit patterns between the two
/// ```
pub(super) fn transition_piece(c: &[f64; 4], lo: f64, hi: f64, rising: bool) -> f64 {
    if !is_monotone_quadratic(c) {
        return bisect_piece(c, lo, hi, rising);
    }
    let closes = |t: f64| (horner(c, t) > 0.0) == rising;
    let bits = |t: f64| t.to_bits();
    let (lo_bits, hi_bits) = (bits(lo), bits(hi));
    let start = (-c[1] / c[2])
        .clamp(lo, hi)
        .to_bits()
        .clamp(lo_bits + 1, hi_bits);
    // Bracket the transition: `f` false (or `lo`), `t` true (or `hi`), as bit patterns
    // (positive doubles are ordered as their bits).
    let (mut f, mut t);
    if closes(f64::from_bits(start)) {
        t = start;
        let mut step = 1;
        loop {
            let x = t.saturating_sub(step).max(lo_bits);
            if x == lo_bits || !closes(f64::from_bits(x)) {
                f = x;
                break;
            }
            t = x;
            step *= 2;
        }
    } else {
        f = start;
        let mut step = 1;
        loop {
            let x = (f + step).min(hi_bits);
            if x == hi_bits || closes(f64::from_bits(x)) {
                t = x;
                break;
            }
            f = x;
            step *= 2;
        }
    }
    while t - f > 1 {
        let mid = f + (t - f) / 2;
        if closes(f64::from_bits(mid)) {
            t = mid;
        } else {
            f = mid;
        }
    }
    f64::from_bits(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (SplitMix64), so the test needs no dependency.
    struct Mix(u64);
    impl Mix {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The piece `[s, bound]` of `τ·(c1 + c2·τ)` as the reference cuts it, and the side.
    fn piece(c: &[f64; 4]) -> (f64, f64, bool) {
        let bound = 1.0 + (c[0] / c[2]).abs().max((c[1] / c[2]).abs());
        let s = (-c[1] / (2.0 * c[2])).clamp(0.0, bound);
        (s, bound, horner(c, bound) > 0.0)
    }

    #[test]
    fn transition_search_returns_the_bisections_bits() {
        let mut rng = Mix(7);
        let mut checked = 0;
        for k in 0..200_000 {
            // Coefficients over many binades, both signs, and zeros of either sign.
            let mag = |r: &mut Mix| (2.0 * r.next() - 1.0) * 10f64.powf(12.0 * r.next() - 6.0);
            let (c1, c2) = (mag(&mut rng), mag(&mut rng));
            let z = |b: bool| if b { -0.0 } else { 0.0 };
            let mut c = [z(k % 2 == 0), c1, c2, z(k % 3 == 0)];
            if k % 5 == 0 {
                // Exactly representable ratios: ties at a double.
                c[1] = -(c[2] * (1.0 + (k % 7) as f64)).round().max(1.0) * c[2].signum();
            }
            let (lo, hi, rising) = piece(&c);
            let (plo, phi) = (horner(&c, lo), horner(&c, hi));
            if !(plo < 0.0 && phi > 0.0 || plo > 0.0 && phi < 0.0) {
                continue;
            }
            assert!(is_monotone_quadratic(&c));
            let (fast, slow) = (
                transition_piece(&c, lo, hi, rising),
                bisect_piece(&c, lo, hi, rising),
            );
            assert_eq!(fast.to_bits(), slow.to_bits(), "{c:?} on [{lo}, {hi}]");
            checked += 1;
        }
        assert!(checked > 90_000, "{checked}");
    }

    #[test]
    fn a_full_cubic_is_bisected() {
        let c = [0.25, -1.0, 0.5, 1.0];
        assert!(!is_monotone_quadratic(&c));
        assert_eq!(
            transition_piece(&c, 0.0, 1.0, false).to_bits(),
            bisect_piece(&c, 0.0, 1.0, false).to_bits()
        );
    }
}
