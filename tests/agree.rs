//! The agreement study's lattice families: degenerate grasps, where the paper is silent.
//! The oracle is the exact wrench test (checked against rational arithmetic in
//! `tests/exact.rs`); these tests pin what the study says of the two methods there.

use trigrasp::campaign::agree::{agree, AgreeConfig, FamilyReport};
use trigrasp::grasps::Family;
use trigrasp::output::Progress;
use trigrasp_core::{wrench_test, Verdict};

/// Grasps per family: bounded so that the whole study runs in a few seconds.
const GRASPS: u64 = 20_000;

fn study() -> Vec<FamilyReport> {
    let config = AgreeConfig {
        grasps: GRASPS,
        examples: 50,
        ..AgreeConfig::default()
    };
    agree(&config, &Progress::hidden()).families
}

fn family(reports: &[FamilyReport], f: Family) -> &FamilyReport {
    reports.iter().find(|r| r.family == f).expect("family")
}

#[test]
fn the_lattice_families_are_degenerate_and_use_only_the_lattice_half_angles() {
    for f in [Family::TrapezoidLattice, Family::FreeLattice] {
        let (mut coincident, mut angles) = (0, std::collections::BTreeSet::new());
        for i in 0..2_000 {
            let g = f.grasp(1, i, 1.0, 60.0);
            let [a, b, c] = g.contacts.map(|c| c.point);
            coincident += u32::from(a == b || b == c || a == c);
            angles.insert(g.friction.half_angle_deg().to_bits());
        }
        let want: std::collections::BTreeSet<u64> =
            [10.0f64, 30.0, 45.0, 60.0].map(f64::to_bits).into();
        assert_eq!(angles, want, "{f:?}");
        assert!(
            coincident > 100,
            "{f:?}: {coincident} grasps with coincident contacts"
        );
    }
    // A range that holds no lattice angle gives its lower end.
    let g = Family::FreeLattice.grasp(1, 0, 11.0, 20.0);
    assert_eq!(g.friction.half_angle_deg(), 11.0);
}

#[test]
fn on_the_lattice_the_paper_says_less_than_the_exact_test_only_for_three_coincident_contacts() {
    let reports = study();
    for f in [Family::TrapezoidLattice, Family::FreeLattice] {
        let r = family(&reports, f);
        assert_eq!(r.grasps, GRASPS);
        assert!(
            r.disagreements > 0,
            "{f:?}: the lattice is meant to be hard"
        );
        for (kind, causes) in &r.causes_by_kind {
            let paper_says_less = kind == "paper=none,wrench=marginal"
                || kind == "paper=none,wrench=force_closure"
                || kind == "paper=marginal,wrench=force_closure";
            if paper_says_less {
                assert_eq!(
                    causes.keys().collect::<Vec<_>>(),
                    ["three_coincident_contacts"],
                    "{f:?} {kind}"
                );
            }
        }
        // Every kept example's exact verdict is the wrench test's, recomputed.
        for e in &r.examples {
            assert_eq!(wrench_test(&e.grasp).verdict, e.evaluation.wrench);
            assert_ne!(e.evaluation.paper, e.evaluation.wrench);
        }
        let total: u64 = r.causes.values().sum();
        assert_eq!(
            total, r.disagreements,
            "{f:?}: every disagreement has one cause"
        );
    }
}

#[test]
fn the_random_families_have_no_degenerate_cause() {
    let reports = study();
    for f in [
        Family::Trapezoid,
        Family::Convex,
        Family::Star,
        Family::Free,
    ] {
        let r = family(&reports, f);
        for cause in r.causes.keys() {
            assert!(
                cause == "edges_in_half_plane" || cause == "edges_span_plane",
                "{f:?}: {cause}"
            );
        }
        for kind in r.causes_by_kind.keys() {
            assert_eq!(kind, "paper=force_closure,wrench=none", "{f:?}");
        }
    }
    // The trapezoid lattice's disagreements are all marginal-vs-none at coincident
    // contacts (two cones sharing an edge line through their common point).
    let t = family(&reports, Family::TrapezoidLattice);
    assert_eq!(t.paper_force_closure, t.wrench_force_closure);
    assert!(t
        .examples
        .iter()
        .all(|e| e.evaluation.paper == Verdict::Marginal && e.evaluation.wrench == Verdict::None));
}
