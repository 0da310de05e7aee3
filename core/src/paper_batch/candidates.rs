//! The batch path's stage 3: the candidate points and inequalities (4), (6).

use super::cones::{o, ConeLanes, MomentLanes};
use super::survivors::UNTAGGED;
use super::{Lane, BATCH_LANES};
use crate::paper::PAIRS;
use crate::predicate::{cross_terms, lanes, moment_terms, underflow_allowance};

/// Stage 3: the 12 candidate points of every lane and inequalities (4), (6), following
/// the cases of [`crate::paper_test`]'s `candidate`. Per lane: whether some candidate
/// satisfies (6), whether some satisfies (4), and whether a sign was left undecided
/// (then the scalar test decides the lane). No candidate point is ever computed: its
/// signs are those of exact polynomials of the inputs, filtered lane by lane.
///
/// ```text
/// edge j tagged k   → B = C_k (none if the two lines are one): signs −m_i(C_k)
/// edge k tagged j   → B = C_j, likewise
/// both tagged i     → B = C_i, or none: never (4) or (6) (a degenerate candidate)
/// otherwise         → none if e_j × e_k = 0; else (6) ⇔ det[w_i0; w_j; w_k] and
///                     det[w_i1; w_j; w_k] have opposite signs (the side of B about
///                     edge b is −Sgn(det_b)·Sgn(e_j × e_k): the cross cancels);
///                     det_b = 0 by the tags when edge b of i and e_j (e_k) were moved
///                     onto one line from both ends; (4) for a zero beside a non-zero
/// ```
///
/// The contacts of these lanes are distinct (every stage-1 moment is non-zero), so a
/// candidate at `C_k` or `C_j` is never the third contact. Exactly parallel untrimmed
/// edges (equal or opposite: two contacts with the same or opposite normals, frequent)
/// are recognised at once; other zero or near-zero values are undecided.
#[inline(always)]
pub(super) fn candidates(
    s: &ConeLanes,
    tag: &[[Lane<f64>; 2]; 3],
    m: &MomentLanes,
) -> (Lane<bool>, Lane<bool>, Lane<bool>) {
    let mut fc = [false; BATCH_LANES];
    let mut marginal = [false; BATCH_LANES];
    let mut unsure = [false; BATCH_LANES];
    for (j, k, i) in PAIRS {
        let (ki, ji, ii) = (k as f64, j as f64, i as f64);
        // The parts of det[w_ib; w_j; w_k] (torques about C_i), each shared by several
        // of the pair's candidates: τ of every edge of j and k, f_i × f_j and f_k × f_i.
        let z = [[[0.0; BATCH_LANES]; 2]; 2];
        // [j or k][edge], [edge of i][edge of j], [edge of i][edge of k]; values and
        // magnitude sums apart, so that every array is a lane of doubles.
        let (mut tau, mut tau_abs, mut xij, mut xij_abs, mut xki, mut xki_abs) = (z, z, z, z, z, z);
        for e in 0..2 {
            for l in 0..BATCH_LANES {
                let ci = (s.x[i][l], s.y[i][l]);
                let (fj, fk) = (
                    (s.ex[j][e][l], s.ey[j][e][l]),
                    (s.ex[k][e][l], s.ey[k][e][l]),
                );
                (tau[0][e][l], tau_abs[0][e][l]) = moment_terms(ci, (s.x[j][l], s.y[j][l]), fj);
                (tau[1][e][l], tau_abs[1][e][l]) = moment_terms(ci, (s.x[k][l], s.y[k][l]), fk);
                for b in 0..2 {
                    let fi = (s.ex[i][b][l], s.ey[i][b][l]);
                    (xij[b][e][l], xij_abs[b][e][l]) = cross_terms(fi, fj);
                    (xki[b][e][l], xki_abs[b][e][l]) = cross_terms(fk, fi);
                }
            }
        }
        // One underflow allowance for the pair's determinants, from all their parts.
        let mut under = [0.0; BATCH_LANES];
        for (l, u) in under.iter_mut().enumerate() {
            let mut m = 0.0;
            for e in 0..2 {
                m += tau_abs[0][e][l] + tau_abs[1][e][l];
                for b in 0..2 {
                    m += xij_abs[b][e][l] + xki_abs[b][e][l];
                }
            }
            *u = underflow_allowance(m);
        }
        for bj in 0..2 {
            for bk in 0..2 {
                for l in 0..BATCH_LANES {
                    let (ejx, ejy) = (s.ex[j][bj][l], s.ey[j][bj][l]);
                    let (ekx, eky) = (s.ex[k][bk][l], s.ey[k][bk][l]);
                    let (tj, tk) = (tag[j][bj][l], tag[k][bk][l]);
                    let given = (tj == UNTAGGED) & (tk == UNTAGGED);
                    let same = (ejx == ekx) & (ejy == eky);
                    let opposed = (ejx == -ekx) & (ejy == -eky);
                    let cross = lanes::edge_cross(ejx, ejy, ekx, eky);
                    let cross = if given & (same | opposed) { 0.0 } else { cross };
                    // An edge of i moved onto C_iC_k (C_iC_j) while e_k (e_j) was moved onto
                    // the same line from the other end: B is on it, a zero (`on_one_line`).
                    let (ti0, ti1) = (tag[i][0][l], tag[i][1][l]);
                    let back = (tk == ii, tj == ii);
                    let one0 = ((ti0 == ki) & back.0) | ((ti0 == ji) & back.1);
                    let one1 = ((ti1 == ki) & back.0) | ((ti1 == ji) & back.1);
                    let (tj_, tk_) = (
                        (tau[0][bj][l], tau_abs[0][bj][l]),
                        (tau[1][bk][l], tau_abs[1][bk][l]),
                    );
                    let (x0, x1) = (
                        (
                            (xki[0][bk][l], xki_abs[0][bk][l]),
                            (xij[0][bj][l], xij_abs[0][bj][l]),
                        ),
                        (
                            (xki[1][bk][l], xki_abs[1][bk][l]),
                            (xij[1][bj][l], xij_abs[1][bj][l]),
                        ),
                    );
                    let d0 = lanes::line_det_of(tj_, x0.0, tk_, x0.1, under[l]);
                    let d1 = lanes::line_det_of(tj_, x1.0, tk_, x1.1, under[l]);
                    let (d0, d1) = (if one0 { 0.0 } else { d0 }, if one1 { 0.0 } else { d1 });
                    let opposite = (lanes::is_positive(d0) & lanes::is_negative(d1))
                        | (lanes::is_negative(d0) & lanes::is_positive(d1));
                    let alike = (lanes::is_positive(d0) & lanes::is_positive(d1))
                        | (lanes::is_negative(d0) & lanes::is_negative(d1));
                    let crosses = lanes::is_positive(cross) | lanes::is_negative(cross);
                    let on_k = tj == ki;
                    let on_j = !on_k & (tk == ji);
                    let on_i = !on_k & !on_j & (tj == ii) & (tk == ii);
                    let generic = !on_k & !on_j & !on_i;
                    let at_k = on_k & (m[k][bk][o(k, j)][l] != 0.0);
                    let at_j = on_j & (m[j][bj][o(j, k)][l] != 0.0);
                    let pk = m[i][0][o(i, k)][l] * m[i][1][o(i, k)][l];
                    let pj = m[i][0][o(i, j)][l] * m[i][1][o(i, j)][l];
                    fc[l] |=
                        (at_k & (pk < 0.0)) | (at_j & (pj < 0.0)) | (generic & crosses & opposite);
                    // A zero (only ever from `one_line`) beside a decided determinant: B is
                    // on a boundary line of cone i and is not C_i, so (4) holds there.
                    let (n0, n1) = (d0.abs() > 0.0, d1.abs() > 0.0); // decided: not 0, not NaN
                    let on_edge = ((d0 == 0.0) & n1) | ((d1 == 0.0) & n0);
                    marginal[l] |=
                        (at_k & (pk == 0.0)) | (at_j & (pj == 0.0)) | (generic & crosses & on_edge);
                    // Same-sign determinants settle the candidate whether or not the
                    // lines cross; anything else undecided (or two zeros: B = C_i?) goes to
                    // the scalar test.
                    unsure[l] |= generic
                        & ((cross.is_nan() & !alike)
                            | (crosses
                                & (d0.is_nan() | d1.is_nan() | ((d0 == 0.0) & (d1 == 0.0)))));
                }
            }
        }
    }
    (fc, marginal, unsure)
}
