//! Property tests (proptest) over arbitrary grasps and vertex lists.

mod common;

use nalgebra::Point2;
use proptest::prelude::*;
use trigrasp_core::{dispose, paper_test, wrench_test, Grasp, Polygon, Verdict};

use common::arb::grasp as arb_grasp;

proptest! {
    #![proptest_config(ProptestConfig { cases: 4096, ..ProptestConfig::default() })]

    /// The paper's method never misses a force-closure grasp: its disagreements with the
    /// exact test are all false positives (see `paper_disagreements.rs`).
    #[test]
    fn wrench_force_closure_implies_paper_force_closure(g in arb_grasp()) {
        if wrench_test(&g).verdict == Verdict::ForceClosure {
            prop_assert_eq!(paper_test(&g).verdict, Verdict::ForceClosure);
        }
    }

    #[test]
    fn verdicts_do_not_depend_on_finger_order(g in arb_grasp(), r in 0usize..6) {
        let perms = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
        let p = Grasp::new(perms[r].map(|i| g.contacts[i]), g.friction);
        prop_assert_eq!(wrench_test(&p).verdict, wrench_test(&g).verdict);
        prop_assert_eq!(paper_test(&p).verdict, paper_test(&g).verdict);
    }

    #[test]
    fn wrench_margin_sign_matches_the_verdict(g in arb_grasp()) {
        let w = wrench_test(&g);
        match w.verdict {
            Verdict::ForceClosure => prop_assert!(w.margin > 0.0),
            Verdict::Marginal => prop_assert!(w.margin.abs() < 1e-12),
            Verdict::None => prop_assert!(w.margin <= 0.0),
        }
    }

    /// Disposition H settles, and every edge it moves stays inside its original cone.
    #[test]
    fn disposition_settles_and_only_shrinks_cones(g in arb_grasp()) {
        let before = g.cones();
        let d = dispose(before);
        prop_assert!(d.converged);
        for (cone, orig) in d.cones.iter().zip(before) {
            for e in cone.edges {
                let tol = 1e-12;
                prop_assert!(orig.edges[0].dir.perp(&e.dir) >= -tol && e.dir.perp(&orig.edges[1].dir) >= -tol);
            }
        }
    }

    /// The paper's certificate really satisfies the inequality its verdict claims.
    #[test]
    fn the_certificate_satisfies_its_inequality(g in arb_grasp()) {
        let out = paper_test(&g);
        match (out.verdict, out.trace.certificate, out.trace.candidates) {
            (Verdict::ForceClosure, Some(i), Some(c)) => prop_assert!(c[i].satisfies_6()),
            (Verdict::Marginal, Some(i), Some(c)) => prop_assert!(c[i].satisfies_4() && !c.iter().any(|x| x.satisfies_6())),
            (Verdict::None, None, c) => prop_assert!(c.is_none_or(|c| !c.iter().any(|x| x.satisfies_4()))),
            other => prop_assert!(false, "inconsistent trace {:?}", other),
        }
    }

    /// Validation never panics, whatever the numbers, and accepted polygons are
    /// counter-clockwise with positive area.
    #[test]
    fn polygon_validation_never_panics(v in proptest::collection::vec(
        (prop_oneof![-10.0..10.0f64, Just(f64::NAN), Just(f64::INFINITY), Just(1e300), Just(0.0)],
         prop_oneof![-10.0..10.0f64, Just(-0.0), Just(1e-300)]), 0..12)) {
        let pts: Vec<_> = v.iter().map(|&(x, y)| Point2::new(x, y)).collect();
        if let Ok(p) = Polygon::new(pts) {
            prop_assert!(p.area() > 0.0);
            prop_assert!(p.perimeter() > 0.0);
        }
    }

    /// Sampled contacts lie on the boundary, never at a vertex, with a unit normal.
    #[test]
    fn arc_contacts_are_on_the_boundary(s in 0.0..1.0f64) {
        let t = common::trapezoid();
        if let Ok(c) = t.contact_at_arc(s * t.perimeter()) {
            let again = t.contact_at_point(c.point).unwrap();
            prop_assert!((again.normal - c.normal).norm() < 1e-12);
            prop_assert!((c.normal.norm() - 1.0).abs() < 1e-15);
        }
    }
}
