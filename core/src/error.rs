//! Typed errors for everything that enters the core from a user.
//!
//! Messages count vertices, edges and contacts from 1 (edge i runs from vertex i to vertex
//! i + 1); the fields hold 0-based indices.

use thiserror::Error;

/// Why a list of vertices is not a valid polygon.
///
/// Vertex and edge indices are 0-based positions in the list as given. Edge `i` runs from
/// vertex `i` to vertex `i + 1` (cyclically).
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum PolygonError {
    /// Fewer than three vertices.
    #[error("a polygon needs at least 3 vertices, got {count}")]
    TooFewVertices {
        /// How many were given.
        count: usize,
    },
    /// More vertices than [`crate::Polygon::MAX_VERTICES`].
    #[error("a polygon may have at most {max} vertices, got {count}")]
    TooManyVertices {
        /// How many were given.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("vertex {} has a non-finite coordinate", index + 1)]
    NonFiniteVertex {
        /// The vertex.
        index: usize,
    },
    /// Two consecutive vertices (cyclically, so also the last and the first) coincide.
    #[error("vertices {} and {} coincide (do not repeat the first vertex at the end)", index + 1, next + 1)]
    RepeatedVertex {
        /// The first of the two.
        index: usize,
        /// The one after it.
        next: usize,
    },
    /// Two edges cross, touch or overlap.
    #[error("the polygon is not simple: edges {} and {} intersect (edge i from vertex i to vertex i + 1)", first + 1, second + 1)]
    SelfIntersecting {
        /// The lower edge index.
        first: usize,
        /// The higher edge index.
        second: usize,
    },
    /// The vertices are all collinear.
    #[error("the polygon has zero area")]
    ZeroArea,
    /// A coordinate's magnitude exceeds [`crate::MAX_COORDINATE`].
    #[error("vertex {} has a coordinate beyond ±{max:e}, outside the exact range (rescale the units)", index + 1, max = crate::MAX_COORDINATE)]
    CoordinateOutOfRange {
        /// The vertex.
        index: usize,
    },
    /// The area is below the rounding of its own computation (`n·ε·extent²`): a sliver
    /// whose area and centroid cannot be computed.
    #[error("the polygon is too thin: area {area:e} is below the rounding of a polygon of size {extent:e}")]
    TooThin {
        /// The computed area.
        area: f64,
        /// The bounding-box diagonal.
        extent: f64,
    },
    /// The bounding-box diagonal is below [`crate::MIN_EXTENT`].
    #[error("the polygon's size {extent:e} is below {min:e}, outside the exact range (rescale the units)", min = crate::MIN_EXTENT)]
    TooSmall {
        /// The bounding-box diagonal.
        extent: f64,
    },
}

/// Why a grasp lies outside the range where the verdicts are exact (see
/// [`crate::check_grasp_range`]).
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum GraspRangeError {
    /// A contact coordinate's magnitude exceeds [`crate::MAX_COORDINATE`].
    #[error("contact {} has a coordinate beyond ±{max:e}, outside the exact range (rescale the units)", finger + 1, max = crate::MAX_COORDINATE)]
    CoordinateOutOfRange {
        /// The finger (0-based).
        finger: usize,
    },
    /// The contacts are closer together than [`crate::MIN_EXTENT`] (but not coincident).
    #[error("the contacts span only {spread:e}, below {min:e}, outside the exact range (rescale the units)", min = crate::MIN_EXTENT)]
    TooSmall {
        /// The contacts' spread.
        spread: f64,
    },
    /// Two distinct contacts are closer than the spread over [`crate::MAX_ASPECT_RATIO`].
    #[error("contacts {} and {} are {distance:e} apart, below the grasp's spread {spread:e} / {ratio:e}: nearly coincident (make them coincide or move them apart)", first + 1, second + 1, ratio = crate::MAX_ASPECT_RATIO)]
    NearlyCoincident {
        /// One contact (0-based).
        first: usize,
        /// The other.
        second: usize,
        /// Their distance (largest coordinate difference).
        distance: f64,
        /// The grasp's spread.
        spread: f64,
    },
}

/// Why a contact is not valid.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum ContactError {
    /// A coordinate of the point or of the normal is NaN or infinite.
    #[error("the contact has a non-finite coordinate")]
    NonFinite,
    /// The normal has zero length.
    #[error("the contact normal is zero")]
    ZeroNormal,
    /// The point is (within [`crate::BOUNDARY_TOLERANCE`]) a vertex of the polygon, where
    /// the normal is not defined.
    #[error("the contact is at vertex {}, where the normal is undefined", vertex + 1)]
    AtVertex {
        /// The vertex index.
        vertex: usize,
    },
    /// The point is not on the polygon's boundary.
    #[error("the contact is not on the polygon boundary (distance {distance:e})")]
    OffBoundary {
        /// The distance to the nearest edge.
        distance: f64,
    },
    /// An arc-length parameter is outside `[0, perimeter)` or not finite.
    #[error("arc length {arc} is outside [0, {perimeter})")]
    ArcOutOfRange {
        /// The parameter given.
        arc: f64,
        /// The polygon's perimeter.
        perimeter: f64,
    },
}

/// Why a friction specification is not valid.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum FrictionError {
    /// The value is NaN or infinite.
    #[error("the friction value is not a finite number")]
    NonFinite,
    /// The half-angle is not strictly between 0° and 90°.
    #[error("the friction half-angle must be strictly between 0 and 90 degrees, got {degrees}")]
    HalfAngleOutOfRange {
        /// The half-angle given, in degrees.
        degrees: f64,
    },
    /// The coefficient is not strictly positive.
    #[error("the friction coefficient mu must be positive, got {mu}")]
    MuOutOfRange {
        /// The coefficient given.
        mu: f64,
    },
    /// Both or neither of the half-angle and the coefficient were given.
    #[error("give exactly one of half_angle_deg and mu")]
    NotExactlyOne,
}

/// Why a torque frame (reference point and torque scale) is not valid.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum TorqueFrameError {
    /// The reference point has a NaN or infinite coordinate.
    #[error("the torque reference point has a non-finite coordinate")]
    NonFiniteReference,
    /// The reference point has a coordinate beyond [`crate::MAX_COORDINATE`].
    #[error("the torque reference point has a coordinate beyond ±{max:e}", max = crate::MAX_COORDINATE)]
    ReferenceOutOfRange,
    /// The scale is not a finite number in [`crate::MIN_EXTENT`, `crate::MAX_COORDINATE`].
    #[error("the torque scale must be positive and finite, within [1e-100, 1e100], got {scale}")]
    BadScale {
        /// The scale given.
        scale: f64,
    },
}

/// Why a [`crate::WrenchCapacity`] cannot be prepared.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum CapacityError {
    /// The total normal-force budget of [`crate::ForceLimit::TotalNormal`] is not a
    /// positive finite number (or is so large that `budget / cos a` overflows).
    #[error("the total normal-force budget must be positive and finite, got {budget}")]
    BadBudget {
        /// The budget given.
        budget: f64,
    },
    /// The per-finger limit of [`crate::ForceLimit::PerFinger`] is not a positive finite
    /// number (or is so large that `limit / cos a` overflows).
    #[error("the per-finger normal-force limit must be positive and finite, got {limit}")]
    BadLimit {
        /// The limit given.
        limit: f64,
    },
    /// The torque frame is not valid (its fields are public: one built without
    /// [`crate::TorqueFrame::new`]).
    #[error("invalid torque frame: {0}")]
    Frame(#[from] TorqueFrameError),
    /// A primitive wrench is not finite: a contact built without [`crate::Contact::new`]
    /// (its fields are public), or torques that overflow.
    #[error("the grasp's primitive wrenches are not finite (a contact with a non-finite field?)")]
    NonFiniteWrench,
}

/// Why a batch of verdicts was refused: the output slice does not have one place per
/// grasp.
#[derive(Clone, Copy, Debug, Error, PartialEq, Eq)]
#[error("{verdicts} places for the verdicts of {grasps} grasps (give one per grasp)")]
pub struct VerdictsLengthError {
    /// How many grasps.
    pub grasps: usize,
    /// How many places for verdicts.
    pub verdicts: usize,
}
