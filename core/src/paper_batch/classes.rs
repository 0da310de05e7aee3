//! What the tags H leaves make of each of the 12 candidate points, for every sign
//! pattern, computed at compile time: the candidate stage's case analysis without a
//! comparison of tags per lane.
//!
//! Every case of [`crate::paper_test`]'s `candidate` that the tags decide depends on the
//! pattern alone: the tags are the table's edges ([`super::table::DISPOSITIONS`]), and a
//! candidate at a contact has the signs of moments the pattern holds (an untrimmed edge's
//! stage-1 sign, or a trimmed edge's `trimmed_moment`). So per pattern, per candidate
//! `n = 4·pair + 2·bj + bk` (pairs in [`crate::paper::PAIRS`]' order):
//!
//! ```text
//! edge j tagged k, or edge k tagged j   → B = C_k (C_j): the signs −m_i(C_k) are known,
//!                                         (6) or (4) is decided here (FIXED_FC / _MARGINAL)
//! both tagged i                         → B = C_i or none: nothing
//! otherwise                             → GENERIC: the lanes decide, knowing
//!   GIVEN   both edges untrimmed (exactly parallel untrimmed edges: no point)
//!   ONE_b   edge b of i and e_j (or e_k) moved onto one line from both ends: det_b = 0
//! ```

use super::table::{dispose, moment, target, UNTRIMMED};
use crate::paper::PAIRS;
use crate::predicate::Sign;

/// Bit [`slot`]`(GENERIC, n)` of a class: candidate `n` is generic (decided by its
/// lines' signs). Each candidate's four bits are side by side, so that the candidate
/// stage shifts a class once per candidate and tests constant bits.
pub(super) const GENERIC: u32 = 0;
/// Bit `slot(GIVEN, n)`: both edges of candidate `n` are untrimmed.
pub(super) const GIVEN: u32 = 1;
/// Bit `slot(ONE[b], n)`: edge `b` of the third cone is on one line with an edge of
/// candidate `n`, so its determinant is zero.
pub(super) const ONE: [u32; 2] = [2, 3];

/// The bit of a class holding property `at` of candidate `n` (`n < 12`).
pub(super) const fn slot(at: u32, n: usize) -> usize {
    4 * n + at as usize
}

/// Bit set when a candidate at a contact satisfies (6): force closure.
pub(super) const FIXED_FC: u32 = 48;
/// Bit set when a candidate at a contact satisfies (4).
pub(super) const FIXED_MARGINAL: u32 = 49;

/// The class of every pattern (bits as the constants above; zero for a pattern that H
/// empties, never asked for). Evaluated at compile time like [`super::table::DISPOSITIONS`]
/// (H again for every pattern, a fraction of a second; hence the lint's leave).
#[allow(long_running_const_eval)]
pub(super) static CLASSES: [u64; 1 << 13] = classes();

const fn classes() -> [u64; 1 << 13] {
    let mut table = [0; 1 << 13];
    let mut code = 0;
    while code < table.len() {
        table[code] = class(code);
        code += 1;
    }
    table
}

/// The tag of an edge in state `e` of cone `c`: the contact it was moved toward, or 3.
const fn tag(c: usize, e: u32) -> usize {
    if e == UNTRIMMED {
        3
    } else {
        target(c, e).0
    }
}

/// `-1`, `0`, `1`.
const fn int(s: Sign) -> i32 {
    match s {
        Sign::Positive => 1,
        Sign::Negative => -1,
        Sign::Zero => 0,
    }
}

/// The class of pattern `code`, by the candidate stage's rules on the edges H leaves.
const fn class(code: usize) -> u64 {
    let d = dispose(code);
    if d.emptied() {
        return 0;
    }
    let mut edges = [[UNTRIMMED; 2]; 3];
    let mut c = 0;
    while c < 3 {
        edges[c] = [d.edge(c, 0), d.edge(c, 1)];
        c += 1;
    }
    let mut bits = 0u64;
    let mut pair = 0;
    while pair < 3 {
        let (j, k, i) = PAIRS[pair];
        let (ti0, ti1) = (tag(i, edges[i][0]), tag(i, edges[i][1]));
        let mut bj = 0;
        while bj < 2 {
            let mut bk = 0;
            while bk < 2 {
                let n = 4 * pair + 2 * bj + bk;
                let (tj, tk) = (tag(j, edges[j][bj]), tag(k, edges[k][bk]));
                let on_k = tj == k;
                let on_j = !on_k && tk == j;
                let on_i = !on_k && !on_j && tj == i && tk == i;
                if !on_k && !on_j && !on_i {
                    bits |= 1 << slot(GENERIC, n);
                }
                if tj == 3 && tk == 3 {
                    bits |= 1 << slot(GIVEN, n);
                }
                let back = (tk == i, tj == i);
                if (ti0 == k && back.0) || (ti0 == j && back.1) {
                    bits |= 1 << slot(ONE[0], n);
                }
                if (ti1 == k && back.0) || (ti1 == j && back.1) {
                    bits |= 1 << slot(ONE[1], n);
                }
                // B = C_k (C_j) when the lines are not one: the signs of cone i's edges
                // about that contact.
                let at = if on_k && int(moment(code, &edges, k, bk, j)) != 0 {
                    Some(k)
                } else if on_j && int(moment(code, &edges, j, bj, k)) != 0 {
                    Some(j)
                } else {
                    None
                };
                if let Some(p) = at {
                    let product =
                        int(moment(code, &edges, i, 0, p)) * int(moment(code, &edges, i, 1, p));
                    if product < 0 {
                        bits |= 1 << FIXED_FC;
                    } else if product == 0 {
                        bits |= 1 << FIXED_MARGINAL;
                    }
                }
                bk += 1;
            }
            bj += 1;
        }
        pair += 1;
    }
    bits
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper_batch::table::tests::{pattern, random_grasps};
    use crate::{dispose, paper_test, CandidatePoint};

    /// The classes against the scalar test on random grasps (half on the trapezoid, half
    /// free): the tags of `dispose`'s cones (`along`) give the generic, untrimmed and
    /// one-line bits, and `paper_test`'s candidates at contacts the fixed verdicts.
    #[test]
    fn the_classes_follow_the_tags_and_the_candidates_at_contacts() {
        let (mut checked, mut tagged) = (0, 0);
        for g in random_grasps(0x6a09_e667_f3bc_c908, 100_000) {
            let Some(code) = pattern(&g) else { continue };
            let h = dispose(g.cones());
            if h.emptied.is_some() {
                continue;
            }
            let class = CLASSES[code];
            let tag = |c: usize, b: usize| h.cones[c].edges[b].along;
            let candidates = paper_test(&g).trace.candidates.unwrap();
            let (mut fc, mut marginal) = (false, false);
            for (pair, &(j, k, i)) in PAIRS.iter().enumerate() {
                for (bj, bk) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                    let n = 4 * pair + 2 * bj + bk;
                    let bit = |at: u32| class >> slot(at, n) & 1 == 1;
                    let (tj, tk) = (tag(j, bj), tag(k, bk));
                    let at_contact =
                        tj == Some(k) || tk == Some(j) || (tj == Some(i) && tk == Some(i));
                    assert_eq!(bit(GENERIC), !at_contact, "{g:?} {n}");
                    assert_eq!(bit(GIVEN), tj.is_none() && tk.is_none(), "{g:?} {n}");
                    for b in 0..2 {
                        let one = (tag(i, b) == Some(k) && tk == Some(i))
                            || (tag(i, b) == Some(j) && tj == Some(i));
                        assert_eq!(bit(ONE[b]), one, "{g:?} {n} {b}");
                    }
                    let c = &candidates[n];
                    if let CandidatePoint::Contact(_) = c.point {
                        assert!(at_contact, "{g:?} {n}");
                        tagged += 1;
                        fc |= c.satisfies_6();
                        marginal |= c.satisfies_4() && !c.satisfies_6();
                    }
                }
            }
            assert_eq!(class >> FIXED_FC & 1 == 1, fc, "{g:?}");
            assert_eq!(class >> FIXED_MARGINAL & 1 == 1, marginal, "{g:?}");
            checked += 1;
        }
        assert!(checked > 20_000 && tagged > 20_000, "{checked} {tagged}");
    }
}
