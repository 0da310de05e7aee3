//! The paper's verdict is exact on the inputs as given: transformations that round
//! nothing give identical verdicts, even on degenerate grasps (coincident and collinear
//! contacts, equal normals, edges along the lines between contacts), and the regressions
//! of issue #15 stay fixed. The oracles are the exact wrench test and the critical
//! half-angle, never the paper's own code on another path.

mod common;

use common::*;
use nalgebra::{Point2, Vector2};
use trigrasp_core::{
    critical_half_angle_deg, paper_test, paper_verdict, paper_verdicts, wrench_test, Contact,
    Degenerate, Friction, Grasp, Polygon, Verdict,
};

/// Grasps in each invariance family (bounded: each test runs in well under a second).
const LATTICE_GRASPS: usize = 3_000;

/// None < Marginal < ForceClosure.
fn rank(v: Verdict) -> u8 {
    match v {
        Verdict::None => 0,
        Verdict::Marginal => 1,
        Verdict::ForceClosure => 2,
    }
}

/// Both lattice families, alternating.
fn lattice(seed: u64) -> Vec<Grasp> {
    let (mut s, t) = (Stream::new(seed), trapezoid());
    (0..2 * LATTICE_GRASPS)
        .map(|n| {
            if n % 2 == 0 {
                free_lattice(&mut s)
            } else {
                trapezoid_lattice(&mut s, &t)
            }
        })
        .collect()
}

/// Whether `x + d` is exact (the two-sum error is zero).
fn sum_is_exact(x: f64, d: f64) -> bool {
    let y = x + d;
    let (a, b) = (y - d, y - (y - d));
    (x - a) + (d - b) == 0.0
}

/// `g` with points and normals mapped (normals re-normalised by `Contact::new`).
fn map(
    g: &Grasp,
    p: impl Fn(Point2<f64>) -> Point2<f64>,
    n: impl Fn(Vector2<f64>) -> Vector2<f64>,
) -> Grasp {
    Grasp::new(
        g.contacts
            .map(|c| Contact::new(p(c.point), n(c.normal)).unwrap()),
        g.friction,
    )
}

/// `g` translated by `(d, −d)`, if that rounds no coordinate.
fn translated(g: &Grasp, d: f64) -> Option<Grasp> {
    let exact = g
        .contacts
        .iter()
        .all(|c| sum_is_exact(c.point.x, d) && sum_is_exact(c.point.y, -d));
    exact.then(|| map(g, |p| p + Vector2::new(d, -d), |n| n))
}

/// The paper's verdict, checked against the batch path on the way (bit for bit).
fn verdicts(grasps: &[Grasp]) -> Vec<Verdict> {
    let scalar: Vec<Verdict> = grasps.iter().map(paper_verdict).collect();
    let mut batch = vec![Verdict::None; grasps.len()];
    paper_verdicts(grasps, &mut batch);
    assert_eq!(batch, scalar, "batch = scalar");
    for (g, v) in grasps.iter().zip(&scalar) {
        assert_eq!(paper_test(g).verdict, *v, "trace = verdict on {g:?}");
    }
    scalar
}

/// Asserts that `t` (where defined) changes no paper verdict of the lattice grasps;
/// returns how many grasps it applied to.
fn invariant(name: &str, grasps: &[Grasp], t: impl Fn(&Grasp) -> Option<Grasp>) -> usize {
    let (before, after): (Vec<Grasp>, Vec<Grasp>) =
        grasps.iter().filter_map(|g| Some((*g, t(g)?))).unzip();
    let (a, b) = (verdicts(&before), verdicts(&after));
    let changed: Vec<_> = (0..a.len()).filter(|&n| a[n] != b[n]).collect();
    assert!(
        changed.is_empty(),
        "{name}: {} of {} verdicts changed, first {:?}: {:?} → {:?}",
        changed.len(),
        a.len(),
        before[changed[0]],
        a[changed[0]],
        b[changed[0]]
    );
    a.len()
}

#[test]
fn lattice_verdicts_survive_exact_translations() {
    let g = lattice(15);
    for d in [0.5, 1024.0, 2f64.powi(45)] {
        let n = invariant(&format!("translation {d}"), &g, |g| translated(g, d));
        // Every free-lattice grasp moves exactly, and some trapezoid ones.
        assert!(n >= LATTICE_GRASPS, "translation {d}: {n}");
    }
}

#[test]
fn lattice_verdicts_survive_scaling_by_powers_of_two() {
    let g = lattice(16);
    for k in [-30, -1, 3, 200] {
        let s = 2f64.powi(k);
        let n = invariant(&format!("scale 2^{k}"), &g, |g| {
            Some(map(g, |p| p * s, |n| n))
        });
        assert_eq!(n, g.len());
    }
}

#[test]
fn lattice_verdicts_survive_rotation_by_90_degrees_and_mirroring() {
    let g = lattice(17);
    let quarter = |v: Vector2<f64>| Vector2::new(-v.y, v.x);
    invariant("rotation by 90°", &g, |g| {
        Some(map(g, |p| Point2::from(quarter(p.coords)), quarter))
    });
    let mirror = |v: Vector2<f64>| Vector2::new(-v.x, v.y);
    invariant("mirror", &g, |g| {
        Some(map(g, |p| Point2::from(mirror(p.coords)), mirror))
    });
}

#[test]
fn lattice_verdicts_survive_every_finger_permutation() {
    let g = lattice(18);
    for perm in [[0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]] {
        invariant(&format!("permutation {perm:?}"), &g, |g| {
            Some(Grasp::new(perm.map(|i| g.contacts[i]), g.friction))
        });
    }
}

#[test]
fn lattice_verdicts_do_not_depend_on_the_polygon_orientation() {
    let t = trapezoid();
    let mut rev = t.vertices().to_vec();
    rev.reverse();
    let r = Polygon::new(rev).unwrap();
    let grasps: Vec<Grasp> = lattice(19).into_iter().skip(1).step_by(2).collect();
    invariant("reversed polygon", &grasps, |g| {
        let c = g.contacts.map(|c| r.contact_at_point(c.point).unwrap());
        Some(Grasp::new(c, g.friction))
    });
}

#[test]
fn three_identical_contacts_are_not_marginal() {
    // Issue #15: three forces in one cone of half-angle < 90° cannot balance, yet every
    // candidate point is the common contact, where Sgn(C_iB × n) = Sgn(0): not (4).
    for deg in [10.0, 45.0, 80.0] {
        let c = contact(1.0, 2.0, 0.6, 0.8);
        let g = Grasp::new([c; 3], friction(deg));
        let p = paper_test(&g);
        assert_eq!(p.verdict, Verdict::None, "{deg}°");
        assert_eq!(
            p.trace.degenerate,
            Some(Degenerate::CoincidentContacts(0, 1))
        );
        assert_eq!(wrench_test(&g).verdict, Verdict::None);
    }
}

#[test]
fn coincident_contacts_at_45_degrees_below_their_critical_angle_are_not_force_closure() {
    // Issue #15: two fingers at one point of the trapezoid's right leg, one on its left
    // leg, at 45°; the exact critical angle is 46.996°. The rounded candidate points
    // used to land strictly inside the third double cone.
    let t = trapezoid();
    // The literal construction's verdicts (docs/spec.md §2.3): `marginal` where the
    // coincident cones share the edge line the candidate lies on; mirror images alike.
    for (a, b, want) in [
        (7.0, 12.5, Verdict::None),
        (12.5, 7.0, Verdict::Marginal),
        (8.5, 14.0, Verdict::Marginal),
        (14.0, 8.5, Verdict::None),
    ] {
        let (ca, cb) = (t.contact_at_arc(a).unwrap(), t.contact_at_arc(b).unwrap());
        for g in [
            Grasp::new([ca, ca, cb], friction(45.0)),
            Grasp::new([ca, cb, ca], friction(45.0)),
            Grasp::new([cb, ca, ca], friction(45.0)),
        ] {
            let crit = critical_half_angle_deg(&g);
            approx::assert_abs_diff_eq!(crit, 46.996, epsilon = 1e-3);
            assert_ne!(wrench_test(&g).verdict, Verdict::ForceClosure);
            let p = paper_test(&g);
            assert_eq!(p.verdict, want, "{g:?}");
            if want == Verdict::Marginal {
                // The certificate lies on an edge line of the third cone.
                let c = p.trace.candidates.unwrap()[p.trace.certificate.unwrap()];
                assert!(c.signs.contains(&trigrasp_core::Sign::Zero), "{c:?}");
            }
            assert!(matches!(
                p.trace.degenerate,
                Some(Degenerate::CoincidentContacts(..))
            ));
        }
    }
}

#[test]
fn grasps_with_critical_angle_zero_agree_with_the_wrench_test_at_half_angle_1e_minus_200() {
    // Issue #15: at half-angle 1e-200 the two cone edges differ from the normal by
    // ~1e-200 rad; 1,047 of 20,000 such grasps whose critical angle is 0 used to get
    // paper = none. Bounded: 4,000 trapezoid grasps.
    let (t, mut s) = (trapezoid(), Stream::new(1_200));
    let f = Friction::from_half_angle_deg(1e-200).unwrap();
    let mut zero = 0;
    for _ in 0..4_000 {
        let g = Grasp::new(on_polygon(&mut s, &t, 10.0).contacts, f);
        if critical_half_angle_deg(&g) != 0.0 {
            continue;
        }
        zero += 1;
        assert_eq!(paper_verdict(&g), wrench_test(&g).verdict, "{g:?}");
    }
    assert!(zero > 100, "{zero}");
}

#[test]
fn random_grasps_translated_by_2_pow_45_disagree_only_as_documented() {
    // Translating by 2^45 rounds every coordinate to a multiple of 2^-7: grasps become
    // degenerate (coincident or collinear contacts) where the paper is silent. Wherever
    // the trace reports no degeneracy, every disagreement is the README's one kind
    // (paper = force closure, wrench = none); the paper never says less than the exact
    // test (issue #15: 5 trapezoid grasps were paper = none, wrench = force closure).
    let d = Vector2::repeat(2f64.powi(45));
    let mut s = Stream::new(45);
    let t = trapezoid();
    let (mut agree, mut documented, mut degenerate) = (0, 0, 0);
    for n in 0..40_000 {
        let g = if n % 2 == 0 {
            on_polygon(&mut s, &t, 10.0)
        } else {
            let deg = s.range(1.0, 60.0);
            free(&mut s, deg)
        };
        let g = map(&g, |p| p + d, |n| n);
        let (p, w) = (paper_test(&g), wrench_test(&g).verdict);
        assert!(rank(p.verdict) >= rank(w), "paper says less: {g:?}");
        if p.verdict == w {
            agree += 1;
        } else if p.trace.degenerate.is_some() {
            degenerate += 1;
        } else {
            assert_eq!(
                (p.verdict, w),
                (Verdict::ForceClosure, Verdict::None),
                "{g:?}"
            );
            documented += 1;
        }
    }
    assert!(
        agree > 39_000 && documented > 0,
        "{agree} {documented} {degenerate}"
    );
}
