//! The wrench batch path (`wrench_verdicts`) gives exactly the scalar verdicts
//! (`wrench_verdict`, whose signs are exact: per pair plane, filter then expansions).

mod common;

use common::*;
use nalgebra::Vector2;
use proptest::prelude::*;
use trigrasp_core::*;

fn batch(grasps: &[Grasp]) -> Vec<Verdict> {
    run_batch(grasps, wrench_verdicts)
}

/// Asserts batch = scalar on every grasp and returns the counts of the three verdicts.
fn assert_same(grasps: &[Grasp]) -> [usize; 3] {
    assert_batch_matches(grasps, wrench_verdicts, wrench_verdict)
}

#[test]
fn batch_matches_scalar_on_a_million_mixed_grasps() {
    let counts = assert_same(&mixed(78, 1_000_000));
    assert!(counts[0] > 100_000 && counts[2] > 100_000, "{counts:?}");
}

/// The trapezoid at many half-angles, from nearly frictionless to nearly 90°.
#[test]
fn batch_matches_scalar_on_the_trapezoid_at_many_half_angles() {
    let t = trapezoid();
    let mut s = Stream::new(6);
    for deg in [0.5, 1.0, 10.0, 30.0, 45.0, 60.0, 85.0, 89.9] {
        let grasps: Vec<_> = (0..20_000).map(|_| on_polygon(&mut s, &t, deg)).collect();
        let counts = assert_same(&grasps);
        assert!(counts[2] > 0 || deg < 1.0, "{deg}: {counts:?}");
    }
    let free: Vec<_> = (0..40_000)
        .map(|n| free(&mut s, [0.5, 89.9][n % 2]))
        .collect();
    assert_same(&free);
}

/// The degenerate lattices: collinear and coincident contacts, axis and diagonal
/// normals (exactly parallel and antiparallel edges, zero determinants, marginal
/// verdicts), where the filter must defer to the scalar test.
#[test]
fn batch_matches_scalar_on_the_degenerate_lattices() {
    let t = trapezoid();
    let mut s = Stream::new(7);
    let grasps: Vec<_> = (0..100_000)
        .map(|n| {
            if n % 2 == 0 {
                free_lattice(&mut s)
            } else {
                trapezoid_lattice(&mut s, &t)
            }
        })
        .collect();
    let counts = assert_same(&grasps);
    assert!(
        counts.iter().all(|&n| n > 1000),
        "every verdict occurs: {counts:?}"
    );
}

/// Far from the origin the torques are large and nearly cancel: the signs are still
/// those of the exact determinants in the user's frame. Beyond the documented range the
/// lanes decide nothing and the scalar test answers (at 1.5e308 the centroid overflows).
#[test]
fn batch_matches_scalar_far_from_the_origin_and_beyond_the_range() {
    let mut s = Stream::new(8);
    let t = trapezoid();
    for shift in [1e6, 1e12, -3e15, 1e99, 1e200, 1.5e308] {
        let grasps: Vec<_> = (0..4_000)
            .map(|n| {
                let g = if n % 2 == 0 {
                    on_polygon(&mut s, &t, 10.0)
                } else {
                    free_lattice(&mut s)
                };
                let c = g.contacts.map(|c| {
                    Contact::new(c.point + Vector2::new(shift, shift / 3.0), c.normal).unwrap()
                });
                Grasp::new(c, g.friction)
            })
            .collect();
        assert_same(&grasps);
    }
}

#[test]
fn batch_handles_every_length_and_the_hand_built_cases() {
    let g = mixed(4, 40);
    for n in 0..=g.len() {
        assert_same(&g[..n]);
    }
    let f = friction(10.0);
    let cases = [
        fig8a(),
        // Three contacts on one edge pushing the same way: none.
        Grasp::new(
            [
                contact(0.0, 0.0, 0.0, 1.0),
                contact(1.0, 0.0, 0.0, 1.0),
                contact(2.0, 0.0, 0.0, 1.0),
            ],
            f,
        ),
        // Three fingers at one point whose forces balance: marginal.
        Grasp::new(
            [
                contact(0.0, 0.0, 1.0, 0.0),
                contact(0.0, 0.0, -0.5, 3f64.sqrt() / 2.0),
                contact(0.0, 0.0, -0.5, -(3f64.sqrt()) / 2.0),
            ],
            f,
        ),
        // Antipodal contacts (force closure with friction), one of them doubled.
        Grasp::new(
            [
                contact(1.0, 0.0, 0.0, 1.0),
                contact(1.0, 0.0, 0.0, 1.0),
                contact(1.0, 2.0, 0.0, -1.0),
            ],
            f,
        ),
    ];
    assert_eq!(
        batch(&cases),
        [
            Verdict::ForceClosure,
            Verdict::None,
            Verdict::Marginal,
            Verdict::ForceClosure
        ]
    );
    assert_same(&cases);
}

#[test]
#[should_panic(expected = "one verdict per grasp")]
fn batch_refuses_an_output_of_another_length() {
    wrench_verdicts(&mixed(1, 3), &mut [Verdict::None; 2]);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Any batch of arbitrary grasps, any friction each.
    #[test]
    fn batch_equals_scalar_on_arbitrary_batches(
        grasps in prop::collection::vec(
            common::arb::grasp(),
            0..40,
        )
    ) {
        let out = batch(&grasps);
        for (g, v) in grasps.iter().zip(out) {
            prop_assert_eq!(v, wrench_verdict(g));
        }
    }
}

/// `wrench_force_closure` (the critical angle's probe: the lane filter on one grasp, the
/// exact signs of what it leaves undecided) says force closure exactly when
/// `wrench_verdict` does: at the grasps' own half-angles, and where it matters most,
/// within units in the last place of their critical angles (one or a few determinants
/// exactly or nearly zero), on random and lattice grasps.
#[test]
fn the_one_grasp_probe_is_the_scalar_force_closure() {
    let is_fc = |g: &Grasp| wrench_verdict(g) == Verdict::ForceClosure;
    let t = trapezoid();
    let mut s = Stream::new(8);
    let mut grasps = mixed(79, 200_000);
    grasps.extend((0..100_000).map(|n| {
        if n % 2 == 0 {
            free_lattice(&mut s)
        } else {
            trapezoid_lattice(&mut s, &t)
        }
    }));
    let mut fc = 0;
    for g in &grasps {
        assert_eq!(wrench_force_closure(g), is_fc(g), "{g:?}");
        fc += usize::from(is_fc(g));
    }
    assert!(fc > 30_000, "{fc}");
    // Near the critical angle c: c itself, the doubles around it, and c ± 1e-7°.
    let (mut near, mut both) = (0, [0, 0]);
    for g in grasps.iter().step_by(10) {
        let c = critical_half_angle_deg(g);
        if !(c > 1e-6 && c < 89.0) {
            continue;
        }
        let ulp = |k: i64| f64::from_bits((c.to_bits() as i64 + k) as u64);
        for a in [-3, -2, -1, 0, 1, 2, 3]
            .map(ulp)
            .into_iter()
            .chain([c - 1e-7, c + 1e-7])
        {
            let at = g.with_friction(friction(a));
            let v = is_fc(&at);
            assert_eq!(wrench_force_closure(&at), v, "{at:?}");
            both[usize::from(v)] += 1;
            near += 1;
        }
    }
    assert!(
        near > 100_000 && both.iter().all(|&n| n > 30_000),
        "{near} {both:?}"
    );
}
