//! # trigrasp
//!
//! The command-line tool around [`trigrasp_core`]: scenario files, streaming CSV
//! analysis, random sampling campaigns, and the agreement study between the paper's
//! method and the exact wrench test.
//!
//! The library never prints; the binary (`src/main.rs`) does the talking.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod agree;
mod analyze;
mod bench;
mod boundary;
mod bounded;
mod calibrate;
mod check;
mod checksum;
mod csvrow;
mod error;
mod evaluate;
mod families;
pub mod io;
pub mod journal;
mod lp;
mod measures;
mod merge;
mod nofollow;
mod numfmt;
mod outdir;
mod plot;
mod progress;
mod regions;
mod render;
mod rng;
mod sample;
mod sample_dir;
mod scenario;
mod shard;
pub mod sim;
mod stats;
mod stop;
mod sweep;
mod tally;
mod temp;
mod validate;

pub use agree::{agree, AgreeConfig, AgreeReport, Example, FamilyReport};
pub use analyze::{analyze, ANALYZE_OUTPUT_COLUMNS, BATCH_ROWS};
pub use bench::{bench, BenchConfig, BenchReport, NsPerGrasp};
pub use bounded::{RecordBound, RecordTooLong, MAX_RECORD_BYTES};
pub use calibrate::{
    bisect, calibrate, calibrate_grasp, calibrate_identity, calibration_grasps, calibration_svg,
    Bisection, BisectionEnd, BisectionSettings, CalibrateConfig, CalibrateOutput, CalibrateSummary,
    CalibrateTiming, GraspCalibration, GraspEntry, PairEntry, PairFlag, PairRecord, SettleStatus,
    Step, WorstPair, ABOVE_CAPACITY, BELOW_CAPACITY, BISECTION_STEPS, CALIBRATE_BATCH,
    CALIBRATION_COLUMNS, CALIBRATION_CSV, CALIBRATION_SVG, CAP_FACTOR, MAX_CALIBRATE_GRASPS,
    MAX_DIRECTIONS, MAX_DRAWS_PER_GRASP, START_FACTOR, WORST_LISTED,
};
pub use check::{check, CheckReport, CheckedGrasp, VerdictCheck, VerdictGate};
pub use checksum::FileSum;
pub use csvrow::{
    frame_fields, framed_grasp_columns, grasp_fields, Columns, GraspRow, GRASP_COLUMNS,
    OPTIONAL_COLUMNS,
};
pub use error::Error;
pub use evaluate::Evaluation;
pub use families::{trapezoid, Family};
pub use lp::{lp_capacity, lp_test, LP_TOLERANCE};
pub use measures::{Distribution, MeasureCollector, MeasureSummary, Measures, MEASURE_COLUMNS};
pub use merge::{merge, merge_sample, merge_sweep, merge_validate, Merged, ShardSet};
pub use numfmt::{short, SHORT_DIGITS};
pub use outdir::OutputDir;
pub use plot::{
    disagreement_series, disagreement_svg, fc_fraction_series, fc_fraction_svg, measure_series,
    measures_svg, PaperPoint, PlotConfig, Series, ALPHA_RGB, EPSILON_RGB, PAPER_POINT, PAPER_RGB,
    REFERENCE_RGB, SIM_RGB, WRENCH_RGB,
};
pub use progress::Progress;
pub use regions::{
    edge_intervals, edge_of, grasp_regions, regions, EdgeInterval, GraspRegions, RegionsReport,
};
pub use render::{
    clip_segment, grasp_from_csv, grasp_from_scenario, render_svg, GraspPicture, RenderConfig,
    Scene, CONE_RGB, CONTACT_RGB, INTERVAL_RGB, LINE_RGB, POLYGON_RGB, REGION_RGB, TRIMMED_RGB,
    WEDGE_ARC_STEPS,
};
pub use rng::{GraspRng, StreamKey};
pub use sample::{
    check_expect, check_sample_grasps, random_contact, random_grasp, random_grasp_keyed, sample,
    sample_columns, sample_shard, GateCheck, GateReport, SampleSummary, BATCH_GRASPS,
    MAX_MEASURED_GRASPS,
};
pub use sample_dir::{finish_sample_dir, sample_identity, SAMPLE_CSV, SAMPLE_SUMMARY};
pub use scenario::{Expect, ExplicitGrasp, Sampling, Scenario, MAX_SCENARIO_BYTES};
pub use shard::{Shard, ShardChoice, SHARD_ENV};
pub use sim::{
    characteristic_length, check_simulated_polygon, convex_pieces, FaultKind, InjectedFault,
    SimConfig, SimConfigError,
};
pub use stats::{quantile, rank_correlation, ranks, spearman};
pub use sweep::{
    sweep, sweep_columns, sweep_identity, sweep_with, CriticalRow, CriticalTable, GraspUnit,
    HalfAngles, SimCounts, SimPoint, SweepConfig, SweepOutput, SweepReport, SweepRow, SweepSim,
    SweepUnit, CRITICAL_COLUMNS, MAX_HALF_ANGLES, MAX_SWEEP_EVALUATIONS, SWEEP_BATCH, SWEEP_FILES,
};
pub use tally::{fraction, wilson_interval, Tally, Z95};
pub use temp::{remove_stray_temps, TEMP_PREFIX, TEMP_SUFFIX};
pub use validate::{
    check_validate_expect, convergence, disagreement_file_name, disagreement_scenario,
    grasp_csv_columns, grasp_margin, id_stream, plan_wrenches, trial_fields, validate,
    validate_grasp, validate_identity, validate_record, validate_total, CapacityMatrix,
    CapacityReport, Convergence, GraspMatrix, GraspRecord, MarginBin, MethodReport, PlannedWrench,
    Prediction, SummaryEntry, ValidateConfig, ValidateOutput, ValidateSummary, WrenchKind,
    WrenchMatrix, WrenchPlan, CONVERGENCE_GRASPS, DEFAULT_BAND, DEFAULT_SLIDE, TRIAL_COLUMNS,
    VALIDATE_BATCH, WRENCH_SEED_SALT,
};
