//! Verdicts and measures of one grasp (`Evaluation`, `Measures`), the LP cross-check,
//! and their batch forms: a CSV of grasps (`analyze`), a scenario's explicit grasps
//! (`check`), certified contact regions (`regions`), the best grasp of a polygon (`best`).

pub(crate) mod analyze;
pub(crate) mod best;
pub(crate) mod check;
pub(crate) mod evaluation;
pub(crate) mod lp;
pub(crate) mod measures;
pub(crate) mod regions;

pub use analyze::{analyze, BATCH_ROWS};
pub use best::{
    best, BestConfig, BestGrasp, BestReport, Objective, CRITICAL_RESOLUTION_DEG,
    CRITICAL_TOLERANCE, EDGE_MARGIN,
};
pub use check::{check, CheckReport, CheckedGrasp, VerdictCheck, VerdictGate};
pub use evaluation::Evaluation;
pub use lp::{lp_capacity, lp_test, LP_TOLERANCE};
pub use measures::{Distribution, MeasureCollector, MeasureSummary, Measures};
pub use regions::{
    edge_intervals, edge_of, grasp_regions, regions, EdgeInterval, GraspRegions, RegionsReport,
};
