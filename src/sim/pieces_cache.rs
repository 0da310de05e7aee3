//! The convex pieces of the object, computed once per polygon rather than once per
//! simulated world: a world is built for every grasp, and [`convex_pieces`] costs
//! `O(n³)` on an `n`-vertex polygon (a 10,000-vertex star took 384 s for one grasp).

use std::sync::{Arc, Mutex};

use trigrasp_core::Polygon;

use super::convex_pieces;

/// A polygon's vertices, bit for bit: the cache key.
type Key = Vec<[u64; 2]>;

/// Convex pieces, as lists of vertex indices.
type Pieces = Arc<Vec<Vec<usize>>>;

/// The last polygon decomposed and its pieces (a run simulates one polygon).
static LAST: Mutex<Option<(Key, Pieces)>> = Mutex::new(None);

/// [`convex_pieces`] of `polygon`, decomposed once for as long as the same polygon
/// (the same vertices, bit for bit) is simulated; threads asking meanwhile wait for it.
pub(crate) fn cached_convex_pieces(polygon: &Polygon) -> Pieces {
    let key: Key = polygon
        .vertices()
        .iter()
        .map(|p| [p.x.to_bits(), p.y.to_bits()])
        .collect();
    // A panic while holding the lock (none is expected) leaves the cache usable.
    let mut last = LAST.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((k, pieces)) = last.as_ref() {
        if *k == key {
            return pieces.clone();
        }
    }
    let pieces = Arc::new(convex_pieces(polygon));
    *last = Some((key, pieces.clone()));
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    #[test]
    fn a_polygon_is_decomposed_once_and_another_one_anew() {
        let l = |s: f64| {
            Polygon::new(vec![
                Point2::new(0.0, 0.0),
                Point2::new(2.0 * s, 0.0),
                Point2::new(2.0 * s, s),
                Point2::new(s, s),
                Point2::new(s, 2.0 * s),
                Point2::new(0.0, 2.0 * s),
            ])
            .unwrap()
        };
        let a = cached_convex_pieces(&l(1.0));
        assert!(Arc::ptr_eq(&a, &cached_convex_pieces(&l(1.0))));
        let b = cached_convex_pieces(&l(2.0));
        assert!(!Arc::ptr_eq(&a, &b));
        assert_eq!(*b, convex_pieces(&l(2.0)));
    }
}
