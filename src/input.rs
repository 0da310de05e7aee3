//! The first stage: what comes in. Scenario files (the polygon, friction, explicit
//! grasps, the `[expect]` gate, the physics), the contacts they name on the boundary,
//! grasp CSV rows (`analyze`'s input), and records read with a bound on their length.

pub(crate) mod boundary;
pub(crate) mod bounded;
pub(crate) mod csvrow;
pub(crate) mod raw_lines;
pub(crate) mod record_lines;
pub(crate) mod scenario;

pub use bounded::{RecordBound, RecordTooLong, MAX_RECORD_BYTES};
pub use csvrow::{
    frame_fields, framed_grasp_columns, grasp_fields, Columns, GraspRow, GRASP_COLUMNS,
    OPTIONAL_COLUMNS,
};
pub use scenario::{Expect, ExplicitGrasp, Sampling, Scenario, MAX_SCENARIO_BYTES};
