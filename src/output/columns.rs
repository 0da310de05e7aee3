//! The output schema: the columns of the CSV files that `analyze`, `sample` and
//! `validate` write, in one place, so that their writers and the readers of their files
//! (`analyze` reads any of them back, ignoring these columns) use the same lists.

use crate::input::framed_grasp_columns;

/// The measure columns, in output order.
///
/// ```
/// assert_eq!(
///     trigrasp::output::columns::MEASURE_COLUMNS,
///     ["measure_deg", "epsilon", "epsilon_linf", "critical_half_angle_deg"]
/// );
/// ```
pub const MEASURE_COLUMNS: [&str; 4] = [
    "measure_deg",
    "epsilon",
    "epsilon_linf",
    "critical_half_angle_deg",
];

/// The output columns of `analyze`: the id, both verdicts, the exact test's margin, then
/// [`MEASURE_COLUMNS`].
///
/// ```
/// let c = trigrasp::output::columns::ANALYZE_OUTPUT_COLUMNS;
/// assert_eq!(c[..4], ["id", "paper", "wrench", "wrench_margin"]);
/// assert_eq!(c[4..], trigrasp::output::columns::MEASURE_COLUMNS);
/// ```
pub const ANALYZE_OUTPUT_COLUMNS: [&str; 8] = [
    "id",
    "paper",
    "wrench",
    "wrench_margin",
    "measure_deg",
    "epsilon",
    "epsilon_linf",
    "critical_half_angle_deg",
];

/// The output columns of `sample`: the `analyze` input columns with the torque frame of
/// the measures ([`framed_grasp_columns`]), then the verdicts, then (unless
/// `verdicts_only`) the exact test's margin and the measures.
///
/// ```
/// use trigrasp::output::columns::sample_columns;
/// let fast = sample_columns(true);
/// assert_eq!(fast[0], "id");
/// assert_eq!(fast[fast.len() - 2..], ["paper", "wrench"]);
/// assert_eq!(sample_columns(false).len(), fast.len() + 5); // the margin and 4 measures
/// ```
pub fn sample_columns(verdicts_only: bool) -> Vec<&'static str> {
    let mut c = framed_grasp_columns();
    c.extend(["paper", "wrench"]);
    if !verdicts_only {
        c.push("wrench_margin");
        c.extend(MEASURE_COLUMNS);
    }
    c
}

/// The columns `p_fc` adds, last, to `analyze`, `sample` and `check --csv`.
pub const ROBUST_COLUMNS: [&str; 3] = ["p_fc", "p_fc_se", "p_fc_samples"];

/// [`sample_columns`], then [`ROBUST_COLUMNS`] when `p_fc` is asked for.
///
/// ```
/// use trigrasp::output::columns::{sample_columns, sample_columns_with};
/// let c = sample_columns_with(true, true);
/// assert_eq!(c[c.len() - 3..], ["p_fc", "p_fc_se", "p_fc_samples"]);
/// assert_eq!(sample_columns_with(true, false), sample_columns(true));
/// ```
pub fn sample_columns_with(verdicts_only: bool, robust: bool) -> Vec<&'static str> {
    let mut c = sample_columns(verdicts_only);
    if robust {
        c.extend(ROBUST_COLUMNS);
    }
    c
}

/// The columns of `validate`'s `grasps.csv`: the grasp with its torque frame, both
/// verdicts, the simulated margin, the measures, then the simulated outcome.
///
/// ```
/// let c = trigrasp::output::columns::grasp_csv_columns();
/// assert_eq!(c.last(), Some(&"error"));
/// assert!(c.contains(&"sim_margin") && c.contains(&"held_trials"));
/// ```
pub fn grasp_csv_columns() -> Vec<&'static str> {
    let mut c = framed_grasp_columns();
    c.extend(["paper", "wrench", "sim_margin"]);
    c.extend(MEASURE_COLUMNS);
    c.extend([
        "sim",
        "trials",
        "held_trials",
        "worst_displacement",
        "worst_rotation",
        "mean_normal_force",
        "finger_clearance",
        "extra_contacts",
        "disagreement",
        "error",
    ]);
    c
}

/// Whether `name` is a column that some trigrasp output has beside the grasp (a
/// verdict, a measure, a simulated outcome…, or a family's name): `analyze` reads such a
/// file and ignores these.
///
/// ```
/// use trigrasp::output::columns::is_output_column;
/// assert!(is_output_column("wrench_margin") && is_output_column("held_trials"));
/// assert!(is_output_column("family") && is_output_column("p_fc"));
/// assert!(!is_output_column("ref_X")); // a misspelt input column
/// ```
pub fn is_output_column(name: &str) -> bool {
    sample_columns(false).contains(&name)
        || grasp_csv_columns().contains(&name)
        || ANALYZE_OUTPUT_COLUMNS.contains(&name)
        || ROBUST_COLUMNS.contains(&name)
        || name == "family"
}
