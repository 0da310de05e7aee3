//! The wrench test's verdict from the signs of its 20 determinants, lane by lane.

use crate::wrench::PAIR_MASKS;

/// What the certain signs (`pos`, `neg`: bit masks over [`TRIPLES`]) prove, per lane:
/// `(none, force_closure)`, at most one of them true; neither when the exact test must
/// decide.
///
/// ```text
/// pair (a, b) one-sided:  its four det[w_a; w_b; w_c] all certainly > 0, or all < 0
///                         → the plane has the other wrenches strictly on one side
///                           (and a × b ≠ 0): verdict none, as `classify` says
/// pair (a, b) split:      a certain > 0 and a certain < 0 among them (a × b ≠ 0)
/// every pair split        → force closure (no pair is parallel, every plane is split)
/// ```
#[inline(always)]
pub(super) fn decide<const N: usize>(pos: &[u32; N], neg: &[u32; N]) -> ([bool; N], [bool; N]) {
    let (mut one_sided, mut all_split) = ([0u32; N], [1u32; N]);
    for (mask, flip) in PAIR_MASKS {
        for l in 0..N {
            let plus = ((pos[l] & !flip) | (neg[l] & flip)) & mask;
            let minus = ((neg[l] & !flip) | (pos[l] & flip)) & mask;
            one_sided[l] |= u32::from(plus == mask) | u32::from(minus == mask);
            all_split[l] &= u32::from(plus != 0) & u32::from(minus != 0);
        }
    }
    (
        std::array::from_fn(|l| one_sided[l] != 0),
        std::array::from_fn(|l| one_sided[l] == 0 && all_split[l] != 0),
    )
}

/// Force closure from the exact signs of all 20 determinants (bit masks over
/// [`TRIPLES`]: `pos`, `neg`, a bit in neither is an exact zero), as `classify` decides
/// it; `None` when some pair has all four determinants zero (it may be parallel, which
/// `classify` skips: the scalar test decides).
///
/// ```text
/// no pair all zero  ⇒  no pair is parallel (a × b = 0 zeroes its four determinants)
///                   ⇒  force closure ⇔ every pair split
/// ```
#[inline(always)]
pub(super) fn exact_force_closure(pos: u32, neg: u32) -> Option<bool> {
    let mut all_split = true;
    for (mask, flip) in PAIR_MASKS {
        let plus = ((pos & !flip) | (neg & flip)) & mask;
        let minus = ((neg & !flip) | (pos & flip)) & mask;
        if plus | minus == 0 {
            return None;
        }
        all_split &= plus != 0 && minus != 0;
    }
    Some(all_split)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrench::PAIRS;

    #[test]
    fn every_pair_is_in_four_triples_and_the_flips_are_the_odd_ones() {
        for (p, &(mask, flip)) in PAIR_MASKS.iter().enumerate() {
            assert_eq!(mask.count_ones(), 4, "{:?}", PAIRS[p]);
            let (a, b) = PAIRS[p];
            assert_eq!(flip.count_ones() as usize, b - a - 1, "{:?}", PAIRS[p]);
        }
        // (0, 2) flips in (0, 1, 2) only: det[w0; w2; w1] = −det[w0; w1; w2].
        assert_eq!(PAIR_MASKS[3].1, 1);
    }

    #[test]
    fn certain_signs_decide_only_what_they_prove() {
        let every = (1u32 << 20) - 1;
        // All certain and positive: pair (0, 1) has its four triples positive: none.
        assert_eq!(decide(&[every], &[0]), ([true], [false]));
        // Nothing certain: the exact test decides.
        assert_eq!(decide(&[0], &[0]), ([false], [false]));
    }
}
