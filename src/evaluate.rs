//! Verdicts and measures of one grasp (`Evaluation`, `Measures`), the LP cross-check,
//! and their batch forms: a CSV of grasps (`analyze`), a scenario's explicit grasps
//! (`check`), certified contact regions (`regions`), `p_fc` under placement and
//! friction error (`robustness`), the best grasp of a polygon (`best`).

pub(crate) mod analyze;
pub(crate) mod analyze_read;
pub(crate) mod best;
pub(crate) mod check;
pub(crate) mod evaluation;
pub(crate) mod lp;
pub(crate) mod measures;
pub(crate) mod regions;
pub(crate) mod robustness;
pub(crate) mod selection;

pub use analyze::{analyze, analyze_selected, analyze_with, BATCH_ROWS};
pub use best::{
    best, BestConfig, BestGrasp, BestReport, Objective, CRITICAL_RESOLUTION_DEG,
    CRITICAL_TOLERANCE, EDGE_MARGIN,
};
pub use check::{check, check_with, CheckReport, CheckedGrasp, VerdictCheck, VerdictGate};
pub use evaluation::Evaluation;
pub use lp::{lp_capacity, lp_test, LP_TOLERANCE};
pub use measures::{Distribution, MeasureCollector, MeasureSummary, Measures};
pub use regions::{
    edge_intervals, edge_of, grasp_regions, regions, EdgeInterval, GraspRegions, RegionsReport,
};
pub use robustness::{
    robust_fields, RobustEvaluator, RobustnessConfig, DEFAULT_ROBUST_SAMPLES,
    MAX_FRICTION_SIGMA_DEG, MAX_PLACEMENT_SIGMA, MAX_ROBUST_SAMPLES, ROBUST_STREAM_TAG,
};
pub use selection::{ColumnSelection, KnownVerdicts};
