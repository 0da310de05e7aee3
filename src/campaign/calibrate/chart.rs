//! `calibration.svg`: the simulated breaking load against the bounded-force capacity,
//! both over `F`, with the identity line.

use plotters::prelude::*;

use super::report::CalibrateSummary;
use crate::picture::plot::{draw_error, legend, rgb};
use crate::{picture::PlotConfig, picture::REFERENCE_RGB, picture::SIM_RGB, Error};

/// The identity line's colour.
const IDENTITY_RGB: [u8; 3] = [120, 120, 120];

/// The scatter of the summary's counted pairs ([`CalibrateSummary::points`]), one filled
/// circle each, in row order: x = capacity / F, y = breaking load / F; `capped` pairs (a
/// lower bound) in red ([`REFERENCE_RGB`]), the others in [`SIM_RGB`]; the line y = x in
/// grey. Both axes run from 0 to 1.08 times the largest value plotted (1 when none).
///
/// Edge cases: a run with no counted pair draws the axes and the identity line only.
pub fn calibration_svg(summary: &CalibrateSummary, plot: &PlotConfig) -> Result<String, Error> {
    let err = draw_error("calibration chart");
    let f = summary.force_limit;
    let points: Vec<((f64, f64), bool)> = summary
        .points()
        .into_iter()
        .map(|(c, b, capped)| ((c / f, b / f), capped))
        .collect();
    let top = points
        .iter()
        .flat_map(|((x, y), _)| [*x, *y])
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let top = if top > 0.0 { 1.08 * top } else { 1.0 };
    let title = format!(
        "{}: breaking load against capacity ({} pairs, {} grasps x {} directions)",
        summary.scenario, summary.pairs, summary.grasps, summary.directions
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (plot.width, plot.height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&title, ("sans-serif", 19))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..top, 0.0..top)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("bounded-force capacity / F (per-finger model)")
            .y_desc("simulated breaking load / F")
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(|e| err(&e))?;
        let line = rgb(IDENTITY_RGB).stroke_width(2);
        chart
            .draw_series(LineSeries::new([(0.0, 0.0), (top, top)], line))
            .map_err(|e| err(&e))?
            .label("y = x (breaking load = capacity)")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], line));
        let dot = |capped: bool| rgb(if capped { REFERENCE_RGB } else { SIM_RGB }).filled();
        chart
            .draw_series(
                points
                    .iter()
                    .map(|&(p, capped)| Circle::new(p, 3, dot(capped))),
            )
            .map_err(|e| err(&e))?
            .label("pair (grasp, direction); red: capped")
            .legend(move |(x, y)| Rectangle::new([(x + 7, y - 4), (x + 15, y + 4)], dot(false)));
        legend(&mut chart, "calibration chart")?;
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}
