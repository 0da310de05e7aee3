//! The region S of the paper's measure, as convex pieces clipped to a view, for drawing.

use nalgebra::{Point2, Vector2};

use crate::predicate::{side, Sign};
use crate::FrictionCone;

/// One convex piece of S: the intersection of one nappe of each trimmed double cone,
/// clipped to a view box.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RegionPiece {
    /// Which nappe of each double cone: `1` the cone itself, `-1` its reflection.
    pub nappes: [i8; 3],
    /// The clipped piece's vertices, counter-clockwise.
    pub vertices: Vec<Point2<f64>>,
    /// Whether the view box cut the piece (it may then be unbounded).
    pub clipped: bool,
}

/// The pieces of S = DC_1 ∩ DC_2 ∩ DC_3 that meet the box `[min, max]`, for drawing.
///
/// ```text
/// S = ∪ over (s1, s2, s3) ∈ {±1}³ of  W_1^s1 ∩ W_2^s2 ∩ W_3^s3,
/// W_i^s = apex_i + { λ1·s·e_i1 + λ2·s·e_i2 : λ ≥ 0 }
/// ```
///
/// Each piece is the box clipped by the six half-planes of its wedges (Sutherland–Hodgman);
/// vertices are rounded, sides are exact (the predicate kernel). Pieces with no area are
/// left out. Use a box around what you draw: unbounded pieces are cut by it, and
/// [`crate::paper_measure`] does not use this function (it handles unbounded S exactly).
///
/// Edge cases: cones trimmed to a ray give no piece of positive area.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_test, region_pieces, Contact, Friction, Grasp};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// let cones = paper_test(&g).trace.disposition.cones;
/// // Fig. 8(a): S is two wedges, above (3, 8.5) and below (3, −8.5), both cut by the box.
/// let s = region_pieces(&cones, Point2::new(-20.0, -20.0), Point2::new(20.0, 20.0));
/// assert_eq!(s.len(), 2);
/// assert!(s.iter().all(|p| p.clipped));
/// ```
pub fn region_pieces(
    cones: &[FrictionCone; 3],
    min: Point2<f64>,
    max: Point2<f64>,
) -> Vec<RegionPiece> {
    let mut out = Vec::new();
    for code in 0..8u8 {
        let nappes = [0, 1, 2].map(|i| if code >> i & 1 == 0 { 1 } else { -1 });
        let mut poly = vec![
            min,
            Point2::new(max.x, min.y),
            max,
            Point2::new(min.x, max.y),
        ];
        for (cone, &s) in cones.iter().zip(&nappes) {
            let [e1, e2] = cone.edges.map(|e| e.dir * f64::from(s));
            // Inside the wedge: e1 × (x − apex) ≥ 0 and (x − apex) × e2 ≥ 0, i.e. the
            // point is on the left of the line along e1 and on the right of that along e2.
            poly = clip(&poly, cone.apex, e1, Sign::Negative);
            poly = clip(&poly, cone.apex, e2, Sign::Positive);
        }
        if area(&poly) > 0.0 {
            let on_box =
                |p: &Point2<f64>| p.x == min.x || p.x == max.x || p.y == min.y || p.y == max.y;
            let clipped = poly.iter().any(on_box);
            out.push(RegionPiece {
                nappes,
                vertices: poly,
                clipped,
            });
        }
    }
    out
}

/// Keeps the part of `poly` where `side(x, q, v)` is `keep` or zero.
fn clip(poly: &[Point2<f64>], q: Point2<f64>, v: Vector2<f64>, keep: Sign) -> Vec<Point2<f64>> {
    let inside = |p: Point2<f64>| side(p, q, v) != keep.flip();
    let mut out = Vec::with_capacity(poly.len() + 1);
    for (k, &a) in poly.iter().enumerate() {
        let b = poly[(k + 1) % poly.len()];
        let (ia, ib) = (inside(a), inside(b));
        if ia {
            out.push(a);
        }
        if ia != ib {
            // Where the segment ab crosses the line q + t·v.
            let (da, db) = ((a - q).perp(&v), (b - q).perp(&v));
            out.push(a + (b - a) * (da / (da - db)));
        }
    }
    out
}

/// Twice the signed area, shoelace.
fn area(poly: &[Point2<f64>]) -> f64 {
    (0..poly.len())
        .map(|k| poly[k].coords.perp(&poly[(k + 1) % poly.len()].coords))
        .sum()
}
