//! Real disagreements between the paper's method and the exact wrench test, found by
//! `trigrasp agree` (seed 1, 10^6 grasps per family), kept as regression cases.
//!
//! In every case the paper's method says force closure and the wrench test says none,
//! and the wrench test is right: there is a plane through two primitive wrenches with
//! the other four strictly on one side (checked below in plain floating point with a
//! margin of more than 0.2, so no rounding is involved). No nonnegative combination of
//! the six wrenches can vanish, so the grasp is not even in equilibrium.
//!
//! Why the paper's method passes them: Proposition 3 tests the intersection of the
//! *double-sided* cones. A point of it fixes the lines of action, but each force may
//! still point either way along its line; disposition H rules out wrong moment signs
//! only pairwise about the contacts, which does not restore the condition of
//! Proposition 2 that the three forces positively span the plane.
//! - Kind A: all six cone edges lie in one open half-plane, so no three forces in the
//!   cones can even sum to zero (here the normals of a non-convex polygon's contacts
//!   all face roughly the same way).
//! - Kind B: the cones do span the plane, but not with forces whose lines meet.

mod common;

use common::*;
use nalgebra::Vector3;
use trigrasp_core::{grasp_frame, paper_test, primitive_wrenches, wrench_test, Grasp, Verdict};

fn grasp(v: [f64; 13]) -> Grasp {
    Grasp::new(
        [
            contact(v[0], v[1], v[2], v[3]),
            contact(v[4], v[5], v[6], v[7]),
            contact(v[8], v[9], v[10], v[11]),
        ],
        friction(v[12]),
    )
}

/// The largest margin, over the 15 planes through two wrenches, by which the other four
/// lie strictly on one side (positive: a separating plane exists).
fn best_separation(g: &Grasp) -> f64 {
    let (o, l) = grasp_frame(g);
    let w = primitive_wrenches(g, o, l);
    let mut best = f64::NEG_INFINITY;
    for a in 0..6 {
        for b in a + 1..6 {
            let n: Vector3<f64> = w[a].cross(&w[b]);
            if n.norm() < 1e-6 {
                continue;
            }
            let n = n.normalize();
            let d: Vec<f64> = (0..6)
                .filter(|&c| c != a && c != b)
                .map(|c| n.dot(&w[c].normalize()))
                .collect();
            let lo = d.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = d.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            best = best.max(lo.max(-hi));
        }
    }
    best
}

/// Whether the six cone edges fit in an open half-plane (the largest angular gap between
/// consecutive edge directions exceeds 180°).
fn edges_in_open_half_plane(g: &Grasp) -> bool {
    let mut t: Vec<f64> = g
        .cones()
        .iter()
        .flat_map(|c| {
            c.edges
                .map(|e| e.dir.y.atan2(e.dir.x).rem_euclid(std::f64::consts::TAU))
        })
        .collect();
    t.sort_by(f64::total_cmp);
    let mut gap = t[0] + std::f64::consts::TAU - t[5];
    for i in 0..5 {
        gap = gap.max(t[i + 1] - t[i]);
    }
    gap > std::f64::consts::PI
}

fn check(v: [f64; 13], kind_a: bool) {
    let g = grasp(v);
    assert_eq!(paper_test(&g).verdict, Verdict::ForceClosure);
    assert_eq!(wrench_test(&g).verdict, Verdict::None);
    assert!(
        best_separation(&g) > 0.2,
        "separation {}",
        best_separation(&g)
    );
    assert_eq!(edges_in_open_half_plane(&g), kind_a);
    // The exact predicate `agree` classifies by says the same.
    assert_eq!(!g.edges_span_plane(), kind_a);
}

#[test]
fn paper_passes_star_polygon_contacts_whose_cones_all_face_one_way() {
    // star-15578: three contacts on downward-facing edges of a star polygon, 45.2°.
    check(
        [
            -0.42636038158814205,
            0.6841437501922167,
            -0.04617135119989857,
            -0.9989335344898456,
            -0.46054995856219044,
            0.09557503748803683,
            -0.03167894296438715,
            -0.9994980963326839,
            -0.5251094938111829,
            0.3846665100650447,
            -0.23025929362377962,
            -0.9731293119107439,
            45.23446594493494,
        ],
        true,
    );
}

#[test]
fn paper_passes_free_contacts_whose_cones_all_face_one_way() {
    // free-101.
    check(
        [
            0.9616664329059275,
            0.563817477633016,
            0.7527703854502941,
            -0.6582831813049881,
            0.25086942638960896,
            0.7385584988005128,
            0.49117025489190647,
            -0.8710635916564414,
            0.9819631891957656,
            0.06541509525915745,
            0.5940740712996385,
            -0.8044103416848095,
            48.88170718670639,
        ],
        true,
    );
}

#[test]
fn paper_passes_star_polygon_cones_that_span_but_cannot_meet() {
    // star-117755.
    check(
        [
            -0.7575491779977017,
            0.4429037719204757,
            -0.21098699278556968,
            -0.977488868926548,
            -0.7629994028436853,
            -0.3547333928960844,
            0.598002377330839,
            -0.8014943273078511,
            -0.47394892945735406,
            -0.5742593287006501,
            0.8543079941056011,
            -0.519767112471792,
            54.82849849238791,
        ],
        false,
    );
}

#[test]
fn paper_passes_free_cones_that_span_but_cannot_meet() {
    // free-380.
    check(
        [
            0.5615759442220399,
            0.8799606916310619,
            0.9186166791137343,
            -0.39514984101484135,
            0.3854469956643579,
            0.8119818519484221,
            0.6178033528278991,
            0.7863326377778086,
            0.1458681437357494,
            0.7678650200030057,
            0.9161737385366746,
            0.4007813379085071,
            53.555520788292775,
        ],
        false,
    );
}
