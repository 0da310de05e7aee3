//! The critical half-angle's fast path returns the reference algorithm's `f64`, bit for
//! bit, on 1,000,000 grasps: random trapezoid and free grasps, the degenerate lattices
//! of `paper_exact.rs` and grasps of regular polygons at their ties. Eight tests of
//! 125,000 grasps each (each about 5 s in release mode on this machine; the reference
//! dominates), two seeds per family.

mod common;

use common::*;
use trigrasp_core::{critical_half_angle_deg, critical_half_angle_deg_reference, Grasp, Polygon};

/// Grasps per test; four tests.
const GRASPS: usize = 125_000;

/// Asserts bit-identical answers; returns how many were finite and positive, to check
/// that the family exercises the root path.
fn same_bits(grasps: impl Iterator<Item = Grasp>) -> usize {
    let mut interior = 0;
    for g in grasps {
        let (fast, reference) = (
            critical_half_angle_deg(&g),
            critical_half_angle_deg_reference(&g),
        );
        assert_eq!(
            fast.to_bits(),
            reference.to_bits(),
            "{g:?}: {fast:?} vs {reference:?}"
        );
        interior += usize::from(fast > 0.0 && fast.is_finite());
    }
    interior
}

fn on_trapezoid(seed: u64) {
    let (mut s, t) = (Stream::new(seed), trapezoid());
    let grasps = (0..GRASPS).map(|i| {
        let deg = if i % 2 == 0 { 10.0 } else { s.range(1.0, 60.0) };
        on_polygon(&mut s, &t, deg)
    });
    assert!(same_bits(grasps) > GRASPS / 4);
}

fn free_random(seed: u64) {
    let mut s = Stream::new(seed);
    let grasps = (0..GRASPS).map(|_| {
        let deg = s.range(1.0, 80.0);
        free(&mut s, deg)
    });
    assert!(same_bits(grasps) > GRASPS / 10);
}

fn lattice(seed: u64) {
    let (mut s, t) = (Stream::new(seed), trapezoid());
    let grasps = (0..GRASPS).map(|i| {
        if i % 2 == 0 {
            free_lattice(&mut s)
        } else {
            trapezoid_lattice(&mut s, &t)
        }
    });
    assert!(same_bits(grasps) > GRASPS / 10);
}

fn ties(seed: u64) {
    // A regular n-gon's ties are at multiples of 90°/n; half the grasps are given a tie
    // as their own half-angle, so that the move to the own decision is exercised.
    let mut s = Stream::new(seed);
    let polygons: Vec<(usize, Polygon)> = [3, 4, 5, 6, 8].map(|n| (n, regular(n))).into();
    let grasps = (0..GRASPS).map(|i| {
        let (n, p) = &polygons[i % polygons.len()];
        let step = 90.0 / *n as f64;
        let ties = (1..2 * n)
            .map(|k| k as f64 * step)
            .filter(|a| *a < 90.0)
            .count();
        let deg = if i % 2 == 0 {
            (1 + pick(&mut s, ties)) as f64 * step
        } else {
            s.range(1.0, 60.0)
        };
        on_polygon(&mut s, p, deg)
    });
    assert!(same_bits(grasps) > GRASPS / 10);
}

#[test]
fn fast_path_matches_the_reference_on_random_trapezoid_grasps() {
    on_trapezoid(101);
}

#[test]
fn fast_path_matches_the_reference_on_more_random_trapezoid_grasps() {
    on_trapezoid(201);
}

#[test]
fn fast_path_matches_the_reference_on_free_random_grasps() {
    free_random(103);
}

#[test]
fn fast_path_matches_the_reference_on_more_free_random_grasps() {
    free_random(203);
}

#[test]
fn fast_path_matches_the_reference_on_degenerate_lattice_grasps() {
    lattice(107);
}

#[test]
fn fast_path_matches_the_reference_on_more_degenerate_lattice_grasps() {
    lattice(207);
}

#[test]
fn fast_path_matches_the_reference_on_regular_polygons_at_their_ties() {
    ties(109);
}

#[test]
fn fast_path_matches_the_reference_on_more_regular_polygons_at_their_ties() {
    ties(209);
}

/// The fast path's answer for grasps that never close comes from one exact probe at
/// `NEVER_PROBE_DEG`, which must lie above every half-angle the reference probes by far
/// more than the rounding of a cone edge (2e-15 rad); on grasps that close at no
/// friction (one normal for all three contacts: every force has a positive component
/// along it below 90°), fast path, reference and bisection oracle all say ∞.
#[test]
fn never_closing_grasps_are_decided_by_one_probe_above_the_reference() {
    use trigrasp_core::NEVER_PROBE_DEG;
    use trigrasp_core::{critical_half_angle_by_bisection, MAX_PROBED_HALF_ANGLE_DEG};
    let highest_middle = (MAX_PROBED_HALF_ANGLE_DEG + 90.0) / 2.0;
    let gap_rad = (NEVER_PROBE_DEG - highest_middle).to_radians();
    assert!(NEVER_PROBE_DEG < 90.0 && gap_rad > 1e-12, "{gap_rad:e}");
    let mut s = Stream::new(4242);
    for _ in 0..2_000 {
        let t = s.range(0.0, std::f64::consts::TAU);
        let c = [(); 3].map(|_| contact(s.uniform(), s.uniform(), t.cos(), t.sin()));
        let g = Grasp::new(c, friction(s.range(1.0, 89.0)));
        let fast = critical_half_angle_deg(&g);
        assert_eq!(
            fast.to_bits(),
            critical_half_angle_deg_reference(&g).to_bits(),
            "{g:?}"
        );
        assert_eq!(fast, f64::INFINITY, "{g:?}");
        assert_eq!(
            critical_half_angle_by_bisection(&g, 1e-9),
            f64::INFINITY,
            "{g:?}"
        );
    }
}

/// Grasps whose normal forces alone balance (two contacts on the trapezoid's base
/// pushing up, one on its top pushing down between them, the paper's Fig. 8(a) family,
/// some of them with a slanted-side contact instead) close with arbitrarily little
/// friction: the fast path certifies the reference's 0 without its roots
/// (`closes_from_zero`); fast path and reference agree bit for bit, and the bisection
/// oracle finds 0 too where the answer is 0.
#[test]
fn grasps_that_close_from_zero_match_the_reference() {
    use trigrasp_core::critical_half_angle_by_bisection;
    let h = 3.0 * 3f64.sqrt() / 2.0;
    let mut s = Stream::new(0x2e70);
    let mut zero = 0;
    for n in 0..5_000 {
        let top = s.range(1.6, 4.4);
        let (a, b) = (s.range(0.0, top), s.range(top, 6.0));
        let third = if n % 4 == 0 {
            // A contact on the left slanted side instead of the top one.
            let t = s.uniform();
            let r = 3f64.sqrt() / 2.0;
            contact(1.5 * t, h * t, r, -0.5)
        } else {
            contact(top, h, 0.0, -1.0)
        };
        let g = Grasp::new(
            [contact(a, 0.0, 0.0, 1.0), contact(b, 0.0, 0.0, 1.0), third],
            friction(s.range(1.0, 60.0)),
        );
        let fast = critical_half_angle_deg(&g);
        assert_eq!(
            fast.to_bits(),
            critical_half_angle_deg_reference(&g).to_bits(),
            "{g:?}"
        );
        if fast == 0.0 {
            zero += 1;
            assert_eq!(critical_half_angle_by_bisection(&g, 1e-9), 0.0, "{g:?}");
        }
    }
    assert!(zero > 3_000, "{zero}");
}
