//! The wrench batch path's lanes: the six primitive wrenches' forces and contacts of
//! [`BATCH_LANES`] grasps, structure of arrays.

use crate::cone::rotated;
use crate::paper_batch::{Lane, BATCH_LANES};
use crate::Grasp;

/// Contacts and untrimmed cone edges of [`BATCH_LANES`] grasps: wrench `k` is the force
/// `(fx[k], fy[k])` at contact `k / 2`, `(px[k / 2], py[k / 2])`.
pub(super) struct WrenchLanes {
    pub(super) px: [Lane<f64>; 3],
    pub(super) py: [Lane<f64>; 3],
    pub(super) fx: [Lane<f64>; 6],
    pub(super) fy: [Lane<f64>; 6],
}

impl WrenchLanes {
    /// Up to [`BATCH_LANES`] grasps (the lanes after the last grasp repeat the first);
    /// the edges exactly as [`crate::FrictionCone::new`] rounds them (`R(∓a)·n`, by the
    /// same function, lane by lane).
    #[inline(always)]
    pub(super) fn of(grasps: &[Grasp]) -> Self {
        let g: Lane<&Grasp> = std::array::from_fn(|l| grasps.get(l).unwrap_or(&grasps[0]));
        let gather = |f: &dyn Fn(&Grasp) -> f64| -> Lane<f64> { std::array::from_fn(|l| f(g[l])) };
        // Written out: `[0, 1, 2].map` is not always inlined.
        let px = [
            gather(&|g| g.contacts[0].point.x),
            gather(&|g| g.contacts[1].point.x),
            gather(&|g| g.contacts[2].point.x),
        ];
        let py = [
            gather(&|g| g.contacts[0].point.y),
            gather(&|g| g.contacts[1].point.y),
            gather(&|g| g.contacts[2].point.y),
        ];
        let nx = [
            gather(&|g| g.contacts[0].normal.x),
            gather(&|g| g.contacts[1].normal.x),
            gather(&|g| g.contacts[2].normal.x),
        ];
        let ny = [
            gather(&|g| g.contacts[0].normal.y),
            gather(&|g| g.contacts[1].normal.y),
            gather(&|g| g.contacts[2].normal.y),
        ];
        let sin = gather(&|g| g.friction.sin_cos().0);
        let cos = gather(&|g| g.friction.sin_cos().1);
        let (mut fx, mut fy) = ([[0.0; BATCH_LANES]; 6], [[0.0; BATCH_LANES]; 6]);
        for c in 0..3 {
            for l in 0..BATCH_LANES {
                (fx[2 * c][l], fy[2 * c][l]) = rotated(nx[c][l], ny[c][l], cos[l], -sin[l]);
                (fx[2 * c + 1][l], fy[2 * c + 1][l]) = rotated(nx[c][l], ny[c][l], cos[l], sin[l]);
            }
        }
        Self { px, py, fx, fy }
    }
}
