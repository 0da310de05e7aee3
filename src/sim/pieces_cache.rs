//! The convex pieces of the object, computed once per polygon rather than once per
//! simulated world: a world is built for every grasp, and [`convex_pieces`] costs
//! `O(n³)` on an `n`-vertex polygon (a 10,000-vertex star took 384 s for one grasp).

use std::sync::{Arc, Mutex};

use trigrasp_core::Polygon;

use super::convex_pieces;
use crate::{Error, Setting};

/// The most vertices of a non-convex object that is simulated (`validate`, `sweep --sim`,
/// `calibrate`). Its convex decomposition ([`convex_pieces`]) grows as `n³`; measured on
/// star polygons (one core): 500 vertices 0.19 s, 1,000 1.2 s, 2,000 9.6 s, 4,000 73 s
/// (10,000, the polygon limit, would take about 20 minutes). A convex object is one
/// piece and has only the polygon limit.
pub const MAX_SIMULATED_VERTICES: usize = 1000;

/// The range of object sizes `ρ` ([`super::characteristic_length`]) the simulation is
/// accurate in. Every parameter is relative to `ρ`, but rapier and parry keep a few
/// absolute tolerances: measured on the trapezoid scaled by `s` (300 grasps × 8
/// wrenches, outcomes against `s = 1`), every outcome is the same for `ρ` from 3.2e-7 to
/// 3.2e11, and 296 of 2,663 change at 3.2e-8 and at 3.2e12 (no force-closure grasp
/// holds). The bounds keep a factor of 3 or more inside the measured range.
pub const SIMULATED_SIZE_RANGE: (f64, f64) = (1e-6, 1e11);

/// Refuses to simulate a non-convex object of more than [`MAX_SIMULATED_VERTICES`]
/// vertices, or an object whose size `ρ` is outside [`SIMULATED_SIZE_RANGE`]
/// ([`Error::Usage`] naming [`Setting::Scenario`], exit code 2).
///
/// ```
/// use nalgebra::Point2;
/// let star = |n: usize| trigrasp_core::Polygon::new((0..n).map(|i| {
///     let (r, a) = (if i % 2 == 0 { 1.0 } else { 0.5 }, i as f64 * std::f64::consts::TAU / n as f64);
///     Point2::new(r * a.cos(), r * a.sin())
/// }).collect()).unwrap();
/// assert!(trigrasp::sim::check_simulated_polygon(&star(1000)).is_ok());
/// let e = trigrasp::sim::check_simulated_polygon(&star(1002)).unwrap_err().to_string();
/// assert!(e.contains("1002 vertices") && e.contains("at most 1000"));
/// let tiny = trigrasp_core::Polygon::new(vec![
///     Point2::new(0.0, 0.0), Point2::new(1e-9, 0.0), Point2::new(0.0, 1e-9),
/// ]).unwrap();
/// let e = trigrasp::sim::check_simulated_polygon(&tiny).unwrap_err().to_string();
/// assert!(e.contains("outside") && e.contains("1e-6"));
/// ```
pub fn check_simulated_polygon(polygon: &Polygon) -> Result<(), Error> {
    let rho = super::characteristic_length(polygon);
    let (lo, hi) = SIMULATED_SIZE_RANGE;
    if !(lo..=hi).contains(&rho) {
        return Err(Error::Usage {
            setting: Setting::Scenario,
            problem: format!(
                "the object's size (largest centroid-to-vertex distance) is {rho:e}, \
                 outside the range the simulation is accurate in, {lo:e} to {hi:e}: \
                 rescale the scenario's units"
            ),
        });
    }
    if polygon.is_convex() || polygon.len() <= MAX_SIMULATED_VERTICES {
        return Ok(());
    }
    Err(Error::Usage {
        setting: Setting::Scenario,
        problem: format!(
            "the object is non-convex with {} vertices; a simulated non-convex object may \
             have at most {MAX_SIMULATED_VERTICES} (its convex decomposition grows as n³: \
             1,000 vertices take about 1 s, 4,000 about 70 s): simplify the polygon",
            polygon.len()
        ),
    })
}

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
