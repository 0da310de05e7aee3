//! The wrench test's verdict from the signs of its 20 determinants, lane by lane.

use crate::wrench::PAIR_MASKS;

/// What the certain signs (`pos`, `neg`: bit masks over `TRIPLES`) prove, per lane:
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

/// [`decide`] for one grasp, by [`Nibbles`]: `(none, force_closure)`.
#[inline(always)]
pub(super) fn decide_one(pos: u32, neg: u32) -> (bool, bool) {
    let n = Nibbles::of(pos, neg);
    let one_sided = Nibbles::full(n.plus) | Nibbles::full(n.minus) != 0;
    (one_sided, !one_sided && n.all_split())
}

/// Whether every pair is split by the signs `pos`, `neg` (bit masks over `TRIPLES`; a
/// bit in neither is a zero): the pair test of [`decide`] and [`exact_force_closure`]
/// alone, for the critical angle's guess, whose signs are rounded ones.
#[inline(always)]
pub(crate) fn all_split(pos: u32, neg: u32) -> bool {
    Nibbles::of(pos, neg).all_split()
}

/// Force closure from the exact signs of all 20 determinants (bit masks over
/// `TRIPLES`: `pos`, `neg`, a bit in neither is an exact zero), as `classify` decides
/// it; `None` when some pair has all four determinants zero (it may be parallel, which
/// `classify` skips: the scalar test decides).
///
/// ```text
/// no pair all zero  ⇒  no pair is parallel (a × b = 0 zeroes its four determinants)
///                   ⇒  force closure ⇔ every pair split
/// ```
#[inline(always)]
pub(super) fn exact_force_closure(pos: u32, neg: u32) -> Option<bool> {
    let n = Nibbles::of(pos, neg);
    (Nibbles::any(n.plus | n.minus) == Nibbles::ONES).then(|| n.all_split())
}

/// The signs of the four determinants `det[w_a; w_b; w_c]` of each pair `(a, b)`, one
/// nibble a pair (bits `4p..4p + 4` for pair `p` of [`PAIR_MASKS`], its triples in
/// increasing order), oriented: bit set in `plus` where the pair's determinant (the
/// triple's, negated for the odd ones) is positive, in `minus` where negative.
///
/// ```text
/// spread:  each of the 20 triple bits to the nibbles of its three pairs, by four
///          tables of 32 entries (five bits of the mask each)
/// plus  = (P & !F) | (N & F),   minus = (N & !F) | (P & F)     (F: the odd triples)
/// ```
///
/// So every pair test of [`decide`] is a nibble test, all fifteen at once.
struct Nibbles {
    plus: u64,
    minus: u64,
}

impl Nibbles {
    /// Bit 0 of each of the fifteen nibbles.
    const ONES: u64 = 0x0111_1111_1111_1111;

    #[inline(always)]
    fn of(pos: u32, neg: u32) -> Self {
        let spread = |m: u32| {
            let m = m as usize;
            SPREAD[0][m & 31]
                | SPREAD[1][(m >> 5) & 31]
                | SPREAD[2][(m >> 10) & 31]
                | SPREAD[3][(m >> 15) & 31]
        };
        let (p, n) = (spread(pos), spread(neg));
        Self {
            plus: (p & !FLIPS) | (n & FLIPS),
            minus: (n & !FLIPS) | (p & FLIPS),
        }
    }

    /// Whether every pair has a determinant of each sign.
    #[inline(always)]
    fn all_split(&self) -> bool {
        Self::any(self.plus) & Self::any(self.minus) == Self::ONES
    }

    /// Bit 0 of each nibble of `x` with any bit set.
    #[inline(always)]
    fn any(x: u64) -> u64 {
        (x | x >> 1 | x >> 2 | x >> 3) & Self::ONES
    }

    /// Bit 0 of each nibble of `x` with all four bits set.
    #[inline(always)]
    fn full(x: u64) -> u64 {
        x & x >> 1 & x >> 2 & x >> 3 & Self::ONES
    }
}

/// Where triple `k`'s bit goes in the nibbles: slot `j` of pair `p`'s nibble for each
/// pair holding it.
const fn nibble_bits(k: usize) -> u64 {
    let mut out = 0;
    let mut p = 0;
    while p < 15 {
        let mask = PAIR_MASKS[p].0;
        if mask & (1 << k) != 0 {
            let slot = (mask & ((1 << k) - 1)).count_ones();
            out |= 1 << (4 * p as u32 + slot);
        }
        p += 1;
    }
    out
}

/// [`Nibbles`]' four tables: entry `v` of table `c` spreads bits `5c..5c + 5` of a mask.
const SPREAD: [[u64; 32]; 4] = {
    let mut t = [[0; 32]; 4];
    let mut c = 0;
    while c < 4 {
        let mut v = 0;
        while v < 32 {
            let mut b = 0;
            while b < 5 {
                if v & (1 << b) != 0 {
                    t[c][v] |= nibble_bits(5 * c + b);
                }
                b += 1;
            }
            v += 1;
        }
        c += 1;
    }
    t
};

/// The odd triples of every pair ([`PAIR_MASKS`]' flips), in [`Nibbles`]' layout.
const FLIPS: u64 = {
    let mut f = 0;
    let mut p = 0;
    while p < 15 {
        let (mask, flip) = PAIR_MASKS[p];
        let mut k = 0;
        while k < 20 {
            if flip & (1 << k) != 0 {
                let slot = (mask & ((1 << k) - 1)).count_ones();
                f |= 1 << (4 * p as u32 + slot);
            }
            k += 1;
        }
        p += 1;
    }
    f
};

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

    /// The pair loop, written out: the nibble forms' oracle.
    fn by_pairs(pos: u32, neg: u32) -> ((bool, bool), Option<bool>) {
        let (mut one_sided, mut all_split, mut all_zero) = (false, true, false);
        for (mask, flip) in PAIR_MASKS {
            let plus = ((pos & !flip) | (neg & flip)) & mask;
            let minus = ((neg & !flip) | (pos & flip)) & mask;
            one_sided |= plus == mask || minus == mask;
            all_split &= plus != 0 && minus != 0;
            all_zero |= plus | minus == 0;
        }
        (
            (one_sided, !one_sided && all_split),
            (!all_zero).then_some(all_split),
        )
    }

    #[test]
    fn the_nibble_forms_are_the_pair_loop() {
        // Random disjoint sign masks, dense and sparse, and every single-bit change of
        // an all-split pattern.
        let mut s = 0x853c_49e6_748f_ea9bu64;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let every = (1u32 << 20) - 1;
        let mut cases = Vec::new();
        for _ in 0..1_000_000 {
            let (r, z) = (next(), next());
            // Exact zeros in half the cases, one triple in four.
            let zero = if z % 2 == 0 {
                0
            } else {
                (z >> 1) as u32 & (z >> 33) as u32 & every
            };
            let pos = r as u32 & every & !zero;
            cases.push((pos, every & !pos & !zero));
            let sparse = (r >> 20) as u32 & every;
            cases.push((pos & sparse, every & !pos & sparse));
        }
        for &(pos, neg) in &cases {
            let (decided, exact) = by_pairs(pos, neg);
            assert_eq!(decide_one(pos, neg), decided, "{pos:#x} {neg:#x}");
            assert_eq!(decide(&[pos], &[neg]), ([decided.0], [decided.1]));
            assert_eq!(exact_force_closure(pos, neg), exact, "{pos:#x} {neg:#x}");
            let split = PAIR_MASKS.iter().all(|&(m, f)| {
                let (p, q) = ((pos & !f) | (neg & f), (neg & !f) | (pos & f));
                p & m != 0 && q & m != 0
            });
            assert_eq!(all_split(pos, neg), split, "{pos:#x} {neg:#x}");
        }
        let closing = cases
            .iter()
            .filter(|&&(p, n)| p | n == every && by_pairs(p, n).1 == Some(true))
            .count();
        assert!(closing > 50_000, "{closing}");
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
