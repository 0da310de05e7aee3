//! The range of coordinates within which every verdict is exact.
//!
//! The predicate kernel is exact as long as no intermediate product overflows to ±∞ or
//! underflows into the subnormals. Every predicate of this crate evaluates a polynomial
//! of degree at most 2 in scene coordinates, times unit-vector components; so the
//! crate bounds the scene at the door instead of rescaling it:
//!
//! ```text
//! |x|, |y| ≤ MAX_COORDINATE = 1e100        every contact point, vertex, torque reference
//! extent  ≥ MIN_EXTENT     = 1e-100        polygon bounding-box diagonal; the spread of a
//!                                          grasp's contacts (0, all coincident, is allowed)
//! |B|    ≤ MAX_CANDIDATE_COORDINATE = 1e200  a candidate point of the paper's test is drawn
//!                                          at most this far out (its signs never use it)
//! torque scale ∈ [MIN_EXTENT, MAX_COORDINATE]
//! closest distinct contacts ≥ spread / MAX_ASPECT_RATIO (1e8)   (wrench torques are
//!                                          rounded relative to the spread)
//! ```
//!
//! With these bounds a product of two coordinate differences is at most ≈ 4e200 (no
//! overflow), and the smallest
//! non-zero difference of two coordinates of a scene of extent ≥ 1e-100 is ≥ 2^-52 ·
//! 1e-100 ≈ 1e-116, so products of two are ≥ 1e-232 and their rounding errors (× 2^-53)
//! ≥ 1e-248, far above the subnormal range (< 2.2e-308): the adaptive predicates stay
//! exact. The paper's line determinants (degree up to four in the coordinates) are
//! filtered in floating point and, where the filter overflows or cannot decide, evaluated
//! with each moved edge's row scaled by a power of two (`predicate/paper_signs.rs`), so
//! that they stay within the doubles too. Coordinates beyond the range are rejected with a typed error (rescale the
//! units); subnormal coordinates inside a scene of normal extent are accepted (they are
//! just very near 0).

use crate::{Grasp, GraspRangeError};

/// The largest magnitude of a scene coordinate (contact point, polygon vertex, torque
/// reference point).
pub const MAX_COORDINATE: f64 = 1e100;

/// The smallest extent of a scene: a polygon's bounding-box diagonal, or the largest
/// distance between two contacts of a grasp (unless it is exactly 0).
pub const MIN_EXTENT: f64 = 1e-100;

/// The largest ratio of a grasp's spread to the distance between its two closest
/// distinct contacts. Torques are rounded relative to the spread, so contacts closer than
/// about `1e-16 × spread` are indistinguishable in the wrench test; at `1e-8 × spread`
/// the geometry is still eight digits above the rounding.
pub const MAX_ASPECT_RATIO: f64 = 1e8;

/// The farthest a candidate point of the paper's test is drawn along its line, so that
/// the rounded point of the trace (`CandidatePoint::At`) stays finite. The test's signs
/// never use that point: a crossing farther out, of edge lines within about `1e-100` rad
/// of parallel, is still a finite point for the test, signed exactly.
pub const MAX_CANDIDATE_COORDINATE: f64 = 1e200;

/// Whether `x` is a finite coordinate within [`MAX_COORDINATE`].
///
/// ```
/// use trigrasp_core::coordinate_in_range;
/// assert!(coordinate_in_range(1e99) && coordinate_in_range(-5e-320));
/// assert!(!coordinate_in_range(1e150) && !coordinate_in_range(f64::NAN));
/// ```
pub fn coordinate_in_range(x: f64) -> bool {
    x.is_finite() && x.abs() <= MAX_COORDINATE
}

/// Checks that a grasp lies in the range where its verdicts are trustworthy (see the
/// module docs): every contact coordinate within [`MAX_COORDINATE`], the contacts' spread
/// either 0 or at least [`MIN_EXTENT`], and no two distinct contacts closer than
/// `spread / MAX_ASPECT_RATIO` (coincident contacts are allowed).
///
/// ```text
/// spread = max over i < j of  max(|x_i − x_j|, |y_i − y_j|)
/// ```
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{check_grasp_range, Contact, Friction, Grasp, GraspRangeError};
/// let c = |x: f64| Contact::new(Point2::new(x, 0.0), Vector2::y()).unwrap();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// assert!(check_grasp_range(&Grasp::new([c(0.0), c(1.0), c(2.0)], f)).is_ok());
/// let tiny = Grasp::new([c(0.0), c(1e-150), c(2e-150)], f);
/// assert!(matches!(check_grasp_range(&tiny), Err(GraspRangeError::TooSmall { .. })));
/// ```
#[inline]
pub fn check_grasp_range(grasp: &Grasp) -> Result<(), GraspRangeError> {
    let p = grasp.contacts.map(|c| c.point);
    for (finger, q) in p.iter().enumerate() {
        if !(coordinate_in_range(q.x) && coordinate_in_range(q.y)) {
            return Err(GraspRangeError::CoordinateOutOfRange { finger });
        }
    }
    let mut spread: f64 = 0.0;
    for i in 0..3 {
        for j in i + 1..3 {
            spread = spread.max((p[i].x - p[j].x).abs().max((p[i].y - p[j].y).abs()));
        }
    }
    if spread != 0.0 && spread < MIN_EXTENT {
        return Err(GraspRangeError::TooSmall { spread });
    }
    for i in 0..3 {
        for j in i + 1..3 {
            let d = (p[i].x - p[j].x).abs().max((p[i].y - p[j].y).abs());
            if d != 0.0 && d * MAX_ASPECT_RATIO < spread {
                return Err(GraspRangeError::NearlyCoincident {
                    first: i,
                    second: j,
                    distance: d,
                    spread,
                });
            }
        }
    }
    Ok(())
}
