//! The exact signs of the paper's test against rounded geometry where it is clear, exact
//! integer arithmetic, and the extremes of the range.

use super::*;

fn given(x: f64, y: f64, ex: f64, ey: f64) -> ExactEdge {
    ExactEdge {
        apex: Point2::new(x, y),
        kind: EdgeKind::Given(Vector2::new(ex, ey)),
    }
}

fn toward(x: f64, y: f64, tx: f64, ty: f64, forward: bool) -> ExactEdge {
    ExactEdge {
        apex: Point2::new(x, y),
        kind: EdgeKind::Toward {
            to: Point2::new(tx, ty),
            forward,
        },
    }
}

/// The side of `B` from rounded arithmetic, where it is clear.
fn rounded_side(i: &ExactEdge, j: &ExactEdge, k: &ExactEdge) -> f64 {
    let (ej, ek, ei) = (j.force(), k.force(), i.force());
    let t = (k.apex - j.apex).perp(&ek) / ej.perp(&ek);
    let b = j.apex + ej * t;
    (b - i.apex).perp(&ei) / (ei.norm() * (b - i.apex).norm())
}

#[test]
fn the_side_of_b_is_minus_det_times_the_cross_on_clear_cases() {
    let mut next = crate::predicate::tests::stream(0x51de_0fb0);
    let mut checked = 0;
    for n in 0..20_000 {
        let mut p = || Point2::new(next(), next());
        let (ci, cj, ck, t) = (p(), p(), p(), p());
        let mut v = || Vector2::new(next(), next());
        let edge = |c: Point2<f64>, v: Vector2<f64>, m: usize| {
            if n % 3 == m {
                toward(c.x, c.y, t.x, t.y, n % 2 == 0)
            } else {
                given(c.x, c.y, v.x, v.y)
            }
        };
        let (i, j, k) = (edge(ci, v(), 0), edge(cj, v(), 1), edge(ck, v(), 2));
        let r = rounded_side(&i, &j, &k);
        if !r.is_finite() || r.abs() < 1e-6 {
            continue;
        }
        let s = line_det(&i, &j, &k).flip().as_i8() * edge_cross(&j, &k).as_i8();
        assert_eq!(f64::from(s), r.signum(), "{i:?} {j:?} {k:?}");
        assert_eq!(line_det(&i, &j, &k), line_det_exact(&i, &j, &k));
        assert_eq!(edge_cross(&j, &k), edge_cross_exact(&j, &k));
        checked += 1;
    }
    assert!(checked > 15_000, "{checked}");
}

#[test]
fn exact_zeros_far_from_the_origin() {
    // B = (1, 1) + 2^45 on the line through C_i along e_i: exactly zero, though no
    // rounded intersection would say so.
    let s = 2f64.powi(45);
    let i = given(s + 3.0, s + 3.0, 1.0, 1.0);
    let j = toward(s, s + 1.0, s + 1.0, s + 1.0, true);
    let k = given(s + 1.0, s + 0.1, 0.0, 3.0);
    assert_eq!(line_det(&i, &j, &k), Sign::Zero);
    // Nudged by one ulp of 0.1, the point leaves the line: not zero.
    let k2 = given(s + 1.0 + 2f64.powi(-7), s + 0.1, 0.0, 3.0);
    assert_ne!(line_det(&i, &j, &k2), Sign::Zero);
    // Parallel lines: the cross is exactly zero.
    let a = toward(s, s, s + 3.0, s + 1.0, false);
    let b = given(7.0, 8.0, 3.0, 1.0);
    assert_eq!(edge_cross(&a, &b), Sign::Zero);
    assert_eq!(edge_moment(&a, Point2::new(s - 3.0, s - 1.0)), Sign::Zero);
    assert_eq!(edge_moment(&a, Point2::new(s, s + 1.0)), Sign::Negative);
}

/// An edge as small integers: its contact, its direction or target, its kind.
type LatticeEdge = ((i64, i64), (i64, i64), u8);

/// An edge from small integers, shifted by `s` (exact: every coordinate is an
/// integer below 2^53): `kind` 0 a given direction, 1 and 2 towards a point.
fn lattice_edge(s: f64, (x, y): (i64, i64), (u, v): (i64, i64), kind: u8) -> ExactEdge {
    let (x, y) = (x as f64 + s, y as f64 + s);
    match kind {
        0 => given(x, y, u as f64, v as f64),
        k => toward(x, y, u as f64 + s, v as f64 + s, k == 1),
    }
}

/// The oracle: `det[w_i; w_j; w_k]` with rows `(f.x, f.y, (C − C_i) × f)` expanded by
/// cofactors in `i128` on the unshifted integers (exact: every entry is below 2^12).
fn det_i128(rows: [LatticeEdge; 3]) -> i128 {
    let ci = rows[0].0;
    let w = rows.map(|((x, y), (u, v), kind)| {
        let (fx, fy) = match kind {
            0 => (u, v),
            1 => (u - x, v - y),
            _ => (x - u, y - v),
        };
        let (dx, dy) = (x - ci.0, y - ci.1);
        [fx as i128, fy as i128, (dx * fy - dy * fx) as i128]
    });
    let minor = |a: usize, b: usize| w[1][a] * w[2][b] - w[1][b] * w[2][a];
    w[0][0] * minor(1, 2) - w[0][1] * minor(0, 2) + w[0][2] * minor(0, 1)
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 2_000,
        rng_seed: proptest::test_runner::RngSeed::Fixed(15),
        failure_persistence: None,
        ..proptest::prelude::ProptestConfig::default()
    })]
    #[test]
    fn line_det_and_edge_cross_are_the_exact_integer_signs(
        pts in proptest::array::uniform3(((-6i64..=6, -6i64..=6), (-6i64..=6, -6i64..=6), 0u8..3)),
        shift in proptest::sample::select(vec![0.0, 0.5, 1024.0, 2f64.powi(45), -2f64.powi(40)]),
    ) {
        // A given direction must be non-zero and a moved edge must point elsewhere.
        for &((x, y), (u, v), kind) in &pts {
            proptest::prop_assume!(if kind == 0 { (u, v) != (0, 0) } else { (u, v) != (x, y) });
        }
        let [i, j, k] = pts.map(|(c, t, kind)| lattice_edge(shift, c, t, kind));
        let want = det_i128(pts);
        proptest::prop_assert_eq!(line_det(&i, &j, &k).as_i8() as i128, want.signum());
        // The scalar test's shared filter parts give the same sign.
        let dets = PairDets::new([[i, i], [j, j], [k, k]]);
        proptest::prop_assert_eq!(dets.sign(1, 0, 1), line_det(&i, &j, &k));
        let f = |(c, t, kind): LatticeEdge| match kind {
            0 => (t.0 as i128, t.1 as i128),
            1 => ((t.0 - c.0) as i128, (t.1 - c.1) as i128),
            _ => ((c.0 - t.0) as i128, (c.1 - t.1) as i128),
        };
        let (a, b) = (f(pts[1]), f(pts[2]));
        let want_cross = (a.0 * b.1 - a.1 * b.0).signum();
        proptest::prop_assert_eq!(edge_cross(&j, &k).as_i8() as i128, want_cross);
    }
}

#[test]
fn tiny_rows_do_not_underflow() {
    // Three moved edges whose lines meet at (1.5, 1.5), in a scene of extent ~2^-338
    // (within crate::range): the exact determinant is a product of three rows of
    // size ~2^-338 each, far below the doubles unless each row is normalised.
    let t = 2f64.powi(-340);
    let (i, j, k) = (
        toward(0.0, 0.0, t, t, true),
        toward(3.0 * t, 0.0, 0.0, 3.0 * t, true),
        toward(1.5 * t, 5.0 * t, 1.5 * t, -t, false),
    );
    assert_eq!(line_det(&i, &j, &k), Sign::Zero);
    // Moved by one ulp of the vertical line's x: no longer through the crossing, and
    // the sign is the one of the same grasp at unit scale.
    let nudge = |e: ExactEdge, s: f64| ExactEdge {
        apex: Point2::new(f64::from_bits((1.5 * s).to_bits() + 1), 5.0 * s),
        kind: match e.kind {
            EdgeKind::Toward { forward, .. } => EdgeKind::Toward {
                to: Point2::new(f64::from_bits((1.5 * s).to_bits() + 1), -s),
                forward,
            },
            g => g,
        },
    };
    let unit = [
        toward(0.0, 0.0, 1.0, 1.0, true),
        toward(3.0, 0.0, 0.0, 3.0, true),
        nudge(k, 1.0),
    ];
    let want = line_det(&unit[0], &unit[1], &unit[2]);
    assert_ne!(want, Sign::Zero);
    assert_eq!(line_det(&i, &j, &nudge(k, t)), want);
    assert_eq!(line_det_exact(&i, &j, &nudge(k, t)), want);
}

#[test]
fn huge_rows_do_not_overflow() {
    let i = toward(-1e100, 3e99, 1e100, -2e99, true);
    let j = toward(1e100, -2e99, -1e100, 1e100, false);
    let k = toward(5e99, 5e99, -3e100, 7e99, true);
    // The filter overflows (its bound is infinite); the exact path decides.
    let (det, bound) = line_det_filter(
        (i.apex.x, i.apex.y),
        (i.force().x, i.force().y),
        (j.apex.x, j.apex.y, j.force().x, j.force().y),
        (k.apex.x, k.apex.y, k.force().x, k.force().y),
    );
    assert!(filtered(det, bound).is_none());
    let scaled = |e: &ExactEdge| ExactEdge {
        apex: e.apex * 2f64.powi(-330),
        kind: match e.kind {
            EdgeKind::Toward { to, forward } => EdgeKind::Toward {
                to: to * 2f64.powi(-330),
                forward,
            },
            g => g,
        },
    };
    let want = line_det(&scaled(&i), &scaled(&j), &scaled(&k));
    assert_ne!(want, Sign::Zero);
    assert_eq!(line_det(&i, &j, &k), want);
}

/// [`LINE_DET_BOUND`] and [`EDGE_CROSS_BOUND`] hold where the filters round: integer
/// contacts and forces large enough that every product rounds (but every rounded value
/// is still an integer, so `i128` is an exact oracle), some nearly degenerate (`f_k`
/// nearly along `f_i`, `C_k` nearly on a line), stay within their bounds of the exact
/// values. With either bound at 0, or at a tenth of its value, this fails.
#[test]
fn the_filters_round_within_their_bounds() {
    let mut next = crate::predicate::tests::stream(0x0b0d_11e5);
    let (mut rounded, mut worst_det, mut worst_cross) = (0, 0.0f64, 0.0f64);
    for n in 0..100_000 {
        let mut int = |bits: i32| (next() * 2f64.powi(bits)).round();
        let (ci, cj) = ((int(40), int(40)), (int(40), int(40)));
        let (fi, fj) = ((int(27), int(27)), (int(27), int(27)));
        let near = n % 2 == 0;
        // Nearly degenerate: f_k a few units off f_i, C_k a few units off C_i + f_j.
        let fk = if near {
            (fi.0 + int(2), fi.1 + int(2))
        } else {
            (int(27), int(27))
        };
        let ck = if near {
            (ci.0 + fj.0 + int(2), ci.1 + fj.1 + int(2))
        } else {
            (int(40), int(40))
        };
        let (det, det_bound) =
            line_det_filter(ci, fi, (cj.0, cj.1, fj.0, fj.1), (ck.0, ck.1, fk.0, fk.1));
        let i = |x: f64| x as i128;
        let moment = |c: (f64, f64), f: (f64, f64)| {
            (i(c.0) - i(ci.0)) * i(f.1) - (i(c.1) - i(ci.1)) * i(f.0)
        };
        let cross = |a: (f64, f64), b: (f64, f64)| i(a.0) * i(b.1) - i(a.1) * i(b.0);
        let exact = moment(cj, fj) * cross(fk, fi) + moment(ck, fk) * cross(fi, fj);
        assert_eq!(det, det.round(), "an integer-valued filter");
        let error = (i(det) - exact).abs() as f64;
        assert!(
            error <= det_bound,
            "{ci:?} {fi:?} {cj:?} {fj:?} {ck:?} {fk:?}: {error} > {det_bound}"
        );
        let (x, x_bound) = edge_cross_filter(fk.0, fk.1, fi.0, fi.1);
        assert_eq!(x, x.round(), "an integer-valued filter");
        let x_error = (i(x) - cross(fk, fi)).abs() as f64;
        assert!(x_error <= x_bound, "{fk:?} {fi:?}: {x_error} > {x_bound}");
        rounded += usize::from(error > 0.0);
        worst_det = worst_det.max(error / (det_bound / LINE_DET_BOUND * EPSILON));
        worst_cross = worst_cross.max(x_error / (x_bound / EDGE_CROSS_BOUND * EPSILON));
    }
    // The filters round, and come within a few ε·P of their bounds (about 3ε of 12ε,
    // 2ε of 6ε).
    assert!(rounded > 50_000, "{rounded} rounded");
    assert!(
        worst_det > 1.2 && worst_cross > 0.6,
        "{worst_det}, {worst_cross}"
    );
}
