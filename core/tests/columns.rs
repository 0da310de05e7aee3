//! The batch path over columns (`paper_verdicts_columns` of a `GraspColumns`) gives exactly
//! the scalar verdicts (`paper_verdict`, an independent implementation), and the columns
//! give back every grasp bit for bit.

mod common;

use common::*;
use nalgebra::{Point2, Vector2};
use proptest::prelude::*;
use trigrasp_core::*;

fn columns_verdicts(set: &GraspColumns) -> Vec<Verdict> {
    let mut out = vec![Verdict::Marginal; set.len()];
    paper_verdicts_columns(set, &mut out).expect("one place per grasp");
    out
}

/// Asserts columns = scalar on every grasp (friction per grasp, and, when they share one,
/// one for the set) and returns the counts of the three verdicts.
fn assert_same(grasps: &[Grasp]) -> [usize; 3] {
    let set = GraspColumns::from_grasps(grasps);
    let mut counts = [0; 3];
    for (g, v) in grasps.iter().zip(columns_verdicts(&set)) {
        assert_eq!(v, paper_verdict(g), "{g:?}");
        counts[v as usize] += 1;
    }
    counts
}

/// The bits of a grasp: every double of its contacts, and its friction's.
fn bits(g: &Grasp) -> Vec<u64> {
    let mut b: Vec<u64> = g
        .contacts
        .iter()
        .flat_map(|c| [c.point.x, c.point.y, c.normal.x, c.normal.y])
        .map(f64::to_bits)
        .collect();
    let (s, c) = g.friction.sin_cos();
    let f = &g.friction;
    b.extend([f.half_angle_deg(), f.half_angle(), s, c].map(f64::to_bits));
    b
}

#[test]
fn columns_match_scalar_on_a_million_mixed_and_degenerate_grasps() {
    let mut grasps = mixed(91, 700_000);
    let mut s = Stream::new(17);
    let t = trapezoid();
    grasps.extend((0..150_000).map(|_| free_lattice(&mut s)));
    grasps.extend((0..150_000).map(|_| trapezoid_lattice(&mut s, &t)));
    let counts = assert_same(&grasps);
    assert!(
        counts.iter().all(|&n| n > 5_000),
        "every verdict occurs: {counts:?}"
    );
}

/// One friction for the whole set (as `sample` and sweeps have), at many half-angles.
#[test]
fn columns_with_one_friction_match_scalar_at_many_half_angles() {
    let t = trapezoid();
    let mut s = Stream::new(23);
    for deg in [0.5, 1.0, 10.0, 30.0, 45.0, 60.0, 85.0, 89.9] {
        let f = friction(deg);
        let mut set = GraspColumns::with_friction(f, 20_000);
        let grasps: Vec<_> = (0..20_000).map(|_| on_polygon(&mut s, &t, deg)).collect();
        grasps.iter().for_each(|g| set.push(g));
        assert_eq!(set.one_friction(), Some(f));
        for (g, v) in grasps.iter().zip(columns_verdicts(&set)) {
            assert_eq!(v, paper_verdict(g), "{deg} {g:?}");
        }
    }
}

#[test]
fn columns_handle_every_length_and_both_frictions() {
    let varied = mixed(5, 40);
    let mut s = Stream::new(8);
    let t = trapezoid();
    let shared: Vec<_> = (0..40).map(|_| on_polygon(&mut s, &t, 10.0)).collect();
    for n in 0..=40 {
        assert_same(&varied[..n]);
        assert_same(&shared[..n]);
    }
    assert!(GraspColumns::from_grasps(&shared).one_friction().is_some());
    assert!(GraspColumns::from_grasps(&varied).one_friction().is_none());
    let empty = GraspColumns::default();
    assert!(empty.is_empty());
    assert_eq!(paper_verdicts_columns(&empty, &mut []), Ok(()));
}

#[test]
fn columns_give_back_every_grasp_bit_for_bit() {
    let mut grasps = mixed(12, 5_000);
    // Numbers a renormalisation or a copy through other arithmetic would change: a
    // normal that is not quite unit, negative zeros, a subnormal, huge coordinates.
    let raw = |x: f64, y: f64, nx: f64, ny: f64| Contact {
        point: Point2::new(x, y),
        normal: Vector2::new(nx, ny),
    };
    grasps.push(Grasp::new(
        [
            raw(-0.0, 0.0, 0.6, 0.800_000_000_000_000_1),
            raw(5e-324, -0.0, -0.0, -1.0),
            raw(
                1e300,
                -1e-300,
                std::f64::consts::FRAC_1_SQRT_2,
                0.707_106_781_186_547_5,
            ),
        ],
        friction(33.3),
    ));
    let set = GraspColumns::from_grasps(&grasps);
    assert_eq!(set.len(), grasps.len());
    for (i, g) in grasps.iter().enumerate() {
        let back = set.grasp(i).expect("in range");
        assert_eq!(bits(&back), bits(g), "{i}");
    }
    assert_eq!(set.grasp(grasps.len()), None);
    let last = grasps.len() - 1;
    assert_eq!(set.nx(0)[last].to_bits(), 0.6f64.to_bits());
    assert_eq!(set.ny(0)[last], 0.800_000_000_000_000_1);
    assert_eq!(set.x(1)[last].to_bits(), 5e-324f64.to_bits());
    assert_eq!(set.y(1)[last].to_bits(), (-0.0f64).to_bits());
    assert!(set.x(3).is_empty());
}

#[test]
fn a_set_turns_to_one_friction_per_grasp_and_back_when_cleared() {
    let (a, b) = (fig8a(), fig8a().with_friction(friction(30.0)));
    let mut set = GraspColumns::with_friction(friction(10.0), 4);
    set.push(&a);
    set.push(&a);
    assert_eq!(set.one_friction(), Some(friction(10.0)));
    set.push(&b);
    set.push(&a);
    assert_eq!(set.one_friction(), None);
    let back: Vec<_> = (0..4).map(|i| set.grasp(i).unwrap()).collect();
    assert_eq!(back, [a, a, b, a]);
    assert_eq!(
        columns_verdicts(&set),
        [a, a, b, a].map(|g| paper_verdict(&g))
    );
    set.clear();
    assert!(set.is_empty());
    assert_eq!(set.one_friction(), Some(friction(10.0)));
    set.push(&b);
    assert_eq!(set.one_friction(), Some(friction(30.0)));
    assert_eq!(set.grasp(0), Some(b));
}

#[test]
fn an_output_of_another_length_is_refused_untouched() {
    let set = GraspColumns::from_grasps(&mixed(1, 3));
    let mut out = [Verdict::Marginal; 2];
    let e = paper_verdicts_columns(&set, &mut out).unwrap_err();
    assert_eq!(
        e,
        VerdictsLengthError {
            grasps: 3,
            verdicts: 2
        }
    );
    assert_eq!(
        e.to_string(),
        "2 places for the verdicts of 3 grasps (give one per grasp)"
    );
    assert_eq!(out, [Verdict::Marginal; 2]);
    assert!(paper_verdicts_columns(&set, &mut [Verdict::None; 4]).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Any batch of arbitrary grasps, any friction each (or all the first one's).
    #[test]
    fn columns_equal_scalar_on_arbitrary_batches(
        grasps in prop::collection::vec(
            common::arb::grasp(),
            0..40,
        ),
        shared in any::<bool>(),
    ) {
        let grasps: Vec<Grasp> = match grasps.first() {
            Some(first) if shared => grasps.iter().map(|g| g.with_friction(first.friction)).collect(),
            _ => grasps,
        };
        let set = GraspColumns::from_grasps(&grasps);
        let alike = grasps.iter().all(|g| g.friction == grasps[0].friction);
        prop_assert_eq!(set.one_friction().is_some(), !grasps.is_empty() && alike);
        for (i, (g, v)) in grasps.iter().zip(columns_verdicts(&set)).enumerate() {
            prop_assert_eq!(v, paper_verdict(g));
            prop_assert_eq!(bits(&set.grasp(i).unwrap()), bits(g));
        }
    }
}
