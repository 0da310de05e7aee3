//! A validated simple polygon with an arc-length parametrisation of its boundary.

use nalgebra::{Point2, Vector2};

use crate::contact::unit;
use crate::predicate::{orient, Sign, BOUNDARY_TOLERANCE};
use crate::{Contact, ContactError, PolygonError};

/// A simple polygon, stored counter-clockwise.
///
/// Validation (at [`Polygon::new`]): at least 3 and at most [`Polygon::MAX_VERTICES`]
/// vertices, all finite and within [`crate::MAX_COORDINATE`], a bounding-box diagonal of
/// at least [`crate::MIN_EXTENT`] (the exact range, see [`crate::check_grasp_range`]), no two consecutive vertices equal (cyclically: do not repeat the
/// first vertex at the end), no two edges crossing, touching or overlapping (exact
/// predicates), non-zero area. Clockwise input is reversed; convex and non-convex
/// polygons are both accepted.
///
/// Edge `i` runs from vertex `i` to vertex `i + 1` of [`Polygon::vertices`] (cyclically);
/// its inward normal is its direction turned by +90°.
///
/// ```text
/// arc length s ∈ [0, perimeter):   s = 0 at vertex 0, increasing counter-clockwise
/// ```
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::Polygon;
/// // Clockwise unit square: accepted and stored counter-clockwise.
/// let sq = Polygon::new(vec![
///     Point2::new(0.0, 0.0), Point2::new(0.0, 1.0), Point2::new(1.0, 1.0), Point2::new(1.0, 0.0),
/// ])?;
/// assert_eq!(sq.area(), 1.0);
/// assert_eq!(sq.perimeter(), 4.0);
/// assert!(sq.is_convex());
/// # Ok::<(), trigrasp_core::PolygonError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<Point2<f64>>,
    /// Arc length at the start of each edge; one more entry, the perimeter, at the end.
    arc_starts: Vec<f64>,
    /// The unit inward normal of each edge (computed once: sampling asks for it per
    /// contact).
    normals: Vec<Vector2<f64>>,
    area: f64,
    convex: bool,
    extent: f64,
}

impl Polygon {
    /// The largest vertex count accepted. The simplicity check is `O(n²)`; at this size it
    /// takes well under a second.
    pub const MAX_VERTICES: usize = 10_000;

    /// Validates `vertices` and builds the polygon (see the type's docs for the rules).
    ///
    /// ```
    /// use nalgebra::Point2;
    /// use trigrasp_core::{Polygon, PolygonError};
    /// // A bow tie crosses itself.
    /// let bow = vec![
    ///     Point2::new(0.0, 0.0), Point2::new(1.0, 1.0), Point2::new(1.0, 0.0), Point2::new(0.0, 1.0),
    /// ];
    /// assert!(matches!(Polygon::new(bow), Err(PolygonError::SelfIntersecting { .. })));
    /// ```
    pub fn new(mut vertices: Vec<Point2<f64>>) -> Result<Self, PolygonError> {
        let n = vertices.len();
        if n < 3 {
            return Err(PolygonError::TooFewVertices { count: n });
        }
        if n > Self::MAX_VERTICES {
            return Err(PolygonError::TooManyVertices {
                count: n,
                max: Self::MAX_VERTICES,
            });
        }
        if let Some(index) = vertices
            .iter()
            .position(|v| !(v.x.is_finite() && v.y.is_finite()))
        {
            return Err(PolygonError::NonFiniteVertex { index });
        }
        if let Some(index) = vertices
            .iter()
            .position(|v| !(crate::coordinate_in_range(v.x) && crate::coordinate_in_range(v.y)))
        {
            return Err(PolygonError::CoordinateOutOfRange { index });
        }
        let (mut lo, mut hi) = (vertices[0], vertices[0]);
        for v in &vertices {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        let extent = (hi - lo).norm();
        if extent < crate::MIN_EXTENT {
            return Err(PolygonError::TooSmall { extent });
        }
        for i in 0..n {
            if vertices[i] == vertices[(i + 1) % n] {
                return Err(PolygonError::RepeatedVertex {
                    index: i,
                    next: (i + 1) % n,
                });
            }
        }
        check_simple(&vertices)?;
        match orientation(&vertices) {
            Sign::Zero => return Err(PolygonError::ZeroArea),
            Sign::Negative => vertices.reverse(),
            Sign::Positive => {}
        }
        let area = shoelace(&vertices);
        if area.is_nan() || area <= 0.0 {
            return Err(PolygonError::ZeroArea);
        }
        // The shoelace sum rounds by about n·ε·extent²: an area below that is noise, and
        // the centroid (divided by it) would overflow.
        let resolvable = n as f64 * f64::EPSILON * extent * extent;
        if area <= resolvable {
            return Err(PolygonError::TooThin { area, extent });
        }
        let mut arc_starts = Vec::with_capacity(n + 1);
        let mut s = 0.0;
        for i in 0..n {
            arc_starts.push(s);
            s += (vertices[(i + 1) % n] - vertices[i]).norm();
        }
        arc_starts.push(s);
        let convex = (0..n).all(|i| {
            orient(
                vertices[(i + n - 1) % n],
                vertices[i],
                vertices[(i + 1) % n],
            ) != Sign::Negative
        });
        let normals = (0..n)
            .map(|i| {
                let d = vertices[(i + 1) % n] - vertices[i];
                // Counter-clockwise boundary: the interior is on the left.
                unit(Vector2::new(-d.y, d.x)).unwrap_or_else(Vector2::zeros)
            })
            .collect();
        Ok(Self {
            vertices,
            arc_starts,
            normals,
            area,
            convex,
            extent,
        })
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Point2<f64>] {
        &self.vertices
    }

    /// The number of vertices (and of edges).
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always `false`: a polygon has at least three vertices.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Edge `i` as `(start, end)`, indices taken modulo the vertex count.
    pub fn edge(&self, i: usize) -> (Point2<f64>, Point2<f64>) {
        let n = self.len();
        (self.vertices[i % n], self.vertices[(i + 1) % n])
    }

    /// Edge `i < len` as `(start, end)`, without the modulo of [`Polygon::edge`].
    fn edge_at(&self, i: usize) -> (Point2<f64>, Point2<f64>) {
        let end = if i + 1 == self.len() { 0 } else { i + 1 };
        (self.vertices[i], self.vertices[end])
    }

    /// The unit inward normal of edge `i`.
    ///
    /// ```
    /// use nalgebra::{Point2, Vector2};
    /// use trigrasp_core::Polygon;
    /// let t = Polygon::new(vec![Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), Point2::new(0.0, 2.0)])?;
    /// assert_eq!(t.inward_normal(0), Vector2::new(0.0, 1.0));
    /// # Ok::<(), trigrasp_core::PolygonError>(())
    /// ```
    pub fn inward_normal(&self, i: usize) -> Vector2<f64> {
        self.normals[i % self.len()]
    }

    /// The perimeter.
    pub fn perimeter(&self) -> f64 {
        self.arc_starts[self.len()]
    }

    /// The (positive) area.
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Whether every interior angle is at most 180°.
    pub fn is_convex(&self) -> bool {
        self.convex
    }

    /// The length of the bounding box diagonal: the scale of the scene, used to make
    /// tolerances relative.
    pub fn extent(&self) -> f64 {
        self.extent
    }

    /// The area centroid.
    ///
    /// ```
    /// use nalgebra::Point2;
    /// use trigrasp_core::Polygon;
    /// let sq = Polygon::new(vec![
    ///     Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), Point2::new(2.0, 2.0), Point2::new(0.0, 2.0),
    /// ])?;
    /// assert_eq!(sq.centroid(), Point2::new(1.0, 1.0));
    /// # Ok::<(), trigrasp_core::PolygonError>(())
    /// ```
    pub fn centroid(&self) -> Point2<f64> {
        // Relative to vertex 0, so that a far-away polygon loses no precision.
        let o = self.vertices[0];
        let mut acc = Vector2::zeros();
        let mut twice_area = 0.0;
        for i in 1..self.len() - 1 {
            let a = self.vertices[i] - o;
            let b = self.vertices[i + 1] - o;
            let w = a.perp(&b);
            acc += (a + b) * w;
            twice_area += w;
        }
        o + acc / (3.0 * twice_area)
    }

    /// The boundary point at arc length `s`, with the edge it lies on.
    ///
    /// At a vertex (the start of an edge) the edge returned is the one that starts there.
    pub fn point_at_arc(&self, s: f64) -> Result<(usize, Point2<f64>), ContactError> {
        let perimeter = self.perimeter();
        if !(s.is_finite() && s >= 0.0 && s < perimeter) {
            return Err(ContactError::ArcOutOfRange { arc: s, perimeter });
        }
        // The last edge whose start is <= s.
        let i = self.arc_starts[..self.len()].partition_point(|&a| a <= s) - 1;
        let (a, b) = self.edge_at(i);
        let len = self.arc_starts[i + 1] - self.arc_starts[i];
        let t = ((s - self.arc_starts[i]) / len).clamp(0.0, 1.0);
        Ok((i, a + (b - a) * t))
    }

    /// The contact at arc length `s`, with the inward normal of its edge.
    ///
    /// Edge cases: a point that is exactly a vertex gives [`ContactError::AtVertex`] (a
    /// vertex has no single normal); `s` outside `[0, perimeter)` gives
    /// [`ContactError::ArcOutOfRange`].
    ///
    /// ```
    /// use nalgebra::{Point2, Vector2};
    /// use trigrasp_core::{ContactError, Polygon};
    /// let sq = Polygon::new(vec![
    ///     Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(1.0, 1.0), Point2::new(0.0, 1.0),
    /// ])?;
    /// let c = sq.contact_at_arc(1.5).unwrap();
    /// assert_eq!(c.point, Point2::new(1.0, 0.5));
    /// assert_eq!(c.normal, Vector2::new(-1.0, 0.0));
    /// assert_eq!(sq.contact_at_arc(1.0), Err(ContactError::AtVertex { vertex: 1 }));
    /// # Ok::<(), trigrasp_core::PolygonError>(())
    /// ```
    pub fn contact_at_arc(&self, s: f64) -> Result<Contact, ContactError> {
        let (i, p) = self.point_at_arc(s)?;
        let (a, b) = self.edge_at(i);
        if p == a {
            return Err(ContactError::AtVertex { vertex: i });
        }
        if p == b {
            return Err(ContactError::AtVertex {
                vertex: (i + 1) % self.len(),
            });
        }
        Ok(Contact {
            point: p,
            normal: self.normals[i],
        })
    }

    /// The contact at a user-given point, which must lie on the boundary within
    /// [`BOUNDARY_TOLERANCE`] × [`Polygon::extent`]; the normal is the inward normal of the
    /// nearest edge and the point is kept as given.
    ///
    /// Edge cases: within the tolerance of a vertex gives [`ContactError::AtVertex`];
    /// farther than the tolerance from every edge gives [`ContactError::OffBoundary`].
    ///
    /// ```
    /// use nalgebra::{Point2, Vector2};
    /// use trigrasp_core::{ContactError, Polygon};
    /// let sq = Polygon::new(vec![
    ///     Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(1.0, 1.0), Point2::new(0.0, 1.0),
    /// ])?;
    /// assert_eq!(sq.contact_at_point(Point2::new(0.5, 1.0)).unwrap().normal, Vector2::new(0.0, -1.0));
    /// assert!(matches!(sq.contact_at_point(Point2::new(0.5, 0.5)), Err(ContactError::OffBoundary { .. })));
    /// # Ok::<(), trigrasp_core::PolygonError>(())
    /// ```
    pub fn contact_at_point(&self, p: Point2<f64>) -> Result<Contact, ContactError> {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(ContactError::NonFinite);
        }
        let tol = BOUNDARY_TOLERANCE * self.extent;
        if let Some(vertex) = self.vertices.iter().position(|v| (p - v).norm() <= tol) {
            return Err(ContactError::AtVertex { vertex });
        }
        let (edge, distance) = (0..self.len())
            .map(|i| {
                let (a, b) = self.edge(i);
                (i, distance_to_segment(p, a, b))
            })
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap_or((0, f64::INFINITY));
        if distance > tol {
            return Err(ContactError::OffBoundary { distance });
        }
        Ok(Contact {
            point: p,
            normal: self.inward_normal(edge),
        })
    }
}

fn distance_to_segment(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let d = b - a;
    let t = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
    (p - (a + d * t)).norm()
}

/// Twice the signed area would overflow for huge coordinates; half of it relative to
/// vertex 0 is what we need.
fn shoelace(v: &[Point2<f64>]) -> f64 {
    let o = v[0];
    let mut twice = 0.0;
    for i in 1..v.len() - 1 {
        twice += (v[i] - o).perp(&(v[i + 1] - o));
    }
    twice / 2.0
}

/// Orientation of a simple polygon: the turn at its lowest (then leftmost) vertex, which
/// is always convex.
fn orientation(v: &[Point2<f64>]) -> Sign {
    let n = v.len();
    let m = (0..n)
        .min_by(|&i, &j| v[i].y.total_cmp(&v[j].y).then(v[i].x.total_cmp(&v[j].x)))
        .unwrap_or(0);
    orient(v[(m + n - 1) % n], v[m], v[(m + 1) % n])
}

/// `c` lies in the bounding box of `a b` (meaningful once `a, b, c` are known collinear).
fn in_box(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> bool {
    c.x >= a.x.min(b.x) && c.x <= a.x.max(b.x) && c.y >= a.y.min(b.y) && c.y <= a.y.max(b.y)
}

/// Whether the closed segments `ab` and `cd` share a point (exact).
fn segments_meet(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>, d: Point2<f64>) -> bool {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    if o1 != Sign::Zero && o2 != Sign::Zero && o3 != Sign::Zero && o4 != Sign::Zero {
        return o1 != o2 && o3 != o4;
    }
    // A zero orientation means an endpoint is on the other segment's line; the segments
    // then meet exactly when that endpoint is on the other segment.
    (o1 == Sign::Zero && in_box(a, b, c))
        || (o2 == Sign::Zero && in_box(a, b, d))
        || (o3 == Sign::Zero && in_box(c, d, a))
        || (o4 == Sign::Zero && in_box(c, d, b))
}

fn check_simple(v: &[Point2<f64>]) -> Result<(), PolygonError> {
    let n = v.len();
    let edge = |i: usize| (v[i], v[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = edge(i);
        for j in i + 1..n {
            let (c, d) = edge(j);
            let fail = Err(PolygonError::SelfIntersecting {
                first: i,
                second: j,
            });
            if j == i + 1 {
                // Shared vertex b == c: they must not fold back onto each other.
                if orient(a, b, d) == Sign::Zero && (in_box(a, b, d) || in_box(c, d, a)) {
                    return fail;
                }
            } else if i == 0 && j == n - 1 {
                // Shared vertex a == d.
                if orient(c, a, b) == Sign::Zero && (in_box(c, a, b) || in_box(a, b, c)) {
                    return fail;
                }
            } else if segments_meet(a, b, c, d) {
                return fail;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    #[test]
    fn rejects_each_kind_of_bad_vertex_list() {
        assert_eq!(
            Polygon::new(vec![p(0.0, 0.0), p(1.0, 0.0)]),
            Err(PolygonError::TooFewVertices { count: 2 })
        );
        assert_eq!(
            Polygon::new(vec![p(0.0, 0.0), p(f64::NAN, 0.0), p(0.0, 1.0)]),
            Err(PolygonError::NonFiniteVertex { index: 1 })
        );
        assert_eq!(
            Polygon::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0), p(0.0, 0.0)]),
            Err(PolygonError::RepeatedVertex { index: 3, next: 0 })
        );
        // Collinear: the closing edge folds back over the first two.
        assert!(matches!(
            Polygon::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0)]),
            Err(PolygonError::SelfIntersecting { .. })
        ));
        // A spike that doubles back along its own edge.
        assert!(matches!(
            Polygon::new(vec![p(0.0, 0.0), p(2.0, 0.0), p(1.0, 0.0), p(0.0, 1.0)]),
            Err(PolygonError::SelfIntersecting { .. })
        ));
        // A vertex touching a non-adjacent edge.
        assert!(matches!(
            Polygon::new(vec![
                p(0.0, 0.0),
                p(2.0, 0.0),
                p(2.0, 2.0),
                p(1.0, 0.0),
                p(0.0, 2.0)
            ]),
            Err(PolygonError::SelfIntersecting { .. })
        ));
    }

    #[test]
    fn accepts_non_convex_and_collinear_vertices() {
        let l = Polygon::new(vec![
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 1.0),
            p(1.0, 1.0),
            p(1.0, 2.0),
            p(0.0, 2.0),
        ])
        .unwrap();
        assert!(!l.is_convex());
        assert_eq!(l.area(), 3.0);
        let with_mid =
            Polygon::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0), p(1.0, 1.0)]).unwrap();
        assert!(with_mid.is_convex());
    }

    #[test]
    fn arc_length_walks_the_boundary_counter_clockwise() {
        // Given clockwise; stored as (0,0) (0,... reversed.
        let sq = Polygon::new(vec![p(0.0, 0.0), p(0.0, 1.0), p(1.0, 1.0), p(1.0, 0.0)]).unwrap();
        assert_eq!(sq.vertices()[0], p(1.0, 0.0));
        let c = sq.contact_at_arc(0.25).unwrap();
        assert_eq!(c.point, p(1.0, 0.25));
        assert_eq!(c.normal, Vector2::new(-1.0, 0.0));
        assert!(sq.contact_at_arc(4.0).is_err());
        assert!(sq.contact_at_arc(-0.0).is_err());
    }
}
