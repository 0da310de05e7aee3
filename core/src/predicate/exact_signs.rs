//! The exact wrench determinant signs of one grasp, remembered by triple: the wrench
//! test meets a determinant its filter cannot decide in each of the three pair planes
//! through two of its wrenches, and expands it once.

use super::{Sign, WrenchSigns, TRIPLES};

/// The exact determinant signs of one grasp's wrenches computed so far, by triple: an
/// exact sign is a property of the three wrenches, so `det[a; b; c]` in any order is the
/// sorted triple's sign times the permutation's parity.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ExactSigns([Option<Sign>; 20]);

impl ExactSigns {
    /// The exact sign of `det[a; b; c]` (three distinct wrenches), from memory or
    /// computed (on the sorted triple) and remembered.
    #[cold]
    pub(super) fn sign(&mut self, w: &WrenchSigns, a: usize, b: usize, c: usize) -> Sign {
        let (mut t, mut odd) = ([a, b, c], false);
        for (i, j) in [(0, 1), (1, 2), (0, 1)] {
            if t[i] > t[j] {
                t.swap(i, j);
                odd = !odd;
            }
        }
        let sorted = *self.0[TRIPLE_INDEX[t[0]][t[1]][t[2]]]
            .get_or_insert_with(|| w.det_sign_exact(t[0], t[1], t[2]));
        if odd {
            sorted.flip()
        } else {
            sorted
        }
    }
}

/// The index of each sorted triple `a < b < c` of the six wrenches in [`TRIPLES`]
/// (lexicographic order, 0 to 19).
const TRIPLE_INDEX: [[[usize; 6]; 6]; 6] = triple_index();

const fn triple_index() -> [[[usize; 6]; 6]; 6] {
    let mut out = [[[0; 6]; 6]; 6];
    let mut k = 0;
    while k < TRIPLES.len() {
        let (a, b, c) = TRIPLES[k];
        out[a][b][c] = k;
        k += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicate::WrenchSigns;
    use nalgebra::{Point2, Vector2};

    /// Wrenches with exact zeros and ties (equal and opposite edges, a shared contact),
    /// where the filter cannot decide and the exact stage runs.
    fn degenerate() -> WrenchSigns {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let v = Vector2::new;
        WrenchSigns::new(
            [
                Point2::new(0.0, 0.0),
                Point2::new(1.0, 0.0),
                Point2::new(0.5, 1.0),
            ],
            [
                [v(s, s), v(-s, s)],
                [v(s, s), v(-s, s)],
                [v(s, -s), v(-s, -s)],
            ],
            Point2::new(0.5, 1.0 / 3.0),
        )
    }

    #[test]
    fn remembered_signs_are_the_exact_signs_in_every_order() {
        let w = degenerate();
        let mut known = ExactSigns::default();
        let mut zeros = 0;
        for round in 0..2 {
            for a in 0..6 {
                for b in 0..6 {
                    for c in 0..6 {
                        if a == b || b == c || a == c {
                            continue;
                        }
                        let exact = w.det_sign_exact(a, b, c);
                        assert_eq!(known.sign(&w, a, b, c), exact, "{a}{b}{c}, round {round}");
                        zeros += usize::from(exact == Sign::Zero);
                    }
                }
            }
        }
        // Both zero and non-zero determinants were checked.
        assert!(zeros > 0 && zeros < 240, "{zeros}");
    }

    #[test]
    fn the_triple_index_counts_the_sorted_triples() {
        assert_eq!(TRIPLE_INDEX[0][1][2], 0);
        assert_eq!(TRIPLE_INDEX[0][4][5], 9);
        assert_eq!(TRIPLE_INDEX[1][2][3], 10);
        assert_eq!(TRIPLE_INDEX[3][4][5], 19);
    }
}
