//! The batch path's stage 3: the candidate points and inequalities (4), (6).

use nalgebra::Vector2;

use super::cones::{o, sign_bit, ConeLanes, FirstPass, MomentLanes};
use super::table::{even, target, Disposition, ORIENTATION_BIT, UNTRIMMED};
use super::{Lane, BATCH_LANES};
use crate::contact::unit;
use crate::predicate::lanes;
use crate::{paper_verdict, Grasp, Verdict, MAX_CANDIDATE_COORDINATE};

/// The candidate pairs `(j, k)` with the third contact `i`, in [`crate::paper_test`]'s order.
const CANDIDATE_PAIRS: [(usize, usize, usize); 3] = [(0, 1, 2), (0, 2, 1), (1, 2, 0)];

/// The tag of an edge that H did not move (tags are stored as doubles, so that every
/// array is a lane of doubles).
const UNTAGGED: f64 = 3.0;

/// Grasps that H did not empty, waiting for the candidate stage in full lanes: the cones
/// H left, the tags of their edges (`UNTAGGED` or the contact an edge was moved onto),
/// their exact moment signs `-1, 0, 1`, and the index of each lane's grasp.
#[derive(Default)]
pub(super) struct Survivors {
    cones: ConeLanes,
    tag: [[Lane<f64>; 2]; 3],
    m: MomentLanes,
    index: Lane<usize>,
    len: usize,
}

impl Survivors {
    /// Appends lane `l` of `from`, with the cones H left as `first` says; true when the
    /// queue is now full.
    #[inline(always)]
    pub(super) fn push(
        &mut self,
        from: &ConeLanes,
        first: &FirstPass,
        l: usize,
        index: usize,
    ) -> bool {
        let to = self.len;
        let code = first.code[l];
        for c in 0..3 {
            self.cones.x[c][to] = from.x[c][l];
            self.cones.y[c][to] = from.y[c][l];
            for b in 0..2 {
                self.cones.ex[c][b][to] = from.ex[c][b][l];
                self.cones.ey[c][b][to] = from.ey[c][b][l];
                self.tag[c][b][to] = UNTAGGED;
                for q in 0..2 {
                    let p = if q < c { q } else { q + 1 };
                    // Bit set: 1, clear: -1 (arithmetic, not a branch: the bits of
                    // random grasps are unpredictable).
                    let bit = (code >> sign_bit(c, b, p) & 1) as u32;
                    self.m[c][b][q][to] = f64::from(bit) * 2.0 - 1.0;
                }
            }
        }
        let d = first.disposition[l];
        if d.trimmed() {
            self.trimmed(from, d, code >> ORIENTATION_BIT & 1 == 1, l);
        }
        self.index[to] = index;
        self.len += 1;
        self.len == BATCH_LANES
    }

    /// Lane `len` gets the trimmed edges of disposition `d`, from lane `l` of `from`
    /// whose contacts have a decided orientation (`positive` or not).
    ///
    /// ```text
    /// edge ±unit(C_t − C_c) tagged t:  moment 0 about C_t,
    ///                                  ±orient(C_p, C_c, C_t) about the third contact C_p
    /// ```
    fn trimmed(&mut self, from: &ConeLanes, d: Disposition, positive: bool, l: usize) {
        let to = self.len;
        let orientation = if positive { 1.0 } else { -1.0 };
        for c in 0..3 {
            for b in 0..2 {
                let e = d.edge(c, b);
                if e == UNTRIMMED {
                    continue;
                }
                let (t, forward) = target(c, e);
                let p = 3 - c - t;
                let toward = Vector2::new(from.x[t][l] - from.x[c][l], from.y[t][l] - from.y[c][l]);
                // Never None: the orientation is decided, so the contacts are distinct.
                let u = unit(toward).unwrap_or(toward);
                let (dir, sense) = if forward { (u, 1.0) } else { (-u, -1.0) };
                let parity = if even(p, c, t) { 1.0 } else { -1.0 };
                self.cones.ex[c][b][to] = dir.x;
                self.cones.ey[c][b][to] = dir.y;
                self.tag[c][b][to] = t as f64;
                self.m[c][b][o(c, t)][to] = 0.0;
                self.m[c][b][o(c, p)][to] = sense * parity * orientation;
            }
        }
    }

    /// The candidate stage on the gathered lanes; empties the queue.
    #[inline(always)]
    pub(super) fn decide(&mut self, grasps: &[Grasp], out: &mut [Verdict]) {
        let (fc, marginal, unsure) = candidates(&self.cones, &self.tag, &self.m);
        for l in 0..self.len {
            let index = self.index[l];
            // A decided candidate satisfying (6) settles the lane whatever the others.
            let v = if marginal[l] {
                Verdict::Marginal
            } else {
                Verdict::None
            };
            out[index] = if fc[l] { Verdict::ForceClosure } else { v };
        }
        if (0..self.len).any(|l| unsure[l] & !fc[l]) {
            for l in (0..self.len).filter(|&l| unsure[l] & !fc[l]) {
                out[self.index[l]] = paper_verdict(&grasps[self.index[l]]);
            }
        }
        self.len = 0;
    }
}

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
fn candidates(
    s: &ConeLanes,
    tag: &[[Lane<f64>; 2]; 3],
    m: &MomentLanes,
) -> (Lane<bool>, Lane<bool>, Lane<bool>) {
    let mut fc = [false; BATCH_LANES];
    let mut marginal = [false; BATCH_LANES];
    let mut unsure = [false; BATCH_LANES];
    let mut collinear = [0.0f64; BATCH_LANES];
    for (l, o) in collinear.iter_mut().enumerate() {
        *o = lanes::orient(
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
                    let o = collinear[l];
                    fc[l] |= (at_k & (pk < 0.0)) | (at_j & (pj < 0.0)) | (generic & at & opposite);
                    marginal[l] |=
                        (at_k & (pk == 0.0)) | (at_j & (pj == 0.0)) | (on_i & !o.is_nan());
                    unsure[l] |= (on_i & o.is_nan()) | (generic & at & (s0.is_nan() | s1.is_nan()));
                }
            }
        }
    }
    (fc, marginal, unsure)
}
