//! The critical friction half-angle: the least friction at which a grasp is force closure.

use nalgebra::{Vector2, Vector3};

use crate::{grasp_frame, wrench_verdict, Friction, Grasp, Verdict};

/// The largest half-angle the bisection fallback probes, degrees: force closure is decided
/// there to tell "some friction below 90° closes it" from "none does".
pub const MAX_PROBED_HALF_ANGLE_DEG: f64 = 90.0 - 1e-9;

/// How far on each side of a root the exact test must disagree with itself for the root
/// to be trusted as the critical angle, degrees.
pub const VERIFY_STEP_DEG: f64 = 1e-7;

/// The bracket width at which the bisection fallback stops, degrees.
pub const FALLBACK_TOLERANCE_DEG: f64 = 1e-10;

/// The most roots: 20 cubics of 3 roots each.
const MAX_ROOTS: usize = 60;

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
    consistent_with_own_angle(grasp, critical_from_roots(grasp))
}

/// `critical` moved, if need be, to agree with the exact verdict at the grasp's own
/// half-angle `a` (the rounded roots may put a critical angle within
/// [`VERIFY_STEP_DEG`] on the wrong side of `a`):
///
/// ```text
/// force closure at a,  critical ≥ a   →  the largest double below a
/// not force closure,   critical < a   →  a
/// ```
fn consistent_with_own_angle(grasp: &Grasp, critical: f64) -> f64 {
    let own = grasp.friction.half_angle_deg();
    let closes = wrench_verdict(grasp) == Verdict::ForceClosure;
    match (closes, critical < own) {
        (true, false) => own.next_down(),
        (false, true) => own,
        _ => critical,
    }
}

fn critical_from_roots(grasp: &Grasp) -> f64 {
    let mut roots = [0.0; MAX_ROOTS + 1];
    let found = positive_roots(grasp, &mut roots[1..]);
    // Cut points in degrees: 0, then the distinct roots in (0°, MAX_PROBED_HALF_ANGLE_DEG]
    // (nearer 90° a root would make an interval too thin to probe).
    let mut n = 0;
    for k in 1..=found {
        let deg = roots[k].atan().to_degrees();
        if deg > 0.0 && deg <= MAX_PROBED_HALF_ANGLE_DEG {
            n += 1;
            roots[n] = deg;
        }
    }
    let cuts = &mut roots[..n + 1];
    cuts.sort_by(f64::total_cmp);
    let mut distinct = 1;
    for k in 1..cuts.len() {
        if cuts[k] > cuts[distinct - 1] {
            cuts[distinct] = cuts[k];
            distinct += 1;
        }
    }
    let n = distinct - 1;
    let cuts = &cuts[..distinct];
    let closes = |k: usize| {
        let hi = cuts.get(k + 1).copied().unwrap_or(90.0);
        let mid = (cuts[k] + hi) / 2.0;
        force_closure_at(grasp, mid)
    };
    // Intervals k = 0..=n, [cuts[k], cuts[k+1]]; find the first that closes.
    let (mut lo, mut hi) = (0, n + 1);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if closes(mid) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    let mid_of = |k: usize| (cuts[k] + cuts.get(k + 1).copied().unwrap_or(90.0)) / 2.0;
    // What the probes proved: no closure at `below`, closure at `above`.
    let below = if lo == 0 { 0.0 } else { mid_of(lo - 1) };
    if lo > n {
        return if force_closure_at(grasp, MAX_PROBED_HALF_ANGLE_DEG) {
            // A root was missed above the last probe: bisect what is left.
            let near = bisect(
                grasp,
                below,
                MAX_PROBED_HALF_ANGLE_DEG,
                FALLBACK_TOLERANCE_DEG,
            );
            last_open_half_angle(grasp, near, below, MAX_PROBED_HALF_ANGLE_DEG)
        } else {
            f64::INFINITY
        };
    }
    let (c, above) = (cuts[lo], mid_of(lo));
    // The root is trusted only if the exact test changes its mind right there; a root of
    // the rounded cubic can be misplaced or missed where the wrenches span many orders of
    // magnitude, and then bisection between the two probes decides.
    let not_below = c - VERIFY_STEP_DEG <= below || !force_closure_at(grasp, c - VERIFY_STEP_DEG);
    let closes_above = c + VERIFY_STEP_DEG >= above || force_closure_at(grasp, c + VERIFY_STEP_DEG);
    let near = if not_below && closes_above {
        c
    } else {
        bisect(grasp, below, above, FALLBACK_TOLERANCE_DEG)
    };
    last_open_half_angle(grasp, near, below, above)
}

/// The exact decision at the critical angle: the largest `f64` half-angle in
/// `[below, above)` at which the exact test does not close the grasp, found from `near`
/// (a root or a bisection result a few units in the last place off) by doubling steps
/// outward, then bisection on the `f64`s between the two last probes.
///
/// ```text
/// returns c:  not force closure at c,  force closure at next_up(c)
/// ```
///
/// The exact verdict is monotone in the half-angle (the grasp frame makes two contacts'
/// wrenches exact), so every half-angle `a` then has `c < a ⇔ force closure at a`, ties
/// included: a half-angle at which the grasp is exactly marginal (30° for two contacts
/// on sides of the paper's trapezoid meeting at 60°) gives a critical angle of at least
/// that half-angle, never one rounded just below it. `below` is known not to close (or
/// is 0) and `above` to close; a `near` of 0 stays 0.
fn last_open_half_angle(grasp: &Grasp, near: f64, below: f64, above: f64) -> f64 {
    if near <= 0.0 {
        return near;
    }
    let ulp = |x: f64| next_up(x) - x;
    let (mut lo, mut hi);
    if force_closure_at(grasp, near) {
        hi = near;
        let mut step = ulp(near);
        loop {
            lo = (near - step).max(below);
            if lo <= below || !force_closure_at(grasp, lo) {
                break;
            }
            hi = lo;
            step *= 2.0;
        }
    } else {
        lo = near;
        let mut step = ulp(near);
        loop {
            hi = (near + step).min(above);
            if hi >= above || force_closure_at(grasp, hi) {
                break;
            }
            lo = hi;
            step *= 2.0;
        }
    }
    // Bisection on the bit patterns (positive floats are ordered as their bits).
    while next_up(lo) < hi {
        let mid = f64::from_bits(lo.to_bits() + (hi.to_bits() - lo.to_bits()) / 2);
        if force_closure_at(grasp, mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    lo
}

/// The next `f64` above a non-negative finite `x`.
fn next_up(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

/// Bisection on the exact test between `lo` (known not to close, or 0) and `hi` (known to
/// close), to `tolerance_deg`; returns the closing end of the last bracket.
fn bisect(grasp: &Grasp, mut lo: f64, mut hi: f64, tolerance_deg: f64) -> f64 {
    while hi - lo > tolerance_deg {
        let mid = (lo + hi) / 2.0;
        if mid <= lo || mid >= hi {
            break;
        }
        if force_closure_at(grasp, mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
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

fn force_closure_at(grasp: &Grasp, half_angle_deg: f64) -> bool {
    Friction::from_half_angle_deg(half_angle_deg)
        .is_ok_and(|f| wrench_verdict(&grasp.with_friction(f)) == Verdict::ForceClosure)
}

/// Writes the sign-changing roots τ > 0 of the 20 triple cubics into `out`; returns how
/// many.
fn positive_roots(grasp: &Grasp, out: &mut [f64]) -> usize {
    let (o, l) = grasp_frame(grasp);
    let mut nt = [(Vector3::zeros(), Vector3::zeros()); 3];
    for (i, c) in grasp.contacts.iter().enumerate() {
        let n = c.normal;
        let t = Vector2::new(-n.y, n.x);
        let r = (c.point - o) / l;
        nt[i] = (
            Vector3::new(n.x, n.y, r.perp(&n)),
            Vector3::new(t.x, t.y, r.perp(&t)),
        );
    }
    // Wrench k: finger k / 2, σ = −1 for k even, +1 for k odd.
    let part = |k: usize| {
        let (n, t) = nt[k / 2];
        (n, if k.is_multiple_of(2) { -t } else { t })
    };
    let mut count = 0;
    for p in 0..6 {
        for q in p + 1..6 {
            for r in q + 1..6 {
                let ((np, tp), (nq, tq), (nr, tr)) = (part(p), part(q), part(r));
                let d = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>| a.dot(&b.cross(&c));
                let coeffs = [
                    d(np, nq, nr),
                    d(tp, nq, nr) + d(np, tq, nr) + d(np, nq, tr),
                    d(tp, tq, nr) + d(tp, nq, tr) + d(np, tq, tr),
                    d(tp, tq, tr),
                ];
                count += cubic_roots(coeffs, &mut out[count..]);
            }
        }
    }
    count
}

/// The sign-changing roots τ > 0 of `c0 + c1 τ + c2 τ² + c3 τ³`, by bisection on its
/// monotone pieces; returns how many were written.
fn cubic_roots(c: [f64; 4], out: &mut [f64]) -> usize {
    let Some(deg) = (0..4).rev().find(|&m| c[m] != 0.0) else {
        return 0;
    };
    let p = |t: f64| ((c[3] * t + c[2]) * t + c[1]) * t + c[0];
    // Every root satisfies |τ| ≤ 1 + max |c_m / c_deg| (Cauchy).
    let bound = 1.0
        + c[..deg]
            .iter()
            .map(|x| (x / c[deg]).abs())
            .fold(0.0, f64::max);
    // Stationary points: roots of 3 c3 τ² + 2 c2 τ + c1.
    let mut cuts = [0.0, bound, bound, bound];
    let (a, b, cc) = (3.0 * c[3], 2.0 * c[2], c[1]);
    if a != 0.0 {
        let disc = b * b - 4.0 * a * cc;
        if disc > 0.0 {
            let s = disc.sqrt();
            let q = -0.5 * (b + b.signum() * s);
            cuts[1] = q / a;
            cuts[2] = if q != 0.0 { cc / q } else { -b / a - cuts[1] };
        }
    } else if b != 0.0 {
        cuts[1] = -cc / b;
    }
    for x in &mut cuts[1..3] {
        *x = x.clamp(0.0, bound);
    }
    cuts.sort_by(f64::total_cmp);
    let mut n = 0;
    for w in cuts.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        let (plo, phi) = (p(lo), p(hi));
        if !(plo < 0.0 && phi > 0.0 || plo > 0.0 && phi < 0.0) || lo == 0.0 && plo == 0.0 {
            continue;
        }
        let rising = phi > 0.0;
        loop {
            let mid = lo + (hi - lo) / 2.0;
            if mid <= lo || mid >= hi {
                break;
            }
            if (p(mid) > 0.0) == rising {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        if n < out.len() && hi > 0.0 {
            out[n] = hi;
            n += 1;
        }
    }
    n
}
