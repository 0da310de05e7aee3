//! The sweep's charts as SVG, drawn with plotters: the data of each chart comes from
//! one function of the sweep's rows, so that what is plotted is what `sweep.csv` says.

mod charts;
mod frame;
pub(crate) use frame::{draw_error, legend, rgb};

use serde::{Deserialize, Serialize};

use crate::{campaign::fraction, campaign::sweep::SweepRow, campaign::Z95};

pub use charts::{
    disagreement_svg, fc_fraction_svg, measures_svg, ALPHA_RGB, EPSILON_RGB, PAPER_RGB,
    REFERENCE_RGB, SIM_RGB, WRENCH_RGB,
};

/// Chart size in pixels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlotConfig {
    /// Width (default 800).
    pub width: u32,
    /// Height (default 500; the two-panel measures chart is 1.2 times as high).
    pub height: u32,
}

impl Default for PlotConfig {
    fn default() -> Self {
        Self {
            width: 800,
            height: 500,
        }
    }
}

/// One plotted line: its legend label and its points `(half-angle, value)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend entry.
    pub label: String,
    /// The points, in half-angle order.
    pub points: Vec<(f64, f64)>,
}

/// The paper's result: 1,394 of 10,000 random grasps of its trapezoid are force closure
/// at half-angle 10° (its "20° cone").
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PaperPoint {
    /// The half-angle, degrees.
    pub half_angle_deg: f64,
    /// Force-closure grasps.
    pub force_closure: u64,
    /// Grasps drawn.
    pub grasps: u64,
}

/// Li, Jin & Liu (2003), Section IV.
pub const PAPER_POINT: PaperPoint = PaperPoint {
    half_angle_deg: 10.0,
    force_closure: 1394,
    grasps: 10_000,
};

impl PaperPoint {
    /// The fraction and its 95% binomial interval `(p, p − 1.96·se, p + 1.96·se)`.
    ///
    /// ```
    /// let (p, lo, hi) = trigrasp::picture::PAPER_POINT.interval();
    /// assert_eq!(p, 0.1394);
    /// assert!((hi - lo - 2.0 * 1.96 * 0.003464).abs() < 1e-5);
    /// ```
    pub fn interval(&self) -> (f64, f64, f64) {
        let (p, se) = fraction(self.force_closure, self.grasps);
        (p, p - Z95 * se, p + Z95 * se)
    }
}

/// The force-closure fraction against half-angle: the paper's method, then the exact
/// test (the `fc_fraction_paper` and `fc_fraction_wrench` columns of `sweep.csv`).
///
/// ```
/// let s = trigrasp::picture::fc_fraction_series(&[]);
/// assert_eq!(s.len(), 2);
/// ```
pub fn fc_fraction_series(rows: &[SweepRow]) -> [Series; 2] {
    [
        Series {
            label: "paper's method (Li, Jin & Liu)".into(),
            points: rows
                .iter()
                .map(|r| (r.half_angle_deg, r.fc_fraction_paper()))
                .collect(),
        },
        Series {
            label: "exact wrench test".into(),
            points: rows
                .iter()
                .map(|r| (r.half_angle_deg, r.fc_fraction_wrench()))
                .collect(),
        },
    ]
}

/// Mean and median of α (degrees) and of ε, over the force-closure grasps of each row
/// (the `mean_measure_deg`, `median_measure_deg`, `mean_epsilon`, `median_epsilon`
/// columns); rows with no force-closure grasp have no point.
///
/// ```
/// let [mean_alpha, ..] = trigrasp::picture::measure_series(&[]);
/// assert_eq!(mean_alpha.label, "mean α");
/// ```
pub fn measure_series(rows: &[SweepRow]) -> [Series; 4] {
    let pick = |label: &str, f: &dyn Fn(&SweepRow) -> Option<f64>| Series {
        label: label.into(),
        points: rows
            .iter()
            .filter_map(|r| f(r).map(|v| (r.half_angle_deg, v)))
            .collect(),
    };
    let some = |d: &crate::evaluate::Distribution, v: f64| (d.count > 0).then_some(v);
    [
        pick("mean α", &|r| some(&r.measure_deg, r.measure_deg.mean)),
        pick("median α", &|r| some(&r.measure_deg, r.measure_deg.median)),
        pick("mean ε", &|r| some(&r.epsilon, r.epsilon.mean)),
        pick("median ε", &|r| some(&r.epsilon, r.epsilon.median)),
    ]
}

/// The simulated disagreement rate of the exact test with its Wilson 95% interval, and
/// the simulated held fraction (the `disagreement_rate`, `disagreement_rate_lo`,
/// `disagreement_rate_hi` and `sim_held_fraction` columns); `None` without `--sim`.
///
/// ```
/// // With no rows every row has its simulation, vacuously: four empty series.
/// assert!(trigrasp::picture::disagreement_series(&[]).is_some_and(|s| s[0].points.is_empty()));
/// ```
pub fn disagreement_series(rows: &[SweepRow]) -> Option<[Series; 4]> {
    let sims: Vec<(f64, crate::campaign::sweep::SimPoint)> = rows
        .iter()
        .map(|r| r.sim.map(|s| (r.half_angle_deg, s)))
        .collect::<Option<_>>()?;
    let pick = |label: &str, f: fn(&crate::campaign::sweep::SimPoint) -> f64| Series {
        label: label.into(),
        points: sims.iter().map(|(h, s)| (*h, f(s))).collect(),
    };
    Some([
        pick("disagreement rate, exact test vs simulation", |s| {
            s.disagreement_rate
        }),
        pick("Wilson 95% interval (low)", |s| s.disagreement_rate_lo),
        pick("Wilson 95% interval (high)", |s| s.disagreement_rate_hi),
        pick("held in simulation", |s| s.held_fraction),
    ])
}
