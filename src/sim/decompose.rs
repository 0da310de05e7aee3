//! Exact convex decomposition of a simple polygon: ear clipping, then Hertel–Mehlhorn.

use nalgebra::Point2;
use trigrasp_core::{orient, Polygon, Sign};

/// Splits a simple polygon into convex pieces whose union is the polygon exactly, using
/// only the polygon's own vertices (no Steiner points, so no boundary edge is split).
///
/// ```text
/// 1. ear clipping:   repeatedly cut off a vertex v whose turn (prev, v, next) is strictly
///                    left and whose triangle holds no other remaining vertex (closed test);
///                    a vertex with a straight turn is dropped from the chain (it stays on
///                    the boundary of a later piece)
/// 2. Hertel–Mehlhorn: remove each diagonal whose two pieces form a convex polygon
///                    (no right turn at either end of the diagonal)
/// ```
///
/// Every turn is decided by the exact [`orient`] predicate. The result has at most
/// `4 × (optimal)` pieces (Hertel–Mehlhorn's bound); a convex polygon gives itself. Pieces
/// are counter-clockwise lists of vertex indices into [`Polygon::vertices`], and may keep
/// straight-angle vertices.
///
/// Edge cases: the polygon is valid by construction (simple, non-zero area), so an ear
/// always exists; if rounding-free predicates somehow found none, the remaining chain is
/// returned as one piece rather than looping forever. Cost `O(n³)` worst case.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp::sim::convex_pieces;
/// use trigrasp_core::Polygon;
/// let l = Polygon::new(vec![
///     Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), Point2::new(2.0, 1.0),
///     Point2::new(1.0, 1.0), Point2::new(1.0, 2.0), Point2::new(0.0, 2.0),
/// ]).unwrap();
/// let pieces = convex_pieces(&l);
/// assert_eq!(pieces.len(), 2);
/// ```
pub fn convex_pieces(polygon: &Polygon) -> Vec<Vec<usize>> {
    let v = polygon.vertices();
    if polygon.is_convex() {
        return vec![(0..v.len()).collect()];
    }
    let mut pieces: Vec<Vec<usize>> = triangulate(v).into_iter().map(|t| t.to_vec()).collect();
    merge_convex(v, &mut pieces);
    pieces
}

/// Ear clipping of a counter-clockwise simple polygon.
fn triangulate(v: &[Point2<f64>]) -> Vec<[usize; 3]> {
    let mut chain: Vec<usize> = (0..v.len()).collect();
    let mut triangles = Vec::with_capacity(v.len());
    let mut guard = 0;
    while chain.len() > 3 {
        let n = chain.len();
        let mut clipped = false;
        for k in 0..n {
            let (a, b, c) = (chain[(k + n - 1) % n], chain[k], chain[(k + 1) % n]);
            match orient(v[a], v[b], v[c]) {
                Sign::Zero => {
                    chain.remove(k);
                    clipped = true;
                    break;
                }
                Sign::Negative => continue,
                Sign::Positive => {}
            }
            let blocked = chain
                .iter()
                .any(|&p| p != a && p != b && p != c && in_closed_triangle(v[a], v[b], v[c], v[p]));
            if !blocked {
                triangles.push([a, b, c]);
                chain.remove(k);
                clipped = true;
                break;
            }
        }
        guard += 1;
        if !clipped || guard > 4 * v.len() {
            break;
        }
    }
    if chain.len() == 3 && orient(v[chain[0]], v[chain[1]], v[chain[2]]) == Sign::Positive {
        triangles.push([chain[0], chain[1], chain[2]]);
    }
    triangles
}

/// `p` is inside or on the counter-clockwise triangle `abc`.
fn in_closed_triangle(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>, p: Point2<f64>) -> bool {
    orient(a, b, p) != Sign::Negative
        && orient(b, c, p) != Sign::Negative
        && orient(c, a, p) != Sign::Negative
}

/// Hertel–Mehlhorn: merges pieces across shared diagonals while the union stays convex.
fn merge_convex(v: &[Point2<f64>], pieces: &mut Vec<Vec<usize>>) {
    loop {
        let mut merged = false;
        'search: for i in 0..pieces.len() {
            for j in i + 1..pieces.len() {
                if let Some(m) = try_merge(v, &pieces[i], &pieces[j]) {
                    pieces[i] = m;
                    pieces.remove(j);
                    merged = true;
                    break 'search;
                }
            }
        }
        if !merged {
            return;
        }
    }
}

/// The union of two pieces sharing an edge `a → b` (in `p`) / `b → a` (in `q`), if convex.
fn try_merge(v: &[Point2<f64>], p: &[usize], q: &[usize]) -> Option<Vec<usize>> {
    let (np, nq) = (p.len(), q.len());
    let (ip, iq) = (0..np).find_map(|i| {
        let (a, b) = (p[i], p[(i + 1) % np]);
        (0..nq)
            .find(|&j| q[j] == b && q[(j + 1) % nq] == a)
            .map(|j| (i, j))
    })?;
    // p from b around to a, then q's vertices strictly between a and b.
    let mut m: Vec<usize> = (0..np).map(|k| p[(ip + 1 + k) % np]).collect();
    m.extend((0..nq - 2).map(|k| q[(iq + 2 + k) % nq]));
    is_convex_chain(v, &m).then_some(m)
}

/// No right turn anywhere along the closed chain.
pub(crate) fn is_convex_chain(v: &[Point2<f64>], m: &[usize]) -> bool {
    let n = m.len();
    (0..n).all(|k| orient(v[m[(k + n - 1) % n]], v[m[k]], v[m[(k + 1) % n]]) != Sign::Negative)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn area(v: &[Point2<f64>], piece: &[usize]) -> f64 {
        let n = piece.len();
        (0..n)
            .map(|k| {
                let (a, b) = (v[piece[k]], v[piece[(k + 1) % n]]);
                a.x * b.y - a.y * b.x
            })
            .sum::<f64>()
            / 2.0
    }

    fn check(poly: &Polygon) -> usize {
        let pieces = convex_pieces(poly);
        let v = poly.vertices();
        let total: f64 = pieces.iter().map(|p| area(v, p)).sum();
        assert_relative_eq!(total, poly.area(), epsilon = 1e-12 * poly.area());
        for p in &pieces {
            assert!(p.len() >= 3);
            assert!(is_convex_chain(v, p), "piece {p:?} is not convex");
            assert!(area(v, p) > 0.0, "piece {p:?} has no area");
        }
        pieces.len()
    }

    fn poly(pts: &[(f64, f64)]) -> Polygon {
        Polygon::new(pts.iter().map(|&(x, y)| Point2::new(x, y)).collect()).unwrap()
    }

    #[test]
    fn pieces_cover_non_convex_polygons_exactly() {
        let l = poly(&[(0., 0.), (2., 0.), (2., 1.), (1., 1.), (1., 2.), (0., 2.)]);
        assert_eq!(check(&l), 2);
        // A comb with three teeth and a collinear vertex on its base.
        let comb = poly(&[
            (0., 0.),
            (2.5, 0.),
            (5., 0.),
            (5., 3.),
            (4., 3.),
            (4., 1.),
            (3., 1.),
            (3., 3.),
            (2., 3.),
            (2., 1.),
            (1., 1.),
            (1., 3.),
            (0., 3.),
        ]);
        assert!(check(&comb) >= 3);
        // A star with 7 points.
        let star: Vec<(f64, f64)> = (0..14)
            .map(|k| {
                let t = k as f64 * std::f64::consts::PI / 7.0;
                let r = if k % 2 == 0 { 2.0 } else { 0.8 };
                (r * t.cos(), r * t.sin())
            })
            .collect();
        let n = check(&poly(&star));
        assert!((7..=14).contains(&n), "{n} pieces");
    }

    #[test]
    fn a_convex_polygon_is_one_piece() {
        assert_eq!(check(&poly(&[(0., 0.), (1., 0.), (1., 1.), (0., 1.)])), 1);
    }
}
