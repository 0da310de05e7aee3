//! The wrench test's determinant signs for many grasps side by side: the 20 determinants
//! `det[w_a; w_b; w_c]` (`a < b < c`) of each grasp's six primitive wrenches, by one
//! floating-point filter whose bound is uniform over the grasp, as lane arrays so that
//! the compiler vectorises across grasps.
//!
//! The sign function is the scalar kernel's ([`super::wrench_signs`]): the exact sign of
//! the determinant of the wrenches `(f.x, f.y, p × f)` of the rounded cone edges at the
//! contacts as given, in the user's frame. The filter takes its torques about the
//! contacts' centroid, as the scalar filter does: the exact determinant does not depend
//! on that reference (moving it adds a combination of the force columns to the torque
//! column). A sign is reported only when it is certain; otherwise none (the batch path
//! then asks the scalar test).

use super::EPSILON;

/// The filter's bound for every determinant of one grasp, relative to the grasp's
/// largest torque magnitude `T = max_k t_k`, `t_k = |fl(d.x·f.y)| + |fl(d.y·f.x)|`,
/// `d = fl(p − o)`: the scalar filter's per-determinant bound
/// `WRENCH_DET_BOUND·P = 10ε·P` (proved in `wrench_signs`: the error is at most
/// `(8ε + O(ε²))·P`) with its permanent `P` bounded over the grasp.
///
/// ```text
/// P = (|f_a.y|·t_b + t_a·|f_b.y|)·|f_c.x| + (t_a·|f_b.x| + |f_a.x|·t_b)·|f_c.y|
///     + (|fl(f_a.x·f_b.y)| + |fl(f_a.y·f_b.x)|)·t_c
///   ≤ T·[(|f_a.y||f_c.x| + |f_a.x||f_c.y|) + (|f_b.y||f_c.x| + |f_b.x||f_c.y|)]
///     + (1 + ε)·(|f_a.x||f_b.y| + |f_a.y||f_b.x|)·T
///   ≤ (2 + (1 + ε))·|f|²_max·T          (Cauchy–Schwarz on each bracket)
/// |f| ≤ 1 + 4ε  (a unit normal rounded by `unit`, rotated by a rounded cos, sin)
/// ⇒ 10ε·P ≤ 30ε·(1 + 10ε)·T < 31ε·T  (the rounded P of the scalar bound included)
/// ```
///
/// `40ε` leaves room for the rounding of `T` and of the bound itself
/// (`fl(40ε·T) ≥ 40ε·T·(1 − ε)`).
pub(crate) const WRENCH_LANE_BOUND: f64 = 40.0 * EPSILON;

/// The largest torque magnitude `T` for which the lanes decide a sign; grasps beyond go
/// to the scalar test. Within the documented coordinate range
/// (`|x|, |y| ≤ MAX_COORDINATE = 1e100`) every `T ≤ 2·|d|_∞·(1 + 4ε) ≤ 4.1e100`, so no
/// product overflows (`|det| ≤ 4·T² ≤ 4e202`), and a product that underflows is off by
/// at most `2^-1074`, multiplied later by at most `2·T` and summed a dozen times: far
/// below the absolute term `UNDERFLOW_GUARD = 1e-200` added to the bound.
pub(crate) const WRENCH_LANE_TORQUE_MAX: f64 = 1e101;

/// The absolute term of the bound, for products that underflow (as the scalar filter's).
const UNDERFLOW_GUARD: f64 = 1e-200;

/// The 20 triples `a < b < c` of the six wrenches, in lexicographic order: bit `k` of a
/// sign mask is the sign of `det[w_a; w_b; w_c]` for `TRIPLES[k]`.
pub(crate) const TRIPLES: [(usize, usize, usize); 20] = triples();

const fn triples() -> [(usize, usize, usize); 20] {
    let mut t = [(0, 0, 0); 20];
    let (mut a, mut k) = (0, 0);
    while a < 6 {
        let mut b = a + 1;
        while b < 6 {
            let mut c = b + 1;
            while c < 6 {
                t[k] = (a, b, c);
                k += 1;
                c += 1;
            }
            b += 1;
        }
        a += 1;
    }
    t
}

/// The signs of the 20 determinants of `N` grasps' wrenches (forces `fx`, `fy` of the
/// six wrenches, acting at the contacts `px`, `py`: wrench `k` at contact `k / 2`), as
/// two bit masks per lane: bit `k` of `pos` set when `det[TRIPLES[k]] > 0` is certain,
/// of `neg` when `< 0` is. A bit in neither is undecided (a zero determinant always is).
///
/// ```text
/// o = fl((p_0 + p_1 + p_2) / 3),  d = fl(p − o),  τ~ = fl(fl(d.x f.y) − fl(d.y f.x))
/// n_ab = w~_a × w~_b (rounded, as the scalar filter),  det~ = n_ab · w~_c
/// certain  ⇔  |det~| > WRENCH_LANE_BOUND·T + UNDERFLOW_GUARD  and  T ≤ WRENCH_LANE_TORQUE_MAX
/// ```
///
/// Edge cases: a NaN torque (an overflowed centroid or difference) makes every
/// determinant it enters NaN, hence undecided; `T` is the largest of the other torques,
/// which bounds every determinant they alone enter. An infinite `T` decides nothing.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
pub(crate) fn triple_signs<const N: usize>(
    px: &[[f64; N]; 3],
    py: &[[f64; N]; 3],
    fx: &[[f64; N]; 6],
    fy: &[[f64; N]; 6],
) -> ([u32; N], [u32; N]) {
    let mut tau = [[0.0; N]; 6];
    let mut bound = [0.0; N];
    for l in 0..N {
        let ox = (px[0][l] + px[1][l] + px[2][l]) / 3.0;
        let oy = (py[0][l] + py[1][l] + py[2][l]) / 3.0;
        let mut t_max: f64 = 0.0;
        for k in 0..6 {
            let (dx, dy) = (px[k / 2][l] - ox, py[k / 2][l] - oy);
            let (left, right) = (dx * fy[k][l], dy * fx[k][l]);
            tau[k][l] = left - right;
            t_max = t_max.max(left.abs() + right.abs());
        }
        // A NaN or an infinite T fails the comparison: nothing is certain.
        bound[l] = if t_max <= WRENCH_LANE_TORQUE_MAX {
            WRENCH_LANE_BOUND * t_max + UNDERFLOW_GUARD
        } else {
            f64::INFINITY
        };
    }
    let (mut pos, mut neg) = ([0u32; N], [0u32; N]);
    let mut k = 0;
    for a in 0..4 {
        for b in a + 1..5 {
            // n = w_a × w_b, as `WrenchSigns::plane` rounds it.
            let mut n = [[0.0; N]; 3];
            for l in 0..N {
                let (ax, ay, at) = (fx[a][l], fy[a][l], tau[a][l]);
                let (bx, by, bt) = (fx[b][l], fy[b][l], tau[b][l]);
                n[0][l] = ay * bt - at * by;
                n[1][l] = at * bx - ax * bt;
                n[2][l] = ax * by - ay * bx;
            }
            for c in b + 1..6 {
                for l in 0..N {
                    let det = n[0][l] * fx[c][l] + n[1][l] * fy[c][l] + n[2][l] * tau[c][l];
                    pos[l] |= u32::from(det > bound[l]) << k;
                    neg[l] |= u32::from(-det > bound[l]) << k;
                }
                k += 1;
            }
        }
    }
    (pos, neg)
}

/// The bound's permanent is below `31ε·T` for every determinant; these check the bound
/// against the scalar filter's own on random wrenches.
#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicate::wrench_signs::WRENCH_DET_BOUND;

    #[test]
    fn the_triples_are_in_lexicographic_order() {
        assert_eq!(TRIPLES[0], (0, 1, 2));
        assert_eq!(TRIPLES[9], (0, 4, 5));
        assert_eq!(TRIPLES[10], (1, 2, 3));
        assert_eq!(TRIPLES[19], (3, 4, 5));
    }

    /// The uniform bound is never below the scalar filter's per-determinant bound
    /// `WRENCH_DET_BOUND·P` (so it certifies only what that proof covers).
    #[test]
    fn the_uniform_bound_covers_every_permanent() {
        let mut next = super::super::tests::stream(0x2545_f491_4f6c_dd1d);
        for n in 0..100_000 {
            let scale = [1.0, 1e-3, 1e3, 1e80][n % 4];
            let p = [(); 3].map(|_| (scale * next(), scale * next()));
            let f = [(); 6].map(|_| {
                let a = next() * std::f64::consts::PI;
                (a.cos(), a.sin())
            });
            let o = (
                (p[0].0 + p[1].0 + p[2].0) / 3.0,
                (p[0].1 + p[1].1 + p[2].1) / 3.0,
            );
            let mut t = [0.0; 6];
            for k in 0..6 {
                let (dx, dy) = (p[k / 2].0 - o.0, p[k / 2].1 - o.1);
                t[k] = (dx * f[k].1).abs() + (dy * f[k].0).abs();
            }
            let t_max = t.iter().copied().fold(0.0, f64::max);
            for (a, b, c) in TRIPLES {
                let (fa, fb, fc) = (f[a], f[b], f[c]);
                let perm = (fa.1.abs() * t[b] + t[a] * fb.1.abs()) * fc.0.abs()
                    + (t[a] * fb.0.abs() + fa.0.abs() * t[b]) * fc.1.abs()
                    + ((fa.0 * fb.1).abs() + (fa.1 * fb.0).abs()) * t[c];
                assert!(
                    WRENCH_DET_BOUND * perm <= WRENCH_LANE_BOUND * t_max,
                    "{p:?} {f:?}"
                );
            }
        }
    }
}
