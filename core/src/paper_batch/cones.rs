//! The batch path's lanes, and stages 1 and 2: the moment signs of the untrimmed cones
//! (from the contact normals) and the orientation of the contacts, then what
//! disposition H does, from its table. Also the lanes of cones the candidate stage reads.

use super::table::{ORIENTATION_BIT, OUTCOMES, OUTCOME_EMPTIED, OUTCOME_TRIMMED};
use super::{Lane, BATCH_LANES};
use crate::cone::rotated;
use crate::predicate::lanes;
use crate::{Contact, Grasp};

/// Three cones of each of [`BATCH_LANES`] grasps: apexes and edge directions.
#[derive(Clone, Copy, Default)]
pub(super) struct ConeLanes {
    pub(super) x: [Lane<f64>; 3],
    pub(super) y: [Lane<f64>; 3],
    pub(super) ex: [[Lane<f64>; 2]; 3],
    pub(super) ey: [[Lane<f64>; 2]; 3],
}

/// The index of contact `p` among the two others than `c`, in [`MomentLanes`].
#[inline(always)]
pub(super) const fn o(c: usize, p: usize) -> usize {
    if p < c {
        p
    } else {
        p - 1
    }
}

/// The contact with index `slot` among the two others than `c`: the inverse of [`o`].
#[inline(always)]
pub(super) const fn other(c: usize, slot: usize) -> usize {
    if slot < c {
        slot
    } else {
        slot + 1
    }
}

impl ConeLanes {
    /// Sets the lanes to the untrimmed cones of one grasp per lane, exactly as
    /// [`crate::FrictionCone::new`] computes them (in place: these lanes are large).
    #[inline(always)]
    pub(super) fn set(&mut self, grasps: &Lane<&Grasp>) {
        // As `set_lane`, read straight from the grasps (through an array of the contacts'
        // numbers, the slice path measured about 1 ns per grasp slower).
        for (l, g) in grasps.iter().enumerate() {
            let (sin, cos) = g.friction.sin_cos();
            for (c, contact) in g.contacts.iter().enumerate() {
                let (p, n) = (contact.point, contact.normal);
                self.x[c][l] = p.x;
                self.y[c][l] = p.y;
                // FrictionCone::new: e_b = R(∓a)·n, by the same function.
                for (b, sin) in [(0, -sin), (1, sin)] {
                    (self.ex[c][b][l], self.ey[c][b][l]) = rotated(n.x, n.y, cos, sin);
                }
            }
        }
    }

    /// Sets lane `l` to the untrimmed cones of the contacts `[x, y, nx, ny]` with the
    /// half-angle's `sin` and `cos`, exactly as [`crate::FrictionCone::new`] computes them.
    #[inline(always)]
    pub(super) fn set_lane(&mut self, l: usize, contacts: [[f64; 4]; 3], sin: f64, cos: f64) {
        for c in 0..3 {
            let [x, y, nx, ny] = contacts[c];
            self.x[c][l] = x;
            self.y[c][l] = y;
            // FrictionCone::new: e_b = R(∓a)·n, by the same function.
            for (b, sin) in [(0, -sin), (1, sin)] {
                (self.ex[c][b][l], self.ey[c][b][l]) = rotated(nx, ny, cos, sin);
            }
        }
    }
}

/// The contacts and friction of `N` grasps ([`BATCH_LANES`] on the batch path, one for
/// the scalar test's filter), for stages 1 and 2.
pub(super) struct ContactLanes<const N: usize = BATCH_LANES> {
    pub(super) x: [[f64; N]; 3],
    pub(super) y: [[f64; N]; 3],
    pub(super) nx: [[f64; N]; 3],
    pub(super) ny: [[f64; N]; 3],
    pub(super) cos: [f64; N],
    pub(super) sin: [f64; N],
}

impl<const N: usize> ContactLanes<N> {
    /// Up to `N` grasps (the lanes after the last grasp repeat the first).
    #[inline(always)]
    pub(super) fn of(grasps: &[Grasp]) -> Self {
        let g: [&Grasp; N] = std::array::from_fn(|l| grasps.get(l).unwrap_or(&grasps[0]));
        // Whole lanes at a time: a lane assembled in registers and stored at once is read
        // back at once (lanes stored one double at a time stall the vector loads).
        Self {
            x: per_contact(&g, |c| c.point.x),
            y: per_contact(&g, |c| c.point.y),
            nx: per_contact(&g, |c| c.normal.x),
            ny: per_contact(&g, |c| c.normal.y),
            cos: gather(&g, |g| g.friction.sin_cos().1),
            sin: gather(&g, |g| g.friction.sin_cos().0),
        }
    }

    /// Stages 1 and 2: the twelve moment signs of the untrimmed cones and the
    /// orientation of the contacts (lane filters), then what H does, from its table.
    #[inline(always)]
    pub(super) fn first_pass(&self) -> FirstPass<N> {
        // The sign pattern as a 13-bit number, with a bit above it for an undecided
        // moment sign and one for an undecided orientation: 64-bit lanes, as wide as the
        // doubles compared (no packing of the comparisons' masks). The pairs are written
        // out, so that every bit position is a constant.
        let mut code = [0u64; N];
        self.pair_signs::<0, 1>(&mut code);
        self.pair_signs::<0, 2>(&mut code);
        self.pair_signs::<1, 2>(&mut code);
        for l in 0..N {
            let (x, y) = (&self.x, &self.y);
            let s =
                lanes::trim_orientation_flags(x[0][l], y[0][l], x[1][l], y[1][l], x[2][l], y[2][l]);
            code[l] |= (u64::from(s.positive) << ORIENTATION_BIT)
                | (u64::from(!s.decided) << UNORIENTED_BIT);
        }
        let (mut survives, mut scalar) = ([false; N], [false; N]);
        for l in 0..N {
            let outcome = OUTCOMES[code[l] as usize & (OUTCOMES.len() - 1)];
            let trimmed = outcome & OUTCOME_TRIMMED != 0;
            scalar[l] = (code[l] >> UNDECIDED_BIT & 1 != 0)
                | (trimmed & (code[l] >> UNORIENTED_BIT & 1 != 0));
            survives[l] = !scalar[l] & (outcome & OUTCOME_EMPTIED == 0);
        }
        FirstPass {
            code: std::array::from_fn(|l| code[l] as u32 & (OUTCOMES.len() as u32 - 1)),
            survives,
            scalar,
        }
    }

    /// The moment signs of cone `C`'s edges about contact `P` and of cone `P`'s about
    /// `C`, into the patterns `code` (and [`UNDECIDED_BIT`] where one is not decided).
    #[inline(always)]
    fn pair_signs<const C: usize, const P: usize>(&self, code: &mut [u64; N]) {
        for l in 0..N {
            // d = C_c − C_p, rounded as `side` rounds it; C_p − C_c is its exact negation,
            // so cone p's moments about C_c are those about d, negated.
            let (dx, dy) = (self.x[C][l] - self.x[P][l], self.y[C][l] - self.y[P][l]);
            let (cos, sin) = (self.cos[l], self.sin[l]);
            let [c0, c1] = lanes::edge_moment_flags(dx, dy, self.nx[C][l], self.ny[C][l], cos, sin);
            let [p0, p1] = lanes::edge_moment_flags(dx, dy, self.nx[P][l], self.ny[P][l], cos, sin);
            let decided = c0.decided & c1.decided & p0.decided & p1.decided;
            // A decided sign is never zero: cone p's, negated, is positive when not.
            code[l] |= (u64::from(c0.positive) << sign_bit(C, 0, P))
                | (u64::from(c1.positive) << sign_bit(C, 1, P))
                | (u64::from(!p0.positive) << sign_bit(P, 0, C))
                | (u64::from(!p1.positive) << sign_bit(P, 1, C))
                | (u64::from(!decided) << UNDECIDED_BIT);
        }
    }
}

/// The bit of a first-stage pattern set when a moment sign is undecided (above the 13
/// bits of the sign pattern).
const UNDECIDED_BIT: usize = ORIENTATION_BIT + 1;
/// The bit set when the orientation is undecided.
const UNORIENTED_BIT: usize = ORIENTATION_BIT + 2;

/// One value of each lane's grasp, as a lane.
#[inline(always)]
fn gather<const N: usize>(g: &[&Grasp; N], f: impl Fn(&Grasp) -> f64) -> [f64; N] {
    std::array::from_fn(|l| f(g[l]))
}

/// One value of each of the three contacts of each lane's grasp, as three lanes.
#[inline(always)]
fn per_contact<const N: usize>(g: &[&Grasp; N], f: impl Fn(&Contact) -> f64) -> [[f64; N]; 3] {
    // Written out: `[0, 1, 2].map` is not always inlined.
    [
        gather(g, |g| f(&g.contacts[0])),
        gather(g, |g| f(&g.contacts[1])),
        gather(g, |g| f(&g.contacts[2])),
    ]
}

/// The bit of the sign of cone `c`'s edge `b` about contact `p` in a sign pattern.
pub(super) const fn sign_bit(c: usize, b: usize, p: usize) -> usize {
    (c * 2 + o(c, p)) * 2 + b
}

/// Stages 1 and 2 of `N` grasps.
pub(super) struct FirstPass<const N: usize = BATCH_LANES> {
    /// The sign pattern: bit [`sign_bit`] set when that moment is positive (decided),
    /// bit [`ORIENTATION_BIT`] when the orientation is.
    pub(super) code: [u32; N],
    /// Lanes that H did not empty, bound for the candidate stage.
    pub(super) survives: [bool; N],
    /// Lanes with a sign H needs undecided: the scalar test decides them (the others
    /// H emptied: verdict none).
    pub(super) scalar: [bool; N],
}
