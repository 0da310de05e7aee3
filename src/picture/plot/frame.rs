//! What every chart shares: colours, the axes and their ticks, a line chart's frame,
//! the legend, and the drawing errors.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::Series;
use crate::Error;

/// Series with more points than this are drawn without markers.
const MAX_MARKERS: usize = 90;

pub(crate) fn rgb([r, g, b]: [u8; 3]) -> RGBColor {
    RGBColor(r, g, b)
}

pub(crate) fn draw_error(what: &'static str) -> impl Fn(&dyn std::fmt::Display) -> Error {
    move |e| Error::Draw {
        what: what.into(),
        problem: e.to_string(),
    }
}

/// `[lo, hi]` of the half-angles, padded by 3% (±1° for a single one).
pub(super) fn x_range(series: &Series) -> (f64, f64) {
    let (lo, hi) = series
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 90.0);
    }
    let pad = if hi > lo { 0.03 * (hi - lo) } else { 1.0 };
    (lo - pad, hi + pad)
}

/// `[0, 1.12 · max]` of the values (at least `[0, floor]`).
pub(super) fn y_top(series: &[&Series], floor: f64) -> f64 {
    let max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold(floor, f64::max);
    1.12 * max
}

pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
pub(crate) type Chart<'b, 'a> =
    ChartContext<'b, SVGBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A chart's frame: its title (if any), what each axis shows, and its ranges (x from
/// `x.0` to `x.1`, y from 0 to `y_max`).
#[derive(Clone, Copy)]
pub(super) struct Axes<'s> {
    pub(super) title: Option<&'s str>,
    pub(super) x_desc: &'s str,
    pub(super) y_desc: &'s str,
    pub(super) x: (f64, f64),
    pub(super) y_max: f64,
}

/// A line chart on `area`: the axes, then each series `(series, colour, width, hollow
/// markers)` as a line (with markers when few); draw more on it, then [`legend`].
pub(super) fn line_chart<'b, 'a>(
    area: &'b Area<'a>,
    axes: &Axes,
    lines: &[(&Series, [u8; 3], u32, bool)],
    what: &'static str,
) -> Result<Chart<'b, 'a>, Error> {
    let Axes {
        title,
        x_desc,
        y_desc,
        x,
        y_max,
    } = *axes;
    let err = draw_error(what);
    let mut builder = ChartBuilder::on(area);
    if let Some(t) = title {
        builder.caption(t, ("sans-serif", 21));
    }
    let mut chart = builder
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(x.0..x.1, 0.0..y_max)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .x_label_formatter(&|v| tick(*v))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(|e| err(&e))?;
    for (series, color, width, hollow) in lines {
        let style = rgb(*color).stroke_width(*width);
        chart
            .draw_series(LineSeries::new(series.points.iter().copied(), style))
            .map_err(|e| err(&e))?
            .label(series.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
        if series.points.len() <= MAX_MARKERS {
            let r = if *hollow { 5 } else { 3 };
            let marker = if *hollow { style } else { style.filled() };
            chart
                .draw_series(series.points.iter().map(|&p| Circle::new(p, r, marker)))
                .map_err(|e| err(&e))?;
        }
    }
    Ok(chart)
}

/// The legend, top left.
pub(crate) fn legend<'b, 'a: 'b>(
    chart: &mut Chart<'b, 'a>,
    what: &'static str,
) -> Result<(), Error> {
    let err = draw_error(what);
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(160, 160, 160))
        .draw()
        .map_err(|e| err(&e))?;
    Ok(())
}

/// A tick label: up to 6 decimals, trailing zeros dropped (`5`, `2.5`).
pub(super) fn tick(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// `100000` as `100,000`.
pub(super) fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_and_thousands() {
        assert_eq!(
            [tick(5.0), tick(2.5), tick(-0.0), tick(0.125)],
            ["5", "2.5", "0", "0.125"]
        );
        assert_eq!(
            [thousands(7), thousands(1000), thousands(100_000)],
            ["7", "1,000", "100,000"]
        );
    }
}
