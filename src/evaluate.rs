//! Verdicts and measures of one grasp (`Evaluation`, `Measures`), the LP cross-check,
//! and their batch forms: a CSV of grasps (`analyze`), a scenario's explicit grasps
//! (`check`), certified contact regions (`regions`), and `p_fc` under placement and
//! friction error (`robustness`).

pub(crate) mod analyze;
pub(crate) mod check;
pub(crate) mod evaluation;
pub(crate) mod lp;
pub(crate) mod measures;
pub(crate) mod regions;
pub(crate) mod robustness;

pub use analyze::{analyze, analyze_with, ANALYZE_OUTPUT_COLUMNS, BATCH_ROWS};
pub use check::{check, check_with, CheckReport, CheckedGrasp, VerdictCheck, VerdictGate};
pub use evaluation::Evaluation;
pub use lp::{lp_capacity, lp_test, LP_TOLERANCE};
pub use measures::{Distribution, MeasureCollector, MeasureSummary, Measures, MEASURE_COLUMNS};
pub use regions::{
    edge_intervals, edge_of, grasp_regions, regions, EdgeInterval, GraspRegions, RegionsReport,
};
pub use robustness::{
    robust_fields, RobustEvaluator, RobustnessConfig, DEFAULT_ROBUST_SAMPLES,
    MAX_FRICTION_SIGMA_DEG, MAX_PLACEMENT_SIGMA, MAX_ROBUST_SAMPLES, ROBUST_COLUMNS,
    ROBUST_STREAM_TAG,
};
