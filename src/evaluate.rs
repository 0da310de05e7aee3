//! Verdicts and measures of one grasp (`Evaluation`, `Measures`), the LP cross-check,
//! and their batch forms: a CSV of grasps (`analyze`), a scenario's explicit grasps
//! (`check`), certified contact regions (`regions`).

pub(crate) mod analyze;
pub(crate) mod check;
pub(crate) mod evaluation;
pub(crate) mod lp;
pub(crate) mod measures;
pub(crate) mod regions;

pub use analyze::{analyze, BATCH_ROWS};
pub use check::{check, CheckReport, CheckedGrasp, VerdictCheck, VerdictGate};
pub use evaluation::Evaluation;
pub use lp::{lp_capacity, lp_test, LP_TOLERANCE};
pub use measures::{Distribution, MeasureCollector, MeasureSummary, Measures};
pub use regions::{
    edge_intervals, edge_of, grasp_regions, regions, EdgeInterval, GraspRegions, RegionsReport,
};
