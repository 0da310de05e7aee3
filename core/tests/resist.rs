//! The exact resistibility predicate against the exact force-closure test, on seeded
//! random grasps of the paper's trapezoid: a force-closure grasp resists every wrench and
//! has no escape; every other grasp has an escape that it provably does not resist.

mod common;

use common::{trapezoid, Stream};
use nalgebra::Vector3;
use trigrasp_core::{escape_wrench, resists, wrench_test, Friction, Grasp, Verdict};

#[test]
fn escapes_exist_exactly_for_grasps_that_are_not_force_closure() {
    let poly = trapezoid();
    let o = poly.centroid();
    let mut rng = Stream::new(42);
    let (mut fc, mut other) = (0, 0);
    for _ in 0..3000 {
        let contacts = [(); 3].map(|_| loop {
            if let Ok(c) = poly.contact_at_arc(rng.uniform() * poly.perimeter()) {
                break c;
            }
        });
        let f = Friction::from_half_angle_deg(rng.range(3.0, 30.0)).unwrap();
        let g = Grasp::new(contacts, f);
        let verdict = wrench_test(&g).verdict;
        let escape = escape_wrench(&g, o, 3.0);
        if verdict == Verdict::ForceClosure {
            fc += 1;
            assert_eq!(escape, None);
            for _ in 0..4 {
                let w = Vector3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                );
                assert!(resists(&g, o, 3.0, w));
            }
        } else {
            other += 1;
            let w = escape.expect("a grasp that is not force closure has an escape");
            assert!(!resists(&g, o, 3.0, w));
        }
    }
    assert!(fc > 100 && other > 100, "fc {fc}, other {other}");
}

#[test]
fn free_contacts_have_an_escape_unless_force_closure() {
    for g in common::mixed(9, 2000) {
        let (o, l) = trigrasp_core::grasp_frame(&g);
        let fc = wrench_test(&g).verdict == Verdict::ForceClosure;
        match escape_wrench(&g, o, l) {
            None => assert!(fc, "{g:?}"),
            Some(w) => {
                assert!(!fc, "{g:?}");
                assert!(!resists(&g, o, l, w));
            }
        }
    }
}
