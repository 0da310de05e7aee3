//! The wrench batch path's lanes: the six primitive wrenches' forces and contacts of
//! [`BATCH_LANES`] grasps (or of one, for [`super::force_closure`]), structure of arrays.

use crate::cone::rotated;
use crate::paper_batch::BATCH_LANES;
use crate::Grasp;

/// Contacts and untrimmed cone edges of `N` grasps: wrench `k` is the force
/// `(fx[k], fy[k])` at contact `k / 2`, `(px[k / 2], py[k / 2])`.
pub(super) struct WrenchLanes<const N: usize = BATCH_LANES> {
    pub(super) px: [[f64; N]; 3],
    pub(super) py: [[f64; N]; 3],
    pub(super) fx: [[f64; N]; 6],
    pub(super) fy: [[f64; N]; 6],
}

impl<const N: usize> WrenchLanes<N> {
    /// Up to `N` grasps (the lanes after the last grasp repeat the first); the edges
    /// exactly as [`crate::FrictionCone::new`] rounds them (`R(∓a)·n`, by the same
    /// function, lane by lane).
    #[inline(always)]
    pub(super) fn of(grasps: &[Grasp]) -> Self {
        let g: [&Grasp; N] = std::array::from_fn(|l| grasps.get(l).unwrap_or(&grasps[0]));
        let gather = |f: &dyn Fn(&Grasp) -> f64| -> [f64; N] { std::array::from_fn(|l| f(g[l])) };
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
        let (mut fx, mut fy) = ([[0.0; N]; 6], [[0.0; N]; 6]);
        for c in 0..3 {
            for l in 0..N {
                (fx[2 * c][l], fy[2 * c][l]) = rotated(nx[c][l], ny[c][l], cos[l], -sin[l]);
                (fx[2 * c + 1][l], fy[2 * c + 1][l]) = rotated(nx[c][l], ny[c][l], cos[l], sin[l]);
            }
        }
        Self { px, py, fx, fy }
    }
}
