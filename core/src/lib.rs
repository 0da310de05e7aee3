//! # trigrasp-core
//!
//! Three point fingers with Coulomb friction on a planar polygon: is the grasp in force
//! closure?
//!
//! - [`paper_test`]: the algorithm of Li, Jin & Liu, "A New Algorithm for Three-finger
//!   Force-closure Grasp of Polygonal Objects" (ICRA 2003) — disposition H, the 12
//!   candidate points, inequalities (4) and (6).
//! - [`paper_verdicts`]: the same verdicts for many grasps at once (structure-of-arrays
//!   lanes, vectorised filters, exact scalar fallbacks), bit for bit [`paper_verdict`]'s.
//! - [`wrench_test`]: the exact wrench-space reference (origin strictly inside the hull
//!   of the six primitive wrenches), to cross-check every verdict.
//! - [`wrench_verdicts`]: its verdicts for many grasps at once (the same design as
//!   [`paper_verdicts`]), bit for bit [`wrench_verdict`]'s.
//! - [`WrenchCapacity`]: how large an external wrench a grasp resists in a direction when
//!   the normal forces are bounded ([`ForceLimit`]), zero exactly when it is not resisted.
//! - [`robust_fc`]: the probability of force closure when the contacts slide along the
//!   boundary and the friction is uncertain (`p_fc`): exact where the noise's support is
//!   certified ([`support_certified`]), else sampled with the exact test.
//! - [`Polygon`], [`Contact`], [`Friction`]: validated inputs, with typed errors.
//!
//! Every sign decision goes through one predicate kernel ([`side`], [`orient`],
//! [`cross_sign`], [`det3_sign`]), exact on its floating-point inputs; the wrench test's
//! verdict is exact on the grasp as given (see [`wrench_test`]).
//!
//! **Friction convention.** Inputs are the cone *half-angle* `a` (or `mu = tan a`). The
//! paper's "friction cone of 20°" is the apex angle: half-angle 10°.
//!
//! ```
//! use nalgebra::Point2;
//! use trigrasp_core::{paper_test, wrench_test, Friction, Grasp, Polygon, Verdict};
//! let h = 3.0 * 3f64.sqrt() / 2.0;
//! let trapezoid = Polygon::new(vec![
//!     Point2::new(0.0, 0.0), Point2::new(6.0, 0.0), Point2::new(4.5, h), Point2::new(1.5, h),
//! ])?;
//! let at = |x, y| trapezoid.contact_at_point(Point2::new(x, y)).unwrap();
//! let g = Grasp::new([at(1.5, 0.0), at(4.5, 0.0), at(3.0, h)], Friction::from_half_angle_deg(10.0).unwrap());
//! assert_eq!(paper_test(&g).verdict, Verdict::ForceClosure);
//! assert_eq!(wrench_test(&g).verdict, Verdict::ForceClosure);
//! # Ok::<(), trigrasp_core::PolygonError>(())
//! ```
// One `unsafe` block in the crate: calling the AVX2 or AVX-512 copy of a batch path's
// body after checking that the CPU has the feature (the `compiled_copies!` macro in
// `batch_body.rs`, expanded once per batch body).
#![deny(unsafe_code)]
#![warn(missing_docs)]

mod batch_body;
mod capacity;
mod cone;
mod contact;
mod contact_regions;
mod critical;
mod degenerate;
mod disposition;
mod epsilon;
mod error;
mod facets;
mod friction;
mod grasp;
mod grasp_columns;
mod measure;
mod paper;
mod paper_batch;
mod perturbation;
mod polygon;
mod predicate;
mod range;
mod region;
mod region_box;
mod resist;
mod robustness;
mod trapezoid;
mod verdict;
mod wrench;
mod wrench_batch;
mod wrench_cone;

pub use capacity::{ForceLimit, WorstCapacity, WrenchCapacity, CAPACITY_ROUNDING};
pub use cone::{ConeEdge, FrictionCone};
pub use contact::Contact;
pub use contact_regions::{contact_regions, ContactRegions, RegionsError, REGION_RESOLUTION};
pub use critical::{
    critical_half_angle_by_bisection, critical_half_angle_deg, critical_half_angle_deg_reference,
    FALLBACK_TOLERANCE_DEG, ISOLATION_DEG, MAX_PROBED_HALF_ANGLE_DEG, NEVER_PROBE_DEG,
    VERIFY_STEP_DEG,
};
pub use degenerate::Degenerate;
pub use disposition::{dispose, Disposition, MAX_PASSES};
pub use epsilon::{
    ferrari_canny, ferrari_canny_with_verdict, Epsilon, TorqueFrame, EPSILON_BELOW_ROUNDING,
};
pub use error::{
    CapacityError, ContactError, FrictionError, GraspRangeError, PolygonError, TorqueFrameError,
    VerdictsLengthError,
};
pub use friction::Friction;
pub use grasp::Grasp;
pub use grasp_columns::GraspColumns;
pub use measure::{
    paper_measure, AngularSpans, ContactMeasure, PaperMeasure, MAX_SPANS, MEASURE_LENGTH_TOLERANCE,
    SPAN_MERGE_DEG,
};
pub use paper::{
    paper_test, paper_verdict, paper_verdict_unfiltered, Candidate, CandidatePoint, PaperOutcome,
    PaperTrace,
};
pub use paper_batch::{paper_verdicts, paper_verdicts_columns, BATCH_LANES};
pub use perturbation::{
    boundary_position, perturbed_grasp, slide, BoundaryPosition, Perturbation,
    MAX_PERTURBED_HALF_ANGLE_DEG, MIN_PERTURBED_HALF_ANGLE_DEG, UNIFORM_SD_TO_HALF_WIDTH,
};
pub use polygon::Polygon;
pub use predicate::{
    cross_sign, det3_sign, orient, orient4_sign, side, Sign, SpanPlane, BOUNDARY_TOLERANCE,
};
pub use range::{
    check_grasp_range, coordinate_in_range, MAX_ASPECT_RATIO, MAX_CANDIDATE_COORDINATE,
    MAX_COORDINATE, MIN_EXTENT,
};
pub use region::{region_pieces, RegionPiece};
pub use region_box::{BoxVerdict, EdgeGrasp, MAX_SPLIT_DEPTH};
pub use resist::{escape_wrench, resists};
pub use robustness::{robust_fc, support_certified, RobustFc, RobustnessError};
pub use trapezoid::paper_trapezoid;
pub use verdict::{ParseVerdictError, Verdict};
pub use wrench::{
    grasp_frame, primitive_wrenches, wrench_test, wrench_verdict, WrenchOutcome,
    MARGIN_PLANE_MIN_SINE,
};
pub use wrench_batch::{wrench_force_closure, wrench_verdicts};
