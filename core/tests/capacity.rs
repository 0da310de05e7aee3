//! Bounded-force capacity: zero exactly where the exact tests say "not resisted", the
//! worst direction is Ferrari–Canny ε rescaled, linear in the bound, invariant under
//! rigid motion, scaling and renumbering, monotone in friction.

mod common;

use approx::assert_relative_eq;
use common::*;
use nalgebra::{Point2, Rotation2, Vector2, Vector3};
use proptest::prelude::*;
use trigrasp_core::*;

/// Directions per grasp.
const DIRECTIONS: usize = 64;

/// Relative tolerance of the identities that hold up to the rounding of two computations
/// of the same quantity (ε and the worst capacity: the same candidate normals, support
/// values to 2⁻⁴⁴; the rescaling by `bound / cos a`).
const SAME_QUANTITY: f64 = 1e-12;

/// Relative tolerance after moving the grasp (translating by 1e6 rounds every coordinate
/// to ~1e-10 relative; rotating, to a few ulps), far from any boundary.
const MOVED: f64 = 1e-6;

/// A uniform random unit vector of R³ (wrench coordinates).
fn direction(s: &mut Stream) -> Vector3<f64> {
    loop {
        let v = Vector3::new(s.range(-1.0, 1.0), s.range(-1.0, 1.0), s.range(-1.0, 1.0));
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

fn frame_of(g: &Grasp) -> TorqueFrame {
    let (o, l) = grasp_frame(g);
    TorqueFrame::new(o, l).unwrap()
}

fn limits(bound: f64) -> [ForceLimit; 2] {
    [
        ForceLimit::TotalNormal { budget: bound },
        ForceLimit::PerFinger { limit: bound },
    ]
}

fn cap(g: &Grasp, frame: &TorqueFrame, limit: ForceLimit) -> WrenchCapacity {
    WrenchCapacity::new(g, frame, limit).unwrap()
}

#[test]
fn positive_in_every_direction_exactly_for_force_closure() {
    let mut s = Stream::new(101);
    let (mut fc, mut other) = (0, 0);
    for g in mixed(7, 3_000) {
        let frame = frame_of(&g);
        let closure = wrench_test(&g).verdict == Verdict::ForceClosure;
        let dirs: Vec<_> = (0..DIRECTIONS).map(|_| direction(&mut s)).collect();
        for limit in limits(1.0) {
            let c = cap(&g, &frame, limit);
            for &d in &dirs {
                let a = c.along(d);
                // Positive exactly when the exact kernel says the wrench is resisted.
                assert_eq!(
                    a > 0.0,
                    resists(&g, frame.reference, frame.scale, d),
                    "{g:?} {d:?}"
                );
                assert!(a.is_finite() && a >= 0.0);
                if closure {
                    assert!(a > 0.0, "force closure but 0 along {d:?}: {g:?}");
                }
            }
            if !closure {
                let e = escape_wrench(&g, frame.reference, frame.scale).expect("an escape");
                assert_eq!(c.along(e), 0.0, "{g:?}");
                assert_eq!(c.worst().capacity, 0.0);
                assert_eq!(c.along(c.worst().direction), 0.0);
            }
        }
        if closure {
            fc += 1;
        } else {
            other += 1;
        }
    }
    assert!(fc > 300 && other > 300, "{fc} force closure, {other} not");
}

#[test]
fn the_worst_capacity_is_epsilon_rescaled() {
    let t = trapezoid();
    let centroid = TorqueFrame::new(t.centroid(), 1.0).unwrap();
    let mut checked = 0;
    for (i, g) in mixed(8, 4_000).into_iter().enumerate() {
        // Trapezoid grasps about the centroid at 1:1, free grasps in their own frame.
        let frame = if i % 2 == 0 { centroid } else { frame_of(&g) };
        let eps = ferrari_canny(&g, &frame);
        let cos = g.friction.sin_cos().1;
        for (bound, limit) in [(2.5, ForceLimit::TotalNormal { budget: 2.5 })]
            .into_iter()
            .chain([(0.75, ForceLimit::PerFinger { limit: 0.75 })])
        {
            let want = match limit {
                ForceLimit::TotalNormal { .. } => bound * eps.l1 / cos,
                ForceLimit::PerFinger { .. } => bound * eps.linf / cos,
            };
            let worst = cap(&g, &frame, limit).worst();
            if want == 0.0 {
                assert_eq!(worst.capacity, 0.0);
            } else {
                assert_relative_eq!(worst.capacity, want, max_relative = SAME_QUANTITY);
                checked += 1;
            }
            assert_relative_eq!(worst.direction.norm(), 1.0, epsilon = 1e-15);
        }
    }
    assert!(checked > 1_000, "{checked}");
}

#[test]
fn the_worst_direction_has_the_least_capacity() {
    let mut s = Stream::new(102);
    for g in mixed(9, 2_000) {
        if wrench_test(&g).verdict != Verdict::ForceClosure {
            continue;
        }
        let frame = frame_of(&g);
        for limit in limits(1.0) {
            let c = cap(&g, &frame, limit);
            let worst = c.worst();
            assert_relative_eq!(
                c.along(worst.direction),
                worst.capacity,
                max_relative = SAME_QUANTITY
            );
            for _ in 0..DIRECTIONS {
                let d = direction(&mut s);
                // along never falls below the exact capacity by more than CAPACITY_ROUNDING,
                // and the worst capacity is min h over the candidates, within the same.
                assert!(
                    c.along(d) >= worst.capacity * (1.0 - 2.0 * CAPACITY_ROUNDING),
                    "{d:?} {} < {}: {g:?}",
                    c.along(d),
                    worst.capacity
                );
            }
        }
    }
}

#[test]
fn points_of_the_wrench_space_bound_the_capacity_from_below_even_on_the_boundary() {
    // Every primitive wrench, and for the per-finger model every sum of one edge wrench
    // per finger, is a point of Q (the unit wrench space), so the ray towards it reaches at
    // least that far: an independent lower bound, in directions that lie on the cone's
    // boundary whenever the grasp is not force closure (extreme rays and faces).
    let mut on_boundary = 0;
    for g in mixed(12, 2_000) {
        let frame = frame_of(&g);
        let w = primitive_wrenches(&g, frame.reference, frame.scale);
        let cos = g.friction.sin_cos().1;
        let total = cap(&g, &frame, ForceLimit::TotalNormal { budget: 2.0 });
        let per = cap(&g, &frame, ForceLimit::PerFinger { limit: 2.0 });
        let at_least = |c: &WrenchCapacity, x: Vector3<f64>, rounding: f64| {
            let got = c.along(-x);
            let want = 2.0 / cos * x.norm();
            assert!(
                got >= want * (1.0 - rounding),
                "{got} < {want}: {x:?} {g:?}"
            );
        };
        // The primitive wrenches exactly: the bound holds to CAPACITY_ROUNDING.
        for x in w {
            at_least(&total, x, CAPACITY_ROUNDING);
            at_least(&per, x, CAPACITY_ROUNDING);
            on_boundary += (escape_wrench(&g, frame.reference, frame.scale).is_some()) as u32;
        }
        // Rounded sums are within rounding of Q: when the exact kernel has them inside the
        // cone, the capacity (continuous on the closed cone) is within rounding of the bound;
        // outside, they are a rounding away from a boundary face, and 0 is right.
        for i in 0..2 {
            for j in 2..4 {
                for k in 4..6 {
                    let x = w[i] + w[j] + w[k];
                    if resists(&g, frame.reference, frame.scale, -x) {
                        at_least(&per, x, 1e-9);
                        at_least(&total, x / 3.0, 1e-9);
                    }
                }
            }
        }
    }
    assert!(on_boundary > 1_000, "{on_boundary}");
}

#[test]
fn fig8a_capacities_by_hand() {
    let g = fig8a();
    let h = 3.0 * 3f64.sqrt() / 2.0;
    let frame = TorqueFrame::new(Point2::new(3.0, 4.0 * h / 9.0), 1.0).unwrap();
    let (sin, cos) = g.friction.sin_cos();
    let total = cap(&g, &frame, ForceLimit::TotalNormal { budget: 1.0 });
    let per = cap(&g, &frame, ForceLimit::PerFinger { limit: 1.0 });
    // Pulled up: the top finger alone, its whole normal force.
    assert_relative_eq!(total.along(Vector3::y()), 1.0, max_relative = 1e-14);
    assert_relative_eq!(per.along(Vector3::y()), 1.0, max_relative = 1e-14);
    // Pushed down: the two bottom fingers share it (torques about the centroid cancel).
    assert_relative_eq!(total.along(-Vector3::y()), 1.0, max_relative = 1e-14);
    assert_relative_eq!(per.along(-Vector3::y()), 2.0, max_relative = 1e-14);
    // Pushed sideways: only friction holds, N·tan a per unit normal force; for the total
    // budget that is the worst direction.
    assert_relative_eq!(total.worst().capacity, sin / cos, max_relative = 1e-14);
    assert_relative_eq!(total.along(Vector3::x()), sin / cos, max_relative = 1e-14);
    assert_relative_eq!(per.worst().capacity, 2.0 * sin, max_relative = 1e-14);
}

#[test]
fn capacity_is_linear_in_the_bound_and_the_models_nest() {
    let mut s = Stream::new(103);
    for g in mixed(10, 1_000) {
        let frame = frame_of(&g);
        let unit = limits(1.0).map(|l| cap(&g, &frame, l));
        let (total3, per) = (
            cap(&g, &frame, ForceLimit::TotalNormal { budget: 3.0 }),
            &unit[1],
        );
        for k in [0.5, 7.0, 1e3] {
            let scaled = limits(k).map(|l| cap(&g, &frame, l));
            for _ in 0..8 {
                let d = direction(&mut s);
                for m in 0..2 {
                    assert_relative_eq!(
                        scaled[m].along(d),
                        k * unit[m].along(d),
                        max_relative = 1e-14
                    );
                }
            }
        }
        for _ in 0..16 {
            let d = direction(&mut s);
            // N_i ≤ F for each finger implies Σ N_i ≤ 3F, and Σ N_i ≤ F implies N_i ≤ F.
            let (lo, mid, hi) = (unit[0].along(d), per.along(d), total3.along(d));
            assert!(
                lo <= mid * (1.0 + 1e-9) && mid <= hi * (1.0 + 1e-9),
                "{lo} {mid} {hi}"
            );
        }
    }
}

/// Capacities of `g` in its own frame along `dirs`, both models.
fn profile(g: &Grasp, frame: &TorqueFrame, dirs: &[Vector3<f64>]) -> Vec<f64> {
    limits(1.0)
        .iter()
        .flat_map(|&l| {
            let c = cap(g, frame, l);
            dirs.iter().map(move |&d| c.along(d)).collect::<Vec<_>>()
        })
        .collect()
}

fn moved(
    g: &Grasp,
    f: impl Fn(Point2<f64>) -> Point2<f64>,
    r: impl Fn(Vector2<f64>) -> Vector2<f64>,
) -> Grasp {
    let c = g
        .contacts
        .map(|c| Contact::new(f(c.point), r(c.normal)).unwrap());
    Grasp::new(c, g.friction)
}

/// Force-closure grasps far from marginal, with a fixed reference (the contacts'
/// centroid) and scale, and directions: every capacity is positive and smooth there.
fn robust_cases() -> Vec<(Grasp, TorqueFrame, Vec<Vector3<f64>>)> {
    let mut s = Stream::new(104);
    mixed(11, 1_500)
        .into_iter()
        .filter(|g| wrench_test(g).verdict == Verdict::ForceClosure && wrench_test(g).margin > 1e-3)
        .map(|g| {
            let frame = frame_of(&g);
            let dirs = (0..16).map(|_| direction(&mut s)).collect();
            (g, frame, dirs)
        })
        .collect()
}

fn assert_all_close(a: &[f64], b: &[f64], what: &str) {
    for (x, y) in a.iter().zip(b) {
        assert_relative_eq!(x, y, max_relative = MOVED);
        assert!(*x > 0.0, "{what}");
    }
}

#[test]
fn capacity_is_invariant_under_translation_rotation_scaling_and_renumbering() {
    let cases = robust_cases();
    assert!(cases.len() > 200, "{}", cases.len());
    let r = Rotation2::new(0.7);
    let shift = Vector2::new(1e6, -1e6);
    for (g, frame, dirs) in &cases {
        let base = profile(g, frame, dirs);
        // Translated with its reference.
        let t = moved(g, |p| p + shift, |n| n);
        let tf = TorqueFrame::new(frame.reference + shift, frame.scale).unwrap();
        assert_all_close(&profile(&t, &tf, dirs), &base, "translated");
        // Rotated with its reference: forces turn, torques do not.
        let rg = moved(g, |p| r * p, |n| r * n);
        let rf = TorqueFrame::new(r * frame.reference, frame.scale).unwrap();
        let rdirs: Vec<_> = dirs
            .iter()
            .map(|d| {
                let f = r * Vector2::new(d.x, d.y);
                Vector3::new(f.x, f.y, d.z)
            })
            .collect();
        assert_all_close(&profile(&rg, &rf, &rdirs), &base, "rotated");
        // Lengths scaled together with the torque scale: the same wrenches.
        for k in [1e-3, 1e3] {
            let sg = moved(g, |p| p * k, |n| n);
            let sf = TorqueFrame::new(frame.reference * k, frame.scale * k).unwrap();
            assert_all_close(&profile(&sg, &sf, dirs), &base, "scaled");
        }
        // Fingers renumbered.
        for perm in [[0, 2, 1], [1, 2, 0], [2, 1, 0]] {
            let pg = Grasp::new(perm.map(|i| g.contacts[i]), g.friction);
            assert_all_close(&profile(&pg, frame, dirs), &base, "permuted");
        }
    }
}

#[test]
fn capacity_never_decreases_with_friction() {
    let mut s = Stream::new(105);
    let t = trapezoid();
    for i in 0..1_500 {
        let g = if i % 2 == 0 {
            on_polygon(&mut s, &t, 5.0)
        } else {
            free(&mut s, 5.0)
        };
        let frame = frame_of(&g);
        let dirs: Vec<_> = (0..16).map(|_| direction(&mut s)).collect();
        let mut last = vec![0.0; 2 * dirs.len()];
        for deg in [5.0, 10.0, 20.0, 35.0, 60.0, 85.0] {
            let now = profile(&g.with_friction(friction(deg)), &frame, &dirs);
            for (k, (&a, &b)) in last.iter().zip(&now).enumerate() {
                // The cones at a larger half-angle contain those at a smaller one, with the
                // same normal forces: the resisted set only grows.
                assert!(
                    b >= a * (1.0 - 1e-9),
                    "{deg}° direction {k}: {a} → {b}: {g:?}"
                );
            }
            last = now;
        }
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    let g = fig8a();
    let frame = TorqueFrame::default();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::MAX] {
        let err = WrenchCapacity::new(&g, &frame, ForceLimit::TotalNormal { budget: bad });
        assert!(
            matches!(err, Err(CapacityError::BadBudget { budget }) if budget.total_cmp(&bad).is_eq()),
            "{bad}: {err:?}"
        );
        assert!(matches!(
            WrenchCapacity::new(&g, &frame, ForceLimit::PerFinger { limit: bad }),
            Err(CapacityError::BadLimit { .. })
        ));
    }
    let no_scale = TorqueFrame {
        reference: Point2::origin(),
        scale: 0.0,
    };
    assert!(matches!(
        WrenchCapacity::new(&g, &no_scale, ForceLimit::PerFinger { limit: 1.0 }),
        Err(CapacityError::Frame(_))
    ));
    let mut broken = g;
    broken.contacts[1].normal = Vector2::new(f64::NAN, 1.0);
    assert_eq!(
        WrenchCapacity::new(&broken, &frame, ForceLimit::PerFinger { limit: 1.0 }).unwrap_err(),
        CapacityError::NonFiniteWrench
    );
}

#[test]
fn coincident_contacts_give_a_flat_capacity_in_their_plane() {
    // All three fingers at one point, torques about that point: the wrenches are the
    // forces (z = 0), P is a polygon. Pushing down onto three upward normals:
    let f = friction(20.0);
    let g = Grasp::new(
        [
            contact(1.0, 1.0, 0.0, 1.0),
            contact(1.0, 1.0, 0.3, 1.0),
            contact(1.0, 1.0, -0.3, 1.0),
        ],
        f,
    );
    let frame = TorqueFrame::new(Point2::new(1.0, 1.0), 1.0).unwrap();
    let per = cap(&g, &frame, ForceLimit::PerFinger { limit: 1.0 });
    let total = cap(&g, &frame, ForceLimit::TotalNormal { budget: 1.0 });
    // Any torque at all: not resisted.
    assert_eq!(per.along(Vector3::new(0.0, -1.0, 1e-9)), 0.0);
    // Straight down in the plane: a finger whose normal is tilted by θ from the vertical
    // gives at most cos(θ − a)/cos a of vertical force per unit normal force (its force
    // turned back towards the vertical by the half-angle a); the tilted fingers' horizontal
    // forces cancel by symmetry. Per finger, every finger gives its best; for the total
    // budget, the tilted pair does (1.0625 against 1 for the upright finger).
    let a = 20f64.to_radians();
    let best = |theta: f64| (theta - a).cos() / a.cos();
    let theta = 0.3f64.atan();
    assert_relative_eq!(
        per.along(-Vector3::y()),
        best(0.0) + 2.0 * best(theta),
        max_relative = 1e-12
    );
    assert_relative_eq!(
        total.along(-Vector3::y()),
        best(theta),
        max_relative = 1e-12
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn along_is_non_negative_homogeneous_and_exact_about_zero(
        pts in prop::array::uniform6(-5.0f64..5.0),
        angles in prop::array::uniform3(0.0f64..std::f64::consts::TAU),
        deg in 1.0f64..80.0,
        bound in 0.01f64..100.0,
        dir in prop::array::uniform3(-1.0f64..1.0),
        k in -30i32..30,
        per_finger in any::<bool>(),
    ) {
        let c = |i: usize| contact(pts[2 * i], pts[2 * i + 1], angles[i].cos(), angles[i].sin());
        let g = Grasp::new([c(0), c(1), c(2)], friction(deg));
        let frame = TorqueFrame::new(Point2::new(0.5, -0.25), 2.0).unwrap();
        let limit = if per_finger {
            ForceLimit::PerFinger { limit: bound }
        } else {
            ForceLimit::TotalNormal { budget: bound }
        };
        let cap = WrenchCapacity::new(&g, &frame, limit).unwrap();
        let d = Vector3::from(dir);
        let a = cap.along(d);
        prop_assert!(a.is_finite() && a >= 0.0);
        // Only the direction matters, bit for bit under power-of-two scaling.
        prop_assert_eq!(cap.along(d * 2f64.powi(k)), a);
        prop_assert_eq!(a > 0.0, resists(&g, frame.reference, frame.scale, d));
        let worst = cap.worst();
        prop_assert!(worst.capacity >= 0.0);
        prop_assert!(a >= worst.capacity * (1.0 - 2.0 * CAPACITY_ROUNDING) || d == Vector3::zeros());
        if worst.capacity == 0.0 {
            // The worst direction then provably escapes (or the grasp is marginal by
            // rounding in this frame, which these inputs do not produce).
            prop_assert_eq!(cap.along(worst.direction), 0.0);
        }
    }
}
