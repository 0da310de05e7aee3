//! Where the batch path reads its grasps: a slice of [`Grasp`]s or [`GraspColumns`].
//! One body serves both; only the loading of lanes and the scalar fallback differ.

use super::cones::{ConeLanes, ContactLanes};
use super::{Lane, BATCH_LANES};
use crate::grasp_columns::Frictions;
use crate::{paper_verdict_unfiltered, Grasp, GraspColumns, Verdict};

/// Grasps the batch path can read: by index, and eight lanes at a time.
pub(super) trait GraspSource {
    /// How many grasps.
    fn count(&self) -> usize;
    /// The contact lanes of grasps `base..base + BATCH_LANES` (all `< count`).
    fn contact_lanes(&self, base: usize) -> ContactLanes;
    /// The contact lanes of the last grasps, `base..count` (`base < count`, fewer than
    /// [`BATCH_LANES`]); the lanes after the last grasp repeat grasp `base`.
    fn tail_lanes(&self, base: usize) -> ContactLanes;
    /// Sets `cones` to the untrimmed cones of grasps `index[l]` (each `< count`).
    fn set_cones(&self, cones: &mut ConeLanes, index: &Lane<usize>);
    /// [`paper_verdict_unfiltered`] of grasp `i < count`: the scalar fallback.
    fn scalar_verdict(&self, i: usize) -> Verdict;
    /// The grasps as structs, if they are (then the body runs its loop for structs).
    fn as_grasps(&self) -> Option<&[Grasp]>;
}

impl GraspSource for [Grasp] {
    #[inline(always)]
    fn as_grasps(&self) -> Option<&[Grasp]> {
        Some(self)
    }

    #[inline(always)]
    fn count(&self) -> usize {
        self.len()
    }

    #[inline(always)]
    fn contact_lanes(&self, base: usize) -> ContactLanes {
        ContactLanes::of(&self[base..base + BATCH_LANES])
    }

    #[inline(always)]
    fn tail_lanes(&self, base: usize) -> ContactLanes {
        ContactLanes::of(&self[base..])
    }

    #[inline(always)]
    fn set_cones(&self, cones: &mut ConeLanes, index: &Lane<usize>) {
        cones.set(&std::array::from_fn(|l| &self[index[l]]));
    }

    #[inline(always)]
    fn scalar_verdict(&self, i: usize) -> Verdict {
        paper_verdict_unfiltered(&self[i])
    }
}

impl GraspSource for GraspColumns {
    #[inline(always)]
    fn as_grasps(&self) -> Option<&[Grasp]> {
        None
    }

    #[inline(always)]
    fn count(&self) -> usize {
        self.len()
    }

    #[inline(always)]
    fn contact_lanes(&self, base: usize) -> ContactLanes {
        self.lanes(base, whole)
    }

    #[inline(always)]
    fn tail_lanes(&self, base: usize) -> ContactLanes {
        self.lanes(base, tail)
    }

    #[inline(always)]
    fn set_cones(&self, cones: &mut ConeLanes, index: &Lane<usize>) {
        let (x, y, nx, ny) = self.columns();
        let one = match self.frictions() {
            Frictions::One(f) => Some(f.sin_cos()),
            _ => None,
        };
        for (l, &i) in index.iter().enumerate() {
            let (sin, cos) = match (one, self.frictions()) {
                (Some(sin_cos), _) => sin_cos,
                (None, Frictions::Each { sin, cos, .. }) => (sin[i], cos[i]),
                // An empty set: never asked for cones.
                (None, _) => (0.0, 1.0),
            };
            let contacts = [
                [x[0][i], y[0][i], nx[0][i], ny[0][i]],
                [x[1][i], y[1][i], nx[1][i], ny[1][i]],
                [x[2][i], y[2][i], nx[2][i], ny[2][i]],
            ];
            cones.set_lane(l, contacts, sin, cos);
        }
    }

    #[inline(always)]
    fn scalar_verdict(&self, i: usize) -> Verdict {
        paper_verdict_unfiltered(&self.grasp_at(i))
    }
}

impl GraspColumns {
    /// The contact lanes from `base` on, each column's lane read by `lane`.
    #[inline(always)]
    fn lanes(&self, base: usize, lane: fn(&[f64], usize) -> Lane<f64>) -> ContactLanes {
        let (x, y, nx, ny) = self.columns();
        let (sin, cos) = match self.frictions() {
            Frictions::Each { sin, cos, .. } => (lane(sin, base), lane(cos, base)),
            Frictions::One(f) => {
                let (s, c) = f.sin_cos();
                ([s; BATCH_LANES], [c; BATCH_LANES])
            }
            // An empty set: never asked for lanes.
            Frictions::Unset => ([0.0; BATCH_LANES], [1.0; BATCH_LANES]),
        };
        // Written out: `[0, 1, 2].map` and `array::from_fn` are not always inlined.
        ContactLanes {
            x: [lane(&x[0], base), lane(&x[1], base), lane(&x[2], base)],
            y: [lane(&y[0], base), lane(&y[1], base), lane(&y[2], base)],
            nx: [lane(&nx[0], base), lane(&nx[1], base), lane(&nx[2], base)],
            ny: [lane(&ny[0], base), lane(&ny[1], base), lane(&ny[2], base)],
            cos,
            sin,
        }
    }
}

/// Lane `column[base..base + BATCH_LANES]`, read at once.
#[inline(always)]
fn whole(column: &[f64], base: usize) -> Lane<f64> {
    let mut lane = [0.0; BATCH_LANES];
    lane.copy_from_slice(&column[base..base + BATCH_LANES]);
    lane
}

/// Lane `column[base..]` (fewer than [`BATCH_LANES`] values), then `column[base]`
/// repeated.
#[inline(always)]
fn tail(column: &[f64], base: usize) -> Lane<f64> {
    let mut lane = [column[base]; BATCH_LANES];
    let n = (column.len() - base).min(BATCH_LANES);
    lane[..n].copy_from_slice(&column[base..base + n]);
    lane
}
