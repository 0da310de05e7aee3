//! The noise model of `p_fc`: sliding along the boundary, the support's bounds, errors.

use approx::assert_abs_diff_eq;
use nalgebra::{Point2, Vector2};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trigrasp_core::{
    boundary_position, paper_trapezoid, perturbed_grasp, robust_fc, slide, support_certified,
    BoundaryPosition, Contact, Friction, Grasp, Perturbation, Polygon, RobustnessError,
    MIN_PERTURBED_HALF_ANGLE_DEG,
};

fn square() -> Polygon {
    Polygon::new(vec![
        Point2::new(0.0, 0.0),
        Point2::new(2.0, 0.0),
        Point2::new(2.0, 2.0),
        Point2::new(0.0, 2.0),
    ])
    .unwrap()
}

#[test]
fn slide_crosses_several_edges_both_ways_and_wraps_by_the_perimeter() {
    let sq = square();
    let from = BoundaryPosition { edge: 0, u: 0.25 }; // (0.5, 0)
                                                      // 4.0 on from (0.5, 0): 1.5 to vertex 1, 2.0 up edge 1, 0.5 along edge 2 to (1.5, 2).
    let c = slide(&sq, from, 4.0);
    assert_abs_diff_eq!(c.point.x, 1.5, epsilon = 1e-15);
    assert_abs_diff_eq!(c.point.y, 2.0, epsilon = 1e-15);
    assert_eq!(c.normal, Vector2::new(0.0, -1.0));
    // 3.0 back from (0.5, 0): 0.5 to vertex 0, 2.0 up edge 3 to vertex 3, 0.5 along edge 2.
    let b = slide(&sq, from, -3.0);
    assert_abs_diff_eq!(b.point.x, 0.5, epsilon = 1e-15);
    assert_abs_diff_eq!(b.point.y, 2.0, epsilon = 1e-15);
    assert_eq!(b.normal, Vector2::new(0.0, -1.0));
    // Whole laps change nothing but rounding.
    for laps in [-3.0, -1.0, 1.0, 2.0, 25.0] {
        let c = slide(&sq, from, 0.3 + laps * sq.perimeter());
        assert_abs_diff_eq!(c.point.x, 0.8, epsilon = 1e-12);
        assert_abs_diff_eq!(c.point.y, 0.0, epsilon = 1e-12);
    }
    // Stopping exactly on a vertex keeps the normal of the edge it came along.
    let v = slide(&sq, from, 1.5);
    assert_eq!(v.point, Point2::new(2.0, 0.0));
    assert_eq!(v.normal, Vector2::new(0.0, 1.0));
}

/// Every perturbed parameter `u + δ/l` lies in the support `[u + (−w)/l, u + w/l]` as
/// computed in floating point, including at the draws' extremes (the shortcut relies on it).
#[test]
fn perturbed_parameters_stay_inside_the_rounded_support() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let unit = |r: &mut ChaCha8Rng| (r.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let below_one = 1.0 - f64::EPSILON / 2.0;
    for _ in 0..100_000 {
        let u = unit(&mut rng);
        let l = 0.01 + 10.0 * unit(&mut rng);
        let w = 1e-3 * unit(&mut rng) * l;
        let (lo, hi) = (u + (-w) / l, u + w / l);
        for v in [0.0, below_one, unit(&mut rng)] {
            let p = u + (w * (2.0 * v - 1.0)) / l;
            assert!(lo <= p && p <= hi, "{u} {l} {w} {v}");
        }
    }
}

fn fig8a() -> (Polygon, Grasp) {
    let t = paper_trapezoid();
    let h = 3.0 * 3f64.sqrt() / 2.0;
    let at = |x, y| t.contact_at_point(Point2::new(x, y)).unwrap();
    let g = Grasp::new(
        [at(1.5, 0.0), at(4.5, 0.0), at(3.0, h)],
        Friction::from_half_angle_deg(10.0).unwrap(),
    );
    (t, g)
}

#[test]
fn the_shortcut_needs_every_support_on_its_own_edge() {
    let (t, g) = fig8a();
    // Inside the regions (the top finger may move 0.65, see `regions`): certified. A
    // half-width of 1.6 takes the finger at 1.5 past vertex 0: not on its edge, sampled.
    let inside = Perturbation {
        placement_half_width: 0.4,
        friction_half_width_deg: 0.0,
    };
    assert!(support_certified(&t, &g, &inside));
    let across = Perturbation {
        placement_half_width: 1.6,
        friction_half_width_deg: 0.0,
    };
    assert!(!support_certified(&t, &g, &across));
    // Friction alone: force closure at any half-angle (critical angle 0).
    let friction = Perturbation {
        placement_half_width: 0.0,
        friction_half_width_deg: 50.0,
    };
    assert!(support_certified(&t, &g, &friction));
    assert_eq!(
        friction.half_angle_deg(10.0, 0.0),
        MIN_PERTURBED_HALF_ANGLE_DEG
    );
}

#[test]
fn friction_noise_moves_the_half_angle_and_clamps_it() {
    let (t, g) = fig8a();
    let pos = g.contacts.map(|c| boundary_position(&t, c.point).unwrap());
    let p = Perturbation {
        placement_half_width: 0.0,
        friction_half_width_deg: 4.0,
    };
    let q = perturbed_grasp(&t, &g, &pos, &p, [0.1, 0.2, 0.3, 0.75]);
    assert_eq!(q.contacts, g.contacts);
    assert_abs_diff_eq!(q.friction.half_angle_deg(), 12.0, epsilon = 1e-12);
    let q = perturbed_grasp(&t, &g, &pos, &p, [0.1, 0.2, 0.3, 0.0]);
    assert_abs_diff_eq!(q.friction.half_angle_deg(), 6.0, epsilon = 1e-12);
}

#[test]
fn errors_name_the_contact_and_the_missing_samples() {
    let (t, mut g) = fig8a();
    let wide = Perturbation {
        placement_half_width: 3.0,
        friction_half_width_deg: 0.0,
    };
    let mut x = 0.0f64;
    let mut uniform = || {
        x = (x + 0.618_033_988_749_895) % 1.0;
        x
    };
    assert_eq!(
        robust_fc(&t, &g, &wide, 0, &mut uniform),
        Err(RobustnessError::NoSamples)
    );
    g.contacts[1] = Contact::new(Point2::new(3.0, 1.0), Vector2::new(0.0, 1.0)).unwrap();
    assert_eq!(
        robust_fc(&t, &g, &wide, 8, &mut uniform),
        Err(RobustnessError::OffPolygon { contact: 2 })
    );
}
