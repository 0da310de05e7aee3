//! The one margin by which validation results are stratified.

use trigrasp_core::{ferrari_canny_with_verdict, Grasp, TorqueFrame};

use crate::evaluate::Evaluation;

/// The margin of a grasp, used to bin the validator's results: Ferrari–Canny ε (L1) **in
/// the simulation's wrench metric** — torques about the object's area centroid divided by
/// its size `ρ`, the coordinates `(f_x, f_y, τ/ρ)` of the loads — for grasps the exact
/// test calls force closure, and the exact test's signed margin (≤ 0) for the others, so
/// that the force-closure bins are quantiles of ε and every other grasp sorts below them.
/// (The ε column of `grasps.csv` is in the scenario's `[measures]` frame instead.) It
/// is the `sim_margin` column of `grasps.csv` and `trials.csv`: for a force-closure grasp
/// not `analyze`'s `wrench_margin`, the exact test's plane margin in the grasp's own frame.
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
/// let e = trigrasp::evaluate::Evaluation::of(&g);
/// // The paper's Fig. 8(a): about the trapezoid's centroid, ε = sin 10° whatever the
/// // torque scale, since its weakest wrenches are pure forces.
/// let frame = TorqueFrame::new(Point2::new(3.0, 4.0 * h / 9.0), 3.2145502536643185).unwrap();
/// assert!((trigrasp::campaign::validate::grasp_margin(&e, &g, &frame) - 10f64.to_radians().sin()).abs() < 1e-12);
/// ```
pub fn grasp_margin(evaluation: &Evaluation, grasp: &Grasp, frame: &TorqueFrame) -> f64 {
    if evaluation.wrench.is_force_closure() {
        ferrari_canny_with_verdict(grasp, frame, evaluation.wrench).l1
    } else {
        evaluation.wrench_margin.min(0.0)
    }
}
