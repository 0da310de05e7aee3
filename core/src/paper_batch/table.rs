//! Disposition H for every pattern of moment signs, computed at compile time.
//!
//! Once the twelve moment signs of the untrimmed cones are known (none zero), every sign
//! H can ask for later is known too, given one more: the orientation `O` of the three
//! contacts. An edge H moved onto the line `C_c C_t` is `±u`, `u = unit(C_t − C_c)`, and
//!
//! ```text
//! about C_t:  0 (the tag)
//! about C_p:  side(C_c, C_p, ±u) = ±Sgn((C_c − C_p) × (C_t − C_c)) = ±orient(C_p, C_c, C_t)
//!             = ±O for an even permutation (p, c, t) of (0, 1, 2), ∓O for an odd one
//! ```
//!
//! The second line holds for the rounded `u` whenever the orientation clears
//! [`crate::predicate::lanes::trim_orientation`]'s margin (the rounding of `u` cannot
//! cross the line then). So H is a function of 13 signs: the table holds, for each
//! pattern, whether H empties a cone and otherwise where every edge ends, and whether
//! any trim happened (if none did, `O` was never asked).

use super::cones::{o, other, sign_bit};
use crate::contact::unit;
use crate::disposition::{one_sided_sign, trim_rule, wrong_edges, Trim, PAIRS};
use crate::predicate::Sign;
use crate::{ConeEdge, FrictionCone, Grasp, MAX_PASSES};

/// What disposition H does to one grasp, for one pattern of 13 signs: the state of each
/// edge (3 bits each, see [`Disposition::edge`]), then the flags.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub(super) struct Disposition(u32);

/// The edge is the untrimmed one.
pub(super) const UNTRIMMED: u32 = 0;
const EMPTIED: u32 = 1 << 18;
const TRIMMED: u32 = 1 << 19;
/// The bit of the orientation sign (set: positive) in a pattern, above the 12 moment bits.
pub(super) const ORIENTATION_BIT: usize = 12;

impl Disposition {
    /// H emptied a cone: verdict none.
    #[inline(always)]
    pub(super) const fn emptied(self) -> bool {
        self.0 & EMPTIED != 0
    }

    /// H trimmed some edge (so the orientation sign was used).
    #[inline(always)]
    pub(super) const fn trimmed(self) -> bool {
        self.0 & TRIMMED != 0
    }

    /// Edge `b` of cone `c`: [`UNTRIMMED`], or `1 + 2·o(c, t) + forward` for the edge
    /// `±unit(C_t − C_c)` tagged `t` (`+` when forward).
    #[inline(always)]
    pub(super) const fn edge(self, c: usize, b: usize) -> u32 {
        self.0 >> ((c * 2 + b) * 3) & 7
    }
}

impl Disposition {
    /// The cones H leaves `grasp`, whose sign pattern this entry is (H not emptying a
    /// cone): its untrimmed cones, each trimmed edge replaced by `±unit(C_t − C_c)`
    /// tagged `t`, as [`crate::dispose`] moves it (`None` if that difference is zero,
    /// which a decided orientation rules out).
    ///
    /// ```text
    /// edge state UNTRIMMED        → the untrimmed edge
    /// edge state (t, forward)     → ±unit(C_t − C_c), along t
    /// ```
    pub(super) fn cones(self, grasp: &Grasp) -> Option<[FrictionCone; 3]> {
        let mut cones = grasp.cones();
        if !self.trimmed() {
            return Some(cones);
        }
        for (c, cone) in cones.iter_mut().enumerate() {
            for (b, edge) in cone.edges.iter_mut().enumerate() {
                let e = self.edge(c, b);
                if e == UNTRIMMED {
                    continue;
                }
                let (t, forward) = target(c, e);
                let u = unit(grasp.contacts[t].point - grasp.contacts[c].point)?;
                *edge = ConeEdge {
                    dir: if forward { u } else { -u },
                    along: Some(t),
                };
            }
        }
        Some(cones)
    }
}

/// Disposition H for every pattern of 12 non-zero moment signs and an orientation sign
/// (bits as [`sign_bit`] and [`ORIENTATION_BIT`] number them).
pub(super) static DISPOSITIONS: [Disposition; 1 << 13] = table();

/// The flags alone of [`DISPOSITIONS`] (emptied: bit 0, trimmed: bit 1), one byte each:
/// what stage 2 reads for every grasp, a quarter of the cache lines.
pub(super) static OUTCOMES: [u8; 1 << 13] = outcomes();

const fn outcomes() -> [u8; 1 << 13] {
    let mut flags = [0; 1 << 13];
    let mut code = 0;
    while code < flags.len() {
        let d = dispose(code);
        flags[code] = (d.emptied() as u8 * OUTCOME_EMPTIED) | (d.trimmed() as u8 * OUTCOME_TRIMMED);
        code += 1;
    }
    flags
}

/// [`OUTCOMES`]'s bit for a pattern that H empties.
pub(super) const OUTCOME_EMPTIED: u8 = 1;
/// [`OUTCOMES`]'s bit for a pattern that H trims.
pub(super) const OUTCOME_TRIMMED: u8 = 2;

const fn table() -> [Disposition; 1 << 13] {
    let mut table = [Disposition(0); 1 << 13];
    let mut code = 0;
    while code < table.len() {
        table[code] = dispose(code);
        code += 1;
    }
    table
}

/// [`crate::dispose`] on the signs of pattern `code`: the same pairs in the same order,
/// by the same rules (`one_sided_sign`, `wrong_edges`, `trim_rule`).
pub(super) const fn dispose(code: usize) -> Disposition {
    let mut edges = [[UNTRIMMED; 2]; 3];
    let mut flags = 0;
    let mut passes = 0;
    while passes < MAX_PASSES {
        passes += 1;
        let mut changed = false;
        let mut n = 0;
        while n < PAIRS.len() {
            let (i, j, k) = PAIRS[n];
            n += 1;
            let mi = [moment(code, &edges, i, 0, k), moment(code, &edges, i, 1, k)];
            let Some(sigma) = one_sided_sign(mi) else {
                continue;
            };
            let mj = [moment(code, &edges, j, 0, k), moment(code, &edges, j, 1, k)];
            let wrong = match wrong_edges(sigma, mj) {
                (true, true) => return Disposition(pack(&edges) | flags | EMPTIED),
                (false, false) => continue,
                (true, false) => 0,
                (false, true) => 1,
            };
            edges[j] = match trim_rule(mj, wrong) {
                // The other edge has zero moment about C_k: it is tagged k (no other
                // edge of these patterns has a zero moment), and both edges become it.
                Trim::Ray => [edges[j][1 - wrong]; 2],
                Trim::Toward { forward } => {
                    let mut e = edges[j];
                    e[wrong] = 1 + 2 * o(j, k) as u32 + forward as u32;
                    e
                }
            };
            flags = TRIMMED;
            changed = true;
        }
        if !changed {
            break;
        }
    }
    Disposition(pack(&edges) | flags)
}

const fn pack(edges: &[[u32; 2]; 3]) -> u32 {
    let mut bits = 0;
    let mut e = 0;
    while e < 6 {
        bits |= edges[e / 2][e % 2] << (e * 3);
        e += 1;
    }
    bits
}

/// The moment sign about contact `p` of edge `b` of cone `c` in state `edges`.
pub(super) const fn moment(
    code: usize,
    edges: &[[u32; 2]; 3],
    c: usize,
    b: usize,
    p: usize,
) -> Sign {
    let e = edges[c][b];
    if e == UNTRIMMED {
        return bit_sign(code, sign_bit(c, b, p));
    }
    let (t, forward) = target(c, e);
    trimmed_moment(c, (t, forward), p, bit_sign(code, ORIENTATION_BIT))
}

/// The moment sign about contact `p ≠ c` of cone `c`'s edge `±unit(C_t − C_c)` (`+` when
/// `forward`), the three contacts having the decided `orientation`:
///
/// ```text
/// p = t:   0 (the tag)
/// p ≠ t:   ±orient(C_p, C_c, C_t) = ±orientation, flipped for an odd permutation (p, c, t)
/// ```
pub(super) const fn trimmed_moment(
    c: usize,
    (t, forward): (usize, bool),
    p: usize,
    orientation: Sign,
) -> Sign {
    if t == p {
        return Sign::Zero;
    }
    let s = if even(p, c, t) {
        orientation
    } else {
        orientation.flip()
    };
    if forward {
        s
    } else {
        s.flip()
    }
}

/// The contact a trimmed edge state points at, and whether the edge is `+u`.
pub(super) const fn target(c: usize, e: u32) -> (usize, bool) {
    (other(c, ((e - 1) / 2) as usize), (e - 1) % 2 == 1)
}

/// Whether `(a, b, c)`, a permutation of `(0, 1, 2)`, is an even one.
const fn even(a: usize, b: usize, c: usize) -> bool {
    (a + 1) % 3 == b && (b + 1) % 3 == c
}

const fn bit_sign(code: usize, bit: usize) -> Sign {
    if code >> bit & 1 == 1 {
        Sign::Positive
    } else {
        Sign::Negative
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::contact::unit;
    use crate::predicate::{lanes, side};
    use crate::{dispose, paper_trapezoid, Contact, Friction, Grasp};
    use nalgebra::{Point2, Vector2};

    /// The table's entry for a grasp, from exact signs, or `None` when a moment sign is
    /// zero or H trims with an undecided orientation (the batch path's scalar cases).
    fn entry(g: &Grasp) -> Option<Disposition> {
        pattern(g).map(|code| DISPOSITIONS[code])
    }

    /// The sign pattern of a grasp, from exact signs, where [`entry`] has one.
    pub(in crate::paper_batch) fn pattern(g: &Grasp) -> Option<usize> {
        let cones = g.cones();
        let mut code = 0;
        for c in 0..3 {
            for p in (0..3).filter(|&p| p != c) {
                for b in 0..2 {
                    match side(cones[c].apex, cones[p].apex, cones[c].edges[b].dir) {
                        Sign::Positive => code |= 1 << sign_bit(c, b, p),
                        Sign::Negative => {}
                        Sign::Zero => return None,
                    }
                }
            }
        }
        let [a, b, c] = g.contacts.map(|c| c.point);
        let orientation = lanes::trim_orientation(a.x, a.y, b.x, b.y, c.x, c.y);
        code |= usize::from(lanes::is_positive(orientation)) << ORIENTATION_BIT;
        let d = DISPOSITIONS[code];
        (!d.trimmed() || !orientation.is_nan()).then_some(code)
    }

    /// `n` seeded grasps for the tables' tests: even ones on the paper's trapezoid, odd
    /// ones free in the unit square, each at a half-angle uniform in 1°–61°.
    pub(in crate::paper_batch) fn random_grasps(
        seed: u64,
        n: usize,
    ) -> impl Iterator<Item = Grasp> {
        let mut next = crate::predicate::tests::unit_stream(seed);
        let t = paper_trapezoid();
        (0..n).map(move |n| {
            let c = [(); 3].map(|_| {
                if n % 2 == 0 {
                    t.contact_at_arc(next() * t.perimeter()).unwrap()
                } else {
                    let a = next() * std::f64::consts::TAU;
                    let p = Point2::new(next(), next());
                    Contact::new(p, Vector2::new(a.cos(), a.sin())).unwrap()
                }
            });
            Grasp::new(
                c,
                Friction::from_half_angle_deg(1.0 + 60.0 * next()).unwrap(),
            )
        })
    }

    #[test]
    fn the_table_leaves_the_cones_dispose_leaves() {
        let (mut checked, mut trimmed) = (0, 0);
        for g in random_grasps(0x2545_f491_4f6c_dd1d, 200_000) {
            let Some(d) = entry(&g) else { continue };
            let h = dispose(g.cones());
            checked += 1;
            trimmed += usize::from(h.trims > 0);
            assert_eq!(d.trimmed(), h.trims > 0, "{g:?}");
            assert_eq!(d.emptied(), h.emptied.is_some(), "{g:?}");
            if d.emptied() {
                continue;
            }
            let untrimmed = g.cones();
            for c in 0..3 {
                for b in 0..2 {
                    let edge = h.cones[c].edges[b];
                    let e = d.edge(c, b);
                    if e == UNTRIMMED {
                        assert_eq!(edge, untrimmed[c].edges[b], "{g:?}");
                        continue;
                    }
                    let (t, forward) = target(c, e);
                    let u = unit(g.contacts[t].point - g.contacts[c].point).unwrap();
                    assert_eq!(edge.along, Some(t), "{g:?}");
                    assert_eq!(edge.dir, if forward { u } else { -u }, "{g:?}");
                }
            }
        }
        // Most grasps are checked, and many of them were trimmed.
        assert!(checked > 190_000 && trimmed > 20_000, "{checked} {trimmed}");
    }

    #[test]
    fn even_permutations_are_the_rotations() {
        assert!(even(0, 1, 2) && even(1, 2, 0) && even(2, 0, 1));
        assert!(!even(0, 2, 1) && !even(2, 1, 0) && !even(1, 0, 2));
    }
}
