//! The batch path's stage 3: the candidate points and inequalities (4), (6).

use super::classes::{slot, FIXED_FC, FIXED_MARGINAL, GENERIC, GIVEN, ONE};
use super::cones::ConeLanes;
use super::{Lane, BATCH_LANES};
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
/// are recognised at once; other zero or near-zero values are undecided. What the tags
/// decide comes from each lane's class (`classes`: one table read per lane, no tag
/// compared here); the pairs are written out, so that every index is a constant.
#[inline(always)]
pub(super) fn candidates(s: &ConeLanes, class: &Lane<u64>) -> (Lane<bool>, Lane<bool>, Lane<bool>) {
    // 0 or 1 in 64-bit lanes, as wide as the doubles compared.
    let mut fc: Lane<u64> = std::array::from_fn(|l| class[l] >> FIXED_FC & 1);
    let mut marginal: Lane<u64> = std::array::from_fn(|l| class[l] >> FIXED_MARGINAL & 1);
    let mut unsure = [0u64; BATCH_LANES];
    let mut acc = (&mut fc, &mut marginal, &mut unsure);
    pair::<0, 1, 2, 0>(s, class, &mut acc);
    pair::<0, 2, 1, 1>(s, class, &mut acc);
    pair::<1, 2, 0, 2>(s, class, &mut acc);
    (
        fc.map(|v| v != 0),
        marginal.map(|v| v != 0),
        unsure.map(|v| v != 0),
    )
}

/// Whether some candidate satisfies (6), some (4), and some is undecided, per lane.
type Found<'a> = (&'a mut Lane<u64>, &'a mut Lane<u64>, &'a mut Lane<u64>);

/// The four candidates of pair `PAIR` of [`crate::paper::PAIRS`], `(J, K, I)`.
#[inline(always)]
fn pair<const J: usize, const K: usize, const I: usize, const PAIR: usize>(
    s: &ConeLanes,
    class: &Lane<u64>,
    (fc, marginal, unsure): &mut Found,
) {
    let (i, j, k) = (I, J, K);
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
            let n = 4 * PAIR + 2 * bj + bk;
            for l in 0..BATCH_LANES {
                // The candidate's four bits, at the bottom.
                let c = class[l] >> slot(GENERIC, n);
                let bit = |at: u32| c & (1 << at) != 0;
                let (generic, given) = (bit(GENERIC), bit(GIVEN));
                let (one0, one1) = (bit(ONE[0]), bit(ONE[1]));
                let (ejx, ejy) = (s.ex[j][bj][l], s.ey[j][bj][l]);
                let (ekx, eky) = (s.ex[k][bk][l], s.ey[k][bk][l]);
                let same = (ejx == ekx) & (ejy == eky);
                let opposed = (ejx == -ekx) & (ejy == -eky);
                // Exactly parallel untrimmed edges: no point, decided.
                let parallel = given & (same | opposed);
                let cross = lanes::edge_cross_flag(ejx, ejy, ekx, eky);
                let crosses = !parallel & cross.decided;
                let cross_undecided = !parallel & !cross.decided;
                let (tj, tk) = (
                    (tau[0][bj][l], tau_abs[0][bj][l]),
                    (tau[1][bk][l], tau_abs[1][bk][l]),
                );
                let d0 = lanes::line_det_flag(
                    tj,
                    (xki[0][bk][l], xki_abs[0][bk][l]),
                    tk,
                    (xij[0][bj][l], xij_abs[0][bj][l]),
                    under[l],
                );
                let d1 = lanes::line_det_flag(
                    tj,
                    (xki[1][bk][l], xki_abs[1][bk][l]),
                    tk,
                    (xij[1][bj][l], xij_abs[1][bj][l]),
                    under[l],
                );
                // A determinant on one line (by the tags) is zero; a decided one is not.
                let (dec0, dec1) = (!one0 & d0.decided, !one1 & d1.decided);
                let (pos0, neg0) = (dec0 & d0.positive, dec0 & !d0.positive);
                let (pos1, neg1) = (dec1 & d1.positive, dec1 & !d1.positive);
                let opposite = (pos0 & neg1) | (neg0 & pos1);
                let alike = (pos0 & pos1) | (neg0 & neg1);
                fc[l] |= u64::from(generic & crosses & opposite);
                // A zero beside a decided determinant: B is on a boundary line of cone i
                // and is not C_i, so (4) holds there.
                let on_edge = (one0 & dec1) | (one1 & dec0);
                marginal[l] |= u64::from(generic & crosses & on_edge);
                // Same-sign determinants settle the candidate whether or not the lines
                // cross; anything else undecided (or two zeros: B = C_i?) goes to the
                // scalar test.
                let undecided = (!one0 & !d0.decided) | (!one1 & !d1.decided) | (one0 & one1);
                unsure[l] |=
                    u64::from(generic & ((cross_undecided & !alike) | (crosses & undecided)));
            }
        }
    }
}
