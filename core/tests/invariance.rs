//! Verdicts do not depend on where the grasp is, how it is turned or scaled, or how the
//! fingers are numbered.

mod common;

use common::*;
use nalgebra::{Point2, Rotation2, Vector2};
use trigrasp_core::{paper_test, wrench_test, Contact, Grasp, Polygon, Verdict};

const GRASPS: usize = 20_000;

fn verdicts(g: &Grasp) -> (Verdict, Verdict) {
    (paper_test(g).verdict, wrench_test(g).verdict)
}

fn map(
    g: &Grasp,
    f: impl Fn(Point2<f64>) -> Point2<f64>,
    r: impl Fn(Vector2<f64>) -> Vector2<f64>,
) -> Grasp {
    let c = g
        .contacts
        .map(|c| Contact::new(f(c.point), r(c.normal)).unwrap());
    Grasp::new(c, g.friction)
}

/// A grasp whose verdicts changed: the grasp, (paper, wrench) before, and after.
type Change = (Grasp, (Verdict, Verdict), (Verdict, Verdict));

/// Counts grasps whose verdicts change under `t`; near-boundary grasps (wrench margin
/// below 1e-9) may legitimately change with the rounding of the moved inputs.
fn changed(t: impl Fn(&Grasp) -> Grasp) -> Vec<Change> {
    mixed(42, GRASPS)
        .into_iter()
        .filter(|g| wrench_test(g).margin.abs() > 1e-9)
        .filter_map(|g| {
            let (a, b) = (verdicts(&g), verdicts(&t(&g)));
            (a != b).then_some((g, a, b))
        })
        .collect()
}

#[test]
fn verdicts_survive_translation_by_1e6() {
    let d = Vector2::new(1e6, -1e6);
    assert_eq!(changed(|g| map(g, |p| p + d, |n| n)), vec![]);
}

#[test]
fn verdicts_survive_rotation() {
    let r = Rotation2::new(0.7);
    assert_eq!(changed(|g| map(g, |p| r * p, |n| r * n)), vec![]);
}

#[test]
fn verdicts_survive_scaling_by_1e_minus_3_and_1e3() {
    for s in [1e-3, 1e3] {
        assert_eq!(changed(|g| map(g, |p| p * s, |n| n)), vec![], "scale {s}");
    }
}

#[test]
fn verdicts_survive_every_permutation_of_the_fingers() {
    for perm in [[0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]] {
        let got = changed(|g| Grasp::new(perm.map(|i| g.contacts[i]), g.friction));
        assert_eq!(got, vec![], "permutation {perm:?}");
    }
}

#[test]
fn reversing_the_polygon_gives_the_same_contacts_and_verdicts() {
    let t = trapezoid();
    let mut rev = t.vertices().to_vec();
    rev.reverse();
    let r = Polygon::new(rev).unwrap();
    assert_eq!(r.vertices().len(), 4);
    assert_eq!(r.area(), t.area());
    let mut s = Stream::new(9);
    for _ in 0..2_000 {
        let g = on_polygon(&mut s, &t, 10.0);
        let c = g.contacts.map(|c| r.contact_at_point(c.point).unwrap());
        for (a, b) in c.iter().zip(g.contacts) {
            assert!((a.normal - b.normal).norm() < 1e-15);
        }
        assert_eq!(verdicts(&Grasp::new(c, g.friction)), verdicts(&g));
    }
}

#[test]
fn wrench_margin_is_invariant_under_similarity() {
    let r = Rotation2::new(-1.3);
    for g in mixed(5, 2_000) {
        let m = wrench_test(&g).margin;
        let moved = map(&g, |p| (r * p) * 250.0 + Vector2::new(3e4, 7.0), |n| r * n);
        approx::assert_abs_diff_eq!(wrench_test(&moved).margin, m, epsilon = 1e-9);
    }
}
