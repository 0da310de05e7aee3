//! The batch path (`paper_verdicts`) and the scalar test's filtered first stage
//! (`paper_verdict`) give exactly the verdicts of the exact steps alone
//! (`paper_verdict_unfiltered`).

mod common;

use common::*;
use nalgebra::{Point2, Vector2};
use proptest::prelude::*;
use trigrasp_core::*;

fn batch(grasps: &[Grasp]) -> Vec<Verdict> {
    run_batch(grasps, paper_verdicts)
}

/// Asserts batch = scalar = the exact steps alone on every grasp (the scalar test's
/// filtered first stage and the batch path against `paper_verdict_unfiltered`, which uses
/// no filter) and returns the counts of the three verdicts.
fn assert_same(grasps: &[Grasp]) -> [usize; 3] {
    for g in grasps {
        assert_eq!(paper_verdict(g), paper_verdict_unfiltered(g), "{g:?}");
    }
    assert_batch_matches(grasps, paper_verdicts, paper_verdict_unfiltered)
}

#[test]
fn batch_matches_scalar_on_a_million_mixed_grasps() {
    let counts = assert_same(&mixed(77, 1_000_000));
    assert!(counts[0] > 100_000 && counts[2] > 100_000, "{counts:?}");
}

/// Other half-angles trim differently (H empties fewer cones as friction grows).
#[test]
fn batch_matches_scalar_on_the_trapezoid_at_many_half_angles() {
    let t = trapezoid();
    let mut s = Stream::new(5);
    for deg in [0.5, 5.0, 10.0, 29.9, 30.0, 45.0, 60.0, 80.0, 89.9] {
        let grasps: Vec<_> = (0..20_000).map(|_| on_polygon(&mut s, &t, deg)).collect();
        assert_same(&grasps);
    }
}

/// Contacts on a coarse grid of a square and an L: exactly parallel edges, collinear
/// contacts, candidate points exactly on cone edges and marginal verdicts, where the
/// lane filters cannot decide and the scalar code must.
#[test]
fn batch_matches_scalar_on_degenerate_grid_grasps() {
    let square = Polygon::new(vec![
        Point2::new(0.0, 0.0),
        Point2::new(4.0, 0.0),
        Point2::new(4.0, 4.0),
        Point2::new(0.0, 4.0),
    ])
    .unwrap();
    let l_shape = Polygon::new(vec![
        Point2::new(0.0, 0.0),
        Point2::new(4.0, 0.0),
        Point2::new(4.0, 2.0),
        Point2::new(2.0, 2.0),
        Point2::new(2.0, 4.0),
        Point2::new(0.0, 4.0),
    ])
    .unwrap();
    let mut counts = [0; 3];
    for polygon in [&square, &l_shape] {
        let sites: Vec<Contact> = (0..64)
            .filter_map(|i| polygon.contact_at_arc(f64::from(i) * 0.25 + 0.125).ok())
            .chain((1..16).filter_map(|i| polygon.contact_at_arc(f64::from(i)).ok()))
            .collect();
        for deg in [10.0, 26.565_051_177_077_99, 45.0] {
            let f = friction(deg);
            let mut grasps = Vec::new();
            for (a, ca) in sites.iter().enumerate().step_by(3) {
                for (b, cb) in sites.iter().enumerate().skip(a + 1) {
                    for cc in sites.iter().skip(b + 1).step_by(2) {
                        grasps.push(Grasp::new([*ca, *cb, *cc], f));
                    }
                }
            }
            let c = assert_same(&grasps);
            (0..3).for_each(|v| counts[v] += c[v]);
        }
    }
    assert!(
        counts.iter().all(|&n| n > 100),
        "every verdict occurs: {counts:?}"
    );
}

/// Contacts on a small integer lattice (collinear triples, axis-aligned and diagonal
/// normals, exactly parallel and antiparallel edges, trimmed edges along the axes): the
/// exactly degenerate cases, where the lanes must defer to the scalar code correctly.
#[test]
fn batch_matches_scalar_on_lattice_grasps() {
    let normals: Vec<Vector2<f64>> = (0..8)
        .map(|k| {
            let a = f64::from(k) * std::f64::consts::FRAC_PI_4;
            Vector2::new(a.cos(), a.sin())
        })
        .chain([Vector2::x(), Vector2::y(), -Vector2::x(), -Vector2::y()])
        .collect();
    let points = [
        (0.0, 0.0),
        (1.0, 0.0),
        (2.0, 0.0),
        (0.0, 1.0),
        (1.0, 1.0),
        (0.0, 2.0),
    ]
    .map(|(x, y)| Point2::new(x, y));
    let mut counts = [0; 3];
    for deg in [30.0, 45.0, 60.0] {
        let f = friction(deg);
        let mut grasps = Vec::new();
        for (a, pa) in points.iter().enumerate() {
            for (b, pb) in points.iter().enumerate().filter(|&(b, _)| b != a) {
                for pc in points.iter().enumerate().filter(|&(c, _)| c != a && c != b) {
                    for na in &normals {
                        for nb in &normals {
                            for nc in &normals {
                                let c = |p: &Point2<f64>, n: &Vector2<f64>| {
                                    Contact::new(*p, *n).unwrap()
                                };
                                grasps.push(Grasp::new([c(pa, na), c(pb, nb), c(pc.1, nc)], f));
                            }
                        }
                    }
                }
            }
        }
        let c = assert_same(&grasps);
        (0..3).for_each(|v| counts[v] += c[v]);
    }
    assert!(
        counts.iter().all(|&n| n > 1000),
        "every verdict occurs: {counts:?}"
    );
}

#[test]
fn batch_handles_every_length_and_the_hand_built_cases() {
    let g = mixed(3, 40);
    for n in 0..g.len() {
        assert_same(&g[..n]);
    }
    let f = friction(10.0);
    let cases = [
        fig8a(),
        // Three contacts on one edge pushing the same way.
        Grasp::new(
            [
                contact(0.0, 0.0, 0.0, 1.0),
                contact(1.0, 0.0, 0.0, 1.0),
                contact(2.0, 0.0, 0.0, 1.0),
            ],
            f,
        ),
        // Antipodal contacts with the third on the line between them: marginal.
        Grasp::new(
            [
                contact(0.0, 0.0, 0.0, 1.0),
                contact(0.0, 2.0, 0.0, -1.0),
                contact(1.0, 1.0, -1.0, 0.0),
            ],
            f,
        ),
        // Coincident contacts.
        Grasp::new(
            [
                contact(1.0, 0.0, 0.0, 1.0),
                contact(1.0, 0.0, 0.0, 1.0),
                contact(1.0, 2.0, 0.0, -1.0),
            ],
            f,
        ),
    ];
    assert_same(&cases);
}

#[test]
#[should_panic(expected = "one verdict per grasp")]
fn batch_refuses_an_output_of_another_length() {
    paper_verdicts(&mixed(1, 3), &mut [Verdict::None; 2]);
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
            prop_assert_eq!(v, paper_verdict_unfiltered(g));
            prop_assert_eq!(paper_verdict(g), v);
        }
    }
}

/// Regression: a candidate point with one decided and one undecided sign was taken for
/// (6) (the undecided sign read as "not positive"); this trapezoid grasp at 30° is none.
#[test]
fn an_undecided_sign_never_makes_a_candidate_satisfy_6() {
    let g = Grasp::new(
        [
            contact(3.141072923213035, 0.0, -0.0, 1.0),
            contact(
                0.20861287314647559,
                0.3613280954026168,
                0.8660254037844387,
                -0.5,
            ),
            contact(0.16033056103861576, 0.0, -0.0, 1.0),
        ],
        friction(30.0),
    );
    assert_eq!(paper_verdict(&g), Verdict::None);
    assert_eq!(batch(&[g]), [Verdict::None]);
}
