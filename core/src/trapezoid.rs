//! The paper's example object.

use nalgebra::Point2;

use crate::Polygon;

/// The isosceles trapezoid of the paper's Section IV and Fig. 8: sides 3, 3, 3 and 6,
/// vertices `(0, 0), (6, 0), (4.5, h), (1.5, h)` with `h = 3·√3/2`.
///
/// ```text
///   (1.5, h) ______ (4.5, h)
///           /      \
///   (0, 0) /________\ (6, 0)
/// ```
///
/// ```
/// let t = trigrasp_core::paper_trapezoid();
/// assert!((t.perimeter() - 15.0).abs() < 1e-12);
/// ```
pub fn paper_trapezoid() -> Polygon {
    let h = 3.0 * 3f64.sqrt() / 2.0;
    Polygon::new(vec![
        Point2::new(0.0, 0.0),
        Point2::new(6.0, 0.0),
        Point2::new(4.5, h),
        Point2::new(1.5, h),
    ])
    .unwrap_or_else(|e| unreachable!("the trapezoid is valid: {e}"))
}
