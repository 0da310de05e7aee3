//! The rows of `regions.csv` (`validate --regions`): one per simulated region corner.

use super::{CornerCounts, CornerRecord, GraspRecord};

/// The columns of `regions.csv`: the grasp and its corner (0–7, bit `j` the end of
/// contact `j + 1`'s interval), the corner's contacts, how far a contact at a vertex was
/// moved inward ([`super::CORNER_INSET`]), the corner's exact verdict and simulated
/// outcome, and its trials under the capacity's prediction.
pub const REGION_CORNER_COLUMNS: [&str; 20] = [
    "grasp_id",
    "corner",
    "x1",
    "y1",
    "x2",
    "y2",
    "x3",
    "y3",
    "inset",
    "wrench",
    "outcome",
    "trials",
    "predicted_hold",
    "predicted_hold_held",
    "predicted_slip",
    "predicted_slip_held",
    "borderline",
    "disagreements",
    "sim_error_trials",
    "error",
];

/// The `regions.csv` rows of one validated grasp (none without corners), in
/// [`REGION_CORNER_COLUMNS`] order, numbers that read back bit for bit.
pub fn corner_fields(r: &GraspRecord, band: f64, load: f64) -> Vec<Vec<String>> {
    r.corners
        .iter()
        .map(|c: &CornerRecord| {
            let counts = CornerCounts::of(std::slice::from_ref(c), band, load);
            let m = &counts.capacity;
            let mut row = vec![r.id.clone(), c.corner.corner.to_string()];
            for k in &c.corner.grasp.contacts {
                row.extend([k.point.x.to_string(), k.point.y.to_string()]);
            }
            row.extend([
                c.corner.inset.to_string(),
                c.record.evaluation.wrench.to_string(),
                c.record.outcome().as_str().to_string(),
                c.record.sim.trials.len().to_string(),
                (m.hold_held + m.hold_slipped).to_string(),
                m.hold_held.to_string(),
                (m.slip_held + m.slip_slipped).to_string(),
                m.slip_held.to_string(),
                m.borderline.to_string(),
                m.disagreements().to_string(),
                counts.sim_error_trials.to_string(),
                c.record.sim.error().unwrap_or("").to_string(),
            ]);
            row
        })
        .collect()
}
