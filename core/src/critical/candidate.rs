//! The fast path's guess: where, by floating-point arithmetic alone, the grasp starts to
//! close. Nothing here decides anything; the exact test confirms or rejects the guess.

use nalgebra::Vector3;

use super::bracket::guess_bracketed;
use super::reference::frame_parts;
use crate::predicate::TRIPLES;
use crate::Grasp;

/// What rounded arithmetic suggests about where the exact test starts to close a grasp.
// Made once per grasp and taken apart at once, on the stack: boxing would allocate.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Guess {
    /// Already the first interval (from 0° to the first root) closes.
    FromZero,
    /// No interval closes.
    Never,
    /// The grasp starts to close at a root: every root within `2 · isolation` degrees of
    /// it (itself included), as `(triple, τ)`; `clear` when they all fit and it is more
    /// than `2 · isolation` from 0°.
    At {
        /// `(triple index, rounded root τ)`, the first `len` entries.
        near: [(usize, f64); MAX_NEAR],
        /// Their roots in degrees, `atan(τ)` as the guess took them.
        deg: [f64; MAX_NEAR],
        /// How many.
        len: usize,
        /// All fit, and 0° is far.
        clear: bool,
    },
}

/// The most roots kept around the critical one; more (a tie of many cubics) sends the
/// grasp to the reference.
pub(super) const MAX_NEAR: usize = 12;

/// `tan` of the largest half-angle the reference probes, rounded up: roots beyond it are
/// not cut points (the reference drops them too), so the root search stops there.
pub(super) const TAU_LIMIT: f64 = 6.0e10;

/// Newton steps per root at most; each step is safeguarded by its bracket, so a root is
/// found to the last few bits in far fewer on the smooth cubics of real grasps.
const MAX_NEWTON_STEPS: usize = 60;

/// The relative step at which the Newton steps stop: the guess needs the root only to
/// tell it from the others (the reference's own bisection gives its bits).
const ROOT_RELATIVE_TOLERANCE: f64 = 1e-13;

/// The coefficients of `det(w_p, w_q, w_r)(τ) / cos³a` for each triple, in the grasp
/// frame. Two wrenches of one finger give a cubic with a double factor:
///
/// ```text
/// (N − τT) × (N + τT) = 2τ·(N × T)      so det = 2τ·(N × T)·(N_r ± τ·T_r)
/// one wrench per finger: D + τ·Σσ_i A_i + τ²·Σσ_iσ_j B_ij + τ³·σ_0σ_1σ_2·C
/// ```
#[cfg(test)]
pub(super) fn cubics(grasp: &Grasp) -> [[f64; 4]; 20] {
    Parts::of(grasp).cubics()
}

/// What [`cubics`] builds its coefficients from: the wrench parts `N_i`, `T_i` in the
/// grasp frame (the reference's own, [`frame_parts`]), the eight triple products of one
/// part per finger, and `2·N_i × T_i`.
pub(super) struct Parts {
    /// `(N_i, T_i)` of each finger, as [`frame_parts`] gives them.
    pub(super) nt: [(Vector3<f64>, Vector3<f64>); 3],
    d0: f64,
    a: [f64; 3],
    b01: f64,
    b02: f64,
    b12: f64,
    c3: f64,
    m: [Vector3<f64>; 3],
}

impl Parts {
    pub(super) fn of(grasp: &Grasp) -> Self {
        let nt = frame_parts(grasp);
        let (n, t) = (nt.map(|p| p.0), nt.map(|p| p.1));
        let d = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>| a.dot(&b.cross(&c));
        Self {
            d0: d(n[0], n[1], n[2]),
            a: [
                d(t[0], n[1], n[2]),
                d(n[0], t[1], n[2]),
                d(n[0], n[1], t[2]),
            ],
            b01: d(t[0], t[1], n[2]),
            b02: d(t[0], n[1], t[2]),
            b12: d(n[0], t[1], t[2]),
            c3: d(t[0], t[1], t[2]),
            m: [0, 1, 2].map(|i| 2.0 * n[i].cross(&t[i])),
            nt,
        }
    }

    /// The 20 cubics' coefficients, `TRIPLES`' order.
    pub(super) fn cubics(&self) -> [[f64; 4]; 20] {
        // One call per triple, each with its triple known when compiled: a loop over the
        // triples decided each one's form at run time, a third of this function's
        // instructions.
        macro_rules! each {
            ($($k:literal)*) => { [$(self.cubic::<$k>()),*] };
        }
        each!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19)
    }

    /// The coefficients of the cubic of `TRIPLES[K]`.
    #[inline(always)]
    fn cubic<const K: usize>(&self) -> [f64; 4] {
        let (p, q, r) = TRIPLES[K];
        let sigma = |w: usize| if w.is_multiple_of(2) { -1.0 } else { 1.0 };
        let (fp, fq, fr) = (p / 2, q / 2, r / 2);
        let (n, t, m) = (self.nt.map(|p| p.0), self.nt.map(|p| p.1), &self.m);
        if fp == fq {
            [0.0, m[fp].dot(&n[fr]), sigma(r) * m[fp].dot(&t[fr]), 0.0]
        } else if fq == fr {
            [0.0, m[fq].dot(&n[fp]), sigma(p) * m[fq].dot(&t[fp]), 0.0]
        } else {
            let (s0, s1, s2) = (sigma(p), sigma(q), sigma(r));
            let a = &self.a;
            [
                self.d0,
                s0 * a[0] + s1 * a[1] + s2 * a[2],
                s0 * s1 * self.b01 + s0 * s2 * self.b02 + s1 * s2 * self.b12,
                s0 * s1 * s2 * self.c3,
            ]
        }
    }
}

/// The 20 cubics' coefficients as columns (`0[j][k]`: coefficient `j` of cubic `k`), so
/// that [`closes`] evaluates them side by side.
pub(super) struct Columns([[f64; 20]; 4]);

impl Columns {
    pub(super) fn of(c: &[[f64; 4]; 20]) -> Self {
        let mut cols = [[0.0; 20]; 4];
        for (k, c) in c.iter().enumerate() {
            for j in 0..4 {
                cols[j][k] = c[j];
            }
        }
        Self(cols)
    }
}

/// Whether the rounded determinants at `tau` say force closure: every pair plane has
/// wrenches strictly on both sides.
pub(super) fn closes(c: &Columns, tau: f64) -> bool {
    let [c0, c1, c2, c3] = &c.0;
    let mut v = [0.0; 20];
    for k in 0..20 {
        v[k] = ((c3[k] * tau + c2[k]) * tau + c1[k]) * tau + c0[k];
    }
    let (mut pos, mut neg) = (0u32, 0u32);
    for (k, &v) in v.iter().enumerate() {
        pos |= u32::from(v > 0.0) << k;
        neg |= u32::from(v < 0.0) << k;
    }
    crate::wrench_batch::pairs::all_split(pos, neg)
}

/// The guess: the roots of the 20 cubics cut `τ > 0` into intervals; the first whose
/// middle the rounded determinants call force closure starts at the guessed angle.
/// `isolation`: how far, degrees, the other roots must be from the chosen one.
///
/// Most grasps get it from the roots near where they start to close alone
/// ([`guess_bracketed`]); the rest by the search of all roots ([`guess_from_all`]).
pub(super) fn guess(c: &[[f64; 4]; 20], isolation: f64) -> Guess {
    let cols = Columns::of(c);
    guess_bracketed(c, &cols, isolation).unwrap_or_else(|| guess_from_all(c, &cols, isolation))
}

/// The index in [`TRIPLES`] of `(0, 2, 4)`, a triple of one wrench per finger: its
/// cubic's constant term is the determinant of the three normal wrenches
/// `det(N_0, N_1, N_2)`, which all eight such cubics share.
const ONE_PER_FINGER: usize = 5;
const _: () = assert!(
    TRIPLES[ONE_PER_FINGER].0 == 0
        && TRIPLES[ONE_PER_FINGER].1 == 2
        && TRIPLES[ONE_PER_FINGER].2 == 4
);

/// Whether a grasp is worth asking first whether it closes from 0° (a routing choice
/// only: every path gives the reference's answer). The grasps that do, and that the
/// rounded signs misjudge, are those whose normal wrenches are exactly dependent (the
/// rounded `det(N_0, N_1, N_2)` of `cubics` is 0: on the trapezoid, contacts on its two
/// parallel sides only, Fig. 8(a)), so that the rounded signs meet exact zeros; and a
/// grasp that closes at every half-angle however small has 0 in the convex hull of its
/// normals (the limit of its cone edges, which positively span the plane), so two
/// opposed normals:
///
/// ```text
/// 0 = Σ λ_i n_i, λ ≥ 0 not all 0   ⇒   0 = |Σ λ_i n_i|² = Σ λ_i² + 2 Σ_{i<j} λ_i λ_j n_i·n_j
///                                  ⇒   some n_i·n_j < 0
/// ```
pub(super) fn may_close_from_zero(grasp: &Grasp, c: &[[f64; 4]; 20]) -> bool {
    let n = grasp.contacts.map(|c| c.normal);
    c[ONE_PER_FINGER][0] == 0.0 && (0..3).any(|i| n[i].dot(&n[(i + 1) % 3]) < 0.0)
}

/// The root of `τ·(c1 + c2·τ)` (`c0`, `c3` zero: two wrenches of one finger), `−c1/c2`,
/// when it is a cut point (in `(0, TAU_LIMIT]`); `None` for a full cubic or no such root.
pub(super) fn cheap_root(c: &[f64; 4]) -> Option<f64> {
    let r = -c[1] / c[2];
    (c[0] == 0.0 && c[3] == 0.0 && r > 0.0 && r <= TAU_LIMIT).then_some(r)
}

/// Whether `c` is a cubic of two wrenches of one finger, `τ·(c1 + c2·τ)`.
pub(super) fn is_cheap(c: &[f64; 4]) -> bool {
    c[0] == 0.0 && c[3] == 0.0
}

/// The roots of one cubic as the full search takes them: [`cheap_root`]'s, or the
/// sign-changing ones of [`positive_roots`]; how many were written.
pub(super) fn cubic_roots(c: &[f64; 4], out: &mut [f64; 3]) -> usize {
    if is_cheap(c) {
        cheap_root(c).map_or(0, |r| {
            out[0] = r;
            1
        })
    } else {
        positive_roots(c, out)
    }
}

/// [`guess`] by the roots of all 20 cubics.
pub(super) fn guess_from_all(c: &[[f64; 4]; 20], cols: &Columns, isolation: f64) -> Guess {
    let mut found = [(0.0, 0); 60];
    let mut n = 0;
    for (t, c) in c.iter().enumerate() {
        let mut r = [0.0; 3];
        let m = cubic_roots(c, &mut r);
        for &x in &r[..m] {
            found[n] = (x, t);
            n += 1;
        }
    }
    let found = &mut found[..n];
    // Every root is positive and finite, and positive doubles are ordered as their bits:
    // integer keys sort in fewer instructions than `total_cmp`.
    found.sort_unstable_by_key(|a| a.0.to_bits());
    let mut roots = [0.0; 60];
    for (r, f) in roots.iter_mut().zip(found.iter()) {
        *r = f.0;
    }
    let roots = &roots[..n];
    let mut firsts = [0; 60];
    let firsts = clusters(roots, &mut firsts);
    // Intervals k = 0..=clusters (interval k starts at cluster k − 1); the first that
    // closes.
    let first = first_closing(cols, 0..firsts.len() + 1, |k| {
        cluster_probe(roots, firsts, k)
    });
    match first {
        0 => Guess::FromZero,
        k if k > firsts.len() => Guess::Never,
        k => {
            let deg = |j: usize| roots[j].atan().to_degrees();
            let start = firsts[k - 1];
            let (at, reach) = (deg(start), 2.0 * isolation);
            let (mut near, mut degs, mut len) = ([(0, 0.0); MAX_NEAR], [0.0; MAX_NEAR], 0);
            let mut clear = at > reach;
            // The roots are sorted and atan is monotone: walk outwards from the start.
            let (mut a, mut b) = (start, start + 1);
            while a > 0 && at - deg(a - 1) <= reach {
                a -= 1;
            }
            while b < n && deg(b) - at <= reach {
                b += 1;
            }
            for (j, &(tau, t)) in found.iter().enumerate().take(b).skip(a) {
                if len == MAX_NEAR {
                    clear = false;
                    break;
                }
                (near[len], degs[len]) = ((t, tau), deg(j));
                len += 1;
            }
            Guess::At {
                near,
                deg: degs,
                len,
                clear,
            }
        }
    }
}

/// The relative gap within which sorted roots count as one cluster: ties of several
/// cubics, often a unit in the last place apart. An interval between two of them has its
/// middle on their own rounding noise, where the rounded signs say nothing (a zero or a
/// wrong sign sends the binary search past the start), so the searches over intervals
/// step over them. A cluster spans at most `1e-10·τ/(1 + τ²) ≤ 5e-11` rad, far inside
/// the neighbourhood's reach (`2 · ISOLATION_DEG`, 1.4e-8 rad), which gathers all of it.
const TIE_RELATIVE: f64 = 1e-10;

/// The index of the first root of each cluster of the sorted positive `roots` (a root
/// joins the cluster whose first root is within [`TIE_RELATIVE`] of it), written into
/// `out`: the slice of them.
pub(super) fn clusters<'a>(roots: &[f64], out: &'a mut [usize; 60]) -> &'a [usize] {
    let mut n = 0;
    for (k, &r) in roots.iter().enumerate() {
        if n == 0 || r > roots[out[n - 1]] * (1.0 + TIE_RELATIVE) {
            out[n] = k;
            n += 1;
        }
    }
    &out[..n]
}

/// The probe of interval `k` of the positive axis cut at the sorted points `cuts`, taken
/// in clusters (`firsts` from [`clusters`]): interval `k` runs from the last cut of
/// cluster `k − 1` to the first of cluster `k`, and is probed at
///
/// ```text
/// lo + (hi − lo)/2   between two clusters,   hi/2   the first,   2·lo + 1   the last,   1   no cut
/// ```
///
/// With every cut its own cluster, interval `k` runs from cut `k − 1` to cut `k`.
pub(super) fn cluster_probe(cuts: &[f64], firsts: &[usize], k: usize) -> f64 {
    let lo = match k {
        0 => None,
        k if k < firsts.len() => Some(cuts[firsts[k] - 1]),
        _ => cuts.last().copied(),
    };
    match (lo, firsts.get(k).map(|&i| cuts[i])) {
        (None, None) => 1.0,
        (None, Some(hi)) => hi / 2.0,
        (Some(lo), None) => 2.0 * lo + 1.0,
        (Some(lo), Some(hi)) => middle(lo, hi),
    }
}

/// The middle of `[lo, hi]` as every probe between two cuts takes it.
#[inline(always)]
pub(super) fn middle(lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) / 2.0
}

/// The first `k` of `range` whose `probe(k)` the rounded determinants call force closure,
/// by binary search (force closure taken as monotone in τ, as the guess takes it; the
/// exact probes check it); `range.end` when none does.
#[inline(always)]
pub(super) fn first_closing(
    cols: &Columns,
    range: std::ops::Range<usize>,
    probe: impl Fn(usize) -> f64,
) -> usize {
    let (mut lo, mut hi) = (range.start, range.end);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if closes(cols, probe(mid)) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    lo
}

/// The sign-changing roots in `(0, TAU_LIMIT]` of the cubic `c`, by Newton steps kept
/// inside a bracket on each monotone piece; returns how many were written.
fn positive_roots(c: &[f64; 4], out: &mut [f64]) -> usize {
    roots_within(c, 0.0, TAU_LIMIT, out)
}

/// The stationary points of the cubic `c`, the roots of `3·c3·τ² + 2·c2·τ + c1` by the
/// stable form of the quadratic formula (no cancellation where `c3` is tiny); NaN for
/// each that does not exist.
pub(super) fn stationary_points(c: &[f64; 4]) -> (f64, f64) {
    let (a, b, cc) = (3.0 * c[3], 2.0 * c[2], c[1]);
    if a != 0.0 {
        let disc = b * b - 4.0 * a * cc;
        if disc > 0.0 {
            let q = -0.5 * (b + b.signum() * disc.sqrt());
            let s1 = q / a;
            return (s1, if q != 0.0 { cc / q } else { -b / a - s1 });
        }
    } else if b != 0.0 {
        return (-cc / b, f64::NAN);
    }
    (f64::NAN, f64::NAN)
}

/// [`positive_roots`] on `[from, to]` (`0 ≤ from < to ≤ TAU_LIMIT`): the monotone pieces
/// cut to it, so that a root is bracketed from the start.
pub(super) fn roots_within(c: &[f64; 4], from: f64, to: f64, out: &mut [f64]) -> usize {
    let p = |t: f64| ((c[3] * t + c[2]) * t + c[1]) * t + c[0];
    let dp = |t: f64| (3.0 * c[3] * t + 2.0 * c[2]) * t + c[1];
    let (s1, s2) = stationary_points(c);
    let mut cuts = [from, s1, s2, to];
    for x in &mut cuts[1..3] {
        *x = if x.is_nan() { to } else { x.clamp(from, to) };
    }
    cuts.sort_unstable_by(f64::total_cmp);
    let mut n = 0;
    for w in cuts.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        let (plo, phi) = (p(lo), p(hi));
        if !(plo < 0.0 && phi > 0.0 || plo > 0.0 && phi < 0.0) {
            continue;
        }
        let rising = phi > 0.0;
        // Wide brackets shrink geometrically first: from far away a Newton step on a
        // cubic only gains a third.
        while hi > 2.0 * lo.max(0.5) {
            let x = if lo > 0.5 {
                (lo * hi).sqrt()
            } else {
                if hi > 4.0 {
                    hi.sqrt()
                } else {
                    0.5 * hi
                }
            };
            if (p(x) > 0.0) == rising {
                hi = x;
            } else {
                lo = x;
            }
        }
        let mut x = lo + (hi - lo) / 2.0;
        for _ in 0..MAX_NEWTON_STEPS {
            let v = p(x);
            if v == 0.0 {
                break;
            }
            if (v > 0.0) == rising {
                hi = x;
            } else {
                lo = x;
            }
            let step = v / dp(x);
            let next = x - step;
            let next = if next > lo && next < hi {
                next
            } else {
                lo + (hi - lo) / 2.0
            };
            let done = (next - x).abs() <= ROOT_RELATIVE_TOLERANCE * x.abs()
                || hi - lo <= f64::EPSILON * hi;
            x = next;
            if done {
                break;
            }
        }
        if n < out.len() && x > 0.0 {
            out[n] = x;
            n += 1;
        }
    }
    n
}
