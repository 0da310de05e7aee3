//! `trigrasp render`: a picture of one grasp as the paper's Figs. 7 and 8 draw it.

mod draw;
mod scene;
mod select;

use nalgebra::Point2;
use serde::{Deserialize, Serialize};
use trigrasp_core::{paper_test, CandidatePoint, Grasp, PaperOutcome, Polygon, TorqueFrame};

use crate::{evaluate::Evaluation, evaluate::Measures};

pub use draw::{
    render_svg, CONE_RGB, CONTACT_RGB, INTERVAL_RGB, LINE_RGB, POLYGON_RGB, REGION_RGB, TRIMMED_RGB,
};
pub use scene::{clip_segment, Scene, WEDGE_ARC_STEPS};
pub use select::{grasp_from_csv, grasp_from_scenario};

/// The picture's size and what of it is caption.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RenderConfig {
    /// Width in pixels (default 800).
    pub width: u32,
    /// Height in pixels, caption included (default 680).
    pub height: u32,
    /// Height of the caption band at the bottom, pixels (default 120).
    pub caption_height: u32,
    /// Margin around the drawing, pixels (default 16).
    pub margin: u32,
}

impl Default for RenderConfig {
    fn default() -> Self {
        Self {
            width: 800,
            height: 680,
            caption_height: 120,
            margin: 16,
        }
    }
}

/// One grasp with everything its picture shows: both verdicts, the paper's trace
/// (trimmed cones, candidate points, the certifying one) and the four measures.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp::picture::GraspPicture;
/// use trigrasp_core::{paper_trapezoid, Friction, Grasp, TorqueFrame};
/// let t = paper_trapezoid();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let at = |x, y| t.contact_at_point(Point2::new(x, y)).unwrap();
/// let g = Grasp::new([at(1.5, 0.0), at(4.5, 0.0), at(3.0, h)], Friction::from_half_angle_deg(10.0).unwrap());
/// let frame = TorqueFrame::new(t.centroid(), 1.0).unwrap();
/// let p = GraspPicture::new("fig8a", &g, Some(&t), &frame);
/// assert!(p.caption()[2].contains("α = 20.00°"));
/// ```
#[derive(Clone, Debug)]
pub struct GraspPicture {
    /// The first caption line.
    pub title: String,
    /// The grasp.
    pub grasp: Grasp,
    /// The object, when known (a CSV row has none).
    pub polygon: Option<Polygon>,
    /// The torque frame of ε.
    pub torque: TorqueFrame,
    /// The paper's verdict and trace.
    pub paper: PaperOutcome,
    /// Both verdicts.
    pub evaluation: Evaluation,
    /// The four measures.
    pub measures: Measures,
    /// Intervals to draw on the edges (the independent contact regions), empty unless
    /// set with [`GraspPicture::with_intervals`].
    pub intervals: Vec<(Point2<f64>, Point2<f64>)>,
}

impl GraspPicture {
    /// Evaluates the grasp for drawing.
    pub fn new(
        title: &str,
        grasp: &Grasp,
        polygon: Option<&Polygon>,
        torque: &TorqueFrame,
    ) -> Self {
        let (evaluation, measures) = Evaluation::measured(grasp, torque);
        Self {
            title: title.to_string(),
            grasp: *grasp,
            polygon: polygon.cloned(),
            torque: *torque,
            paper: paper_test(grasp),
            evaluation,
            measures,
            intervals: Vec::new(),
        }
    }

    /// The same picture with these intervals drawn on the edges.
    pub fn with_intervals(mut self, intervals: Vec<(Point2<f64>, Point2<f64>)>) -> Self {
        self.intervals = intervals;
        self
    }

    /// The candidate point that decided the paper's verdict (the first satisfying (6) for
    /// force closure, (4) for marginal), when it is a finite point.
    pub fn certificate(&self) -> Option<Point2<f64>> {
        let t = &self.paper.trace;
        let c = t.candidates?[t.certificate?];
        match c.point {
            CandidatePoint::At(p) => Some(p),
            CandidatePoint::Contact(k) => Some(self.grasp.contacts[k].point),
            CandidatePoint::Parallel => None,
        }
    }

    /// The caption: title; verdicts and friction; measures.
    pub fn caption(&self) -> [String; 3] {
        let a = self.grasp.friction.half_angle_deg();
        let e = &self.evaluation;
        let m = &self.measures;
        let critical = match m.critical_half_angle_deg {
            0.0 => "0° (any friction)".to_string(),
            c if c.is_infinite() => "none below 90°".to_string(),
            c => format!("{c:.3}°"),
        };
        let r = self.torque.reference;
        let emptied = match self.paper.trace.disposition.emptied {
            Some(j) => format!(" · H emptied cone C{}", j + 1),
            None => String::new(),
        };
        [
            self.title.clone(),
            format!(
                "paper: {} · wrench: {} · friction half-angle {}° (apex {}°){emptied}",
                e.paper,
                e.wrench,
                short(a),
                short(2.0 * a)
            ),
            format!(
                "α = {:.2}° · ε = {:.4} (torque about ({:.3}, {:.3}) / {}) · critical half-angle {critical}",
                m.measure_deg, m.epsilon, r.x, r.y, self.torque.scale
            ),
        ]
    }
}

/// Up to four decimals, trailing zeros dropped: `10`, `45.2345`.
fn short(x: f64) -> String {
    let s = format!("{x:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
