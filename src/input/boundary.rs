//! Contacts of a scenario's `[[grasps]]` on the polygon's boundary, and the messages that
//! say where a contact that is not on it is.
//!
//! One indexing rule for every message of trigrasp: grasps, contacts, vertices and edges
//! are counted from 1, and edge `i` runs from vertex `i` to vertex `i + 1` (the last one
//! back to vertex 1), vertices in the order the scenario lists them.

use nalgebra::Point2;
use trigrasp_core::{Contact, ContactError, Polygon, BOUNDARY_TOLERANCE};

/// How a contact is given.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Spec {
    /// A point `[x, y]`, on the boundary within the tolerance.
    Point(Point2<f64>),
    /// Edge `edge` (1-based) at parameter `t` in (0, 1).
    Edge { edge: usize, t: f64 },
}

/// The contact `spec` names, with the polygon's inward normal; the error says why not,
/// for a point off the boundary with the tolerance, the nearest boundary point and its
/// edge.
///
/// `listed` are the vertices as the scenario lists them (the polygon itself may have
/// reversed them to counter-clockwise): edges and vertices are numbered in that order.
pub(crate) fn contact(
    polygon: &Polygon,
    listed: &[Point2<f64>],
    spec: Spec,
) -> Result<Contact, String> {
    let n = listed.len();
    let edge_of = |i: usize| (listed[i], listed[(i + 1) % n]);
    match spec {
        Spec::Edge { edge, t } => {
            if edge == 0 || edge > n {
                return Err(format!(
                    "edge = {edge}: edges are 1 to {n} (edge i runs from vertex i to vertex i + 1)"
                ));
            }
            if !(t > 0.0 && t < 1.0) {
                return Err(format!(
                    "t = {t}: must be strictly between 0 and 1 (0 and 1 are vertices, where \
                     the normal is undefined)"
                ));
            }
            let (a, b) = edge_of(edge - 1);
            let p = a + (b - a) * t;
            polygon.contact_at_point(p).map_err(|e| {
                format!(
                    "edge = {edge}, t = {t} is the point ({}, {}): {e}",
                    p.x, p.y
                )
            })
        }
        Spec::Point(p) => polygon.contact_at_point(p).map_err(|e| match e {
            ContactError::AtVertex { vertex } => {
                let v = polygon.vertices()[vertex];
                let vertex = listed.iter().position(|w| *w == v).unwrap_or(vertex);
                format!(
                    "point ({}, {}) is at vertex {} ({}, {}), where the normal is undefined; \
                     move it along an edge or give {{ edge = i, t = s }}",
                    p.x,
                    p.y,
                    vertex + 1,
                    v.x,
                    v.y
                )
            }
            ContactError::OffBoundary { distance } => {
                let (edge, q) = nearest(listed, p);
                format!(
                    "point ({}, {}) is not on the polygon boundary: it is {} from it, more than the \
                     tolerance {} ({BOUNDARY_TOLERANCE:e} × the object's extent {}); the \
                     nearest boundary point is ({}, {}) on edge {} (vertex {} to vertex {})",
                    p.x,
                    p.y,
                    crate::output::short(distance),
                    crate::output::short(BOUNDARY_TOLERANCE * polygon.extent()),
                    crate::output::short(polygon.extent()),
                    q.x,
                    q.y,
                    edge + 1,
                    edge + 1,
                    (edge + 1) % n + 1
                )
            }
            other => format!("point ({}, {}): {other}", p.x, p.y),
        }),
    }
}

/// The nearest boundary point to `p` and its edge (0-based, in `listed` order).
fn nearest(listed: &[Point2<f64>], p: Point2<f64>) -> (usize, Point2<f64>) {
    let n = listed.len();
    (0..n)
        .map(|i| {
            let (a, b) = (listed[i], listed[(i + 1) % n]);
            let d = b - a;
            let t = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            (i, a + d * t)
        })
        .min_by(|x, y| (p - x.1).norm().total_cmp(&(p - y.1).norm()))
        .unwrap_or((0, p))
}
