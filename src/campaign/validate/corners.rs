//! `validate --regions`: the corners of a grasp's independent contact regions (each
//! contact at one end of its interval, 8 grasps), simulated as validate's other grasps.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};
use trigrasp_core::{Contact, Grasp, Polygon};

use super::{CapacityMatrix, GraspRecord};
use crate::evaluate::grasp_regions;
use crate::sim::TrialOutcome;

/// How far a corner contact at a polygon vertex (an interval ending at its edge's end)
/// is moved inward along its edge, as a fraction of the edge's length: a finger ball at
/// the vertex itself would touch the neighbouring edge too, which the simulation refuses
/// (`sim_error`). A move never leaves the interval (at most to its middle), so the moved
/// corner is still inside the certified regions.
pub const CORNER_INSET: f64 = 0.01;

/// The corners of one grasp's regions: 8 per grasp with regions.
pub const CORNERS: usize = 8;

/// One corner of a grasp's regions.
#[derive(Clone, Debug)]
pub struct RegionCorner {
    /// The corner, 0–7: bit `j` says which end of contact `j + 1`'s interval (0 the end
    /// nearer its edge's first vertex, 1 the other).
    pub corner: usize,
    /// The corner grasp (at the grasp's friction).
    pub grasp: Grasp,
    /// The largest inward move of its three contacts ([`CORNER_INSET`]), as a fraction of
    /// the edge; 0 when no contact was at a vertex.
    pub inset: f64,
}

/// A simulated corner: the corner and its grasp's record (same id, so same wrench
/// directions, as the grasp whose regions it comes from).
#[derive(Clone, Debug)]
pub struct CornerRecord {
    /// The corner.
    pub corner: RegionCorner,
    /// Its validation.
    pub record: GraspRecord,
}

/// The interval ends of each contact, after the inset: `[contact][end]` as edge
/// parameters, and how far each end moved.
fn ends(interval: [f64; 2]) -> [(f64, f64); 2] {
    let mid = 0.5 * (interval[0] + interval[1]);
    interval.map(|u| {
        let v = if u < CORNER_INSET {
            CORNER_INSET.min(mid)
        } else if u > 1.0 - CORNER_INSET {
            (1.0 - CORNER_INSET).max(mid)
        } else {
            u
        };
        (v, (v - u).abs())
    })
}

/// The 8 corners of `grasp`'s independent contact regions on `polygon`, corner `k`
/// putting contact `j` at end `(k >> j) & 1` of its interval; `None` when the grasp has
/// no regions (not certified force closure).
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::{paper_trapezoid, Friction, Grasp};
/// use trigrasp::campaign::validate::{region_corners, CORNER_INSET};
/// let t = paper_trapezoid();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let at = |x, y| t.contact_at_point(Point2::new(x, y)).unwrap();
/// // The Fig. 8(a) grasp at 10°: its base intervals reach the base's corners.
/// let g = Grasp::new([at(1.5, 0.0), at(4.5, 0.0), at(3.0, h)], Friction::from_half_angle_deg(10.0).unwrap());
/// let c = region_corners(&t, &g).unwrap();
/// assert_eq!(c.len(), 8);
/// assert!(c.iter().all(|c| c.inset <= CORNER_INSET + 1e-12));
/// assert!((c[0].grasp.contacts[0].point.x - CORNER_INSET * 6.0).abs() < 1e-12);
/// // Not force closure (no friction to speak of on a bad grasp): no corners.
/// let bad = Grasp::new([at(1.0, 0.0), at(2.0, 0.0), at(3.0, 0.0)], g.friction);
/// assert!(region_corners(&t, &bad).is_none());
/// ```
pub fn region_corners(polygon: &Polygon, grasp: &Grasp) -> Option<Vec<RegionCorner>> {
    let (edges, r) = grasp_regions(polygon, grasp).ok().flatten()?;
    let per_contact: Vec<[(f64, f64); 2]> = r.intervals.iter().map(|&i| ends(i)).collect();
    (0..CORNERS)
        .map(|k| {
            let mut inset: f64 = 0.0;
            let mut contacts = [grasp.contacts[0]; 3];
            for j in 0..3 {
                let (u, moved) = per_contact[j][(k >> j) & 1];
                inset = inset.max(moved);
                let (a, b) = polygon.edge(edges[j]);
                let p: Point2<f64> = a + (b - a) * u;
                contacts[j] = Contact::new(p, polygon.inward_normal(edges[j])).ok()?;
            }
            Some(RegionCorner {
                corner: k,
                grasp: Grasp::new(contacts, grasp.friction),
                inset,
            })
        })
        .collect()
}

/// What the corners of one grasp (or of a run) came to, under the capacity's prediction
/// of validate's trials.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CornerCounts {
    /// Grasps with regions.
    pub grasps: u64,
    /// Corners simulated.
    pub corners: u64,
    /// Corners that slipped while settling (their trials were never run).
    pub slipped_settling: u64,
    /// Trials that failed (`sim_error`).
    pub sim_error_trials: u64,
    /// The capacity's prediction against the simulated trials.
    pub capacity: CapacityMatrix,
}

impl CornerCounts {
    /// The counts of one grasp's simulated corners, `load` the size of every trial's
    /// load (`load_ratio · F`) and `band` the capacity's band.
    pub fn of(corners: &[CornerRecord], band: f64, load: f64) -> Self {
        let mut c = CornerCounts {
            grasps: u64::from(!corners.is_empty()),
            corners: corners.len() as u64,
            ..Self::default()
        };
        for r in corners.iter().map(|c| &c.record) {
            c.slipped_settling += u64::from(!r.sim.settled && r.sim.error().is_none());
            for (w, (o, _)) in r.wrenches.iter().zip(&r.sim.trials) {
                match o {
                    TrialOutcome::SimError => c.sim_error_trials += 1,
                    TrialOutcome::SlippedSettling => {}
                    _ => c.capacity.add(w.prediction(load, band), o.held()),
                }
            }
        }
        c
    }

    /// Adds another grasp's counts.
    pub fn add(&mut self, o: &CornerCounts) {
        self.grasps += o.grasps;
        self.corners += o.corners;
        self.slipped_settling += o.slipped_settling;
        self.sim_error_trials += o.sim_error_trials;
        self.capacity.merge(&o.capacity);
    }
}

/// The `regions` summary of `validate --regions`: the corner counts, and the share of
/// the trials predicted to hold that held.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RegionsSummary {
    /// The counts over all grasps.
    #[serde(flatten)]
    pub counts: CornerCounts,
    /// Trials predicted to hold.
    pub predicted_holds: u64,
    /// Of them, held.
    pub predicted_holds_held: u64,
    /// `predicted_holds_held / predicted_holds` (0 over none).
    pub predicted_holds_held_fraction: f64,
    /// Trials whose decided prediction (hold or slip) the simulation contradicted.
    pub disagreements: u64,
}

impl RegionsSummary {
    /// From the counts.
    ///
    /// ```
    /// let mut c = trigrasp::campaign::validate::CornerCounts::default();
    /// c.capacity.hold_held = 3;
    /// c.capacity.hold_slipped = 1;
    /// let s = trigrasp::campaign::validate::RegionsSummary::of(c);
    /// assert_eq!((s.predicted_holds, s.predicted_holds_held_fraction, s.disagreements), (4, 0.75, 1));
    /// ```
    pub fn of(counts: CornerCounts) -> Self {
        let m = &counts.capacity;
        let holds = m.hold_held + m.hold_slipped;
        Self {
            counts,
            predicted_holds: holds,
            predicted_holds_held: m.hold_held,
            predicted_holds_held_fraction: if holds == 0 {
                0.0
            } else {
                m.hold_held as f64 / holds as f64
            },
            disagreements: m.disagreements(),
        }
    }
}
