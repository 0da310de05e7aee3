//! What a grasp picture draws, in the object's coordinates: the view box and the shapes.

use nalgebra::{Point2, Vector2};
use trigrasp_core::{region_pieces, FrictionCone, RegionPiece};

use super::GraspPicture;

/// Segments per wedge arc.
pub const WEDGE_ARC_STEPS: usize = 16;

/// The shapes of one grasp picture, in object coordinates, all inside `view`.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The view box `(min, max)`.
    pub view: (Point2<f64>, Point2<f64>),
    /// The object's outline, when known.
    pub polygon: Option<Vec<Point2<f64>>>,
    /// The friction cones as wedges (apex, then the arc from the first edge to the second).
    pub cones: [Vec<Point2<f64>>; 3],
    /// The cones after disposition H, as wedges.
    pub trimmed: [Vec<Point2<f64>>; 3],
    /// The edge lines of the trimmed double cones, clipped to the view.
    pub lines: Vec<(Point2<f64>, Point2<f64>)>,
    /// The pieces of S (the intersection of the trimmed double cones) in the view.
    pub region: Vec<RegionPiece>,
    /// The contact points.
    pub contacts: [Point2<f64>; 3],
    /// The certifying candidate point, when it is in the view.
    pub certificate: Option<Point2<f64>>,
    /// The independent contact regions' intervals, when drawn.
    pub intervals: Vec<(Point2<f64>, Point2<f64>)>,
}

impl GraspPicture {
    /// The wedge length: a quarter of the object's (or the contacts') size.
    fn wedge_length(&self) -> f64 {
        let (lo, hi) = bbox(self.outline_points());
        let s = (hi - lo).amax();
        if s > 0.0 && s.is_finite() {
            s / 4.0
        } else {
            1.0
        }
    }

    fn outline_points(&self) -> Vec<Point2<f64>> {
        match &self.polygon {
            Some(p) => p.vertices().to_vec(),
            None => self.grasp.contacts.iter().map(|c| c.point).collect(),
        }
    }

    /// What must be in view: the object (or the contacts), the cone wedges, and the
    /// certifying point when it is not far away (within three object sizes).
    ///
    /// ```text
    /// box = bbox(object ∪ contacts ∪ wedge tips ∪ {B ± 0.2·size if |B − centre| ≤ 3·size}),
    ///       padded by 8%
    /// ```
    pub fn content_box(&self) -> (Point2<f64>, Point2<f64>) {
        let mut pts = self.outline_points();
        pts.extend(self.grasp.contacts.iter().map(|c| c.point));
        let l = self.wedge_length();
        for cone in self.grasp.cones() {
            pts.extend(cone.edges.iter().map(|e| cone.apex + e.dir * l));
        }
        let (lo, hi) = bbox(pts.iter().copied());
        let size = (hi - lo).amax().max(l);
        let centre = lo + (hi - lo) / 2.0;
        if let Some(b) = self.certificate() {
            if (b - centre).norm() <= 3.0 * size {
                // With room around it: S meets B, and should be seen there.
                let r = Vector2::repeat(0.2 * size);
                pts.extend([b - r, b + r]);
            }
        }
        let (lo, hi) = bbox(pts);
        let pad = Vector2::repeat(0.08 * (hi - lo).amax().max(l));
        (lo - pad, hi + pad)
    }

    /// The view box with the aspect ratio `width / height` that contains
    /// [`GraspPicture::content_box`], centred on it (equal scales on both axes).
    pub fn view_box(&self, width: f64, height: f64) -> (Point2<f64>, Point2<f64>) {
        let (lo, hi) = self.content_box();
        let (w, h) = (hi.x - lo.x, hi.y - lo.y);
        let scale = (width / w).min(height / h);
        let half = Vector2::new(width / scale, height / scale) / 2.0;
        let c = lo + (hi - lo) / 2.0;
        (c - half, c + half)
    }

    /// The shapes in the view box `(min, max)`.
    pub fn scene(&self, view: (Point2<f64>, Point2<f64>)) -> Scene {
        let l = self.wedge_length();
        let cones = self.grasp.cones();
        let trimmed = self.paper.trace.disposition.cones;
        let diagonal = (view.1 - view.0).norm();
        let mut lines = Vec::new();
        for cone in &trimmed {
            let dirs = if cone.is_ray() {
                &cone.edges[..1]
            } else {
                &cone.edges[..]
            };
            for e in dirs {
                let (a, b) = (
                    cone.apex - e.dir * 2.0 * diagonal,
                    cone.apex + e.dir * 2.0 * diagonal,
                );
                lines.extend(clip_segment(a, b, view));
            }
        }
        let inside = |p: &Point2<f64>| {
            p.x >= view.0.x && p.x <= view.1.x && p.y >= view.0.y && p.y <= view.1.y
        };
        Scene {
            view,
            polygon: self.polygon.as_ref().map(|p| p.vertices().to_vec()),
            cones: cones.map(|c| wedge(&c, l)),
            trimmed: trimmed.map(|c| wedge(&c, l)),
            lines,
            region: region_pieces(&trimmed, view.0, view.1),
            contacts: self.grasp.contacts.map(|c| c.point),
            certificate: self.certificate().filter(inside),
            intervals: self.intervals.clone(),
        }
    }
}

/// The wedge of `cone` out to length `l`: the apex, then [`WEDGE_ARC_STEPS`] + 1 points
/// on the arc from the first edge to the second (counter-clockwise).
fn wedge(cone: &FrictionCone, l: f64) -> Vec<Point2<f64>> {
    let [e1, e2] = cone.edges.map(|e| e.dir);
    let width = e1.perp(&e2).atan2(e1.dot(&e2)).max(0.0);
    let mut out = vec![cone.apex];
    for k in 0..=WEDGE_ARC_STEPS {
        let t = width * k as f64 / WEDGE_ARC_STEPS as f64;
        let (s, c) = t.sin_cos();
        out.push(cone.apex + Vector2::new(e1.x * c - e1.y * s, e1.x * s + e1.y * c) * l);
    }
    out
}

/// The part of the segment `ab` inside the box `(min, max)` (Liang–Barsky), if any.
///
/// ```
/// use nalgebra::Point2;
/// let view = (Point2::new(0.0, 0.0), Point2::new(1.0, 1.0));
/// let (a, b) = trigrasp::picture::clip_segment(Point2::new(-1.0, 0.5), Point2::new(2.0, 0.5), view).unwrap();
/// assert_eq!((a, b), (Point2::new(0.0, 0.5), Point2::new(1.0, 0.5)));
/// assert!(trigrasp::picture::clip_segment(Point2::new(-1.0, 2.0), Point2::new(2.0, 2.0), view).is_none());
/// ```
pub fn clip_segment(
    a: Point2<f64>,
    b: Point2<f64>,
    (min, max): (Point2<f64>, Point2<f64>),
) -> Option<(Point2<f64>, Point2<f64>)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x - min.x),
        (d.x, max.x - a.x),
        (-d.y, a.y - min.y),
        (d.y, max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 < t1).then(|| (a + d * t0, a + d * t1))
}

fn bbox(pts: impl IntoIterator<Item = Point2<f64>>) -> (Point2<f64>, Point2<f64>) {
    let mut lo = Point2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in pts {
        lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (lo, hi)
}
