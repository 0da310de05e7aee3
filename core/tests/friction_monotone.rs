//! More friction never loses force closure (wrench method), and the paper's method is
//! measured for the same property.

mod common;

use common::*;
use trigrasp_core::{paper_test, wrench_test, Verdict};

#[test]
fn wrench_force_closure_is_monotone_in_the_half_angle() {
    let mut s = Stream::new(11);
    let t = trapezoid();
    for i in 0..5_000 {
        let g = if i % 2 == 0 {
            on_polygon(&mut s, &t, 5.0)
        } else {
            free(&mut s, 5.0)
        };
        let mut was_fc = false;
        for deg in [5.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0, 80.0, 89.0] {
            let fc = wrench_test(&g.with_friction(friction(deg))).verdict == Verdict::ForceClosure;
            assert!(fc || !was_fc, "lost force closure at {deg}°: {g:?}");
            was_fc = fc;
        }
    }
}

#[test]
fn force_closure_fraction_grows_with_friction_on_the_trapezoid() {
    let mut s = Stream::new(12);
    let t = trapezoid();
    let grasps: Vec<_> = (0..4_000).map(|_| on_polygon(&mut s, &t, 10.0)).collect();
    let mut last = (0, 0);
    for deg in [2.0, 5.0, 10.0, 20.0, 40.0] {
        let count = |paper: bool| {
            grasps
                .iter()
                .filter(|g| {
                    let g = g.with_friction(friction(deg));
                    let v = if paper {
                        paper_test(&g).verdict
                    } else {
                        wrench_test(&g).verdict
                    };
                    v == Verdict::ForceClosure
                })
                .count()
        };
        let now = (count(true), count(false));
        assert!(
            now.0 >= last.0 && now.1 >= last.1,
            "{deg}°: {now:?} after {last:?}"
        );
        last = now;
    }
    assert!(last.1 > 1_000);
}
