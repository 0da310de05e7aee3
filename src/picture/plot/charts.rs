//! The three charts of a sweep, drawn with plotters' SVG backend.

use plotters::prelude::*;

use super::frame::{draw_error, legend, line_chart, rgb, thousands, x_range, y_top, Axes};
use super::{disagreement_series, fc_fraction_series, measure_series, PlotConfig};
use crate::{campaign::sweep::SweepReport, picture::PAPER_POINT, Error};

/// The paper's method.
pub const PAPER_RGB: [u8; 3] = [31, 78, 160];
/// The exact wrench test.
pub const WRENCH_RGB: [u8; 3] = [250, 160, 70];
/// The paper's own result (1,394 / 10,000 at 10°).
pub const REFERENCE_RGB: [u8; 3] = [200, 30, 30];
/// α.
pub const ALPHA_RGB: [u8; 3] = [31, 78, 160];
/// ε.
pub const EPSILON_RGB: [u8; 3] = [30, 130, 60];
/// The simulation.
pub const SIM_RGB: [u8; 3] = [120, 60, 160];
const X_DESC: &str = "friction half-angle (degrees)";

/// `fc_fraction.svg`: the force-closure fraction of both methods against half-angle;
/// on the paper's trapezoid, the paper's 1,394 / 10,000 at 10° with its 95% binomial
/// interval.
///
/// ```
/// let sc = trigrasp::input::Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml"))?;
/// let config = trigrasp::campaign::sweep::SweepConfig { half_angles: vec![5.0, 10.0, 15.0], grasps: 300, ..Default::default() };
/// let r = trigrasp::campaign::sweep::sweep(&sc, &config, &trigrasp::output::Progress::hidden())?;
/// let svg = trigrasp::picture::fc_fraction_svg(&r, &trigrasp::picture::PlotConfig::default())?;
/// assert!(svg.contains("force-closure fraction") && svg.contains("1,394"));
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn fc_fraction_svg(report: &SweepReport, config: &PlotConfig) -> Result<String, Error> {
    let err = draw_error("force-closure chart");
    let [paper, wrench] = fc_fraction_series(&report.rows);
    let x = x_range(&paper);
    let (p, lo, hi) = PAPER_POINT.interval();
    let mark = report.paper_trapezoid && (x.0..=x.1).contains(&PAPER_POINT.half_angle_deg);
    let y_max = y_top(&[&paper, &wrench], if mark { hi } else { 0.01 });
    let title = format!(
        "{}: force closure against friction ({} grasps, seed {})",
        report.scenario,
        thousands(report.grasps),
        report.seed
    );
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (config.width, config.height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = line_chart(
            &root,
            &Axes {
                title: Some(&title),
                x_desc: X_DESC,
                y_desc: "force-closure fraction of random grasps",
                x,
                y_max,
            },
            &[
                (&wrench, WRENCH_RGB, 6, false),
                (&paper, PAPER_RGB, 2, true),
            ],
            "force-closure chart",
        )?;
        if mark {
            let red = rgb(REFERENCE_RGB);
            let bar = red.stroke_width(3);
            let a = PAPER_POINT.half_angle_deg;
            let label =
                format!("paper: 1,394 / 10,000 at {a}° ({p}, 95% interval {lo:.4}–{hi:.4})");
            chart
                .draw_series([
                    EmptyElement::at((a, lo)) + PathElement::new(vec![(-8, 0), (8, 0)], bar),
                    EmptyElement::at((a, hi)) + PathElement::new(vec![(-8, 0), (8, 0)], bar),
                ])
                .map_err(|e| err(&e))?;
            chart
                .draw_series([PathElement::new(vec![(a, lo), (a, hi)], bar)])
                .map_err(|e| err(&e))?;
            chart
                .draw_series([Cross::new((a, p), 8, red.stroke_width(3))])
                .map_err(|e| err(&e))?
                .label(label)
                .legend(move |(x, y)| Cross::new((x + 11, y), 5, red.stroke_width(2)));
        }
        legend(&mut chart, "force-closure chart")?;
        drop(chart);
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}

/// `measures.svg`: mean and median α (top panel, degrees) and ε (bottom panel) over the
/// force-closure grasps, against half-angle.
///
/// ```
/// let sc = trigrasp::input::Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml"))?;
/// let config = trigrasp::campaign::sweep::SweepConfig { half_angles: vec![10.0, 20.0], grasps: 200, ..Default::default() };
/// let r = trigrasp::campaign::sweep::sweep(&sc, &config, &trigrasp::output::Progress::hidden())?;
/// let svg = trigrasp::picture::measures_svg(&r, &trigrasp::picture::PlotConfig::default())?;
/// assert!(svg.contains("mean α") && svg.contains("median ε"));
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn measures_svg(report: &SweepReport, config: &PlotConfig) -> Result<String, Error> {
    let err = draw_error("measures chart");
    let [mean_a, median_a, mean_e, median_e] = measure_series(&report.rows);
    let x = x_range(&mean_a);
    let height = config.height * 6 / 5;
    let title = format!(
        "{}: the measures over force-closure grasps (of {} grasps)",
        report.scenario,
        thousands(report.grasps)
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (config.width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let root = root
            .titled(&title, ("sans-serif", 21))
            .map_err(|e| err(&e))?;
        let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 / 2);
        let mut chart = line_chart(
            &top,
            &Axes {
                title: None,
                x_desc: X_DESC,
                y_desc: "α (degrees, apex convention)",
                x,
                y_max: y_top(&[&mean_a, &median_a], 0.01),
            },
            &[
                (&mean_a, ALPHA_RGB, 3, false),
                (&median_a, ALPHA_RGB, 1, true),
            ],
            "measures chart",
        )?;
        legend(&mut chart, "measures chart")?;
        let [r0, r1] = report.torque_reference;
        let mut chart = line_chart(
            &bottom,
            &Axes {
                title: None,
                x_desc: X_DESC,
                y_desc: &format!(
                    "ε (L1; torque about ({r0:.2}, {r1:.2}) / {})",
                    report.torque_scale
                ),
                x,
                y_max: y_top(&[&mean_e, &median_e], 0.001),
            },
            &[
                (&mean_e, EPSILON_RGB, 3, false),
                (&median_e, EPSILON_RGB, 1, true),
            ],
            "measures chart",
        )?;
        legend(&mut chart, "measures chart")?;
        drop(chart);
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}

/// `disagreement.svg` (with `--sim`): the exact test's per-grasp disagreement rate with
/// the simulation, its Wilson 95% band, and the fraction of grasps that held; `None`
/// without simulation results.
///
/// ```
/// let sc = trigrasp::input::Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml"))?;
/// let mut config = trigrasp::campaign::sweep::SweepConfig { half_angles: vec![10.0, 20.0], grasps: 50, ..Default::default() };
/// let plot = trigrasp::picture::PlotConfig::default();
/// let r = trigrasp::campaign::sweep::sweep(&sc, &config, &trigrasp::output::Progress::hidden())?;
/// assert!(trigrasp::picture::disagreement_svg(&r, &plot)?.is_none());
/// config.sim = Some(trigrasp::campaign::sweep::SweepSim { grasps: 4, wrenches: 1, ..Default::default() });
/// let r = trigrasp::campaign::sweep::sweep(&sc, &config, &trigrasp::output::Progress::hidden())?;
/// assert!(trigrasp::picture::disagreement_svg(&r, &plot)?.unwrap().contains("Wilson 95%"));
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn disagreement_svg(
    report: &SweepReport,
    config: &PlotConfig,
) -> Result<Option<String>, Error> {
    let err = draw_error("disagreement chart");
    let Some([rate, lo, hi, held]) = disagreement_series(&report.rows) else {
        return Ok(None);
    };
    let x = x_range(&rate);
    let sim_grasps = report
        .rows
        .first()
        .and_then(|r| r.sim)
        .map_or(0, |s| s.grasps);
    let title = format!(
        "{}: exact test against rapier2d ({} simulated grasps per half-angle)",
        report.scenario,
        thousands(sim_grasps)
    );
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (config.width, config.height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let band: Vec<(f64, f64)> = lo
            .points
            .iter()
            .copied()
            .chain(hi.points.iter().rev().copied())
            .collect();
        let mut chart = line_chart(
            &root,
            &Axes {
                title: Some(&title),
                x_desc: X_DESC,
                y_desc: "fraction of simulated grasps",
                x,
                y_max: y_top(&[&hi, &held], 0.05).min(1.05),
            },
            &[
                (&rate, SIM_RGB, 3, false),
                (&held, [110, 110, 110], 1, true),
            ],
            "disagreement chart",
        )?;
        let fill = rgb(SIM_RGB).mix(0.2);
        chart
            .draw_series([Polygon::new(band, fill.filled())])
            .map_err(|e| err(&e))?
            .label("Wilson 95% interval of the rate")
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 22, y + 6)], fill.filled()));
        legend(&mut chart, "disagreement chart")?;
        drop(chart);
        root.present().map_err(|e| err(&e))?;
    }
    Ok(Some(svg))
}
