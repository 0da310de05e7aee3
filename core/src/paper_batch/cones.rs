//! The batch path's lanes of cones, and stages 1 and 2: the moment signs of the
//! untrimmed cones and the orientation of the contacts, then disposition H from its table.

use super::table::{Disposition, DISPOSITIONS, ORIENTATION_BIT};
use super::{Lane, BATCH_LANES};
use crate::predicate::lanes;
use crate::Grasp;

/// Three cones of each of [`BATCH_LANES`] grasps: apexes and edge directions.
#[derive(Clone, Copy, Default)]
pub(super) struct ConeLanes {
    pub(super) x: [Lane<f64>; 3],
    pub(super) y: [Lane<f64>; 3],
    pub(super) ex: [[Lane<f64>; 2]; 3],
    pub(super) ey: [[Lane<f64>; 2]; 3],
}

/// `m[c][b][o(c, p)]`: the exact sign `-1, 0, 1` of the moment of cone `c`'s edge `b`
/// about contact `p ≠ c`.
pub(super) type MomentLanes = [[[Lane<f64>; 2]; 2]; 3];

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
        let mut s = Self::default();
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

    /// Stages 1 and 2 on the untrimmed cones: the twelve moment signs and the
    /// orientation of the contacts (lane filters), then disposition H looked up from them.
    #[inline(always)]
    pub(super) fn first_pass(&self) -> FirstPass {
        // The sign pattern as a 13-bit number, and whether a moment sign is undecided.
        let mut code = [0usize; BATCH_LANES];
        let mut undecided = [false; BATCH_LANES];
        for (c, p) in SIGN_PAIRS {
            let (xc, yc, xp, yp) = (&self.x[c], &self.y[c], &self.x[p], &self.y[p]);
            for b in 0..2 {
                let (bit, ex, ey) = (sign_bit(c, b, p), &self.ex[c][b], &self.ey[c][b]);
                for l in 0..BATCH_LANES {
                    let s = lanes::side(xc[l], yc[l], xp[l], yp[l], ex[l], ey[l]);
                    code[l] |= usize::from(lanes::is_positive(s)) << bit;
                    undecided[l] |= s.is_nan();
                }
            }
        }
        let mut orientation = [0.0; BATCH_LANES];
        for l in 0..BATCH_LANES {
            let (x, y) = (&self.x, &self.y);
            let s = lanes::trim_orientation(x[0][l], y[0][l], x[1][l], y[1][l], x[2][l], y[2][l]);
            code[l] |= usize::from(lanes::is_positive(s)) << ORIENTATION_BIT;
            orientation[l] = s;
        }
        let disposition: Lane<Disposition> = std::array::from_fn(|l| DISPOSITIONS[code[l]]);
        let class = std::array::from_fn(|l| {
            let d = disposition[l];
            if undecided[l] || (d.trimmed() && orientation[l].is_nan()) {
                Class::Undecided
            } else if d.emptied() {
                Class::Emptied
            } else {
                Class::Survives
            }
        });
        FirstPass {
            code,
            disposition,
            class,
        }
    }
}

/// The `(cone, pivot)` pairs of the moment signs.
const SIGN_PAIRS: [(usize, usize); 6] = [(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)];

/// The bit of the sign of cone `c`'s edge `b` about contact `p` in a sign pattern.
pub(super) const fn sign_bit(c: usize, b: usize, p: usize) -> usize {
    (c * 2 + o(c, p)) * 2 + b
}

/// Stages 1 and 2 of [`BATCH_LANES`] grasps.
pub(super) struct FirstPass {
    /// The sign pattern: bit [`sign_bit`] set when that moment is positive (decided),
    /// bit [`ORIENTATION_BIT`] when the orientation is.
    pub(super) code: Lane<usize>,
    /// What H does, from the table.
    pub(super) disposition: Lane<Disposition>,
    /// Where each lane goes next.
    pub(super) class: Lane<Class>,
}

/// Where a lane goes after H.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Class {
    /// H emptied a cone: verdict none.
    Emptied,
    /// On to the candidate stage, with the cones H left.
    Survives,
    /// A sign H needs was not decided: the scalar test decides the lane.
    Undecided,
}
