//! `sweep --regions`: the size of the certified independent contact regions of the
//! force-closure grasps at each half-angle.

use serde::{Deserialize, Serialize};
use trigrasp_core::{Grasp, Polygon};

use crate::evaluate::grasp_regions;

/// The default of [`SweepRegions::grasps`]: the regions cost about 1 ms of CPU per
/// force-closure grasp at 5° and more at larger half-angles (17 ms on average over
/// `1:45:1` on the paper's trapezoid), so 1,000 grasps × 45 half-angles take about
/// 4 CPU minutes.
pub const DEFAULT_REGIONS_GRASPS: u64 = 1000;

/// What `--regions` computes at each half-angle.
///
/// ```
/// let r = trigrasp::campaign::sweep::SweepRegions::default();
/// assert_eq!(r.grasps, trigrasp::campaign::sweep::DEFAULT_REGIONS_GRASPS);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweepRegions {
    /// The sweep's first grasps (global indices `0..grasps`, whatever the shard) whose
    /// regions are certified, at every half-angle where the exact test calls them force
    /// closure.
    pub grasps: u64,
}

impl Default for SweepRegions {
    fn default() -> Self {
        Self {
            grasps: DEFAULT_REGIONS_GRASPS,
        }
    }
}

/// The size of a force-closure grasp's independent contact regions: the smallest of its
/// three intervals as a fraction of its edge ([`crate::evaluate::GraspRegions::min_fraction`]).
/// A grasp the exact test calls force closure whose regions cannot be certified (too
/// close to marginal for the certificate, or a contact the certificate refuses) has
/// regions of size 0.
///
/// ```
/// use trigrasp_core::{paper_trapezoid, Friction};
/// let t = paper_trapezoid();
/// let g = trigrasp::grasps::random_grasp(&t, Friction::from_half_angle_deg(30.0).unwrap(), 1, 0);
/// let size = trigrasp::campaign::sweep::region_size(&t, &g);
/// assert!((0.0..=1.0).contains(&size));
/// ```
pub fn region_size(polygon: &Polygon, grasp: &Grasp) -> f64 {
    match grasp_regions(polygon, grasp) {
        Ok(Some((_, r))) => r.min_fraction(),
        Ok(None) | Err(_) => 0.0,
    }
}
