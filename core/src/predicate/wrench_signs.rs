//! Exact signs of the wrench test's determinants, in the user's frame.
//!
//! A primitive wrench is a unit cone edge `f` (as [`crate::FrictionCone::new`] rounds
//! it) acting at its contact `p`, with its torque about the origin of the coordinates
//! the grasp was given in:
//!
//! ```text
//! w = (f.x, f.y, τ),   τ = p × f = p.x·f.y − p.y·f.x      (τ exact: never rounded)
//! det[a; b; c] = τ_a·(f_b × f_c) + τ_b·(f_c × f_a) + τ_c·(f_a × f_b)
//! ```
//!
//! Every sign decided here is the sign of that exact polynomial of the given doubles:
//! first a floating-point filter with a proved error bound, then, only when the filter
//! cannot decide, the exact value as an expansion ([`super::expansion`]). The filter may
//! take torques about any point `o` (a double; the wrench test uses the contacts'
//! centroid so that the filter stays sharp far from the origin): the exact determinant
//! does not depend on `o` (moving the reference adds a combination of the force columns
//! to the torque column), and the bound covers the rounding of `p − o`. No rounded change
//! of frame ever decides a sign.

use nalgebra::{Point2, Vector2};

use super::exact_signs::ExactSigns;
use super::expansion::{self, Expansion};
use super::{cross_sign, filtered, Sign, EPSILON};

/// The filter's error bound for a wrench determinant, relative to its permanent `P`
/// (torque magnitudes replaced by `T = |d.x·f.y| + |d.y·f.x|`, `d = fl(p − o)`):
///
/// ```text
/// τ~ = fl(fl(d.x f.y) − fl(d.y f.x)):    |τ~ − τ_o| ≤ (3ε + O(ε²))·T    (d, two products, one difference)
/// n = a × b (rounded), det~ = n · c:    x, y terms (5ε + ε)·P_x,y;  torque term (2ε + 3ε + ε)·P_z
/// the sum of three terms                 + 2ε·P
/// |det~ − det| ≤ (8ε + O(ε²))·P,   P computed from the rounded products within 8ε of the exact one
/// ```
///
/// `10ε` leaves room for the second-order terms and the rounding of the bound itself.
pub(super) const WRENCH_DET_BOUND: f64 = 10.0 * EPSILON;

/// The filter's error bound for a torque minor `u_a·τ_b − τ_a·u_b`, relative to
/// `|u_a|·T_b + T_a·|u_b|`: the torques `3ε`, the products `ε`, the difference `ε`, and
/// room for the second-order terms and the bound's own rounding.
const WRENCH_MINOR_BOUND: f64 = 6.0 * EPSILON;

/// An absolute term added to the filter's bound for the rounding of products that
/// underflow: each such product is off by at most `2^-1075`, multiplied later by at most
/// a coordinate difference (`≤ 2·MAX_COORDINATE`) and summed a few dozen times, far below
/// `1e-200`. Determinants smaller than this go to the exact path.
const UNDERFLOW_GUARD: f64 = 1e-200;

/// The six primitive wrenches of a grasp, ready for exact signs: the floating-point
/// torques for the filter, and the contacts and edges for the exact fallback.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WrenchSigns {
    /// The forces (unit cone edges).
    f: [Vector2<f64>; 6],
    /// Where each force acts.
    p: [Point2<f64>; 6],
    /// `fl((p − o) × f)`, the filter's torque.
    tau: [f64; 6],
    /// `|fl(d.x·f.y)| + |fl(d.y·f.x)|`, the filter's torque magnitude.
    t: [f64; 6],
}

impl WrenchSigns {
    /// The wrenches of forces `edges[i][b]` at `points[i]`, the filter's torques taken
    /// about `o`.
    #[inline]
    #[allow(clippy::needless_range_loop)]
    pub(crate) fn new(
        points: [Point2<f64>; 3],
        edges: [[Vector2<f64>; 2]; 3],
        o: Point2<f64>,
    ) -> Self {
        let mut w = Self {
            f: [Vector2::zeros(); 6],
            p: [Point2::origin(); 6],
            tau: [0.0; 6],
            t: [0.0; 6],
        };
        for i in 0..3 {
            let d = points[i] - o;
            for b in 0..2 {
                let (k, f) = (2 * i + b, edges[i][b]);
                let (l, r) = (d.x * f.y, d.y * f.x);
                w.f[k] = f;
                w.p[k] = points[i];
                w.tau[k] = l - r;
                w.t[k] = l.abs() + r.abs();
            }
        }
        w
    }

    /// The plane spanned by wrenches `a` and `b`, for the signs of `det[a; b; c]`.
    #[inline]
    pub(crate) fn plane(&self, a: usize, b: usize) -> WrenchPlane {
        let (fa, fb) = (self.f[a], self.f[b]);
        let (ta, tb) = (self.tau[a], self.tau[b]);
        let (yz, zy) = (fa.y * tb, ta * fb.y);
        let (zx, xz) = (ta * fb.x, fa.x * tb);
        let (xy, yx) = (fa.x * fb.y, fa.y * fb.x);
        let (pa, pb) = (self.t[a], self.t[b]);
        WrenchPlane {
            a,
            b,
            n: [yz - zy, zx - xz, xy - yx],
            perm: [
                fa.y.abs() * pb + pa * fb.y.abs(),
                pa * fb.x.abs() + fa.x.abs() * pb,
                xy.abs() + yx.abs(),
            ],
        }
    }

    /// The exact torque `p × f` about the origin.
    fn torque(&self, a: usize) -> Expansion<4> {
        let (p, f) = (self.p[a], self.f[a]);
        expansion::product_difference(p.x, f.y, p.y, f.x)
    }

    /// Coordinate `i` (x, y, torque) of wrench `a`, exactly.
    fn coord(&self, a: usize, i: usize) -> Expansion<4> {
        match i {
            0 => Expansion::of(self.f[a].x),
            1 => Expansion::of(self.f[a].y),
            _ => self.torque(a),
        }
    }

    /// The exact `u_i·v_j − u_j·v_i` of wrenches `u`, `v`.
    fn minor(&self, u: usize, v: usize, i: usize, j: usize) -> Expansion<64> {
        let l = expansion::multiply::<4, 4, 32>(&self.coord(u, i), &self.coord(v, j));
        let r = expansion::multiply::<4, 4, 32>(&self.coord(u, j), &self.coord(v, i));
        expansion::sum(&l, &expansion::negate(&r))
    }

    /// The exact sign of `det[w_a; w_b; w_c]` for `(a, b, c) = TRIPLES[k]`.
    #[inline]
    pub(crate) fn triple_sign(&self, k: usize) -> Sign {
        let (a, b, c) = super::TRIPLES[k];
        self.det_sign_exact(a, b, c)
    }

    /// The exact sign of `det[a; b; c]`, expanded along the torque column.
    ///
    /// A force cross product that is exactly zero (parallel forces: frequent, e.g. on
    /// opposite parallel faces) contributes nothing and is skipped; three pairwise
    /// parallel forces give zero at once, without expansions. The order of the stages
    /// after the factorisation below: forces equal or opposite in pairs (zero, by
    /// comparison alone: the same edge of cones with equal or opposite normals, about one
    /// call in eight near the bench's critical angles), the double-double stage
    /// ([`super::wrench_dd`], which proves most signs there), then the force minors and
    /// the expansions.
    ///
    /// Two wrenches acting at one point `q` (the two edges of one cone, the usual
    /// triple near a critical angle) factor it: with torques about `q` only the third
    /// wrench has one, so (cyclically, `z` the third)
    ///
    /// ```text
    /// p_u = p_v = q:   det = ((p_z − q) × f_z) · (f_u × f_v)
    /// ```
    ///
    /// and its sign is the product of two exact signs, [`super::side`]'s and
    /// [`cross_sign`]'s, without expansions of the whole determinant.
    #[cold]
    pub(super) fn det_sign_exact(&self, a: usize, b: usize, c: usize) -> Sign {
        let f = &self.f;
        for (z, u, v) in [(a, b, c), (b, c, a), (c, a, b)] {
            if self.p[u] == self.p[v] {
                let moment = super::side(self.p[z], self.p[u], f[z]);
                return moment.times(cross_sign(f[u], f[v]));
            }
        }
        // Forces equal or opposite in pairs (contacts with equal or opposite normals, the
        // same edge of each cone): every force minor is zero, so is the determinant.
        let same_line = |u: usize, v: usize| f[u] == f[v] || f[u] == -f[v];
        if same_line(b, c) && same_line(c, a) && same_line(a, b) {
            return Sign::Zero;
        }
        // The double-double stage first: it proves a sign or gives none (exact zeros
        // included), whatever the force minors are.
        let (p, f3) = ([self.p[a], self.p[b], self.p[c]], [f[a], f[b], f[c]]);
        if let Some(sign) = super::wrench_dd::det_sign(p, f3) {
            return sign;
        }
        let zero = [
            cross_sign(f[b], f[c]) == Sign::Zero,
            cross_sign(f[c], f[a]) == Sign::Zero,
            cross_sign(f[a], f[b]) == Sign::Zero,
        ];
        if zero.iter().all(|&z| z) {
            return Sign::Zero;
        }
        // Three terms of at most 32 components each.
        let mut det = Expansion::<96>::zero();
        for (k, (z, u, v)) in [(a, b, c), (b, c, a), (c, a, b)].into_iter().enumerate() {
            if zero[k] {
                continue;
            }
            let cross = expansion::product_difference(f[u].x, f[v].y, f[u].y, f[v].x);
            det.add(&expansion::multiply::<4, 4, 32>(&self.torque(z), &cross));
        }
        expansion::sign(&det)
    }

    /// Whether `w_a × w_b = 0` exactly (each 2×2 minor is zero).
    ///
    /// The force minor `f_a × f_b` first (exact on doubles); only when it is zero the two
    /// torque minors, each first by the filter: with `f_a × f_b = 0` they do not depend
    /// on the filter's reference `o` (the change is `o.y·(f_a × f_b)`, resp.
    /// `o.x·(f_a × f_b)`), and the rounded one is within [`WRENCH_MINOR_BOUND`] of the
    /// exact one.
    #[inline]
    pub(crate) fn parallel(&self, a: usize, b: usize) -> bool {
        cross_sign(self.f[a], self.f[b]) == Sign::Zero
            && self.torque_minor_is_zero(a, b, 1)
            && self.torque_minor_is_zero(a, b, 0)
    }

    /// Whether `f_a[i]·τ_b − τ_a·f_b[i] = 0` exactly (`i` = 0 for x, 1 for y).
    fn torque_minor_is_zero(&self, a: usize, b: usize, i: usize) -> bool {
        let (ua, ub) = (self.f[a][i], self.f[b][i]);
        let (l, r) = (ua * self.tau[b], self.tau[a] * ub);
        let bound = WRENCH_MINOR_BOUND * (ua.abs() * self.t[b] + self.t[a] * ub.abs());
        if filtered(l - r, bound + UNDERFLOW_GUARD).is_some() {
            return false;
        }
        self.minor(a, b, i, 2).is_zero()
    }

    /// Whether the origin is in the closed convex hull of the six wrenches, by
    /// Carathéodory: it is then in a segment, a triangle or a tetrahedron of them, each
    /// tested with exact signs (no rounded difference of wrenches is formed).
    ///
    /// ```text
    /// orient(a,b,c,d) = det(a,b,c) − det(b,c,d) + det(a,c,d) − det(a,b,d)
    /// 0 ∈ tetrahedron  ⇔  the four terms (barycentric numerators) all of one sign or
    ///                      zero, not all zero (then orient has that sign and is ≠ 0)
    /// ```
    #[cold]
    #[allow(clippy::needless_range_loop)]
    pub(crate) fn origin_in_hull(&self) -> bool {
        let mut det = [[[Sign::Zero; 6]; 6]; 6];
        for a in 0..6 {
            for b in a + 1..6 {
                for c in b + 1..6 {
                    det[a][b][c] = self.det_sign_exact(a, b, c);
                }
            }
        }
        for a in 0..6 {
            for b in a + 1..6 {
                if self.in_segment(a, b) {
                    return true;
                }
                for c in b + 1..6 {
                    if det[a][b][c] == Sign::Zero && self.in_triangle(a, b, c) {
                        return true;
                    }
                    for d in c + 1..6 {
                        let parts = [
                            det[a][b][c],
                            det[b][c][d].flip(),
                            det[a][c][d],
                            det[a][b][d].flip(),
                        ];
                        if one_strict_sign(&parts) {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }

    /// The origin lies on the segment between wrenches `a` and `b`: they are exactly
    /// parallel and point opposite ways (compared on a coordinate where both are
    /// non-zero).
    fn in_segment(&self, a: usize, b: usize) -> bool {
        self.parallel(a, b)
            && (0..3).any(|i| {
                let sa = expansion::sign(&self.coord(a, i));
                let sb = expansion::sign(&self.coord(b, i));
                sa != Sign::Zero && sb != Sign::Zero && sa != sb
            })
    }

    /// The origin lies in the triangle of wrenches `a, b, c`, which are linearly
    /// dependent: in the first coordinate plane where the triangle's shadow is
    /// non-degenerate, the origin's barycentric signs are those of the shadow's
    /// orientation.
    ///
    /// ```text
    /// orient(A, B, C) = B×C + C×A + A×B   (the sub-orientations of the origin)
    /// ```
    fn in_triangle(&self, a: usize, b: usize, c: usize) -> bool {
        for (i, j) in [(0, 1), (1, 2), (0, 2)] {
            let parts = [
                self.minor(b, c, i, j),
                self.minor(c, a, i, j),
                self.minor(a, b, i, j),
            ];
            let pair = expansion::sum::<64, 64, 128>(&parts[0], &parts[1]);
            let full = expansion::sum::<128, 64, 192>(&pair, &parts[2]);
            if full.is_zero() {
                continue;
            }
            let want = expansion::sign(&full);
            return parts.iter().all(|e| {
                let s = expansion::sign(e);
                s == Sign::Zero || s == want
            });
        }
        false
    }
}

/// Whether signs that sum (as values) to an orientation are all of one strict sign or
/// zero, and not all zero: the orientation is then non-zero with that sign.
fn one_strict_sign(parts: &[Sign]) -> bool {
    let pos = parts.contains(&Sign::Positive);
    let neg = parts.contains(&Sign::Negative);
    pos != neg
}

/// The plane through the origin spanned by two wrenches: `n = w_a × w_b` (rounded, for
/// the filter) and the per-component permanents of the bound ([`WRENCH_DET_BOUND`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct WrenchPlane {
    a: usize,
    b: usize,
    n: [f64; 3],
    perm: [f64; 3],
}

impl WrenchPlane {
    /// The exact sign of `det[a; b; c]`: the filter's, or the exact one, kept in `known`
    /// (one grasp's, so that a determinant the filter cannot decide, which the wrench
    /// test meets in each of the three planes through two of its wrenches, is expanded
    /// once).
    #[inline]
    pub(crate) fn side(&self, w: &WrenchSigns, c: usize, known: &mut ExactSigns) -> Sign {
        let (f, tau, t) = (w.f[c], w.tau[c], w.t[c]);
        let det = self.n[0] * f.x + self.n[1] * f.y + self.n[2] * tau;
        let perm = self.perm[0] * f.x.abs() + self.perm[1] * f.y.abs() + self.perm[2] * t;
        filtered(det, WRENCH_DET_BOUND * perm + UNDERFLOW_GUARD)
            .unwrap_or_else(|| known.sign(w, self.a, self.b, c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `det_sign_exact` against integer arithmetic on wrenches of small integer points and
    /// forces, the forces drawn from a few directions with their opposites (pairwise
    /// parallel triples, the early zero) and multiples (parallel but not opposite), so
    /// that every stage is met.
    #[test]
    fn exact_signs_are_integer_arithmetic_with_parallel_forces() {
        let mut s: u64 = 0x0dd5_eed5_1234_5678;
        let mut pick = |n: u64| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % n) as i64
        };
        let dirs = [
            (1, 2),
            (-1, -2),
            (2, 4),
            (3, -1),
            (-3, 1),
            (0, 1),
            (0, -1),
            (1, 0),
        ];
        let (mut zeros, mut signed) = (0, 0);
        for _ in 0..20_000 {
            let p = [(); 3].map(|_| (pick(9) - 4, pick(9) - 4));
            let f = [(); 6].map(|_| dirs[pick(dirs.len() as u64) as usize]);
            let v = |(x, y): (i64, i64)| Vector2::new(x as f64, y as f64);
            let pt = |(x, y): (i64, i64)| Point2::new(x as f64, y as f64);
            let edges = [0, 1, 2].map(|i| [v(f[2 * i]), v(f[2 * i + 1])]);
            let w = WrenchSigns::new(p.map(pt), edges, Point2::new(0.25, -0.5));
            // Wrench k: (f_x, f_y, p × f) about the origin, in integers.
            let wr = |k: usize| {
                let ((px, py), (fx, fy)) = (p[k / 2], f[k]);
                [fx as i128, fy as i128, (px * fy - py * fx) as i128]
            };
            for (a, b, c) in super::super::TRIPLES {
                let (x, y, z) = (wr(a), wr(b), wr(c));
                let det = x[0] * (y[1] * z[2] - y[2] * z[1]) - x[1] * (y[0] * z[2] - y[2] * z[0])
                    + x[2] * (y[0] * z[1] - y[1] * z[0]);
                let want = match det.signum() {
                    1 => Sign::Positive,
                    -1 => Sign::Negative,
                    _ => Sign::Zero,
                };
                assert_eq!(
                    w.det_sign_exact(a, b, c),
                    want,
                    "{p:?} {f:?} ({a}, {b}, {c})"
                );
                zeros += usize::from(det == 0);
                signed += usize::from(det != 0);
            }
        }
        assert!(
            zeros > 10_000 && signed > 10_000,
            "{zeros} zeros, {signed} signed"
        );
    }
}
