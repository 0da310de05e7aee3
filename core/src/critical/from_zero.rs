//! The fast path for grasps that close with arbitrarily little friction: the reference's
//! answer 0, certified without its roots.

use super::reference::{coefficients, consistent_with_own_angle, frame_parts};
use super::{force_closure_at, VERIFY_STEP_DEG};
use crate::predicate::TRIPLES;
use crate::Grasp;

/// Below this `τ = tan a` no cubic of the reference has a root it takes as a cut, for
/// the grasps [`closes_from_zero`] answers (each cubic is certified by [`no_cut_up_to`]).
pub(super) const CUT_FREE_TAU: f64 = 1e-10;

/// The half-angle, degrees, at which [`closes_from_zero`] asks the exact test: far below
/// the reference's first probe once no cut lies below `atan(CUT_FREE_TAU)` (its first
/// interval's middle is then above 2.8e-9°), far above the rounding of a cone edge
/// (1e-10° is 1.7e-12 rad, the rounding about 2e-15 rad).
pub(super) const ZERO_PROBE_DEG: f64 = 1e-10;

/// The reference's answer, 0 (then moved to the own half-angle's decision), for a grasp
/// that the exact test closes at [`ZERO_PROBE_DEG`] and none of whose reference cubics
/// has a cut below `atan(CUT_FREE_TAU)`; `None` otherwise (the reference decides).
///
/// ```text
/// no cut in (0, atan τ0]      → the reference's first interval [0, d_1] has its middle
///                               above 2.8e-9°, and every other middle above that
/// force closure at 1e-10°     → force closure at every middle (the cones there contain
///                               this one's: see NEVER_PROBE_DEG) and at VERIFY_STEP_DEG
/// so the reference's binary search ends on the first interval, its check at
/// VERIFY_STEP_DEG passes, its root is 0 and its last step keeps 0
/// ```
///
/// The own half-angle's decision needs no exact test above 1e-9° either: the grasp
/// closes there by the same containment, and the move keeps 0.
pub(super) fn closes_from_zero(grasp: &Grasp) -> Option<f64> {
    if !force_closure_at(grasp, ZERO_PROBE_DEG) {
        return None;
    }
    let nt = frame_parts(grasp);
    for (p, q, r) in TRIPLES {
        if !no_cut_up_to(&coefficients(&nt, p, q, r), CUT_FREE_TAU) {
            return None;
        }
    }
    let own = grasp.friction.half_angle_deg();
    Some(if own > ZERO_PROBE_DEG + VERIFY_STEP_DEG / 100.0 {
        0.0
    } else {
        consistent_with_own_angle(grasp, 0.0)
    })
}

/// Whether the reference (`cubic_roots`: the monotone pieces of the rounded cubic
/// `c0 + c1 τ + c2 τ² + c3 τ³` between its computed stationary points, each bisected)
/// takes no root in `(0, tau0]` from `c`. `true` only when certain, with no tolerance:
///
/// ```text
/// c0 ≠ 0:  |c0| > R,  R = fl(((|c3|·τ0 + |c2|)·τ0 + |c1|)·τ0)
///          → for every double τ in [0, τ0] the reference's rounded Horner value
///            fl(I(τ) + c0), I(τ) = fl(((c3·τ + c2)·τ + c1)·τ), has the sign of c0:
///            rounding is monotone and odd, so |fl(a·b)| = fl(|a|·|b|) and
///            |fl(a + b)| ≤ fl(|a| + |b|), and step by step |I(τ)| ≤ R < |c0|;
///            then I(τ) + c0 is an exact non-zero multiple of 2^-1074 with the sign of
///            c0, and rounds to that sign. A piece's bisection ends where the rounded
///            value has the other sign, so beyond τ0.
/// c0 = 0:  |c1| > B,  B = fl((4|c2| + 12|c3|·τ0)·τ0)
///          → B ≥ (1 − 4ε)·b − 3·2^-1075 for the exact b = (4|c2| + 12|c3| τ0)·τ0
///            (four roundings; τ0 ≤ 1), and |c1| − B ≥ 2^-1074, so |c1| > 0.51·b;
///            and |2 c2 τ + 3 c3 τ²| ≤ 0.505·b for τ ≤ 1.01 τ0, so the derivative
///            c1 + 2 c2 τ + 3 c3 τ² keeps c1's sign on [0, 1.01 τ0]: the computed
///            stationary points (relative error far below 1%) lie beyond τ0; the piece
///            from 0 starts at the value 0 and is skipped; every other piece starts
///            beyond τ0
/// all zero → no root
/// ```
///
/// The first rule is the edge itself (a `c0` one unit in the last place above `R` is
/// certified), so it has no room to lose; the second has a factor of two in `τ0`.
pub(super) fn no_cut_up_to(c: &[f64; 4], tau0: f64) -> bool {
    let [c0, c1, c2, c3] = c.map(f64::abs);
    if c0 != 0.0 {
        c0 > ((c3 * tau0 + c2) * tau0 + c1) * tau0
    } else if c1 != 0.0 {
        c1 > (4.0 * c2 + 12.0 * c3 * tau0) * tau0
    } else {
        c2 == 0.0 && c3 == 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::super::reference::cubic_roots;
    use super::*;

    /// Whether [`no_cut_up_to`] certifies `c` for `tau0`, and whether the reference's
    /// root search takes a root in `(0, tau0]` from it; both at once fails the test.
    fn certified_and_small(c: [f64; 4], tau0: f64) -> (bool, bool) {
        let mut roots = [0.0; 3];
        let found = cubic_roots(c, &mut roots);
        let small = roots[..found].iter().any(|&t| t > 0.0 && t <= tau0);
        let certified = no_cut_up_to(&c, tau0);
        assert!(
            !(certified && small),
            "τ0 {tau0:e}, {c:?}: {:?}",
            &roots[..found]
        );
        (certified, small)
    }

    /// Against the reference's own root search: a certified cubic has no root it takes
    /// in `(0, τ0]`, on cubics built to have roots near and below τ0 (and noise
    /// coefficients like those of same-finger triples rounded in the grasp frame).
    #[test]
    fn a_certified_cubic_has_no_reference_root_below_tau0() {
        let mut next = crate::predicate::tests::stream(0x0bad_cafe_f00d_0001);
        let (mut certified, mut refused_with_a_small_root) = (0, 0);
        for n in 0..200_000 {
            let scale = |e: f64| 10f64.powf(e);
            // Roots r1, r2, r3 (some tiny, some negative), times a leading coefficient,
            // then perturbed like rounding noise.
            let r = [(); 3].map(|_| {
                let magnitude = scale(-16.0 + 18.0 * (next() + 1.0) / 2.0);
                if next() > 0.0 {
                    magnitude
                } else {
                    -magnitude
                }
            });
            let k = next();
            let mut c = [
                -k * r[0] * r[1] * r[2],
                k * (r[0] * r[1] + r[0] * r[2] + r[1] * r[2]),
                -k * (r[0] + r[1] + r[2]),
                k,
            ];
            match n % 4 {
                0 => c[0] = 0.0,
                1 => c[0] = 1e-17 * next(),
                2 => c[3] = 1e-17 * next(),
                _ => {}
            }
            let (ok, small) = certified_and_small(c, CUT_FREE_TAU);
            certified += ok as u32;
            refused_with_a_small_root += (!ok && small) as u32;
        }
        assert!(
            certified > 50_000 && refused_with_a_small_root > 5_000,
            "{certified} {refused_with_a_small_root}"
        );
    }

    /// On the certificate's edge: cubics whose terms pull against `c0` (but for a tiny
    /// one that pulls with it, in a quarter of them) and whose `c0` exceeds their sum at
    /// `τ0` by 0 to 23 times 2⁻⁵² relative, so that the rounded Horner value, which the
    /// reference bisects, may change sign in `(0, τ0]`. Every certified one must have no
    /// reference root there, and some uncertified ones must have one, or the edge was
    /// not reached. Certifying `c0 = R` (`>=`), or summing `R` in another order, fails.
    #[test]
    fn cubics_on_the_certificates_edge_keep_their_roots_above_tau0() {
        let mut unit = crate::predicate::tests::unit_stream(0x0bad_cafe_f00d_0002);
        let (mut certified, mut small_roots) = (0, 0);
        for n in 0..200_000 {
            let tau0 = if n % 2 == 0 {
                CUT_FREE_TAU
            } else {
                10f64.powf(-12.0 + 12.0 * unit())
            };
            let sign = if unit() > 0.5 { 1.0 } else { -1.0 };
            let c0 = sign * 10f64.powf(-20.0 + 40.0 * unit());
            // Shares of c0 for the three terms at τ0 (some of them 0, one maybe tiny and
            // of the other sign).
            let mut w = [(); 3]
                .map(|_| unit())
                .map(|x| if x < 0.2 { 0.0 } else { x });
            if n % 4 == 1 {
                w[n / 4 % 3] = -1e-14 * unit();
            }
            let total = w.iter().sum::<f64>().max(f64::MIN_POSITIVE);
            let mut c = [c0, 0.0, 0.0, 0.0];
            for k in 0..3 {
                c[k + 1] = -c0 * w[k] / total / tau0.powi(k as i32 + 1);
            }
            let rest = ((c[3].abs() * tau0 + c[2].abs()) * tau0 + c[1].abs()) * tau0;
            let ulps = (24.0 * unit()).floor();
            c[0] = sign * rest * (1.0 + ulps * f64::EPSILON);
            let (ok, small) = certified_and_small(c, tau0);
            certified += ok as u32;
            small_roots += (!ok && small) as u32;
        }
        assert!(
            certified > 100_000 && small_roots > 2_000,
            "{certified} {small_roots}"
        );
    }
}
