//! The one margin by which validation results are stratified.

use trigrasp_core::{wrench_test, Grasp};

/// The margin of a grasp, used to bin the validator's disagreements: for now the exact
/// wrench test's signed margin (positive for force closure; see
/// [`trigrasp_core::wrench_test`]). This is the single place to swap in the measures
/// (Ferrari–Canny ε, the paper's α) once they exist.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// assert!(trigrasp::grasp_margin(&g) > 0.0);
/// ```
pub fn grasp_margin(grasp: &Grasp) -> f64 {
    wrench_test(grasp).margin
}
