//! Numerical edge cases, each decided and pinned: the verdict is right or `marginal`,
//! never a confident wrong answer, or the input is refused with a typed error.

use nalgebra::{Point2, Vector2};
use trigrasp_core::{
    check_grasp_range, critical_half_angle_deg, critical_half_angle_deg_reference, paper_measure,
    paper_test, wrench_test, wrench_verdict, wrench_verdicts, CandidatePoint, Contact, Friction,
    Grasp, GraspRangeError, Polygon, PolygonError, Verdict, MAX_CANDIDATE_COORDINATE,
    MAX_PROBED_HALF_ANGLE_DEG,
};

const H: f64 = 2.598076211353316;

fn c(x: f64, y: f64, nx: f64, ny: f64) -> Contact {
    Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap()
}

fn deg(d: f64) -> Friction {
    Friction::from_half_angle_deg(d).unwrap()
}

fn fig8a() -> Grasp {
    Grasp::new(
        [
            c(1.5, 0.0, 0.0, 1.0),
            c(4.5, 0.0, 0.0, 1.0),
            c(3.0, H, 0.0, -1.0),
        ],
        deg(10.0),
    )
}

fn verdicts(g: &Grasp) -> (Verdict, Verdict) {
    (paper_test(g).verdict, wrench_test(g).verdict)
}

fn scaled(g: &Grasp, k: i32) -> Grasp {
    let s = 2f64.powi(k);
    Grasp::new(
        g.contacts.map(|c| Contact {
            point: c.point * s,
            normal: c.normal,
        }),
        g.friction,
    )
}

/// Grasps on the paper's trapezoid, deterministic.
fn trapezoid_grasps(n: usize) -> Vec<Grasp> {
    let t = trigrasp_core::paper_trapezoid();
    let mut out = Vec::new();
    let mut s = 0.1234_f64;
    while out.len() < n {
        let mut arc = || {
            s = (s * 7.31 + 0.377).fract();
            s * t.perimeter()
        };
        let (a, b, d) = (arc(), arc(), arc());
        if let (Ok(a), Ok(b), Ok(d)) = (
            t.contact_at_arc(a),
            t.contact_at_arc(b),
            t.contact_at_arc(d),
        ) {
            out.push(Grasp::new([a, b, d], deg(5.0 + out.len() as f64 % 50.0)));
        }
    }
    out
}

#[test]
fn scenes_scaled_by_powers_of_two_up_to_1e_pm99_get_identical_verdicts() {
    for g in trapezoid_grasps(500) {
        if check_grasp_range(&g).is_err() {
            continue;
        }
        let v = verdicts(&g);
        for k in [-320, -100, -1, 1, 100, 320] {
            let s = scaled(&g, k);
            assert!(check_grasp_range(&s).is_ok(), "2^{k}");
            assert_eq!(verdicts(&s), v, "scaled by 2^{k}: {g:?}");
        }
    }
}

#[test]
fn coordinates_near_1e150_are_refused_with_a_typed_error() {
    let p = |x, y| Point2::new(x, y);
    assert_eq!(
        Polygon::new(vec![p(0.0, 0.0), p(1e150, 0.0), p(0.0, 1e150)]),
        Err(PolygonError::CoordinateOutOfRange { index: 1 })
    );
    let far = scaled(&fig8a(), 500);
    assert_eq!(
        check_grasp_range(&far),
        Err(GraspRangeError::CoordinateOutOfRange { finger: 0 })
    );
}

#[test]
fn subnormal_scenes_are_refused_but_subnormal_coordinates_in_a_normal_scene_are_fine() {
    let p = |x, y| Point2::new(x, y);
    assert!(matches!(
        Polygon::new(vec![p(0.0, 0.0), p(1e-310, 0.0), p(0.0, 1e-310)]),
        Err(PolygonError::TooSmall { .. })
    ));
    assert!(matches!(
        Polygon::new(vec![p(0.0, 0.0), p(1e-150, 0.0), p(0.0, 1e-150)]),
        Err(PolygonError::TooSmall { .. })
    ));
    let tri = Polygon::new(vec![p(0.0, 0.0), p(1.0, 5e-324), p(0.0, 1.0)]).unwrap();
    assert!(tri.area() > 0.49);
    // Fig. 8(a) with a subnormal nudge of one contact: still force closure.
    let mut g = fig8a();
    g.contacts[0].point.y = 5e-324;
    assert_eq!(verdicts(&g), (Verdict::ForceClosure, Verdict::ForceClosure));
    let tiny = scaled(&fig8a(), -500);
    assert!(matches!(
        check_grasp_range(&tiny),
        Err(GraspRangeError::TooSmall { .. })
    ));
}

#[test]
fn nearly_coincident_contacts_keep_a_robust_verdict_or_are_refused() {
    // Two fingers 1e-6 apart under the third (aspect 2.6e6 < 1e8): a perturbation of
    // the antipodal grasp along x = 3, still closure.
    let mut g = fig8a();
    g.contacts[0] = c(3.0, 0.0, 0.0, 1.0);
    g.contacts[1] = c(3.0 + 1e-6, 0.0, 0.0, 1.0);
    assert!(check_grasp_range(&g).is_ok());
    assert_eq!(wrench_test(&g).verdict, Verdict::ForceClosure);
    // 1e-12 apart: below the spread / MAX_ASPECT_RATIO, refused with a typed error.
    g.contacts[1] = c(3.0 + 1e-12, 0.0, 0.0, 1.0);
    assert!(matches!(
        check_grasp_range(&g),
        Err(GraspRangeError::NearlyCoincident {
            first: 0,
            second: 1,
            ..
        })
    ));
}

#[test]
fn exactly_coincident_contacts_are_an_antipodal_pair() {
    // Two fingers at (1.5, 0) and one at (1.5, H) above it: the antipodal two-finger
    // grasp along x = 1.5, force closure with any friction.
    let g = Grasp::new(
        [
            c(1.5, 0.0, 0.0, 1.0),
            c(1.5, 0.0, 0.0, 1.0),
            c(1.5, H, 0.0, -1.0),
        ],
        deg(10.0),
    );
    assert!(check_grasp_range(&g).is_ok());
    let (paper, wrench) = verdicts(&g);
    assert_eq!(wrench, Verdict::ForceClosure);
    // The paper's method wants three distinct force lines; it must not claim more
    // than the exact test (it may say less).
    assert!(paper != Verdict::ForceClosure || wrench == Verdict::ForceClosure);
}

#[test]
fn all_three_contacts_coincident_is_never_force_closure() {
    let g = Grasp::new(
        [
            c(0.1, 0.3, 0.0, 1.0),
            c(0.1, 0.3, -0.866, -0.5),
            c(0.1, 0.3, 0.866, -0.5),
        ],
        deg(10.0),
    );
    let (paper, wrench) = verdicts(&g);
    assert_ne!(wrench, Verdict::ForceClosure);
    assert_ne!(paper, Verdict::ForceClosure);
}

#[test]
fn exactly_parallel_cone_edges_give_a_point_at_infinity_and_the_right_verdict() {
    // Fig. 8(a): contacts 1 and 2 have equal normals, so their edges are exactly
    // parallel and two of the 12 candidates are points at infinity.
    let out = paper_test(&fig8a());
    let parallel = out
        .trace
        .candidates
        .unwrap()
        .iter()
        .filter(|c| c.point == trigrasp_core::CandidatePoint::Parallel)
        .count();
    assert!(parallel >= 2);
    assert_eq!(out.verdict, Verdict::ForceClosure);
}

#[test]
fn nearly_parallel_cone_edges_keep_the_verdict() {
    for tilt in [1e-15, 1e-100, 1e-200, 1e-300, 5e-324] {
        let mut g = fig8a();
        g.contacts[1] = c(4.5, 0.0, tilt, 1.0);
        assert_eq!(
            verdicts(&g),
            (Verdict::ForceClosure, Verdict::ForceClosure),
            "tilt {tilt}"
        );
    }
}

#[test]
fn crossings_beyond_the_doubles_are_drawn_at_max_candidate_coordinate() {
    // Fig. 8(a) turned on its side, with cones of 1e-300° and 1e-305°: the upper
    // contact's normal is tilted by 1e-10 of the cone's sine, so its edges and the lower
    // contact's cross 1e312 and more away, beyond the doubles. The crossing is drawn on its
    // line at MAX_CANDIDATE_COORDINATE, so the trace and α stay finite.
    for a in [1e-300f64, 1e-305] {
        let tilt = a.to_radians().sin() * 1e-10;
        let g = Grasp::new(
            [
                c(0.0, 1.5, 1.0, 0.0),
                c(0.0, 4.5, 1.0, tilt),
                c(H, 3.0, -1.0, 0.0),
            ],
            deg(a),
        );
        assert!(check_grasp_range(&g).is_ok());
        let out = paper_test(&g);
        assert_eq!(out.verdict, Verdict::ForceClosure, "{a}°");
        let mut far = 0.0f64;
        for cand in out.trace.candidates.unwrap() {
            if let CandidatePoint::At(p) = cand.point {
                assert!(p.x.is_finite() && p.y.is_finite(), "{a}°: {p:?}");
                far = far.max(p.coords.amax());
            }
        }
        assert!((MAX_CANDIDATE_COORDINATE..=2.0 * MAX_CANDIDATE_COORDINATE).contains(&far));
        let alpha = paper_measure(&g, &out).alpha_deg;
        assert!(alpha.is_finite() && alpha >= 0.0, "{a}°: α {alpha}");
    }
}

#[test]
fn three_contacts_on_one_edge_pushing_the_same_way_are_not_in_equilibrium() {
    let g = Grasp::new(
        [
            c(1.0, 0.0, 0.0, 1.0),
            c(2.0, 0.0, 0.0, 1.0),
            c(3.0, 0.0, 0.0, 1.0),
        ],
        deg(40.0),
    );
    assert_eq!(verdicts(&g), (Verdict::None, Verdict::None));
}

#[test]
fn antipodal_contacts_with_a_third_on_their_line_are_force_closure() {
    // Antipodal contacts on the parallel sides at x = 1.5, normals along the line joining
    // them: by Nguyen's two-finger condition (the segment lies strictly inside both cones)
    // the pair alone is force closure for any friction, and a third finger on that line
    // cannot undo it. Both methods must say so, exactly, though every normal force has
    // zero lever arm about the line.
    for (third, d) in [((1.5, 1.0, 0.0, 1.0), 10.0), ((1.5, 1.0, 0.0, -1.0), 1e-6)] {
        let g = Grasp::new(
            [
                c(1.5, 0.0, 0.0, 1.0),
                c(1.5, H, 0.0, -1.0),
                c(third.0, third.1, third.2, third.3),
            ],
            deg(d),
        );
        assert_eq!(
            verdicts(&g),
            (Verdict::ForceClosure, Verdict::ForceClosure),
            "{d}°"
        );
    }
}

#[test]
fn an_exactly_marginal_grasp_from_exact_values_is_marginal() {
    // Two fingers whose joining segment lies exactly on an edge of both cones (Nguyen's
    // condition on its boundary): A at the origin pushing up, B at A + 2·e (e = A's first
    // cone edge as computed, so 2·e is exact) pushing down, whose first edge is exactly
    // −e. The forces e and −e along AB balance and nothing else does: equilibrium, not
    // force closure. The third finger duplicates A. Both methods: exactly marginal.
    for d in [10.0, 30.0, 45.0] {
        let a = c(0.0, 0.0, 0.0, 1.0);
        let e = Grasp::new([a, a, a], deg(d)).cones()[0].edges[0].dir;
        let b = c(2.0 * e.x, 2.0 * e.y, 0.0, -1.0);
        let g = Grasp::new([a, b, a], deg(d));
        assert_eq!(verdicts(&g), (Verdict::Marginal, Verdict::Marginal), "{d}°");
        assert_eq!(wrench_test(&g).margin, 0.0, "{d}°");
    }
}

#[test]
fn half_angles_within_1e_9_of_the_bounds() {
    assert!(Friction::from_half_angle_deg(0.0).is_err());
    assert!(Friction::from_half_angle_deg(90.0).is_err());
    let lo = deg(1e-9);
    let hi = deg(90.0 - 1e-9);
    // Fig. 8(a) closes with any friction: its normals alone balance.
    assert_eq!(
        verdicts(&fig8a().with_friction(lo)),
        (Verdict::ForceClosure, Verdict::ForceClosure)
    );
    assert_eq!(critical_half_angle_deg(&fig8a()), 0.0);
    // Three pushes from one side never close, however wide the cones.
    let g = Grasp::new(
        [
            c(1.0, 0.0, 0.0, 1.0),
            c(2.0, 0.0, 0.0, 1.0),
            c(3.0, 0.0, 0.0, 1.0),
        ],
        hi,
    );
    assert_ne!(wrench_test(&g).verdict, Verdict::ForceClosure);
    assert_eq!(MAX_PROBED_HALF_ANGLE_DEG, 90.0 - 1e-9);
    // A grasp at the top of the range: the exact verdict is consistent with friction
    // monotonicity (closure at 90 − 1e-9 if at 60).
    for g in trapezoid_grasps(200) {
        if wrench_test(&g.with_friction(deg(60.0))).verdict == Verdict::ForceClosure {
            assert_eq!(
                wrench_test(&g.with_friction(hi)).verdict,
                Verdict::ForceClosure
            );
        }
    }
}

#[test]
/// Found by the polygon fuzz target (seed 11, iteration 40913074): a sliver with
/// coordinates from 1e-235 to 1e100 was accepted with area 1.6e-235 and an infinite
/// centroid. Such polygons are now refused as `TooThin`.
fn fuzz_polygon_40913074_sliver_is_refused_not_given_an_infinite_centroid() {
    let v = [
        (6.669607194203851e-236, 3.420188158484774e-235),
        (3.7344631389495524e-235, 3.0567511665941416e-235),
        (-4.7171664750869535, 1e100),
        (2.322313765582928e-235, 1.39769476548455e-236),
        (6.742647892297347e56, -3.779909751562815e46),
        (-8.615640403678848, -0.0),
    ];
    let r = Polygon::new(v.iter().map(|&(x, y)| Point2::new(x, y)).collect());
    assert!(matches!(r, Err(PolygonError::TooThin { .. })), "{r:?}");
    // The same target, iteration 127017491.
    let v = [
        (1.2774747874609833, -0.0),
        (3.577651343158515e94, 3.8503310860400945e-61),
        (6.114288632787957e-309, 7.886618742653726e-309),
        (1.0, 1.0000000000000002),
        (1.343063160788961e-308, 9.354791703531784e-309),
        (6.18660236759244e-309, 5.73653234993107e-310),
    ];
    if let Ok(p) = Polygon::new(v.iter().map(|&(x, y)| Point2::new(x, y)).collect()) {
        let c = p.centroid();
        assert!(
            c.x.is_finite() && c.y.is_finite() && p.area() > 0.0,
            "{p:?}"
        );
    }
}

/// Regression: at a half-angle so small that both edges of every cone round to the
/// normal, contacts on one line with normals along it give six wrenches on one line.
/// No pair of them spans a plane; the exact test used to skip every pair as parallel
/// and call that force closure (three equal normals on the lattice, the critical angle's
/// reference probing 1e-15°). Six wrenches on a line span no more than a line: never
/// force closure; marginal exactly when two of them point opposite ways.
#[test]
fn wrenches_on_one_line_are_never_force_closure() {
    let tiny = deg(2.5e-15);
    let s = std::f64::consts::FRAC_1_SQRT_2;
    // The lattice grasp: contacts on the line x + y = −1, normals along it.
    let g = Grasp::new(
        [
            c(-1.0, 0.0, s, -s),
            c(2.0, -3.0, s, -s),
            c(-2.0, 1.0, s, -s),
        ],
        tiny,
    );
    assert!(
        g.cones().iter().all(|k| k.is_ray()),
        "the edges round to one ray"
    );
    assert_eq!(wrench_verdict(&g), Verdict::None);
    assert_eq!(wrench_test(&g).verdict, Verdict::None);
    assert!(wrench_test(&g).margin < 0.0);
    let mut out = [Verdict::ForceClosure];
    wrench_verdicts(std::slice::from_ref(&g), &mut out);
    assert_eq!(out, [Verdict::None]);
    // The second contact pushing back along the line: the wrenches ±(s, −s, τ) hold the
    // origin in their hull (a segment), so equilibrium but not force closure. (Axis
    // normals would not do: their edges (1, ±sin a) keep the tiny sine exactly.)
    let facing = Grasp::new(
        [
            c(-1.0, 0.0, s, -s),
            c(2.0, -3.0, -s, s),
            c(-2.0, 1.0, s, -s),
        ],
        tiny,
    );
    assert!(facing.cones().iter().all(|k| k.is_ray()));
    assert_eq!(wrench_verdict(&facing), Verdict::Marginal);
    assert_eq!(wrench_test(&facing).verdict, Verdict::Marginal);
    // The grasp never closes at any friction below 90°: every force has a component
    // along +n, so the critical angle is infinite by the fast path and the reference.
    let own = g.with_friction(deg(45.0));
    assert_eq!(critical_half_angle_deg(&own), f64::INFINITY);
    assert_eq!(critical_half_angle_deg_reference(&own), f64::INFINITY);
}
