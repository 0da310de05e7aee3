//! The critical friction half-angle: the least friction at which a grasp is force closure.

mod candidate;
mod reference;

use crate::{wrench_verdict, Friction, Grasp, Verdict};
use candidate::{guess, Guess};
pub use reference::critical_half_angle_deg_reference;
use reference::{
    bisect, coefficients, consistent_with_own_angle, cubic_roots, frame_parts, last_open_within,
};

/// The largest half-angle the bisection fallback probes, degrees: force closure is decided
/// there to tell "some friction below 90° closes it" from "none does".
pub const MAX_PROBED_HALF_ANGLE_DEG: f64 = 90.0 - 1e-9;

/// How far on each side of a root the exact test must disagree with itself for the root
/// to be trusted as the critical angle, degrees.
pub const VERIFY_STEP_DEG: f64 = 1e-7;

/// The bracket width at which the bisection fallback stops, degrees.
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
/// the tie itself.
///
/// The steps above are the reference ([`critical_half_angle_deg_reference`]). Most grasps
/// take a fast path to the same `f64`: the 20 cubics by fewer products (the same
/// coefficients), their roots by safeguarded Newton steps, the first closing interval by
/// the rounded signs of the cubics alone, then only the reference's own steps at that
/// one root (its bisection of that cubic, its two verification probes, its last step and
/// the move to the own half-angle). Grasps whose root is not isolated, or that the
/// rounded signs say close from 0° or never, go to the reference.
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
    fast_path(grasp).unwrap_or_else(|| critical_half_angle_deg_reference(grasp))
}

/// How far, degrees, every other root must be from the fast path's root: farther than
/// the reference's verification probes reach ([`VERIFY_STEP_DEG`]) with room for the
/// rounding of the guessed roots, so that the reference's neighbouring probes are beyond
/// the fast path's search.
pub const ISOLATION_DEG: f64 = 4.0 * VERIFY_STEP_DEG;

/// How far, degrees, the reference's rounded root may be from the guessed one to be taken
/// as the same root.
const SAME_ROOT_DEG: f64 = 1e-9;

/// The reference's answer by the reference's own steps at its critical root, without its
/// other 19 cubics' roots and its search over their intervals; `None` sends the grasp to
/// the reference.
///
/// ```text
/// guess root c0 of triple t, isolated by ISOLATION_DEG:
///   c  = the reference's root of t's cubic nearest c0 (its coefficients, its bisection)
///   ¬FC(c − VERIFY_STEP_DEG),  FC(c + VERIFY_STEP_DEG)       (the reference's two probes)
///   the reference's last step from c, within c ± VERIFY_STEP_DEG, then its own-angle move
/// ```
///
/// Why this is the reference's `f64`: the reference's premise is that the exact verdict
/// changes only at the cubics' roots (monotone in the half-angle, up to rounding within
/// a probe step of a root). With no other root within [`ISOLATION_DEG`], the probes at
/// `c ∓ VERIFY_STEP_DEG` are in the intervals just below and above `c`, so its binary
/// search ends on the interval starting at `c`, with its `below` and `above` beyond
/// `c ∓ VERIFY_STEP_DEG`. It then makes the same two probes, starts its last step from
/// the same `c` and, as long as that step stays within `c ± VERIFY_STEP_DEG`, probes the
/// same `f64`s in the same order; the own-angle move is the same function. The tests compare the two on 1,000,000 grasps.
fn fast_path(grasp: &Grasp) -> Option<f64> {
    match guess(grasp, ISOLATION_DEG) {
        // Where no interval closes by rounded arithmetic, the reference's probes may
        // still close by the exact test's rounding (three equal normals on the lattice
        // at 45°): its own path decides.
        Guess::Never
        | Guess::FromZero
        | Guess::At {
            isolated: false, ..
        } => None,
        Guess::At { triple, tau, .. } => {
            let [p, q, r] = candidate::TRIPLES[triple];
            let mut roots = [0.0; 3];
            let n = cubic_roots(coefficients(&frame_parts(grasp), p, q, r), &mut roots);
            let nearest = roots[..n]
                .iter()
                .copied()
                .min_by(|a, b| (a - tau).abs().total_cmp(&(b - tau).abs()))?;
            let c = nearest.atan().to_degrees();
            let guessed = tau.atan().to_degrees();
            if !(c > 0.0 && c <= MAX_PROBED_HALF_ANGLE_DEG && (c - guessed).abs() <= SAME_ROOT_DEG)
            {
                return None;
            }
            let (below, above) = (c - VERIFY_STEP_DEG, c + VERIFY_STEP_DEG);
            if force_closure_at(grasp, below) || !force_closure_at(grasp, above) {
                return None;
            }
            match last_open_within(grasp, c, below, above) {
                (last, false) => Some(consistent_with_own_angle(grasp, last)),
                _ => None,
            }
        }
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

pub(super) fn force_closure_at(grasp: &Grasp, half_angle_deg: f64) -> bool {
    Friction::from_half_angle_deg(half_angle_deg)
        .is_ok_and(|f| wrench_verdict(&grasp.with_friction(f)) == Verdict::ForceClosure)
}
