//! The paper's own example and hand-built grasps with known answers.

mod common;

use common::*;
use trigrasp_core::{paper_test, wrench_test, CandidatePoint, Grasp, Verdict};

#[test]
fn fig8a_is_force_closure_by_both_methods() {
    let g = fig8a();
    let p = paper_test(&g);
    assert_eq!(p.verdict, Verdict::ForceClosure);
    let c = p.trace.candidates.unwrap()[p.trace.certificate.unwrap()];
    assert!(matches!(c.point, CandidatePoint::At(_)));
    assert_eq!(wrench_test(&g).verdict, Verdict::ForceClosure);
}

#[test]
fn fig8a_point_a_is_where_the_bottom_cone_edges_cross() {
    // docs/spec.md §1: A = (3.0, 8.5) is where the 80° and 100° edge lines from (1.5, 0)
    // and (4.5, 0) meet.
    let p = paper_test(&fig8a());
    let found = p.trace.candidates.unwrap().iter().any(|c| match c.point {
        CandidatePoint::At(b) => (b.x - 3.0).abs() < 1e-9 && (b.y - 8.5).abs() < 0.01,
        _ => false,
    });
    assert!(found);
}

#[test]
fn three_contacts_pushing_the_same_way_are_not_in_equilibrium() {
    let g = Grasp::new(
        [
            contact(0.0, 0.0, 0.0, 1.0),
            contact(1.0, 0.0, 0.0, 1.0),
            contact(2.0, 0.0, 0.0, 1.0),
        ],
        friction(30.0),
    );
    assert_eq!(paper_test(&g).verdict, Verdict::None);
    assert_eq!(wrench_test(&g).verdict, Verdict::None);
}

#[test]
fn antipodal_pair_with_a_third_finger_is_force_closure() {
    // Nguyen: two antipodal contacts with friction already close; a third adds nothing
    // that could break it.
    let g = Grasp::new(
        [
            contact(0.0, 0.0, 0.0, 1.0),
            contact(0.0, 1.0, 0.0, -1.0),
            contact(0.5, 0.5, -1.0, 0.0),
        ],
        friction(10.0),
    );
    assert_eq!(paper_test(&g).verdict, Verdict::ForceClosure);
    assert_eq!(wrench_test(&g).verdict, Verdict::ForceClosure);
}

#[test]
fn three_fingers_at_one_point_are_marginal_by_the_wrench_test() {
    // Forces at one point can balance (the cones span the plane) but no torque can be
    // resisted: equilibrium, not force closure.
    let g = Grasp::new(
        [
            contact(0.0, 0.0, 1.0, 0.0),
            contact(0.0, 0.0, -0.5, 3f64.sqrt() / 2.0),
            contact(0.0, 0.0, -0.5, -(3f64.sqrt()) / 2.0),
        ],
        friction(10.0),
    );
    assert_eq!(wrench_test(&g).verdict, Verdict::Marginal);
    assert_ne!(paper_test(&g).verdict, Verdict::ForceClosure);
}

#[test]
fn trapezoid_force_closure_fraction_matches_the_paper() {
    // The paper: 1,394 of 10,000 at half-angle 10°. 20,000 grasps here: s.e. ≈ 0.0025.
    let t = trapezoid();
    let mut s = Stream::new(2003);
    let n = 20_000;
    let (mut paper, mut wrench) = (0, 0);
    for _ in 0..n {
        let g = on_polygon(&mut s, &t, 10.0);
        paper += (paper_test(&g).verdict == Verdict::ForceClosure) as u32;
        wrench += (wrench_test(&g).verdict == Verdict::ForceClosure) as u32;
    }
    let f = paper as f64 / n as f64;
    let se = (0.1394f64 * 0.8606 / n as f64).sqrt();
    assert!((f - 0.1394).abs() < 4.0 * se, "fraction {f}");
    assert_eq!(paper, wrench, "the trapezoid shows no disagreement");
}
