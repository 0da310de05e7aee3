//! The critical angle and the exact verdict at a half-angle are one decision: for every
//! half-angle `a`, `critical < a ⇔ force closure at a`, also at the half-angles where many
//! grasps are exactly marginal (the ties of regular polygons).

mod common;

use common::*;
use trigrasp_core::{critical_half_angle_deg, wrench_verdict, Polygon, Verdict};

/// For `grasps` random grasps of `polygon`: at every half-angle of `angles`, the critical
/// angle is below it exactly when the exact test closes the grasp there; returns how many
/// grasps were force closure at `tie` and how many had a critical angle within 1e-9° of it.
fn check(polygon: &Polygon, seed: u64, grasps: usize, angles: &[f64], tie: f64) -> (usize, usize) {
    let mut s = Stream::new(seed);
    let (mut closing_at_tie, mut near_tie) = (0, 0);
    for _ in 0..grasps {
        let g = on_polygon(&mut s, polygon, 10.0);
        let c = critical_half_angle_deg(&g);
        near_tie += usize::from((c - tie).abs() < 1e-9);
        for &a in angles {
            let fc = wrench_verdict(&g.with_friction(friction(a))) == Verdict::ForceClosure;
            closing_at_tie += usize::from(fc && a == tie);
            assert_eq!(c < a, fc, "{g:?}: critical {c:?}, half-angle {a}");
        }
    }
    (closing_at_tie, near_tie)
}

#[test]
fn critical_angle_agrees_with_the_verdict_at_30_degrees_on_the_trapezoid() {
    let angles: Vec<f64> = (1..=45).map(f64::from).collect();
    let (_, near) = check(&trapezoid(), 41, 4_000, &angles, 30.0);
    // About 10% of the trapezoid's grasps have a critical angle of exactly 30°.
    assert!(near > 200, "{near} grasps at the tie");
}

#[test]
fn critical_angle_agrees_with_the_verdict_at_18_degrees_on_a_regular_pentagon() {
    let angles = [5.0, 17.0, 18.0, 19.0, 36.0, 54.0, 72.0];
    let (_, near) = check(&regular(5), 43, 4_000, &angles, 18.0);
    assert!(near > 100, "{near} grasps at the tie");
}

#[test]
fn critical_angle_agrees_with_the_verdict_on_regular_polygons_at_their_ties() {
    // A regular n-gon's adjacent normals are 360°/n apart: ties at 90° − 180°/n and
    // other multiples of 180°/n.
    for (n, seed) in [(3, 47), (4, 53), (6, 59), (8, 61)] {
        let step = 180.0 / n as f64;
        let angles: Vec<f64> = (1..n)
            .map(|k| k as f64 * step / 2.0)
            .filter(|a| *a < 90.0)
            .collect();
        check(&regular(n), seed, 1_000, &angles, 90.0 - step);
    }
}

#[test]
fn critical_angle_is_the_last_half_angle_that_does_not_close() {
    for g in mixed(67, 5_000) {
        let c = critical_half_angle_deg(&g);
        if c > 0.0 && c.is_finite() {
            let up = f64::from_bits(c.to_bits() + 1);
            let at = |a: f64| wrench_verdict(&g.with_friction(friction(a)));
            assert_ne!(at(c), Verdict::ForceClosure, "{g:?}: critical {c:?}");
            assert_eq!(at(up), Verdict::ForceClosure, "{g:?}: critical {c:?}");
        }
    }
}
