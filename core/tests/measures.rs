//! The measures: the paper's α, Ferrari–Canny ε, the critical friction angle.

mod common;

use approx::assert_abs_diff_eq;
use common::*;
use nalgebra::{Point2, Rotation2, Vector2, Vector3};
use trigrasp_core::*;

fn alpha(g: &Grasp) -> PaperMeasure {
    paper_measure(g, &paper_test(g))
}

fn trapezoid_centroid() -> TorqueFrame {
    TorqueFrame::new(trapezoid().centroid(), 1.0).unwrap()
}

// ---------------------------------------------------------------------------------------
// Hand-built cases.
// ---------------------------------------------------------------------------------------

#[test]
fn fig8a_reproduces_the_paper_alpha_20_and_epsilon_0_1736() {
    let g = fig8a();
    let m = alpha(&g);
    assert_abs_diff_eq!(m.alpha_deg, 20.0, epsilon = 1e-9);
    for c in m.contacts.unwrap() {
        assert_abs_diff_eq!(c.alpha_deg, 20.0, epsilon = 1e-9);
        assert_eq!(c.spans.as_slice().len(), 1);
    }
    let e = ferrari_canny(&g, &trapezoid_centroid());
    // The paper's Fig. 9(a): 0.173; exactly sin 10°.
    assert_abs_diff_eq!(e.l1, 10f64.to_radians().sin(), epsilon = 1e-12);
    assert_abs_diff_eq!(e.l1, 0.1736, epsilon = 5e-5);
    assert!(e.linf >= e.l1);
    // Its normal forces alone balance: any friction at all closes it.
    assert_eq!(critical_half_angle_deg(&g), 0.0);
}

#[test]
fn fig8a_unbounded_s_is_exact_where_a_box_would_lose_angle() {
    // S is two wedges; the directions from C1 close to its 100° edge only meet S very far
    // away. The paper's 1e10 box loses about 3/1e10 rad there; the exact measure loses
    // nothing.
    let g = fig8a();
    let cones = paper_test(&g).trace.disposition.cones;
    let pieces = region_pieces(&cones, Point2::new(-1e3, -1e3), Point2::new(1e3, 1e3));
    assert_eq!(pieces.len(), 2);
    assert!(
        pieces.iter().all(|p| p.clipped),
        "both pieces are unbounded"
    );
    // The upper piece's apex is the paper's point A = (3.0, 8.5).
    let apex_y = 1.5 / 10f64.to_radians().tan();
    assert!(pieces.iter().any(|p| p
        .vertices
        .iter()
        .any(|v| (v - Point2::new(3.0, apex_y)).norm() < 1e-9)));
    assert_abs_diff_eq!(alpha(&g).alpha_deg, 20.0, epsilon = 1e-12);
}

/// Contacts at the midpoints of an equilateral triangle's sides, normals to its centre.
fn equilateral_midpoints(deg: f64) -> Grasp {
    let c = [90.0f64, 210.0, 330.0].map(|t| {
        let u = Vector2::new(t.to_radians().cos(), t.to_radians().sin());
        contact(u.x, u.y, -u.x, -u.y)
    });
    Grasp::new(c, friction(deg))
}

#[test]
fn bounded_s_symmetric_hexagon_gives_the_whole_cone() {
    // For a < 30° the three double cones meet only around the centre, in a hexagon whose
    // six sides lie on the six edge lines: every cone edge touches S, so α_i = 2a.
    for deg in [5.0, 10.0, 20.0, 29.0] {
        let g = equilateral_midpoints(deg);
        let cones = paper_test(&g).trace.disposition.cones;
        let pieces = region_pieces(&cones, Point2::new(-1e6, -1e6), Point2::new(1e6, 1e6));
        assert_eq!(pieces.len(), 1, "{deg}");
        assert!(!pieces[0].clipped, "S is bounded at {deg}°");
        assert_eq!(pieces[0].vertices.len(), 6, "{deg}");
        let m = alpha(&g);
        for c in m.contacts.unwrap() {
            assert_abs_diff_eq!(c.alpha_deg, 2.0 * deg, epsilon = 1e-9);
        }
    }
}

#[test]
fn bounded_s_after_trimming_gives_each_trimmed_cone() {
    // Two fingers squeeze along the x axis at (±1, 0) and a third pushes up from (0, −1),
    // 45°. About C3 the moments of f1 and f2 must cancel, so H trims cones 1 and 2 to
    // their lower halves (edges −45° and 0°, and 180° and 225°): 45° each. S is then the
    // lower half of the diamond |x| + |y| ≤ 1, the triangle (−1, 0), (1, 0), (0, −1), a
    // bounded piece whose sides lie on all six trimmed edge lines: α_1 = α_2 = 45,
    // α_3 = 90 (the triangle's angle at C3), α = 45.
    let g = Grasp::new(
        [
            contact(-1.0, 0.0, 1.0, 0.0),
            contact(1.0, 0.0, -1.0, 0.0),
            contact(0.0, -1.0, 0.0, 1.0),
        ],
        friction(45.0),
    );
    let out = paper_test(&g);
    assert_eq!(out.verdict, Verdict::ForceClosure);
    assert_eq!(out.trace.disposition.trims, 2);
    let pieces = region_pieces(
        &out.trace.disposition.cones,
        Point2::new(-1e6, -1e6),
        Point2::new(1e6, 1e6),
    );
    let bounded: Vec<_> = pieces.iter().filter(|p| !p.clipped).collect();
    assert_eq!(bounded.len(), 1);
    for v in [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0)] {
        let v = Point2::new(v.0, v.1);
        assert!(
            bounded[0].vertices.iter().any(|p| (p - v).norm() < 1e-12),
            "{v}"
        );
    }
    let m = paper_measure(&g, &out);
    let a = m.contacts.unwrap().map(|c| c.alpha_deg);
    assert_abs_diff_eq!(a[0], 45.0, epsilon = 1e-9);
    assert_abs_diff_eq!(a[1], 45.0, epsilon = 1e-9);
    assert_abs_diff_eq!(a[2], 90.0, epsilon = 1e-9);
    assert_abs_diff_eq!(m.alpha_deg, 45.0, epsilon = 1e-9);
}

#[test]
fn s_with_a_vertex_at_a_contact_beyond_the_apex_a() {
    // Fingers up at (−1, 0) and (1, 0), down at C3 = (0, 7), 10°. The lower cones meet
    // above A = (0, cot 10°) ≈ (0, 5.67) in a wedge |x| ≤ (y − cot 10°)·tan 10°. C3 lies
    // beyond A, so S is the diamond between A and C3, the wedge above C3 (C3's own upper
    // nappe) and, below, the mirror wedge under (0, −cot 10°): C3 and A are both vertices
    // of S. About C1 and C2, H trims cone 3 onto the lines C3C2 and C3C1: its width
    // becomes 2·atan(1/7) ≈ 16.26°. Every (trimmed) edge line bounds a piece of S, so
    // α_1 = α_2 = 20 and α_3 = α = 2·atan(1/7).
    let k = 1.0 / 10f64.to_radians().tan();
    let g = Grasp::new(
        [
            contact(-1.0, 0.0, 0.0, 1.0),
            contact(1.0, 0.0, 0.0, 1.0),
            contact(0.0, 7.0, 0.0, -1.0),
        ],
        friction(10.0),
    );
    let out = paper_test(&g);
    let pieces = region_pieces(
        &out.trace.disposition.cones,
        Point2::new(-100.0, -100.0),
        Point2::new(100.0, 100.0),
    );
    let diamond = pieces.iter().find(|p| !p.clipped).expect("a bounded piece");
    for v in [Point2::new(0.0, k), Point2::new(0.0, 7.0)] {
        assert!(
            diamond.vertices.iter().any(|p| (p - v).norm() < 1e-9),
            "{v}"
        );
    }
    let m = paper_measure(&g, &out);
    let a = m.contacts.unwrap().map(|c| c.alpha_deg);
    let narrow = 2.0 * (1.0f64 / 7.0).atan().to_degrees();
    assert_abs_diff_eq!(a[0], 20.0, epsilon = 1e-9);
    assert_abs_diff_eq!(a[1], 20.0, epsilon = 1e-9);
    assert_abs_diff_eq!(a[2], narrow, epsilon = 1e-9);
    assert_abs_diff_eq!(m.alpha_deg, narrow, epsilon = 1e-9);
    // One span each: no gaps from rounding of coincident critical directions.
    assert!(m
        .contacts
        .unwrap()
        .iter()
        .all(|c| c.spans.as_slice().len() == 1));
}

#[test]
fn s_touching_a_contact_point_counts_the_lines_through_it() {
    // Fingers up at (0, 0) and (2, 0), down at (1, 1), 45°: the upper wedges of the first
    // two meet exactly in the upper nappe of the third, with apex at the third contact.
    let g = Grasp::new(
        [
            contact(0.0, 0.0, 0.0, 1.0),
            contact(2.0, 0.0, 0.0, 1.0),
            contact(1.0, 1.0, 0.0, -1.0),
        ],
        friction(45.0),
    );
    let out = paper_test(&g);
    assert_eq!(out.verdict, Verdict::ForceClosure);
    let pieces = region_pieces(
        &out.trace.disposition.cones,
        Point2::new(-50.0, -50.0),
        Point2::new(50.0, 50.0),
    );
    assert!(pieces.iter().any(|p| p
        .vertices
        .iter()
        .any(|v| (v - Point2::new(1.0, 1.0)).norm() < 1e-12)));
    let m = paper_measure(&g, &out);
    for c in m.contacts.unwrap() {
        assert_abs_diff_eq!(c.alpha_deg, 90.0, epsilon = 1e-9);
    }
}

// ---------------------------------------------------------------------------------------
// α against an independent oracle: dense directions, every piece of S clipped by plain
// floating-point half-planes.
// ---------------------------------------------------------------------------------------

fn oracle_alpha_i(cones: &[FrictionCone; 3], i: usize, directions: usize, tol: f64) -> f64 {
    let [e1, e2] = cones[i].edges.map(|e| e.dir);
    let width = e1.perp(&e2).atan2(e1.dot(&e2));
    let mut hits = 0;
    for m in 0..directions {
        let t = (m as f64 + 0.5) / directions as f64 * width;
        let d = Rotation2::new(t) * e1;
        let p = cones[i].apex;
        let hit = (0..8).any(|code| {
            let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
            for (k, cone) in cones.iter().enumerate() {
                let s = if code >> k & 1 == 0 { 1.0 } else { -1.0 };
                let [a, b] = cone.edges.map(|e| e.dir * s);
                let r = p - cone.apex;
                for (c0, c1) in [(a.perp(&r), a.perp(&d)), (r.perp(&b), d.perp(&b))] {
                    if c1 > 0.0 {
                        lo = lo.max(-c0 / c1);
                    } else if c1 < 0.0 {
                        hi = hi.min(-c0 / c1);
                    } else if c0 < 0.0 {
                        hi = f64::NEG_INFINITY;
                    }
                }
            }
            hi - lo > tol
        });
        hits += usize::from(hit);
    }
    hits as f64 / directions as f64 * width.to_degrees()
}

#[test]
fn alpha_matches_a_dense_direction_oracle_including_partial_cones() {
    const DIRECTIONS: usize = 2000;
    let mut partial = 0;
    let mut checked = 0;
    for g in mixed(31, 6000) {
        let out = paper_test(&g);
        if out.verdict != Verdict::ForceClosure {
            continue;
        }
        let m = paper_measure(&g, &out);
        let cones = out.trace.disposition.cones;
        let tol = 1e-9 * grasp_frame(&g).1;
        for (i, c) in m.contacts.unwrap().iter().enumerate() {
            let oracle = oracle_alpha_i(&cones, i, DIRECTIONS, tol);
            // Each of at most 12 span ends costs the oracle one direction step.
            let step = c.cone_width_deg / DIRECTIONS as f64;
            assert!(
                (oracle - c.alpha_deg).abs() <= 12.0 * step + 1e-9,
                "{g:?} contact {i}: α_i {} vs oracle {oracle}",
                c.alpha_deg
            );
            partial += usize::from(c.alpha_deg < c.cone_width_deg - 0.1);
        }
        checked += 1;
        if checked == 400 {
            break;
        }
    }
    assert_eq!(checked, 400);
    assert!(
        partial > 20,
        "the sample must include partial cones, got {partial}"
    );
}

// ---------------------------------------------------------------------------------------
// Properties.
// ---------------------------------------------------------------------------------------

#[test]
fn alpha_is_positive_exactly_for_paper_force_closure_and_at_most_the_apex_angle() {
    for g in mixed(7, 20_000) {
        let out = paper_test(&g);
        let m = paper_measure(&g, &out);
        let fc = out.verdict == Verdict::ForceClosure;
        assert_eq!(m.alpha_deg > 0.0, fc, "{g:?}: α {}", m.alpha_deg);
        assert!(m.alpha_deg <= 2.0 * g.friction.half_angle_deg() + 1e-9);
    }
}

fn moved(g: &Grasp, rot: f64, scale: f64, shift: Vector2<f64>) -> Grasp {
    let r = Rotation2::new(rot);
    let c = g.contacts.map(|c| {
        let p = Point2::from(r * c.point.coords * scale + shift);
        Contact::new(p, r * c.normal).unwrap()
    });
    Grasp::new(c, g.friction)
}

#[test]
fn alpha_and_critical_angle_survive_rigid_motion_and_scaling() {
    let motions = [
        (0.7, 1.0, Vector2::new(1e6, -1e6)),
        (-2.1, 1e-3, Vector2::new(0.3, 0.1)),
        (1.3, 1e3, Vector2::new(-5.0, 2.0)),
    ];
    for g in mixed(11, 3000) {
        let wm = wrench_test(&g).margin.abs();
        let (a, c) = (alpha(&g).alpha_deg, critical_half_angle_deg(&g));
        for &(rot, scale, shift) in &motions {
            let h = moved(&g, rot, scale, shift);
            if paper_test(&h).verdict != paper_test(&g).verdict || wm < 1e-9 {
                continue; // a near-boundary verdict may move with the rounding
            }
            assert_abs_diff_eq!(alpha(&h).alpha_deg, a, epsilon = 1e-6);
            let ch = critical_half_angle_deg(&h);
            if c.is_finite() {
                assert_abs_diff_eq!(ch, c, epsilon = 1e-6);
            } else {
                assert!(ch > 89.9, "{ch}");
            }
        }
    }
}

#[test]
fn epsilon_survives_rigid_motion_with_the_reference() {
    let t = trapezoid();
    let frame = trapezoid_centroid();
    let mut s = Stream::new(5);
    for _ in 0..3000 {
        let g = on_polygon(&mut s, &t, 10.0);
        let e = ferrari_canny(&g, &frame);
        let (rot, shift) = (0.9, Vector2::new(1e6, 3e5));
        let h = moved(&g, rot, 1.0, shift);
        let r = Point2::from(Rotation2::new(rot) * frame.reference.coords + shift);
        let eh = ferrari_canny(&h, &TorqueFrame::new(r, 1.0).unwrap());
        assert_abs_diff_eq!(eh.l1, e.l1, epsilon = 1e-8);
        assert_abs_diff_eq!(eh.linf, e.linf, epsilon = 1e-8);
    }
}

/// Ferrari–Canny L1 by facet enumeration: every triple whose plane has the other three
/// wrenches on one side is a facet; ε is the least facet distance.
fn oracle_epsilon_l1(w: &[Vector3<f64>; 6]) -> f64 {
    let mut best = f64::INFINITY;
    for a in 0..6 {
        for b in a + 1..6 {
            for c in b + 1..6 {
                let n = (w[b] - w[a]).cross(&(w[c] - w[a]));
                if n.norm() < 1e-12 {
                    continue;
                }
                let u = n.normalize();
                let d: Vec<f64> = w.iter().map(|x| u.dot(&(x - w[a]))).collect();
                let facet = d.iter().all(|&x| x <= 1e-12) || d.iter().all(|&x| x >= -1e-12);
                if facet {
                    best = best.min(u.dot(&w[a]).abs());
                }
            }
        }
    }
    best
}

#[test]
fn epsilon_l1_matches_facet_enumeration_and_linf_dominates_it() {
    let frame = trapezoid_centroid();
    let mut n = 0;
    for g in mixed(13, 20_000) {
        let e = ferrari_canny(&g, &frame);
        if wrench_test(&g).verdict != Verdict::ForceClosure {
            assert_eq!((e.l1, e.linf), (0.0, 0.0));
            continue;
        }
        n += 1;
        let w = primitive_wrenches(&g, frame.reference, frame.scale);
        assert_abs_diff_eq!(e.l1, oracle_epsilon_l1(&w), epsilon = 1e-9);
        assert!(e.l1 > 0.0 && e.linf >= e.l1 - 1e-12, "{e:?}");
    }
    assert!(n > 3000, "{n}");
}

#[test]
fn epsilon_grows_with_friction() {
    let frame = trapezoid_centroid();
    let mut s = Stream::new(17);
    let t = trapezoid();
    for _ in 0..2000 {
        let g = on_polygon(&mut s, &t, 10.0);
        let lo = ferrari_canny(&g, &frame).l1;
        let hi = ferrari_canny(&g.with_friction(friction(20.0)), &frame).l1;
        assert!(hi >= lo - 1e-12, "{lo} > {hi}");
    }
}

// ---------------------------------------------------------------------------------------
// The critical angle.
// ---------------------------------------------------------------------------------------

#[test]
fn critical_angle_agrees_with_bisection_on_100000_grasps() {
    let mut infinite = 0;
    let mut positive = 0;
    for g in mixed(23, 100_000) {
        let exact = critical_half_angle_deg(&g);
        let bisected = critical_half_angle_by_bisection(&g, 1e-9);
        if exact.is_infinite() || bisected.is_infinite() {
            assert_eq!(exact, bisected, "{g:?}");
            infinite += 1;
            continue;
        }
        positive += usize::from(exact > 0.0);
        assert!(
            (exact - bisected).abs() <= 1e-6,
            "{g:?}: closed form {exact}, bisection {bisected}"
        );
    }
    assert!(
        infinite > 1000 && positive > 10_000,
        "{infinite} {positive}"
    );
}

#[test]
fn critical_angle_decides_force_closure_at_the_grasps_own_friction() {
    for g in mixed(29, 20_000) {
        let c = critical_half_angle_deg(&g);
        let a = g.friction.half_angle_deg();
        let v = wrench_test(&g).verdict;
        if (a - c).abs() > 1e-7 {
            assert_eq!(
                v == Verdict::ForceClosure,
                a > c,
                "{g:?}: critical {c}, a {a}"
            );
        }
    }
}

/// Regression: roots of the triple cubics whose angle rounds to 90° made empty intervals
/// at the top whose probe could not close the grasp, so the binary search over intervals
/// (which needs monotone answers) returned `inf` for grasps that close near 71° and 78°.
#[test]
fn critical_angle_ignores_roots_that_round_to_90_degrees() {
    let cases = [
        (
            [
                contact(
                    0.759729711102065,
                    0.10822639808539647,
                    -0.7599213708519104,
                    0.650015007613327,
                ),
                contact(
                    0.4903671687488991,
                    0.9922302414818768,
                    -0.1894925736735608,
                    0.9818821540910957,
                ),
                contact(
                    0.6964160882959838,
                    0.7054675114648529,
                    0.24255054536905993,
                    0.9701387699402451,
                ),
            ],
            71.46381769,
        ),
        (
            [
                contact(
                    0.13498507486962041,
                    0.8486268699875814,
                    0.9983830990026961,
                    -0.05684353635878732,
                ),
                contact(
                    0.06311963760432349,
                    0.6934991577897847,
                    -0.42500144310374255,
                    0.9051926719542841,
                ),
                contact(
                    0.07212043090121989,
                    0.7118618479579634,
                    -0.6952182886269329,
                    0.7187986722014994,
                ),
            ],
            77.67285923,
        ),
    ];
    for (c, expected) in cases {
        let g = Grasp::new(c, friction(10.0));
        assert_abs_diff_eq!(critical_half_angle_deg(&g), expected, epsilon = 1e-6);
    }
}

/// Regression (fuzz, seed 11, iterations 611014 and 1085345): with two contacts at exactly
/// the same point, the rounded torques about the centroid tilted the plane of that
/// point's wrenches by a few ulps, so the exact test's verdict depended on rounding and
/// was not monotone in friction: force closure at 28.5° but not at 40°, and a critical
/// angle of 62.5°. The frame's reference is now the shared point.
#[test]
fn coincident_contacts_give_a_critical_angle_consistent_with_the_verdict() {
    let cases = [
        (
            [
                contact(0.0, 1e-150, -1.0, 7.016257596194359e-199),
                contact(0.0, 1e-150, 0.5734623443633283, 0.8192319205190405),
                contact(
                    -8.294379775861513,
                    6.866245592945493,
                    0.2166905338500113,
                    0.9762403456832732,
                ),
            ],
            28.50569403880436,
        ),
        (
            [
                contact(
                    0.0,
                    2.220446049250313e-16,
                    -0.49979874430481563,
                    -0.8661415676385296,
                ),
                contact(
                    -3.146717632964977,
                    -0.60001454386828,
                    -0.15071139189727786,
                    0.9885778049058076,
                ),
                contact(
                    0.0,
                    2.220446049250313e-16,
                    0.6842937848720934,
                    0.7292064289249136,
                ),
            ],
            41.61157840574351,
        ),
    ];
    for (c, deg) in cases {
        let g = Grasp::new(c, friction(deg));
        let fc = wrench_verdict(&g) == Verdict::ForceClosure;
        let critical = critical_half_angle_deg(&g);
        assert_eq!(
            fc,
            critical < deg,
            "verdict {fc} at {deg}°, critical {critical}°"
        );
        let b = critical_half_angle_by_bisection(&g, 1e-9);
        assert!((b - critical).abs() < 1e-6 || (b.is_infinite() && critical.is_infinite()));
        // Monotone in friction on a grid.
        let closes: Vec<bool> = (1..90)
            .map(|d| wrench_verdict(&g.with_friction(friction(d as f64))) == Verdict::ForceClosure)
            .collect();
        assert!(closes.windows(2).all(|w| !w[0] || w[1]), "{closes:?}");
    }
}
