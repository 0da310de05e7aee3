//! Drawing a grasp picture with plotters' SVG backend.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{GraspPicture, RenderConfig, Scene};
use crate::Error;

/// Fill of the object.
pub const POLYGON_RGB: [u8; 3] = [225, 225, 225];
/// Fill of the friction cones (before disposition H).
pub const CONE_RGB: [u8; 3] = [158, 202, 225];
/// Fill of the cones after disposition H.
pub const TRIMMED_RGB: [u8; 3] = [33, 113, 181];
/// Fill of the region S.
pub const REGION_RGB: [u8; 3] = [253, 141, 60];
/// The double-cone edge lines.
pub const LINE_RGB: [u8; 3] = [150, 150, 150];
/// The contacts.
pub const CONTACT_RGB: [u8; 3] = [0, 0, 0];
/// The independent contact regions' intervals.
pub const INTERVAL_RGB: [u8; 3] = [0, 158, 115];
/// The certifying candidate point.
const CERTIFICATE_RGB: [u8; 3] = [200, 0, 0];

fn rgb([r, g, b]: [u8; 3]) -> RGBColor {
    RGBColor(r, g, b)
}

fn plot_error(e: impl std::fmt::Display) -> Error {
    Error::Draw {
        what: "grasp picture".into(),
        problem: e.to_string(),
    }
}

/// Draws the picture as an SVG document: the object, the friction cones as filled
/// wedges, the trimmed cones over them, the trimmed double cones' edge lines, the region
/// S shaded, the contacts, the certifying candidate point `B`, and a three-line caption
/// with a legend.
///
/// The view keeps equal scales on both axes; unbounded pieces of S are cut by it.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp::{picture::render_svg, picture::GraspPicture, picture::RenderConfig};
/// use trigrasp_core::{paper_trapezoid, Friction, Grasp, TorqueFrame};
/// let t = paper_trapezoid();
/// let at = |x, y| t.contact_at_point(Point2::new(x, y)).unwrap();
/// let g = Grasp::new([at(1.5, 0.0), at(4.5, 0.0), at(3.0, 3.0 * 3f64.sqrt() / 2.0)],
///     Friction::from_half_angle_deg(10.0).unwrap());
/// let p = GraspPicture::new("fig8a", &g, Some(&t), &TorqueFrame::default());
/// let svg = render_svg(&p, &RenderConfig::default())?;
/// assert!(svg.starts_with("<svg") && svg.contains("α = 20.00°"));
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn render_svg(picture: &GraspPicture, config: &RenderConfig) -> Result<String, Error> {
    let RenderConfig {
        width,
        height,
        caption_height,
        margin,
    } = *config;
    if width < 200 || height < caption_height + 100 || margin * 4 > width.min(height) {
        return Err(Error::Draw {
            what: "grasp picture".into(),
            problem: format!("a {width}×{height} picture with a {caption_height}-pixel caption and {margin}-pixel margins is too small"),
        });
    }
    let plot_w = f64::from(width - 2 * margin);
    let plot_h = f64::from(height - caption_height - 2 * margin);
    let view = picture.view_box(plot_w, plot_h);
    let scene = picture.scene(view);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (top, bottom) = root.split_vertically(height - caption_height);
        draw_scene(&top, &scene, margin)?;
        draw_caption(&bottom, picture, &scene)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

fn draw_scene(area: &DrawingArea<SVGBackend, Shift>, s: &Scene, margin: u32) -> Result<(), Error> {
    let (lo, hi) = s.view;
    let chart = ChartBuilder::on(area)
        .margin(margin)
        .build_cartesian_2d(lo.x..hi.x, lo.y..hi.y)
        .map_err(plot_error)?;
    let pa = chart.plotting_area();
    let pts = |v: &[nalgebra::Point2<f64>]| v.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>();
    if let Some(poly) = &s.polygon {
        let mut outline = pts(poly);
        pa.draw(&Polygon::new(outline.clone(), rgb(POLYGON_RGB).filled()))
            .map_err(plot_error)?;
        outline.push(outline[0]);
        pa.draw(&PathElement::new(
            outline,
            rgb([64, 64, 64]).stroke_width(2),
        ))
        .map_err(plot_error)?;
    }
    for piece in &s.region {
        pa.draw(&Polygon::new(
            pts(&piece.vertices),
            rgb(REGION_RGB).mix(0.45).filled(),
        ))
        .map_err(plot_error)?;
    }
    for (a, b) in &s.lines {
        pa.draw(&PathElement::new(
            vec![(a.x, a.y), (b.x, b.y)],
            rgb(LINE_RGB).mix(0.9).stroke_width(1),
        ))
        .map_err(plot_error)?;
    }
    for w in &s.cones {
        pa.draw(&Polygon::new(pts(w), rgb(CONE_RGB).mix(0.8).filled()))
            .map_err(plot_error)?;
    }
    for w in &s.trimmed {
        pa.draw(&Polygon::new(pts(w), rgb(TRIMMED_RGB).mix(0.7).filled()))
            .map_err(plot_error)?;
    }
    for (a, b) in &s.intervals {
        pa.draw(&PathElement::new(
            vec![(a.x, a.y), (b.x, b.y)],
            rgb(INTERVAL_RGB).stroke_width(7),
        ))
        .map_err(plot_error)?;
        for p in [a, b] {
            pa.draw(&Circle::new((p.x, p.y), 4, rgb(INTERVAL_RGB).filled()))
                .map_err(plot_error)?;
        }
    }
    let font = ("sans-serif", 18).into_font();
    for (k, c) in s.contacts.iter().enumerate() {
        pa.draw(&Circle::new((c.x, c.y), 5, rgb(CONTACT_RGB).filled()))
            .map_err(plot_error)?;
        pa.draw(
            &(EmptyElement::at((c.x, c.y))
                + Text::new(format!("C{}", k + 1), (8, 4), font.clone())),
        )
        .map_err(plot_error)?;
    }
    if let Some(b) = s.certificate {
        let red = rgb(CERTIFICATE_RGB);
        pa.draw(
            &(EmptyElement::at((b.x, b.y))
                + Cross::new((0, 0), 7, red.stroke_width(3))
                + Text::new("B", (9, -22), font.clone().color(&red))),
        )
        .map_err(plot_error)?;
    }
    Ok(())
}

fn draw_caption(
    area: &DrawingArea<SVGBackend, Shift>,
    p: &GraspPicture,
    s: &Scene,
) -> Result<(), Error> {
    let lines = p.caption();
    let x = 16;
    for (k, line) in lines.iter().enumerate() {
        let style = if k == 0 {
            ("sans-serif", 20, FontStyle::Bold).into_font()
        } else {
            ("sans-serif", 17).into_font()
        };
        area.draw(&Text::new(line.as_str(), (x, 6 + 24 * k as i32), style))
            .map_err(plot_error)?;
    }
    // The legend: a swatch and a word per shape.
    let mut legend: Vec<(&str, [u8; 3], f64)> = vec![
        ("friction cone", CONE_RGB, 0.8),
        ("trimmed by H", TRIMMED_RGB, 0.7),
        ("double-cone lines", LINE_RGB, 0.9),
        ("S", REGION_RGB, 0.45),
    ];
    if !s.intervals.is_empty() {
        legend.push(("regions", INTERVAL_RGB, 1.0));
    }
    if s.certificate.is_some() {
        legend.push(("B: certifying candidate", CERTIFICATE_RGB, 1.0));
    }
    let y = 6 + 24 * lines.len() as i32 + 6;
    let mut cx = x;
    let font = ("sans-serif", 16).into_font();
    for (label, color, alpha) in legend {
        area.draw(&Rectangle::new(
            [(cx, y + 2), (cx + 18, y + 16)],
            rgb(color).mix(alpha).filled(),
        ))
        .map_err(plot_error)?;
        area.draw(&Text::new(label, (cx + 24, y), font.clone()))
            .map_err(plot_error)?;
        cx += 24 + 9 * label.chars().count() as i32 + 24;
    }
    Ok(())
}
