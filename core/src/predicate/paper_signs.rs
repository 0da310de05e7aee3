//! Exact signs of the paper's test, on the inputs as given.
//!
//! The paper's test works with cone edges and the lines they span. An edge is either a
//! cone edge as [`crate::FrictionCone::new`] rounds it (an input, exact as a double), or
//! an edge that disposition H moved onto the line to another contact: mathematically the
//! unnormalised difference `±(C_t − C_c)` of two contact points, which is what this module
//! uses (its stored unit direction is rounded and never decides a sign here). Every sign
//! that depends on an edge only through its direction is unchanged when the edge is
//! scaled by a positive number, so `unit(C_t − C_c)` and `C_t − C_c` give the same sign.
//!
//! A candidate point `B = L_j ∩ L_k` (the edge lines through `C_j` along `e_j` and through
//! `C_k` along `e_k`) is never rounded either. With the torques `τ = C × e` of the three
//! edges taken as forces at their contacts,
//!
//! ```text
//! B = C_j + t·e_j,   t = ((C_k − C_j) × e_k) / (e_j × e_k)
//! (B − C_i) × e_i = −det[w_i; w_j; w_k] / (e_j × e_k),     w = (e.x, e.y, C × e)
//! det[w_i; w_j; w_k] = τ_i·(e_j × e_k) + τ_j·(e_k × e_i) + τ_k·(e_i × e_j)
//! ```
//!
//! (the 2-D identity `(P×a)(b×c) + (P×b)(c×a) + (P×c)(a×b) = 0` turns the left side into
//! the determinant), so the side of `B` is a sign of a ratio of two polynomials of the
//! given doubles: `−sign(det)·sign(e_j × e_k)`. Each sign is first computed by a
//! floating-point filter with a proved bound ([`LINE_DET_BOUND`], [`EDGE_CROSS_BOUND`]),
//! then, only when the filter cannot decide, exactly with expansions. The filter takes
//! torques about `C_i` (the determinant does not depend on the reference point, and `τ_i`
//! is then 0): sharp far from the origin. The exact path takes them about the origin,
//! each row scaled by a power of two (exact; the sign of a determinant does not change
//! when a row is scaled by a positive number) so that nothing overflows.

use nalgebra::{Point2, Vector2};

use super::expansion::{self, Expansion};
use super::{cross_sign, filtered, orient, side, Sign, EPSILON};

/// One edge of a friction cone, as the paper's test uses it exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ExactEdge {
    /// The contact the edge acts at.
    pub(crate) apex: Point2<f64>,
    /// Its direction.
    pub(crate) kind: EdgeKind,
}

/// The direction of an [`ExactEdge`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum EdgeKind {
    /// A cone edge as given (rounded once by `FrictionCone::new`): exact as a double.
    Given(Vector2<f64>),
    /// `+(to − apex)` (`forward`) or `−(to − apex)`, exactly: an edge disposition H moved
    /// onto the line to the contact at `to` (`to ≠ apex`).
    Toward {
        /// The contact the line goes to.
        to: Point2<f64>,
        /// Whether the edge points at `to`.
        forward: bool,
    },
}

impl ExactEdge {
    /// The filter's force: the given edge, or `±fl(to − apex)` (each component within
    /// one rounding of the exact difference).
    #[inline(always)]
    pub(crate) fn force(&self) -> Vector2<f64> {
        match self.kind {
            EdgeKind::Given(v) => v,
            EdgeKind::Toward { to, forward } => {
                let d = to - self.apex;
                if forward {
                    d
                } else {
                    -d
                }
            }
        }
    }

    /// The exact force components and the exact torque `C × e` about the origin, a
    /// moved edge's row scaled by a power of two ([`normalising_scale`]: its largest
    /// force component in `[1, 4)`).
    fn exact(&self) -> ExactRow {
        let c = self.apex;
        match self.kind {
            EdgeKind::Given(v) => ExactRow {
                force: [Expansion::of(v.x), Expansion::of(v.y)],
                torque: expansion::product_difference(c.x, v.y, c.y, v.x),
            },
            EdgeKind::Toward { to, forward } => {
                // C × (T − C) = C × T.
                let d = to - c;
                let scale = normalising_scale(d.x.abs().max(d.y.abs()));
                let p = if forward { scale } else { -scale };
                let difference = |t: f64, c: f64| {
                    expansion::sum(&Expansion::<1>::of(t), &Expansion::<1>::of(-c))
                };
                ExactRow {
                    force: [
                        difference(to.x, c.x).scaled_by_power_of_two(p),
                        difference(to.y, c.y).scaled_by_power_of_two(p),
                    ],
                    torque: expansion::product_difference(c.x, to.y, c.y, to.x)
                        .scaled_by_power_of_two(p),
                }
            }
        }
    }
}

/// An edge's wrench `(e.x, e.y, C × e)`, exactly: force components of at most 2
/// components (a double, or a difference of two), a torque of at most 4.
struct ExactRow {
    force: [Expansion<2>; 2],
    torque: Expansion<4>,
}

/// `2^-k` with `2^k ≤ m < 2^(k+1)` (`m` a positive normal double, else `1.0`): scaling a
/// row by it is exact (within the range of `crate::range` nothing leaves the normal
/// doubles) and brings its largest force component into `[1, 4)`, whether the contacts
/// are far apart (no overflow of the products of three rows) or very close (no underflow).
fn normalising_scale(m: f64) -> f64 {
    if !(m.is_normal() && m > 0.0) {
        return 1.0;
    }
    let k = ((m.to_bits() >> 52) & 0x7ff) as i64 - 1023; // m = 1.f · 2^k
                                                         // 2^-k is normal for k in −1022..=1022; beyond, keep the row as it is.
    if !(-1022..=1022).contains(&k) {
        return 1.0;
    }
    f64::from_bits(((1023 - k) as u64) << 52)
}

/// The filter's error bound for `line_det_filter`, relative to its permanent `P`:
///
/// ```text
/// inputs:  d = fl(C_r − C_i) (1 rounding), trimmed force ±fl(T − C) (1 rounding)
/// τ_r  = fl(fl(d.x·f.y) − fl(d.y·f.x))            ≤ 4 roundings on any monomial
/// X_ab = fl(fl(a.x·b.y) − fl(a.y·b.x))            ≤ 4
/// det  = fl(fl(τ_j·X_ki) + fl(τ_k·X_ij))           ≤ 4 + 4 + 1 + 1 = 10
/// |det~ − det| ≤ γ_10·P_exact ≤ γ_10/(1 − γ_10)·P~  < 10.01ε·P~
/// ```
///
/// with `P~` the same sums with every product replaced by its magnitude (computed from
/// the rounded quantities, within a factor `1 ± γ_10` of the exact one). `12ε` leaves room
/// for the rounding of the bound itself. Underflow is covered by [`UNDERFLOW_UNIT`].
pub(crate) const LINE_DET_BOUND: f64 = 12.0 * EPSILON;

/// The filter's error bound for [`edge_cross_filter`], relative to `|a.x·b.y| + |a.y·b.x|`:
/// each force within one rounding, a product and a difference: `γ_4`, and `6ε` leaves
/// room for the rounding of the bound.
pub(crate) const EDGE_CROSS_BOUND: f64 = 6.0 * EPSILON;

/// `2^-1022`, the smallest normal double, far above `4η` (`η = 2^-1075`, the largest error
/// of a product that underflows): added, times one plus the magnitudes that multiply
/// such an error later, to the filters' bounds, so that underflowing products never
/// decide a sign (see `line_det_filter`). A normal number, not the tighter `2^-1072`:
/// a product with a subnormal operand or result costs a microcode assist on x86 (about
/// a hundred cycles), which every lane of the batch path would pay; the looser bound
/// only leaves determinants below about `10^-307` to the exact path.
pub(crate) const UNDERFLOW_UNIT: f64 = f64::MIN_POSITIVE;

/// The floating-point `det[w_i; w_j; w_k]` (torques about `C_i`, so `τ_i = 0`) of the
/// forces `fi` at `ci`, `fj` at `cj`, `fk` at `ck`, and its error bound:
///
/// ```text
/// det~ = τ_j·(f_k × f_i) + τ_k·(f_i × f_j),   τ_r = (C_r − C_i) × f_r
/// bound = LINE_DET_BOUND·P + UNDERFLOW_UNIT·(1 + T_j + T_k + X_ki + X_ij)
/// ```
///
/// (an underflowing product is off by at most `η`; the ones inside `τ_r` are multiplied
/// by `X` later, those inside `X` by `T`, so the underflow error is at most
/// `4η·(1 + T + X)`, within [`UNDERFLOW_UNIT`]`·(1 + …)`). Shared by the scalar predicate
/// and the batch path's lanes.
#[cfg(test)]
#[inline(always)]
pub(crate) fn line_det_filter(
    (cix, ciy): (f64, f64),
    (fix, fiy): (f64, f64),
    (cjx, cjy, fjx, fjy): (f64, f64, f64, f64),
    (ckx, cky, fkx, fky): (f64, f64, f64, f64),
) -> (f64, f64) {
    let (tj, xki) = (
        moment_terms((cix, ciy), (cjx, cjy), (fjx, fjy)),
        cross_terms((fkx, fky), (fix, fiy)),
    );
    let (tk, xij) = (
        moment_terms((cix, ciy), (ckx, cky), (fkx, fky)),
        cross_terms((fix, fiy), (fjx, fjy)),
    );
    let under = underflow_allowance(tj.1 + tk.1 + xki.1 + xij.1);
    line_det_terms(tj, xki, tk, xij, under)
}

/// The filter's torque `τ = fl(C − P) × f` of force `f` at `C` about the pivot `P`, with
/// the sum of the magnitudes of its two products (for [`line_det_terms`]'s bound).
#[inline(always)]
pub(crate) fn moment_terms(
    (px, py): (f64, f64),
    (cx, cy): (f64, f64),
    (fx, fy): (f64, f64),
) -> (f64, f64) {
    let (l, r) = ((cx - px) * fy, (cy - py) * fx);
    (l - r, l.abs() + r.abs())
}

/// The filter's `a × b` of two forces, with the sum of the magnitudes of its products.
#[inline(always)]
pub(crate) fn cross_terms((ax, ay): (f64, f64), (bx, by): (f64, f64)) -> (f64, f64) {
    let (l, r) = (ax * by, ay * bx);
    (l - r, l.abs() + r.abs())
}

/// The underflow allowance `UNDERFLOW_UNIT·(1 + m)` of a filter whose products are
/// multiplied later by magnitudes summing to at most `m` (any larger `m` is valid too:
/// the candidates of one pair share one, from the sum over all their parts).
#[inline(always)]
pub(crate) fn underflow_allowance(m: f64) -> f64 {
    UNDERFLOW_UNIT * (1.0 + m)
}

/// `line_det_filter` from its parts (computed once for the candidates that share them)
/// and an underflow allowance at least [`underflow_allowance`]`(T_j + T_k + X_ki + X_ij)`:
/// `τ_j·X_ki + τ_k·X_ij` and its bound.
#[inline(always)]
pub(crate) fn line_det_terms(
    (tj, tja): (f64, f64),
    (xki, xkia): (f64, f64),
    (tk, tka): (f64, f64),
    (xij, xija): (f64, f64),
    under: f64,
) -> (f64, f64) {
    let det = tj * xki + tk * xij;
    let perm = tja * xkia + tka * xija;
    (det, LINE_DET_BOUND * perm + under)
}

/// The four determinants `det[w_ib; w_j,bj; w_k,bk]` of one pair of cones `(j, k)` about
/// the third cone `i`, for the scalar test: their filter parts computed once (the
/// torques of the four crossed edges about `C_i`, the eight cross products with the
/// edges of `i`, one underflow allowance for all), the exact path per determinant.
pub(crate) struct PairDets {
    /// The edges of cones `i`, `j` and `k`.
    pub(crate) edges: [[ExactEdge; 2]; 3],
    tau: [[(f64, f64); 2]; 2],
    xij: [[(f64, f64); 2]; 2],
    xki: [[(f64, f64); 2]; 2],
    under: f64,
}

impl PairDets {
    /// The parts for the edges of `i` (apex `C_i`), `j` and `k`.
    pub(crate) fn new(edges: [[ExactEdge; 2]; 3]) -> Self {
        let ci = edges[0][0].apex;
        let ci = (ci.x, ci.y);
        let f = edges.map(|c| c.map(|e| (e.force().x, e.force().y)));
        let (mut tau, mut xij, mut xki) = (
            [[(0.0, 0.0); 2]; 2],
            [[(0.0, 0.0); 2]; 2],
            [[(0.0, 0.0); 2]; 2],
        );
        let mut sum = 0.0;
        for e in 0..2 {
            for (r, t) in tau.iter_mut().enumerate() {
                let apex = edges[r + 1][e].apex;
                t[e] = moment_terms(ci, (apex.x, apex.y), f[r + 1][e]);
                sum += t[e].1;
            }
            for b in 0..2 {
                xij[b][e] = cross_terms(f[0][b], f[1][e]);
                xki[b][e] = cross_terms(f[2][e], f[0][b]);
                sum += xij[b][e].1 + xki[b][e].1;
            }
        }
        Self {
            edges,
            tau,
            xij,
            xki,
            under: underflow_allowance(sum),
        }
    }

    /// The exact sign of `det[w_ib; w_j,bj; w_k,bk]` (as `line_det`).
    pub(crate) fn sign(&self, b: usize, bj: usize, bk: usize) -> Sign {
        let (t, x) = (
            (self.tau[0][bj], self.tau[1][bk]),
            (self.xki[b][bk], self.xij[b][bj]),
        );
        let (det, bound) = line_det_terms(t.0, x.0, t.1, x.1, self.under);
        filtered(det, bound).unwrap_or_else(|| {
            let [i, j, k] = &self.edges;
            line_det_exact(&i[b], &j[bj], &k[bk])
        })
    }
}

/// The floating-point `a × b` of two filter forces and its error bound
/// ([`EDGE_CROSS_BOUND`], plus [`UNDERFLOW_UNIT`] for the two products).
#[inline(always)]
pub(crate) fn edge_cross_filter(ax: f64, ay: f64, bx: f64, by: f64) -> (f64, f64) {
    let (x, x_abs) = cross_terms((ax, ay), (bx, by));
    (x, EDGE_CROSS_BOUND * x_abs + UNDERFLOW_UNIT)
}

/// The exact sign of the moment about `pivot` of edge `e` acting at its apex:
/// `(apex − pivot) × e`.
///
/// ```text
/// given e:            side(apex, pivot, e)
/// e = ±(T − apex):    (apex − pivot) × (T − apex) = ±orient(pivot, apex, T)
/// ```
#[inline]
pub(crate) fn edge_moment(e: &ExactEdge, pivot: Point2<f64>) -> Sign {
    match e.kind {
        EdgeKind::Given(v) => side(e.apex, pivot, v),
        EdgeKind::Toward { to, forward } => {
            let s = orient(pivot, e.apex, to);
            if forward {
                s
            } else {
                s.flip()
            }
        }
    }
}

/// The exact sign of `a × b` (zero exactly when the edge lines are parallel).
pub(crate) fn edge_cross(a: &ExactEdge, b: &ExactEdge) -> Sign {
    if let (EdgeKind::Given(u), EdgeKind::Given(v)) = (a.kind, b.kind) {
        return cross_sign(u, v);
    }
    let (u, v) = (a.force(), b.force());
    let (det, bound) = edge_cross_filter(u.x, u.y, v.x, v.y);
    filtered(det, bound).unwrap_or_else(|| edge_cross_exact(a, b))
}

#[cold]
fn edge_cross_exact(a: &ExactEdge, b: &ExactEdge) -> Sign {
    let (u, v) = (a.exact(), b.exact());
    expansion::sign(&cross(&u, &v))
}

/// The exact `u × v` of two exact rows' force components (`2·(2·2·2) = 16` components).
fn cross(u: &ExactRow, v: &ExactRow) -> Expansion<16> {
    let l = expansion::multiply::<2, 2, 8>(&u.force[0], &v.force[1]);
    let r = expansion::multiply::<2, 2, 8>(&u.force[1], &v.force[0]);
    expansion::sum(&l, &expansion::negate(&r))
}

/// The exact sign of `det[w_i; w_j; w_k]` (see the module's text): with
/// `e_j × e_k ≠ 0`, the side of `B = L_j ∩ L_k` about edge `i` is
/// `(B − C_i) × e_i = −sign(det)·sign(e_j × e_k)`.
#[cfg(test)]
pub(crate) fn line_det(i: &ExactEdge, j: &ExactEdge, k: &ExactEdge) -> Sign {
    let (fi, fj, fk) = (i.force(), j.force(), k.force());
    let (det, bound) = line_det_filter(
        (i.apex.x, i.apex.y),
        (fi.x, fi.y),
        (j.apex.x, j.apex.y, fj.x, fj.y),
        (k.apex.x, k.apex.y, fk.x, fk.y),
    );
    filtered(det, bound).unwrap_or_else(|| line_det_exact(i, j, k))
}

/// `line_det`'s exact path: `Σ τ_a·(f_b × f_c)` over the cyclic rotations, each row
/// exact and scaled (at most `3 · 2·16·4 = 384` components).
#[cold]
fn line_det_exact(i: &ExactEdge, j: &ExactEdge, k: &ExactEdge) -> Sign {
    let rows = [i.exact(), j.exact(), k.exact()];
    // Three terms of at most 128 components each.
    let mut det = Expansion::<384>::zero();
    for (a, b, c) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        let x = cross(&rows[b], &rows[c]);
        det.add(&expansion::multiply::<16, 4, 128>(&x, &rows[a].torque));
    }
    expansion::sign(&det)
}

#[cfg(test)]
mod tests;
