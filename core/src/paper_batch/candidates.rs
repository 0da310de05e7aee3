//! The batch path's stage 3: the candidate points and inequalities (4), (6).

use super::cones::{o, ConeLanes, MomentLanes};
use super::{Lane, BATCH_LANES};
use crate::predicate::lanes;
use crate::MAX_CANDIDATE_COORDINATE;

/// The candidate pairs `(j, k)` with the third contact `i`, in [`crate::paper_test`]'s order.
const CANDIDATE_PAIRS: [(usize, usize, usize); 3] = [(0, 1, 2), (0, 2, 1), (1, 2, 0)];

/// Stage 3: the 12 candidate points of every lane and inequalities (4), (6), following
/// the cases of [`crate::paper_test`]'s `crossing`. Per lane: whether some candidate
/// satisfies (6), whether some satisfies (4), and whether a sign was left undecided
/// (then the scalar test decides the lane).
///
/// ```text
/// edge j tagged k   → the point is C_k (none if the two lines are one): signs −m_i·(C_k)
/// edge k tagged j   → the point is C_j, likewise
/// both tagged i     → the point is C_i: both signs zero (none if C_i, C_j, C_k collinear)
/// otherwise         → t = ((C_k − C_j) × e_k) / (e_j × e_k),  B = C_j + t·e_j,
///                     none unless |B| ≤ MAX_CANDIDATE_COORDINATE
/// ```
///
/// The scalar test also calls exactly parallel lines "none" before dividing; here the
/// division by `e_j × e_k` decides it: the exact cross product is zero only when the
/// two rounded products are equal, so the rounded one is `0.0` too, and `B` is then
/// infinite or NaN, which the coordinate bound rejects (as it does in the scalar test
/// for a rounded zero of a non-zero cross product).
#[inline(always)]
pub(super) fn candidates(
    s: &ConeLanes,
    tag: &[[Lane<f64>; 2]; 3],
    m: &MomentLanes,
) -> (Lane<bool>, Lane<bool>, Lane<bool>) {
    let mut fc = [false; BATCH_LANES];
    let mut marginal = [false; BATCH_LANES];
    let mut unsure = [false; BATCH_LANES];
    let mut collinear = [0.0f64; BATCH_LANES];
    for (l, c) in collinear.iter_mut().enumerate() {
        *c = lanes::orient(
            s.x[0][l], s.y[0][l], s.x[1][l], s.y[1][l], s.x[2][l], s.y[2][l],
        );
    }
    let far = MAX_CANDIDATE_COORDINATE;
    for (j, k, i) in CANDIDATE_PAIRS {
        let (ki, ji, ii) = (k as f64, j as f64, i as f64);
        for bj in 0..2 {
            for bk in 0..2 {
                for l in 0..BATCH_LANES {
                    let (ejx, ejy) = (s.ex[j][bj][l], s.ey[j][bj][l]);
                    let (ekx, eky) = (s.ex[k][bk][l], s.ey[k][bk][l]);
                    let (cjx, cjy) = (s.x[j][l], s.y[j][l]);
                    let t = ((s.x[k][l] - cjx) * eky - (s.y[k][l] - cjy) * ekx)
                        / (ejx * eky - ejy * ekx);
                    let (px, py) = (cjx + ejx * t, cjy + ejy * t);
                    let at = (px.abs() <= far) & (py.abs() <= far);
                    let (cix, ciy) = (s.x[i][l], s.y[i][l]);
                    let s0 = lanes::side(px, py, cix, ciy, s.ex[i][0][l], s.ey[i][0][l]);
                    let s1 = lanes::side(px, py, cix, ciy, s.ex[i][1][l], s.ey[i][1][l]);
                    // Both decided and of opposite signs: (6) holds at this point.
                    let opposite = (lanes::is_positive(s0) & lanes::is_negative(s1))
                        | (lanes::is_negative(s0) & lanes::is_positive(s1));
                    let (tj, tk) = (tag[j][bj][l], tag[k][bk][l]);
                    let on_k = tj == ki;
                    let on_j = !on_k & (tk == ji);
                    let on_i = !on_k & !on_j & (tj == ii) & (tk == ii);
                    let generic = !on_k & !on_j & !on_i;
                    let at_k = on_k & (m[k][bk][o(k, j)][l] != 0.0);
                    let at_j = on_j & (m[j][bj][o(j, k)][l] != 0.0);
                    let pk = m[i][0][o(i, k)][l] * m[i][1][o(i, k)][l];
                    let pj = m[i][0][o(i, j)][l] * m[i][1][o(i, j)][l];
                    let ijk = collinear[l];
                    fc[l] |= (at_k & (pk < 0.0)) | (at_j & (pj < 0.0)) | (generic & at & opposite);
                    marginal[l] |=
                        (at_k & (pk == 0.0)) | (at_j & (pj == 0.0)) | (on_i & !ijk.is_nan());
                    unsure[l] |=
                        (on_i & ijk.is_nan()) | (generic & at & (s0.is_nan() | s1.is_nan()));
                }
            }
        }
    }
    (fc, marginal, unsure)
}
