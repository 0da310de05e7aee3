//! The batch path's lanes of cones, and stages 1 and 2: the moment signs of the
//! untrimmed cones and the first pass of disposition H.

use super::{Lane, BATCH_LANES, H_PAIRS};
use crate::disposition::{one_sided_sign, wrong_edges};
use crate::predicate::{lanes, Sign};
use crate::Grasp;

/// The tag of an edge that H did not move (tags are stored as doubles, so that every
/// array is a lane of doubles).
pub(super) const UNTAGGED: f64 = 3.0;

/// Three cones of each of [`BATCH_LANES`] grasps: apexes, edge directions and the tags of
/// H (`UNTAGGED` or the contact index).
#[derive(Clone, Copy, Default)]
pub(super) struct ConeLanes {
    pub(super) x: [Lane<f64>; 3],
    pub(super) y: [Lane<f64>; 3],
    pub(super) ex: [[Lane<f64>; 2]; 3],
    pub(super) ey: [[Lane<f64>; 2]; 3],
    pub(super) tag: [[Lane<f64>; 2]; 3],
}

/// `m[c][b][o(c, p)]`: the moment of cone `c`'s edge `b` about contact `p ≠ c`, as lane
/// signs (stage 1) or as exact signs `-1, 0, 1` (the later stages).
pub(super) type MomentLanes = [[[Lane<f64>; 2]; 2]; 3];

/// The moment signs of one lane, `[c][b][o(c, p)]` as in [`MomentLanes`].
pub(super) type LaneMoments = [[[f64; 2]; 2]; 3];

/// The index of contact `p` among the two others than `c`, in [`MomentLanes`].
#[inline(always)]
pub(super) const fn o(c: usize, p: usize) -> usize {
    if p < c {
        p
    } else {
        p - 1
    }
}

impl ConeLanes {
    /// The untrimmed cones of up to [`BATCH_LANES`] grasps (the lanes after the last
    /// grasp repeat the first one), exactly as [`crate::FrictionCone::new`] computes them.
    #[inline(always)]
    pub(super) fn untrimmed(grasps: &[Grasp]) -> Self {
        let mut s = Self {
            tag: [[[UNTAGGED; BATCH_LANES]; 2]; 3],
            ..Self::default()
        };
        for l in 0..BATCH_LANES {
            let g = grasps.get(l).unwrap_or(&grasps[0]);
            let (sin, cos) = g.friction.sin_cos();
            for (c, contact) in g.contacts.iter().enumerate() {
                let (p, n) = (contact.point, contact.normal);
                s.x[c][l] = p.x;
                s.y[c][l] = p.y;
                // FrictionCone::new: e_b = R(∓a)·n, the same operations in the same order.
                for (b, sin) in [(0, -sin), (1, sin)] {
                    s.ex[c][b][l] = n.x * cos - n.y * sin;
                    s.ey[c][b][l] = n.x * sin + n.y * cos;
                }
            }
        }
        s
    }

    /// Copies lane `from` of `src` into lane `to`.
    #[inline(always)]
    pub(super) fn copy_lane(&mut self, src: &ConeLanes, from: usize, to: usize) {
        for c in 0..3 {
            self.x[c][to] = src.x[c][from];
            self.y[c][to] = src.y[c][from];
            for b in 0..2 {
                self.ex[c][b][to] = src.ex[c][b][from];
                self.ey[c][b][to] = src.ey[c][b][from];
                self.tag[c][b][to] = src.tag[c][b][from];
            }
        }
    }

    /// Stage 1 and 2 on untagged cones: the twelve moment lane signs, and what the first
    /// pass of H does in each lane.
    #[inline(always)]
    pub(super) fn first_pass(&self) -> (MomentLanes, Lane<FirstPass>) {
        let mut m = [[[[f64::NAN; BATCH_LANES]; 2]; 2]; 3];
        // The sign pattern as a 12-bit number, and whether a sign is undecided.
        let mut code = [0u64; BATCH_LANES];
        let mut undecided = [false; BATCH_LANES];
        for (c, p) in SIGN_PAIRS {
            for b in 0..2 {
                let bit = sign_bit(c, b, p);
                let (xc, yc, xp, yp) = (&self.x[c], &self.y[c], &self.x[p], &self.y[p]);
                let (ex, ey) = (&self.ex[c][b], &self.ey[c][b]);
                let out = &mut m[c][b][o(c, p)];
                for l in 0..BATCH_LANES {
                    let s = lanes::side(xc[l], yc[l], xp[l], yp[l], ex[l], ey[l]);
                    out[l] = s;
                    code[l] |= u64::from(lanes::is_positive(s)) << bit;
                    undecided[l] |= s.is_nan();
                }
            }
        }
        let first = std::array::from_fn(|l| {
            if undecided[l] {
                FirstPass::Undecided
            } else {
                FIRST_PASS[code[l] as usize]
            }
        });
        (m, first)
    }
}

/// The `(cone, pivot)` pairs of the moment signs, in bit order.
const SIGN_PAIRS: [(usize, usize); 6] = [(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)];

/// The bit of the sign of cone `c`'s edge `b` about contact `p` in a sign pattern.
const fn sign_bit(c: usize, b: usize, p: usize) -> usize {
    (c * 2 + o(c, p)) * 2 + b
}

/// What the first pass of H does to a lane.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum FirstPass {
    /// A cone is emptied before any trim: verdict none.
    Emptied,
    /// Nothing changes: H is done, the cones are the untrimmed ones.
    Clean,
    /// A trim comes first: H goes on, in lockstep with other such lanes.
    Trims,
    /// A sign was not decided: the scalar test decides the lane.
    Undecided,
}

/// The first pass of [`crate::dispose`] for every pattern of twelve non-zero moment
/// signs (bit set: positive), as [`sign_bit`] numbers them.
const FIRST_PASS: [FirstPass; 4096] = first_pass_table();

const fn first_pass_table() -> [FirstPass; 4096] {
    let mut table = [FirstPass::Clean; 4096];
    let mut code = 0;
    while code < 4096 {
        let mut n = 0;
        while n < 6 {
            // `dispose`'s rule for pair n, on the pattern's signs.
            let (i, j, k) = H_PAIRS[n];
            let mi = [sign(code, i, 0, k), sign(code, i, 1, k)];
            if let Some(sigma) = one_sided_sign(mi) {
                match wrong_edges(sigma, [sign(code, j, 0, k), sign(code, j, 1, k)]) {
                    (true, true) => {
                        table[code] = FirstPass::Emptied;
                        break;
                    }
                    (false, false) => {}
                    _ => {
                        table[code] = FirstPass::Trims;
                        break;
                    }
                }
            }
            n += 1;
        }
        code += 1;
    }
    table
}

/// The sign of cone `c`'s edge `b` about `p` in pattern `code` (never zero).
const fn sign(code: usize, c: usize, b: usize, p: usize) -> Sign {
    if code >> sign_bit(c, b, p) & 1 == 1 {
        Sign::Positive
    } else {
        Sign::Negative
    }
}
