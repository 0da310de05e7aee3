//! The one predicate kernel.
//!
//! Every sign decision in this crate (side of a line, orientation of a wrench triple,
//! parallelism of two directions) goes through the functions of this module. They are
//! **exact** on the floating-point numbers they are given: each is Shewchuk's adaptive
//! predicate (the `robust` crate), so the sign returned is the sign of the real
//! determinant of the stored doubles, never a rounded guess.
//!
//! Exactness is about the inputs as stored. Rotated cone edges and line intersections
//! are themselves rounded, so two grasps that differ by less than a few ulps of their
//! coordinates may still get different verdicts; what the kernel guarantees is that one
//! input always gets one answer, that `side(p, q, v)` and `side(q, p, v)` are exact
//! opposites, and that the fixpoint loops built on it terminate.
//!
//! The one tolerance of the crate, [`BOUNDARY_TOLERANCE`], is not a sign: it decides
//! whether a point given by a user is on a polygon's boundary.

use nalgebra::{Point2, Vector2, Vector3};
use robust::{orient2d, orient3d, Coord, Coord3D};

/// Relative distance within which a user-given point counts as lying on a polygon edge
/// (or at a vertex), as a fraction of the polygon's diameter.
///
/// ```text
/// on edge  <=>  dist(p, edge) <= BOUNDARY_TOLERANCE * diameter
/// ```
///
/// `1e-9` is far above the rounding of coordinates typed with ~15 digits (≈1e-15
/// relative) and far below any contact spacing a user would mean.
pub const BOUNDARY_TOLERANCE: f64 = 1e-9;

/// The sign of a determinant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Sign {
    /// Strictly negative.
    Negative,
    /// Exactly zero.
    Zero,
    /// Strictly positive.
    Positive,
}

impl Sign {
    /// The sign as `-1`, `0` or `1`.
    ///
    /// ```
    /// use trigrasp_core::Sign;
    /// assert_eq!(Sign::Negative.as_i8(), -1);
    /// ```
    pub fn as_i8(self) -> i8 {
        match self {
            Sign::Negative => -1,
            Sign::Zero => 0,
            Sign::Positive => 1,
        }
    }

    /// The opposite sign (`Zero` stays `Zero`).
    ///
    /// ```
    /// use trigrasp_core::Sign;
    /// assert_eq!(Sign::Positive.flip(), Sign::Negative);
    /// ```
    pub fn flip(self) -> Sign {
        match self {
            Sign::Negative => Sign::Positive,
            Sign::Zero => Sign::Zero,
            Sign::Positive => Sign::Negative,
        }
    }

    fn of(x: f64) -> Sign {
        // `robust` returns a value whose sign is exact; this is the single place where a
        // determinant is compared with zero.
        if x > 0.0 {
            Sign::Positive
        } else if x < 0.0 {
            Sign::Negative
        } else {
            Sign::Zero
        }
    }
}

fn c2(p: Vector2<f64>) -> Coord<f64> {
    Coord { x: p.x, y: p.y }
}

fn c3(p: Vector3<f64>) -> Coord3D<f64> {
    Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// Exact sign of the 2D cross product `u × v`.
///
/// ```text
/// u × v = u.x·v.y − u.y·v.x      (> 0: v is counter-clockwise from u)
/// ```
///
/// Zero exactly when `u` and `v` are parallel (or one is zero).
///
/// ```
/// use nalgebra::Vector2;
/// use trigrasp_core::{cross_sign, Sign};
/// assert_eq!(cross_sign(Vector2::x(), Vector2::y()), Sign::Positive);
/// assert_eq!(cross_sign(Vector2::new(1.0, 2.0), Vector2::new(2.0, 4.0)), Sign::Zero);
/// ```
pub fn cross_sign(u: Vector2<f64>, v: Vector2<f64>) -> Sign {
    Sign::of(orient2d(c2(u), c2(v), Coord { x: 0.0, y: 0.0 }))
}

/// Exact sign of `(p − q) × v`: on which side of the line through `q` along `v` the point
/// `p` lies, or equivalently the sense of the moment about `q` of a force `v` acting at `p`.
///
/// ```text
/// (p − q) × v = det | q.x  q.y  1 |
///                   | p.x  p.y  1 |   (evaluated exactly, with no rounded difference)
///                   | v.x  v.y  0 |
/// ```
///
/// Positive when `v` turns counter-clockwise about `q` when applied at `p`. Zero when `p`
/// lies on the line through `q` along `v`, or when `v` is zero.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{side, Sign};
/// let q = Point2::new(0.0, 0.0);
/// // A force +y applied at (1, 0) turns counter-clockwise about the origin.
/// assert_eq!(side(Point2::new(1.0, 0.0), q, Vector2::y()), Sign::Positive);
/// assert_eq!(side(Point2::new(0.0, 5.0), q, Vector2::y()), Sign::Zero);
/// ```
pub fn side(p: Point2<f64>, q: Point2<f64>, v: Vector2<f64>) -> Sign {
    // Expanding along the last column, det[[q,1],[p,1],[v,0]] = (p − q) × v.
    Sign::of(orient3d(
        c3(Vector3::new(q.x, q.y, 1.0)),
        c3(Vector3::new(p.x, p.y, 1.0)),
        c3(Vector3::new(v.x, v.y, 0.0)),
        Coord3D {
            x: 0.0,
            y: 0.0,
            z: 0.0,
        },
    ))
}

/// Exact orientation of three points: the sign of `(b − a) × (c − a)`.
///
/// Positive when `a, b, c` turn counter-clockwise.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::{orient, Sign};
/// let (a, b, c) = (Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(0.0, 1.0));
/// assert_eq!(orient(a, b, c), Sign::Positive);
/// assert_eq!(orient(a, c, b), Sign::Negative);
/// ```
pub fn orient(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> Sign {
    Sign::of(orient2d(c2(a.coords), c2(b.coords), c2(c.coords)))
}

/// Exact sign of the 3×3 determinant `det[a; b; c] = (a × b) · c`.
///
/// Zero exactly when the three vectors are linearly dependent.
///
/// ```
/// use nalgebra::Vector3;
/// use trigrasp_core::{det3_sign, Sign};
/// assert_eq!(det3_sign(Vector3::x(), Vector3::y(), Vector3::z()), Sign::Positive);
/// assert_eq!(det3_sign(Vector3::x(), Vector3::x(), Vector3::z()), Sign::Zero);
/// ```
pub fn det3_sign(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) -> Sign {
    orient4_sign(a, b, c, Vector3::zeros())
}

/// Exact sign of `det[a − d; b − d; c − d]`: the orientation of the tetrahedron `abcd`.
///
/// ```
/// use nalgebra::Vector3;
/// use trigrasp_core::{orient4_sign, Sign};
/// let o = Vector3::zeros();
/// assert_eq!(orient4_sign(Vector3::x(), Vector3::y(), Vector3::z(), o), Sign::Positive);
/// ```
pub fn orient4_sign(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, d: Vector3<f64>) -> Sign {
    Sign::of(orient3d(c3(a), c3(b), c3(c), c3(d)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn side_matches_the_cross_product_on_easy_values() {
        let p = Point2::new(3.0, 1.0);
        let q = Point2::new(1.0, 1.0);
        // (p − q) × v = (2, 0) × (0, 1) = 2.
        assert_eq!(side(p, q, Vector2::new(0.0, 1.0)), Sign::Positive);
        assert_eq!(side(q, p, Vector2::new(0.0, 1.0)), Sign::Negative);
        assert_eq!(side(p, q, Vector2::new(1.0, 0.0)), Sign::Zero);
    }

    #[test]
    fn side_is_exact_where_the_rounded_difference_is_not() {
        // p − q rounds to (1, 1), parallel to v, but the exact difference is not.
        let p = Point2::new(1.0, 1.0);
        let q = Point2::new(1e-17, 0.0);
        let v = Vector2::new(1.0, 1.0);
        let rounded = (p - q).perp(&v);
        assert_eq!(rounded, 0.0);
        // (p − q) × v = (1 − 1e-17)·1 − 1·1 = −1e-17.
        assert_eq!(side(p, q, v), Sign::Negative);
    }

    #[test]
    fn det3_is_antisymmetric() {
        let a = Vector3::new(0.3, -1.2, 0.7);
        let b = Vector3::new(1.1, 0.4, -0.2);
        let c = Vector3::new(-0.5, 0.9, 1.3);
        assert_eq!(det3_sign(a, b, c), det3_sign(b, a, c).flip());
        assert_eq!(det3_sign(a, b, c), det3_sign(b, c, a));
    }
}
