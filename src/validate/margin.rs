//! The one margin by which validation results are stratified.

use crate::{Evaluation, Measures};

/// The margin of a grasp, used to bin the validator's disagreements: Ferrari–Canny ε
/// (L1, torque in the scenario's `[measures]` frame) for grasps the exact test calls force
/// closure, and the exact test's signed margin (≤ 0) for the others, so that the
/// force-closure bins are quantiles of ε and every other grasp sorts below them.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{Contact, Friction, Grasp, TorqueFrame};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// let (e, m) = trigrasp::Evaluation::measured(&g, &TorqueFrame::new(Point2::new(3.0, 4.0 * h / 9.0), 1.0).unwrap());
/// assert!((trigrasp::grasp_margin(&e, &m) - 10f64.to_radians().sin()).abs() < 1e-12);
/// ```
pub fn grasp_margin(evaluation: &Evaluation, measures: &Measures) -> f64 {
    if evaluation.wrench.is_force_closure() {
        measures.epsilon
    } else {
        evaluation.wrench_margin.min(0.0)
    }
}
