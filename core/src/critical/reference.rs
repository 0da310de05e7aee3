//! The reference algorithm for the critical half-angle: every cubic's roots, a binary
//! search over the intervals they cut, verification probes, a bisection fallback and the
//! exact test's own decision. [`super::critical_half_angle_deg`] falls back to it
//! whenever its fast path cannot confirm its answer, and the tests compare the two bit
//! for bit.

use nalgebra::{Vector2, Vector3};

use super::{
    force_closure_at, next_up, FALLBACK_TOLERANCE_DEG, MAX_PROBED_HALF_ANGLE_DEG, VERIFY_STEP_DEG,
};
use crate::{grasp_frame, wrench_verdict, Grasp, Verdict};

/// The most roots: 20 cubics of 3 roots each.
const MAX_ROOTS: usize = 60;

/// The critical half-angle by the reference algorithm (the one before the fast path):
/// the same `f64` as [`crate::critical_half_angle_deg`], kept as the fallback and as the
/// tests' reference.
///
/// ```text
/// roots of the 20 cubics  →  binary search over the intervals (exact tests)
///   →  the root, verified at ±VERIFY_STEP_DEG (else bisection)
///   →  the largest f64 half-angle that the exact test does not close
/// ```
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{critical_half_angle_deg, critical_half_angle_deg_reference};
/// use trigrasp_core::{Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(0.2, 0.0, 0.0, 1.0), c(1.0, 0.5, -1.0, 0.0), c(0.0, 0.7, 1.0, 0.0)],
///     Friction::from_half_angle_deg(30.0).unwrap(),
/// );
/// let (fast, reference) = (critical_half_angle_deg(&g), critical_half_angle_deg_reference(&g));
/// assert_eq!(fast.to_bits(), reference.to_bits());
/// ```
#[doc(hidden)]
pub fn critical_half_angle_deg_reference(grasp: &Grasp) -> f64 {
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
pub(super) fn consistent_with_own_angle(grasp: &Grasp, critical: f64) -> f64 {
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
/// included (up to the rounding of the cone edges: within a few units in the last place
/// of a root that no tie fixes, the verdict can flip back and forth, and the search's
/// path decides which of those `f64`s it returns): a half-angle at which the grasp is exactly marginal (30° for two contacts
/// on sides of the paper's trapezoid meeting at 60°) gives a critical angle of at least
/// that half-angle, never one rounded just below it. `below` is known not to close (or
/// is 0) and `above` to close; a `near` of 0 stays 0.
fn last_open_half_angle(grasp: &Grasp, near: f64, below: f64, above: f64) -> f64 {
    last_open_within(grasp, near, below, above).0
}

/// [`last_open_half_angle`], and whether its search reached `below`, and `above` (the
/// fast path may pass nearer bounds than the reference's and must then leave the grasp
/// to the reference).
pub(super) fn last_open_within(
    grasp: &Grasp,
    near: f64,
    below: f64,
    above: f64,
) -> (f64, bool, bool) {
    if near <= 0.0 {
        return (near, false, false);
    }
    let (mut reached_below, mut reached_above) = (false, false);
    let ulp = |x: f64| next_up(x) - x;
    let (mut lo, mut hi);
    if force_closure_at(grasp, near) {
        hi = near;
        let mut step = ulp(near);
        loop {
            lo = (near - step).max(below);
            if lo <= below {
                reached_below = true;
                break;
            }
            if !force_closure_at(grasp, lo) {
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
            if hi >= above {
                reached_above = true;
                break;
            }
            if force_closure_at(grasp, hi) {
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
    (lo, reached_below, reached_above)
}

/// Bisection on the exact test between `lo` (known not to close, or 0) and `hi` (known to
/// close), to `tolerance_deg`; returns the closing end of the last bracket.
pub(super) fn bisect(grasp: &Grasp, mut lo: f64, mut hi: f64, tolerance_deg: f64) -> f64 {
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

/// Writes the sign-changing roots τ > 0 of the 20 triple cubics into `out`; returns how
/// many.
fn positive_roots(grasp: &Grasp, out: &mut [f64]) -> usize {
    let nt = frame_parts(grasp);
    let mut count = 0;
    for p in 0..6 {
        for q in p + 1..6 {
            for r in q + 1..6 {
                count += cubic_roots(coefficients(&nt, p, q, r), &mut out[count..]);
            }
        }
    }
    count
}

/// `(N_i, T_i)` of each finger in the grasp frame.
pub(super) fn frame_parts(grasp: &Grasp) -> [(Vector3<f64>, Vector3<f64>); 3] {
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
    nt
}

/// The reference's coefficients of the cubic `det(w_p, w_q, w_r)(τ)`, `p < q < r`.
pub(super) fn coefficients(
    nt: &[(Vector3<f64>, Vector3<f64>); 3],
    p: usize,
    q: usize,
    r: usize,
) -> [f64; 4] {
    // Wrench k: finger k / 2, σ = −1 for k even, +1 for k odd.
    // Negation as a product with −1, exact: a branch-free select of the sign.
    let part = |k: usize| {
        let (n, t) = &nt[k / 2];
        (*n, t * if k.is_multiple_of(2) { -1.0 } else { 1.0 })
    };
    let ((np, tp), (nq, tq), (nr, tr)) = (part(p), part(q), part(r));
    let d = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>| a.dot(&b.cross(&c));
    [
        d(np, nq, nr),
        d(tp, nq, nr) + d(np, tq, nr) + d(np, nq, tr),
        d(tp, tq, nr) + d(tp, nq, tr) + d(np, tq, tr),
        d(tp, tq, tr),
    ]
}

/// The sign-changing roots τ > 0 of `c0 + c1 τ + c2 τ² + c3 τ³`, by bisection on its
/// monotone pieces; returns how many were written.
pub(super) fn cubic_roots(c: [f64; 4], out: &mut [f64]) -> usize {
    cubic_roots_in(c, out, |_, _| true)
}

/// [`cubic_roots`], bisecting only the monotone pieces `[lo, hi]` for which
/// `wanted(lo, hi)`: the same roots there, bit for bit.
pub(super) fn cubic_roots_in(
    c: [f64; 4],
    out: &mut [f64],
    wanted: impl Fn(f64, f64) -> bool,
) -> usize {
    cubic_roots_by(c, out, wanted, bisect_piece)
}

/// [`cubic_roots_in`] with the root of each wanted piece found by `solve(c, lo, hi,
/// rising)`, which must return what [`bisect_piece`] returns there.
pub(super) fn cubic_roots_by(
    c: [f64; 4],
    out: &mut [f64],
    wanted: impl Fn(f64, f64) -> bool,
    solve: impl Fn(&[f64; 4], f64, f64, bool) -> f64,
) -> usize {
    let Some(deg) = (0..4).rev().find(|&m| c[m] != 0.0) else {
        return 0;
    };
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
        let (lo, hi) = (w[0], w[1]);
        let (plo, phi) = (horner(&c, lo), horner(&c, hi));
        if !(plo < 0.0 && phi > 0.0 || plo > 0.0 && phi < 0.0) || lo == 0.0 && plo == 0.0 {
            continue;
        }
        if !wanted(lo, hi) {
            continue;
        }
        let root = solve(&c, lo, hi, phi > 0.0);
        if n < out.len() && root > 0.0 {
            out[n] = root;
            n += 1;
        }
    }
    n
}

/// The cubic `c0 + c1 τ + c2 τ² + c3 τ³` at `t`, by Horner's rule (the reference's
/// rounding, which every root search here reproduces).
#[inline(always)]
pub(super) fn horner(c: &[f64; 4], t: f64) -> f64 {
    ((c[3] * t + c[2]) * t + c[1]) * t + c[0]
}

/// The reference's bisection of one monotone piece `[lo, hi]` (the rounded cubic has the
/// sign of `rising` at `hi`, the other one at `lo`): the `hi` of its last bracket.
pub(super) fn bisect_piece(c: &[f64; 4], mut lo: f64, mut hi: f64, rising: bool) -> f64 {
    loop {
        let mid = lo + (hi - lo) / 2.0;
        if mid <= lo || mid >= hi {
            break;
        }
        if (horner(c, mid) > 0.0) == rising {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}
