//! The critical friction half-angle: the least friction at which a grasp is force closure.

mod bracket;
mod candidate;
mod from_zero;
mod reference;
mod transition;

use crate::{Friction, Grasp};
use candidate::{guess, may_close_from_zero, Guess, Parts, MAX_NEAR};
use from_zero::closes_from_zero;
use nalgebra::Vector3;
pub use reference::critical_half_angle_deg_reference;
use reference::{
    bisect, coefficients, consistent_with_own_angle, cubic_roots_by, last_open_within,
};
use transition::transition_piece;

#[cfg(test)]
mod tests;

/// The largest half-angle the bisection fallback probes, degrees: force closure is decided
/// there to tell "some friction below 90° closes it" from "none does".
pub const MAX_PROBED_HALF_ANGLE_DEG: f64 = 90.0 - 1e-9;

/// How far on each side of a root the exact test must disagree with itself for the root
/// to be trusted as the critical angle, degrees.
pub const VERIFY_STEP_DEG: f64 = 1e-7;

/// The bracket width at which the bisection fallback stops, degrees.
///
/// A choice of speed, not of the answer: the last step moves the answer from wherever the
/// bisection stops to the exact test's own decision, by doubling steps in units in the
/// last place, so a wider bracket costs more of those probes and a narrower one more
/// bisection probes. (Within the few units in the last place of a root where the exact
/// verdict can flip, the transition found may depend on the start; see
/// [`critical_half_angle_deg`].)
pub const FALLBACK_TOLERANCE_DEG: f64 = 1e-10;

/// The exact critical friction half-angle, degrees: the infimum half-angle in (0°, 90°)
/// at which the exact wrench test says force closure.
///
/// The grasp's own friction is ignored. With the normal `n_i`, its left perpendicular
/// `t_i` and `σ = −1, +1` for the two edges, each primitive wrench is, up to the positive
/// factor cos a,
///
/// ```text
/// w_iσ(a) ∝ N_i + σ·τ·T_i,   τ = tan a,  N_i = (n_i, r_i × n_i),  T_i = (t_i, r_i × t_i)
/// det(w_p, w_q, w_r) = D0 + D1·τ + D2·τ² + D3·τ³        (trilinear: a cubic in τ)
/// ```
///
/// Every sign the exact test takes is such a determinant, so its verdict can change only
/// where one of the 20 cubics changes sign. The roots τ > 0 cut (0°, 90°) into intervals
/// of constant verdict; force closure is monotone in friction, so the first interval whose
/// middle is force closure (found by binary search over the intervals, each probe one
/// exact test) starts at the critical angle: a root, found by bisection in τ to the last
/// bit. The root is then checked with two more exact tests, [`VERIFY_STEP_DEG`] on either
/// side; where the rounded cubics misplaced or missed a root (wrenches spanning many
/// orders of magnitude), bisection between the two probes that bracket it decides, to
/// [`FALLBACK_TOLERANCE_DEG`]. Last, the answer is moved to the exact test's own
/// decision: the largest `f64` half-angle at which the exact test does not close the
/// grasp (a few more exact tests, by doubling steps and bisection on the `f64`s). So for
/// every half-angle `a`, ties included,
///
/// ```text
/// critical < a   ⇔   wrench_verdict(grasp at a) = force closure
/// ```
///
/// where a root rounded a unit in the last place below a tie (30° on the paper's
/// trapezoid, 18° on a regular pentagon) would otherwise count the grasp as closing at
/// the tie itself. One limit, from the rounding of the cone edges (`R(∓a)·n` with the
/// rounded sine and cosine of `a`): within a few units in the last place of a root that
/// no tie fixes, the exact verdict can flip back and forth between consecutive `f64`
/// half-angles, and there the equivalence holds for the transition the search meets
/// (`c` does not close, `next_up(c)` does), not for every `f64` of those few. It always
/// holds at the grasp's own half-angle.
///
/// The steps above are the reference ([`critical_half_angle_deg_reference`]). Most grasps
/// take a fast path to the same `f64`: the 20 cubics by fewer products (the same
/// coefficients), their roots by safeguarded Newton steps, the first closing interval by
/// the rounded signs of the cubics alone, then only the reference's own steps there (its
/// bisection of the few cubics with a root within `2 · ISOLATION_DEG`, their merge, its
/// probes, its last step and the move to the own half-angle). The bisection's result is
/// a function of the rounded cubic's signs alone; where that sign is monotone in τ
/// (`τ·(c1 + c2·τ)`, two wrenches of one finger, the usual critical cubic) it is the
/// transition from one sign to the other, found from the root in a few evaluations.
/// Grasps that may close with arbitrarily little friction (their normal wrenches exactly
/// dependent and two normals opposed, as in the paper's Fig. 8(a)) are first asked that:
/// one exact probe at 1e-10° and a bound on each cubic near 0, which certify the
/// reference's answer 0. Grasps that the rounded signs say close from 0° or never, whose
/// nearby roots are too many, or whose probes disagree with the guess go to the
/// reference.
///
/// Edge cases: `0.0` when arbitrarily little friction closes the grasp (the first
/// interval already does: the paper's Fig. 8(a), whose normal forces alone balance),
/// `f64::INFINITY` when no half-angle below 90° does. At the critical angle itself the
/// grasp is at most marginal: the set of closing half-angles is open. The answer agrees
/// exactly with the exact test at the grasp's own half-angle `a`: below `a` exactly when
/// [`crate::wrench_verdict`] says force closure there (a root within rounding of `a` is
/// put on the side the exact test decides).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{critical_half_angle_deg, Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// // Three contacts on the unit square whose normals alone do not balance.
/// let g = Grasp::new(
///     [c(0.2, 0.0, 0.0, 1.0), c(1.0, 0.5, -1.0, 0.0), c(0.0, 0.7, 1.0, 0.0)],
///     Friction::from_half_angle_deg(30.0).unwrap(),
/// );
/// let a = critical_half_angle_deg(&g);
/// assert!(a > 0.0 && a < 90.0);
/// // Just above it the grasp closes, just below it does not.
/// use trigrasp_core::{wrench_test, Verdict};
/// let at = |d: f64| wrench_test(&g.with_friction(Friction::from_half_angle_deg(d).unwrap())).verdict;
/// assert_eq!(at(a + 1e-6), Verdict::ForceClosure);
/// assert_ne!(at(a - 1e-6), Verdict::ForceClosure);
/// ```
pub fn critical_half_angle_deg(grasp: &Grasp) -> f64 {
    let parts = Parts::of(grasp);
    let c = parts.cubics();
    // Each path answers only with the reference's answer, so their order is a choice of
    // speed alone: grasps that may close from 0° are asked that first.
    let zero_first = may_close_from_zero(grasp, &c);
    if zero_first {
        if let Some(a) = closes_from_zero(grasp) {
            return a;
        }
    }
    fast_path(grasp, &c, &parts.nt)
        .or_else(|| (!zero_first).then(|| closes_from_zero(grasp)).flatten())
        .unwrap_or_else(|| critical_half_angle_deg_reference(grasp))
}

/// The fast path's neighbourhood of the critical root, degrees: the roots within
/// `2 · ISOLATION_DEG` of it are taken in the reference's own bits, those farther away
/// are farther than the reference's verification probes reach ([`VERIFY_STEP_DEG`]),
/// with room for the rounding of the guessed roots.
pub const ISOLATION_DEG: f64 = 4.0 * VERIFY_STEP_DEG;

/// How far, degrees, the reference's rounded root may be from the guessed one to be taken
/// as the same root (the guess is good to about 1e-13 relative; farther off, the cubic
/// is ill-conditioned there and the reference decides).
const SAME_ROOT_DEG: f64 = 1e-9;

/// The reference's answer by the reference's own steps near its critical root, without
/// the other cubics' roots and its binary search over their intervals; `None` sends the
/// grasp to the reference.
///
/// ```text
/// guess: the first interval whose middle the cubics' rounded signs call force closure,
///        starting at root c0; the roots within 2·ISOLATION_DEG of c0
/// cuts:  those roots as the reference computes them (its coefficients, its bisection
///        of each cubic on the piece holding the guess), merged: d_1 < … < d_m
/// then:  the reference's steps on them ([`from_cuts`]), its last step and its
///        own-angle move
/// ```
///
/// Why this is the reference's `f64`: the reference's binary search assumes what its
/// last step does, that the exact verdict at its interval middles is monotone (it
/// changes only at the cubics' roots). The probes of [`from_cuts`] find, under that
/// premise, the interval its search ends on, with the same `below` and `above` within
/// the cluster and ones beyond `c ∓ VERIFY_STEP_DEG` outside it; its verification
/// probes are then the ones made here, its last step from the same `c` probes the same
/// `f64`s in the same order (a search that would reach a bound not known in the
/// reference's bits goes to the reference), and the own-angle move is the same
/// function. Rounding can make the verdict non-monotone within units in the last place
/// of a root, which is why the cuts are the reference's own and not any nearby root.
/// The tests compare the two on 1,000,000 grasps, bit for bit.
fn fast_path(
    grasp: &Grasp,
    cubics: &[[f64; 4]; 20],
    nt: &[(Vector3<f64>, Vector3<f64>); 3],
) -> Option<f64> {
    match guess(cubics, ISOLATION_DEG) {
        // Where no interval closes by rounded arithmetic, one exact probe above all of
        // the reference's shows that none of them closes either (or sends the grasp to
        // the reference).
        Guess::Never => never_closes(grasp),
        Guess::FromZero | Guess::At { clear: false, .. } => None,
        Guess::At { near, deg, len, .. } => {
            // The reference's cuts near the critical root, in its own bits: it merges
            // equal cuts, and ties of several cubics a few units in the last place apart
            // are common.
            let mut cuts = [0.0; MAX_NEAR];
            for ((cut, &(triple, tau)), &guessed) in cuts.iter_mut().zip(&near[..len]).zip(&deg) {
                let (p, q, r) = crate::predicate::TRIPLES[triple];
                let mut root = [0.0; 3];
                let within = |lo: f64, hi: f64| lo <= tau && tau <= hi;
                let c = coefficients(nt, p, q, r);
                if cubic_roots_by(c, &mut root, within, transition_piece) != 1 {
                    return None;
                }
                *cut = root[0].atan().to_degrees();
                if (*cut - guessed).abs() > SAME_ROOT_DEG
                    || !(*cut > 0.0 && *cut <= MAX_PROBED_HALF_ANGLE_DEG)
                {
                    return None;
                }
            }
            let cuts = &mut cuts[..len];
            cuts.sort_unstable_by(f64::total_cmp);
            let mut m = 1;
            for k in 1..len {
                if cuts[k] > cuts[m - 1] {
                    cuts[m] = cuts[k];
                    m += 1;
                }
            }
            from_cuts(grasp, &cuts[..m])
        }
    }
}

/// The half-angle, degrees, at which the fast path asks whether a grasp that the rounded
/// signs say never closes does close: above every half-angle the reference probes, by a
/// margin no rounding of the cone edges can cross.
///
/// ```text
/// reference's probes:  interval middles ≤ fl((MAX_PROBED + 90) / 2) = 90° − 5e-10°,
///                      MAX_PROBED = 90° − 1e-9°
/// this probe:          90° − 1e-10°, at least 4e-10° = 7e-12 rad above them all
/// ```
///
/// The exact test signs the wrenches `(e, p × e)` of the rounded edges `e = R(∓a)·n`,
/// linear in `e`. The rounded edge is within about ten units in the last place (2e-15 rad)
/// of its angle `a` from the normal (the rounding of `a` in radians, of its sine and
/// cosine, of the rotation), so for every probe `x` above, each edge at `x` lies in the
/// cone of the two edges at this angle, every wrench at `x` is a positive combination of
/// the wrenches here, and force closure at `x` (the six wrenches positively span the
/// wrench space) implies force closure here. So where this probe does not close, none of
/// the reference's probes closes, and the reference answers `∞` (then moved to the own
/// half-angle like every answer).
///
/// ```
/// use trigrasp_core::{MAX_PROBED_HALF_ANGLE_DEG, NEVER_PROBE_DEG};
/// let highest_middle = (MAX_PROBED_HALF_ANGLE_DEG + 90.0) / 2.0;
/// assert!(NEVER_PROBE_DEG < 90.0);
/// assert!((NEVER_PROBE_DEG - highest_middle).to_radians() > 1e-12);
/// ```
pub const NEVER_PROBE_DEG: f64 = 90.0 - 1e-10;

/// The reference's answer for a grasp the rounded signs say never closes: `∞` when the
/// exact test does not close it at [`NEVER_PROBE_DEG`] (no probe of the reference can,
/// see there), else `None` (the reference decides).
fn never_closes(grasp: &Grasp) -> Option<f64> {
    (!force_closure_at(grasp, NEVER_PROBE_DEG))
        .then(|| consistent_with_own_angle(grasp, f64::INFINITY))
}

/// The reference's steps from its cuts `d_1 < … < d_m` near the critical angle, the
/// other cuts farther than `2 · ISOLATION_DEG`: interval `i` runs from `d_i` to
/// `d_{i+1}` (0 and `m` are the outer ones, whose middles the reference takes beyond
/// `d_1 − ISOLATION_DEG` and `d_m + ISOLATION_DEG`, and the probes at
/// `d_1 − VERIFY_STEP_DEG`, `d_m + VERIFY_STEP_DEG` stand for them).
///
/// ```text
/// FC at the middles:  ¬FC(d_1 − v), FC(M_1), …, FC(M_{m−1}), FC(d_m + v)   monotone
/// first closing interval j:  c = d_j,  below = M_{j−1} (or outer), above = M_j (or outer)
/// ```
///
/// The reference's verification then holds without probes within the cluster
/// (`c ∓ v` is beyond an inner middle) and by the probes above at its ends; its last
/// step runs from `c` with the same inner bounds, and an outer bound stands in at
/// `c ∓ v`: reaching it sends the grasp to the reference.
///
/// Where the first closing interval is the last (`j = m`, as always for a lone cut, the
/// usual case), the probe at `d_m + v` is not made first: the last step's own probes
/// imply it by cone containment ([`own_angle_move`]'s argument), because they lie far
/// inside `(c − v, c + v)`:
///
/// ```text
/// ¬FC(M_{m−1}), then the last step from c = d_m, no outer bound reached:
///     FC(next_up(lo)),  (c + v) − next_up(lo) > v/2  ⇒  cone(next_up(lo)) ⊂ cone(c + v)  ⇒  FC(c + v)
/// ```
///
/// the fact the probe would have found; it still runs where they lie less far inside.
/// The probe at `d_1 − v` is deferred in the same way, to the end: a probe that does not
/// close, far enough above it, implies its answer.
///
/// ```text
/// j > 1:   ¬FC(M_1),  M_1 > d_1 > (d_1 − v) + v/2                    ⇒  ¬FC(d_1 − v)
/// j = 1:   ¬FC(lo)  (the last step's, no outer bound reached),
///          lo − (d_1 − v) > v/2  ⇒  cone(d_1 − v) ⊂ cone(lo)          ⇒  ¬FC(d_1 − v)
/// ```
///
/// Where either would have failed, the answer is `None` either way: a failing probe
/// below contradicts every later step's finding but the last step's reaching its lower
/// bound (`None`) or stopping within `v/2` of `d_1 − v` (then the probe runs).
fn from_cuts(grasp: &Grasp, d: &[f64]) -> Option<f64> {
    let m = d.len();
    let v = VERIFY_STEP_DEG;
    let middle = |i: usize| (d[i - 1] + d[i]) / 2.0;
    // Interval j's middle closes; the first one, then all above it must.
    let closes = |j: usize| {
        if j == m {
            force_closure_at(grasp, d[m - 1] + v)
        } else {
            force_closure_at(grasp, middle(j))
        }
    };
    // The last interval's probe is deferred (see above).
    let j = (1..m).find(|&j| closes(j)).unwrap_or(m);
    if ((j + 1)..=m).any(|k| !closes(k)) {
        return None;
    }
    let c = d[j - 1];
    let (below, below_exact) = if j == 1 {
        (c - v, false)
    } else {
        (middle(j - 1), true)
    };
    let (above, above_exact) = if j == m {
        (c + v, false)
    } else {
        (middle(j), true)
    };
    let (last, reached_below, reached_above) = last_open_within(grasp, c, below, above);
    // An outer bound is not the reference's: reaching it sends the grasp there.
    if !below_exact && reached_below || !above_exact && reached_above {
        return None;
    }
    // With j = 1, `last` is a probe that does not close (reaching `below` returned above).
    let open_below = j > 1 || last - (d[0] - v) > v / 2.0 || !force_closure_at(grasp, d[0] - v);
    let closes_above = j < m || (c + v) - next_up(last) > v / 2.0 || closes(m);
    (open_below && closes_above).then(|| own_angle_move(grasp, last, d[0] - v, d[m - 1] + v))
}

/// [`consistent_with_own_angle`] for a `critical` found between `open_at` (where the
/// exact test does not close the grasp) and `closed_at` (where it does), without its
/// exact test when the own half-angle `a` is farther than [`VERIFY_STEP_DEG`] outside:
///
/// ```text
/// a < open_at − v:    cone(a) ⊂ cone(open_at)  → not force closure at a;  critical ≥ open_at > a
/// a > closed_at + v:  cone(closed_at) ⊂ cone(a) → force closure at a;     critical < closed_at < a
/// ```
///
/// Either way the move changes nothing. (Containment: the rounded edges are within about
/// 2e-15 rad of their angles, see [`NEVER_PROBE_DEG`], and `v` is 1.7e-9 rad; the
/// wrenches are linear in the edges, so a grasp closed at the smaller cone is closed at
/// the larger one.)
fn own_angle_move(grasp: &Grasp, critical: f64, open_at: f64, closed_at: f64) -> f64 {
    let own = grasp.friction.half_angle_deg();
    if own < open_at - VERIFY_STEP_DEG || own > closed_at + VERIFY_STEP_DEG {
        critical
    } else {
        consistent_with_own_angle(grasp, critical)
    }
}

/// The next `f64` above a non-negative finite `x`.
fn next_up(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

/// The fallback and test oracle: bisection on the exact test, to `tolerance_deg`.
///
/// Returns the upper end of the final bracket (a half-angle that closes the grasp), `0.0`
/// if `tolerance_deg` already closes it, `f64::INFINITY` if
/// [`MAX_PROBED_HALF_ANGLE_DEG`] does not.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{critical_half_angle_by_bisection, critical_half_angle_deg};
/// use trigrasp_core::{Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(0.2, 0.0, 0.0, 1.0), c(1.0, 0.5, -1.0, 0.0), c(0.0, 0.7, 1.0, 0.0)],
///     Friction::from_half_angle_deg(30.0).unwrap(),
/// );
/// let b = critical_half_angle_by_bisection(&g, 1e-9);
/// assert!((b - critical_half_angle_deg(&g)).abs() < 1e-8);
/// ```
pub fn critical_half_angle_by_bisection(grasp: &Grasp, tolerance_deg: f64) -> f64 {
    if !force_closure_at(grasp, MAX_PROBED_HALF_ANGLE_DEG) {
        return f64::INFINITY;
    }
    if force_closure_at(grasp, tolerance_deg) {
        return 0.0;
    }
    bisect(grasp, 0.0, MAX_PROBED_HALF_ANGLE_DEG, tolerance_deg)
}

/// Whether the exact test closes `grasp` at `half_angle_deg` (`false` for a half-angle
/// out of range): the probe of every search here.
pub(super) fn force_closure_at(grasp: &Grasp, half_angle_deg: f64) -> bool {
    Friction::from_half_angle_deg(half_angle_deg)
        .is_ok_and(|f| crate::wrench_force_closure(&grasp.with_friction(f)))
}
