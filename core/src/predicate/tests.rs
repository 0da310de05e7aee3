use super::dot::pow2;
use super::*;

/// A seeded xorshift stream of doubles in `[-1, 1)` for the kernel's tests.
pub(crate) fn stream(seed: u64) -> impl FnMut() -> f64 {
    let mut x = seed;
    move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// [`stream`] mapped to `[0, 1)`: `(x + 1) / 2` of each draw.
pub(crate) fn unit_stream(seed: u64) -> impl FnMut() -> f64 {
    let mut next = stream(seed);
    move || (next() + 1.0) / 2.0
}

#[test]
fn side_matches_the_cross_product_on_easy_values() {
    let p = Point2::new(3.0, 1.0);
    let q = Point2::new(1.0, 1.0);
    // (p − q) × v = (2, 0) × (0, 1) = 2.
    assert_eq!(side(p, q, Vector2::new(0.0, 1.0)), Sign::Positive);
    assert_eq!(side(q, p, Vector2::new(0.0, 1.0)), Sign::Negative);
    assert_eq!(side(p, q, Vector2::new(1.0, 0.0)), Sign::Zero);
}

#[test]
fn side_is_exact_where_the_rounded_difference_is_not() {
    // p − q rounds to (1, 1), parallel to v, but the exact difference is not.
    let p = Point2::new(1.0, 1.0);
    let q = Point2::new(1e-17, 0.0);
    let v = Vector2::new(1.0, 1.0);
    let rounded = (p - q).perp(&v);
    assert_eq!(rounded, 0.0);
    // (p − q) × v = (1 − 1e-17)·1 − 1·1 = −1e-17.
    assert_eq!(side(p, q, v), Sign::Negative);
}

/// Random inputs, many of them nearly degenerate (a third vector built from the first
/// two, a point nudged onto a line), where the filter must defer to the exact answer.
#[test]
fn the_filter_never_changes_an_exact_sign() {
    let mut next = stream(0x9e37_79b9_7f4a_7c15);
    for _ in 0..200_000 {
        let v3 = |n: &mut dyn FnMut() -> f64| Vector3::new(n(), n(), n());
        let (a, b) = (v3(&mut next), v3(&mut next));
        let (s, t) = (next(), next());
        let c = a * s + b * t + v3(&mut next) * 1e-17 * next();
        let d = v3(&mut next) * next();
        let exact = Sign::of(orient3d(c3(a), c3(b), c3(c), c3(d)));
        assert_eq!(orient4_sign(a, b, c, d), exact);
        let exact0 = Sign::of(orient3d(c3(a), c3(b), c3(c), c3(Vector3::zeros())));
        assert_eq!(det3_sign(a, b, c), exact0);
        assert_eq!(SpanPlane::new(b, c).side(a), exact0, "a cyclic permutation");
        let (u, w) = (Vector2::new(a.x, a.y), Vector2::new(b.x, b.y));
        let near = u * s + Vector2::new(next(), next()) * 1e-17;
        let z = Coord { x: 0.0, y: 0.0 };
        assert_eq!(cross_sign(u, near), Sign::of(orient2d(c2(u), c2(near), z)));
        assert_eq!(cross_sign(u, w), Sign::of(orient2d(c2(u), c2(w), z)));
        let (p, q) = (Point2::from(u * 1e3), Point2::from(w));
        let v = (p - q) * (1.0 + 1e-16 * next());
        assert_eq!(side(p, q, v), side_exact(p, q, v));
        assert_eq!(side(p, q, near), side_exact(p, q, near));
    }
}

/// `side_exact`'s expansions against two independent oracles: `robust`'s orient3d of
/// the 3×3 form in `side`'s doc, on random and nearly degenerate doubles (points on
/// the line nudged by units in the last place, far from the origin), and integer
/// arithmetic on lattice points and directions scaled by powers of two.
#[test]
fn side_exact_is_orient3d_and_integer_arithmetic() {
    let by_orient3d = |p: Point2<f64>, q: Point2<f64>, v: Vector2<f64>| {
        Sign::of(orient3d(
            c3(Vector3::new(q.x, q.y, 1.0)),
            c3(Vector3::new(p.x, p.y, 1.0)),
            c3(Vector3::new(v.x, v.y, 0.0)),
            Coord3D {
                x: 0.0,
                y: 0.0,
                z: 0.0,
            },
        ))
    };
    let mut next = stream(0x2b99_2ddf_a232_49d6);
    let (mut zeros, mut decided) = (0, 0);
    for n in 0..300_000 {
        let far = [1.0, 1e6, 1e-6, 1e90][n % 4];
        let q = Point2::new(next() * far, next() * far);
        let v = Vector2::new(next(), next());
        let t = next() * far;
        let mut p = q + v * t;
        if n % 3 == 0 {
            p.x = f64::from_bits(p.x.to_bits().wrapping_add(n as u64 % 5));
        }
        let exact = by_orient3d(p, q, v);
        assert_eq!(side_exact(p, q, v), exact, "{p:?} {q:?} {v:?}");
        assert_eq!(side_expansion(p, q, v), exact, "{p:?} {q:?} {v:?}");
        decided += usize::from(side_dd(p, q, v).is_some());
        // Lattice: small integers times 2^k (every product exact in i128).
        let i = |n: &mut dyn FnMut() -> f64| (n() * 40.0).round();
        let (k, m) = ([-30, 0, 20][n % 3], [-10, 0, 7][(n / 3) % 3]);
        let (px, py, qx, qy) = (i(&mut next), i(&mut next), i(&mut next), i(&mut next));
        let (mut vx, mut vy) = (i(&mut next), i(&mut next));
        if n % 4 == 1 {
            // Along p − q: exactly zero.
            (vx, vy) = (px - qx, py - qy);
        }
        let s = |x: f64, e: i32| x * 2f64.powi(e);
        let (p, q) = (
            Point2::new(s(px, k), s(py, k)),
            Point2::new(s(qx, k), s(qy, k)),
        );
        let v = Vector2::new(s(vx, m), s(vy, m));
        let exact = (px as i128 - qx as i128) * vy as i128 - (py as i128 - qy as i128) * vx as i128;
        zeros += usize::from(exact == 0);
        assert_eq!(
            side_exact(p, q, v).as_i8(),
            exact.signum() as i8,
            "{p:?} {q:?} {v:?}"
        );
        assert_eq!(side_expansion(p, q, v).as_i8(), exact.signum() as i8);
    }
    // Exact zeros whose four products are not doubles (40-bit factors): q = p + 2^j·v
    // exactly, so (p − q) × v = 0 while the products' low parts and the tail's
    // roundings are not; the double-double stage must leave them to the expansion.
    let bits40 =
        |n: &mut dyn FnMut() -> f64| (n() * (1u64 << 40) as f64).round() / (1u64 << 40) as f64;
    for n in 0..100_000 {
        let p = Point2::new(bits40(&mut next), bits40(&mut next));
        let v = Vector2::new(bits40(&mut next), bits40(&mut next));
        let q = p + v * 2f64.powi(n % 5 - 2);
        assert_eq!(q - p, v * 2f64.powi(n % 5 - 2), "q − p exact");
        assert_eq!(side_exact(p, q, v), Sign::Zero, "{p:?} {q:?} {v:?}");
        assert_eq!(side_exact(q, p, v), Sign::Zero, "{p:?} {q:?} {v:?}");
        // Nudged a unit in the last place: not zero, and the stages agree.
        let r = Point2::new(f64::from_bits(q.x.to_bits() + 1), q.y);
        assert_eq!(side_exact(p, r, v), by_orient3d(p, r, v));
    }
    assert!(zeros > 70_000, "{zeros}");
    // The double-double stage decides the nudged points, not only the easy ones.
    assert!(decided > 250_000, "{decided}");
}

/// [`SIDE_DD_BOUND`] holds: on integer points and directions up to 2^55, where every
/// product is exact in i128 (the oracle) and every partial sum of the double-double
/// stage is an integer, its `s + tail` stays within the bound of the exact value, and
/// a sign it decides is the exact sign. The points are near the line (`q = p + t·v`,
/// moved by a few units), so the four products, up to 2^110, cancel far below their
/// size, and the tail's terms, up to 2^58, round in units: the worst error is about
/// 1.3·u²·M, and with the bound at `u²·M` (or 0) the test fails.
#[test]
fn the_double_double_side_stays_within_its_bound() {
    let mut next = stream(0x51de_dd00_b0d0_0001);
    let big = |n: &mut dyn FnMut() -> f64| (n() * 2f64.powi(55)).round();
    let (mut inexact, mut decided, mut worst) = (0, 0, 0.0f64);
    for n in 0..200_000 {
        let (p, v) = (
            Point2::new(big(&mut next), big(&mut next)),
            Vector2::new(big(&mut next), big(&mut next)),
        );
        let t = [1.0, -1.0, 2.0][n % 3];
        let nudge = |n: &mut dyn FnMut() -> f64| (n() * 4.0).round();
        let q = Point2::new(
            p.x + t * v.x + nudge(&mut next),
            p.y + t * v.y + nudge(&mut next),
        );
        let i = |x: f64| x as i128;
        let exact = (i(p.x) - i(q.x)) * i(v.y) - (i(p.y) - i(q.y)) * i(v.x);
        let (s, tail, bound) = side_dd_parts(p, q, v);
        assert!(
            s == s.round() && tail == tail.round(),
            "an integer-valued stage"
        );
        let error = (i(s) + i(tail) - exact).abs() as f64;
        assert!(
            error <= bound,
            "{p:?} {q:?} {v:?}: error {error}, bound {bound}"
        );
        if let Some(sign) = side_dd(p, q, v) {
            assert_eq!(sign.as_i8(), exact.signum() as i8, "{p:?} {q:?} {v:?}");
            decided += 1;
        }
        inexact += usize::from(error > 0.0);
        worst = worst.max(error / bound);
    }
    // The stage rounds, and decides most of these.
    assert!(
        inexact > 1_000 && decided > 100_000,
        "{inexact} inexact, {decided} decided"
    );
    assert!(worst > 0.05, "the worst error is {worst} of the bound");
}

/// The lane forms decide only what is exact: on random and nearly degenerate inputs
/// every decided lane sign has the exact predicate's sign.
#[test]
fn lane_predicates_never_contradict_the_exact_ones() {
    let mut next = stream(0x2545_f491_4f6c_dd1d);
    let check = |lane: f64, exact: Sign| {
        let s = match (lanes::is_positive(lane), lanes::is_negative(lane)) {
            (true, _) => Sign::Positive,
            (_, true) => Sign::Negative,
            _ => return false,
        };
        assert_eq!(s, exact, "{lane}");
        true
    };
    let (mut decided, mut undecided) = (0, 0);
    for n in 0..100_000 {
        let (u, w) = (Vector2::new(next(), next()), Vector2::new(next(), next()));
        let (p, q) = (Point2::from(u * 1e3), Point2::from(w));
        // Nearly parallel, exactly parallel (rounded) and general directions; the
        // trimmed edge `p → q` far from the origin half the time.
        let shift = if n % 2 == 0 { 0.0 } else { 2f64.powi(40) };
        let (p, q) = (p + Vector2::repeat(shift), q + Vector2::repeat(shift));
        let toward = ExactEdge {
            apex: p,
            kind: EdgeKind::Toward {
                to: q,
                forward: n % 4 < 2,
            },
        };
        let f = toward.force();
        let dir = match n % 3 {
            0 => f * (1.0 + 1e-16 * next()),
            1 => f + Vector2::new(next(), next()) * 1e-14,
            _ => Vector2::new(next(), next()),
        };
        let c = q + (p - q) * next();
        let given = |at: Point2<f64>, v: Vector2<f64>| ExactEdge {
            apex: at,
            kind: EdgeKind::Given(v),
        };
        let (i, k) = (given(c, Vector2::new(next(), next())), given(q, dir));
        let fi = i.force();
        let cross = lanes::edge_cross(f.x, f.y, dir.x, dir.y);
        let flag = lanes::edge_cross_flag(f.x, f.y, dir.x, dir.y);
        assert_eq!(flag.decided, !cross.is_nan());
        assert!(!flag.decided || flag.positive == lanes::is_positive(cross));
        // The flag of the shared parts says what the whole filter says.
        let (tj, xki) = (
            moment_terms((c.x, c.y), (p.x, p.y), (f.x, f.y)),
            cross_terms((dir.x, dir.y), (fi.x, fi.y)),
        );
        let (tk, xij) = (
            moment_terms((c.x, c.y), (q.x, q.y), (dir.x, dir.y)),
            cross_terms((fi.x, fi.y), (f.x, f.y)),
        );
        let under = underflow_allowance(tj.1 + tk.1 + xki.1 + xij.1);
        let det_flag = lanes::line_det_flag(tj, xki, tk, xij, under);
        let det = lanes::line_det(
            (c.x, c.y),
            (fi.x, fi.y),
            (p.x, p.y, f.x, f.y),
            (q.x, q.y, dir.x, dir.y),
        );
        assert_eq!(det_flag.decided, !det.is_nan());
        assert!(!det_flag.decided || det_flag.positive == lanes::is_positive(det));
        for ok in [
            check(cross, edge_cross(&toward, &k)),
            check(
                lanes::line_det(
                    (c.x, c.y),
                    (fi.x, fi.y),
                    (p.x, p.y, f.x, f.y),
                    (q.x, q.y, dir.x, dir.y),
                ),
                line_det(&i, &toward, &k),
            ),
        ] {
            if ok {
                decided += 1
            } else {
                undecided += 1
            }
        }
    }
    // The general cases are decided; the degenerate ones are left to the exact path.
    assert!(
        decided > 60_000 && undecided > 5_000,
        "{decided} {undecided}"
    );
    assert!(
        lanes::edge_cross(1.0, 2.0, 2.0, 4.0).is_nan(),
        "exact zero: undecided"
    );
}

/// Where `trim_orientation` decides, the moment of every rounded unit direction
/// between two of the contacts about the third has the orientation's sign (what the
/// batch path's table of H assumes), on nearly collinear contacts at several scales.
#[test]
fn a_decided_trim_orientation_signs_every_rounded_trim_direction() {
    let mut next = stream(0x51_7cc1_b727_220a);
    let (mut decided, mut close) = (0, 0);
    for n in 0..300_000 {
        let scale = [1.0, 1e-3, 1e6][n % 3];
        let shift = Vector2::new(next(), next()) * [0.0, 1.0, 1e6][n % 3];
        let a = Point2::new(next(), next()) * scale + shift;
        let b = Point2::new(next(), next()) * scale + shift;
        let off = 10f64.powf(-17.0 + 5.0 * (next() + 1.0) / 2.0);
        let c = a + (b - a) * next() + Vector2::new(next(), next()) * off * scale;
        let lane = lanes::trim_orientation(a.x, a.y, b.x, b.y, c.x, c.y);
        // The flags the batch path reads say the same.
        let flag = lanes::trim_orientation_flags(a.x, a.y, b.x, b.y, c.x, c.y);
        assert_eq!(flag.decided, !lane.is_nan());
        assert!(!flag.decided || flag.positive == lanes::is_positive(lane));
        if lane.is_nan() {
            continue;
        }
        decided += 1;
        let o = orient(a, b, c);
        assert_eq!(lanes::is_positive(lane), o == Sign::Positive);
        let pts = [a, b, c];
        for (p, q, t) in [
            (0, 1, 2),
            (1, 2, 0),
            (2, 0, 1),
            (0, 2, 1),
            (2, 1, 0),
            (1, 0, 2),
        ] {
            let u = crate::contact::unit(pts[t] - pts[q]).unwrap();
            let expect = if (p + 1) % 3 == q { o } else { o.flip() };
            assert_eq!(side(pts[q], pts[p], u), expect, "{a} {b} {c}");
            assert_eq!(side(pts[q], pts[p], -u), expect.flip(), "{a} {b} {c}");
        }
        close += usize::from(off < 1e-13);
    }
    assert!(decided > 100_000 && close > 20_000, "{decided} {close}");
}

/// `edge_moments` decides only exact signs of the rounded cone edges' moments: on
/// contacts placed nearly on an edge's line (at several scales and offsets).
#[test]
fn edge_moments_never_contradict_side() {
    let mut next = stream(0x3c6e_f372_fe94_f82b);
    let (mut decided, mut undecided) = (0, 0);
    for n in 0..300_000 {
        let scale = [1.0, 1e-4, 1e5][n % 3];
        let shift = Vector2::new(next(), next()) * [0.0, 1.0, 1e6][n % 3];
        let a = next() * std::f64::consts::PI;
        let normal = crate::contact::unit(Vector2::new(a.cos(), a.sin())).unwrap();
        let contact =
            crate::Contact::new(Point2::new(next(), next()) * scale + shift, normal).unwrap();
        let friction =
            crate::Friction::from_half_angle_deg(1.0 + 88.0 * (next() + 1.0) / 2.0).unwrap();
        let cone = crate::FrictionCone::new(&contact, &friction);
        let b = n % 2;
        let off = 10f64.powf(-18.0 + 6.0 * (next() + 1.0) / 2.0);
        let pivot = contact.point
            + cone.edges[b].dir * (next() * scale)
            + Vector2::new(next(), next()) * off * scale;
        let d = contact.point - pivot;
        let (sin, cos) = friction.sin_cos();
        let m = lanes::edge_moments(d.x, d.y, normal.x, normal.y, cos, sin);
        let flags = lanes::edge_moment_flags(d.x, d.y, normal.x, normal.y, cos, sin);
        for (f, lane) in flags.iter().zip(m) {
            assert_eq!(f.decided, !lane.is_nan());
            assert!(!f.decided || f.positive == lanes::is_positive(lane));
        }
        for (e, lane) in cone.edges.iter().zip(m) {
            let exact = side(contact.point, pivot, e.dir);
            if lane.is_nan() {
                undecided += 1;
                continue;
            }
            decided += 1;
            let s = if lanes::is_positive(lane) {
                Sign::Positive
            } else {
                Sign::Negative
            };
            assert_eq!(s, exact, "{contact:?} {pivot} {friction:?}");
        }
    }
    assert!(
        decided > 300_000 && undecided > 10_000,
        "{decided} {undecided}"
    );
}

/// The second filter of `cross_sign` (equal rounded products) against `robust`.
#[test]
fn equal_products_are_signed_exactly() {
    let mut next = stream(0x1234_5678_9abc_def1);
    let z = Coord { x: 0.0, y: 0.0 };
    let mut decided = 0;
    for n in 0..200_000 {
        let u = Vector2::new(next(), next());
        // Equal, opposite, and nearly parallel vectors: equal rounded products often.
        let v = match n % 3 {
            0 => u,
            1 => -u * 2.0,
            _ => u * (1.0 + f64::EPSILON * next()),
        };
        let (l, r) = (u.x * v.y, u.y * v.x);
        if let Some(s) = equal_products(u, v, l, r) {
            decided += 1;
            assert_eq!(s, Sign::of(orient2d(c2(u), c2(v), z)), "{u:?} {v:?}");
        }
        assert_eq!(cross_sign(u, v), Sign::of(orient2d(c2(u), c2(v), z)));
    }
    assert!(decided > 100_000, "{decided}");
}

#[test]
fn det3_is_antisymmetric() {
    let a = Vector3::new(0.3, -1.2, 0.7);
    let b = Vector3::new(1.1, 0.4, -0.2);
    let c = Vector3::new(-0.5, 0.9, 1.3);
    assert_eq!(det3_sign(a, b, c), det3_sign(b, a, c).flip());
    assert_eq!(det3_sign(a, b, c), det3_sign(b, c, a));
}

#[test]
fn dot3_agrees_with_integer_arithmetic_even_under_cancellation() {
    // a_i = m_i·2⁻²⁰, b_i = n_i·2⁻²⁵ with integers |m| < 2⁴⁵, |n| < 2²⁰: every double is
    // exact and a·b = (Σ m_i n_i)·2⁻⁴⁵ exactly, Σ m_i n_i in i128.
    // The documented accuracy, 2⁻⁴⁴, written out: the test must fail if the constant is
    // loosened, so it does not read DOT_RELATIVE_ERROR.
    let spec = 1.0 / (1u64 << 44) as f64;
    let mut next = stream(0x0dd_ba11_5eed);
    let int = |x: f64, bits: i32| (x * 2f64.powi(bits)).trunc() as i128;
    let (mut zero, mut tiny, mut moderate) = (0, 0, 0);
    for n in 0..100_000 {
        let (n1, n2) = (int(next(), 20), int(next(), 20));
        let n3 = int(next(), 20) | 1;
        let (m1, m2, m3) = if n % 4 == 0 {
            // Exactly orthogonal: (k·n2, −k·n1, 0)·(n1, n2, n3) = 0.
            let k = int(next(), 24);
            (k * n2, -k * n1, 0)
        } else if n % 4 == 1 {
            // The third product cancels the first two to 1e-2 … 1e-7 of their size: the
            // floating-point sum is off by more than 2⁻⁴⁴ of the result, but not by much
            // more than 1e-9 of it.
            let (m1, m2) = (int(next(), 45), int(next(), 45));
            let size = (m1 * n1).abs() + (m2 * n2).abs();
            let keep = size as f64 * 10f64.powf(-2.0 - 5.0 * (next() + 1.0) / 2.0);
            (m1, m2, (-(m1 * n1 + m2 * n2) + keep as i128) / n3)
        } else {
            // The third product nearly cancels the first two.
            let (m1, m2) = (int(next(), 45), int(next(), 45));
            (m1, m2, -(m1 * n1 + m2 * n2) / n3 + [0, 1, -3][n % 3])
        };
        let exact = m1 * n1 + m2 * n2 + m3 * n3;
        if m3.abs() >= 1 << 53 {
            continue;
        }
        let a = Vector3::new(m1 as f64, m2 as f64, m3 as f64) * 2f64.powi(-20);
        let b = Vector3::new(n1 as f64, n2 as f64, n3 as f64) * 2f64.powi(-25);
        // The last scale makes every product underflow (about 2⁻¹¹⁰⁰): the sign must
        // still be exact, and the value within the spec or a few subnormal units.
        for (scale_a, scale_b) in [(0, 0), (600, -700), (-500, -400), (-560, -560)] {
            let (sa, sb) = (a * 2f64.powi(scale_a), b * 2f64.powi(scale_b));
            let (sign, value) = dot3(sa, sb);
            assert_eq!(sign, Sign::of(exact as f64), "{sa:?} {sb:?}");
            let want = exact as f64 * 2f64.powi(-45 + scale_a) * 2f64.powi(scale_b);
            let subnormal_units = 4.0 * f64::from_bits(1);
            assert!(
                (value - want).abs() <= (spec + 4.0 * EPSILON) * want.abs() + subnormal_units,
                "{value:e} vs {want:e}"
            );
            let (neg, neg_value) = dot3(-sa, sb);
            assert_eq!((neg, neg_value), (sign.flip(), -value));
        }
        let size = (m1 * n1).abs() + (m2 * n2).abs() + (m3 * n3).abs();
        zero += (exact == 0) as u32;
        tiny += (exact != 0 && exact.abs() < 1 << 30) as u32;
        moderate +=
            (exact != 0 && exact.abs() * 100 < size && exact.abs() * 100_000_000 > size) as u32;
    }
    assert!(
        zero > 1_000 && tiny > 10_000 && moderate > 10_000,
        "{zero} exact zeros, {tiny} cancellations, {moderate} moderate ones"
    );
}

#[test]
fn pow2_normalised_is_exact_and_rejects_zero_and_non_finite() {
    let v = Vector3::new(3e-300, -1e-310, 0.0);
    let (u, k) = pow2_normalised(v).unwrap();
    assert!((0.5..4.0).contains(&u.x.abs().max(u.y.abs())));
    assert_eq!(pow2(u.x, -k), v.x);
    assert_eq!(pow2(u.y, -k), v.y);
    assert_eq!(pow2_normalised(Vector3::zeros()), None);
    assert_eq!(pow2_normalised(Vector3::new(f64::INFINITY, 0.0, 0.0)), None);
    assert_eq!(pow2_normalised(Vector3::new(f64::NAN, 1.0, 0.0)), None);
}
