//! The exact wrench test on the inputs as given (issue 15): against the crate's LP on
//! random grasps, against exact integer arithmetic on a degenerate lattice, invariant
//! under every transformation that rounds nothing, and the issue's example rows.

use nalgebra::{Point2, Vector2};
use num_bigint::BigInt;
use num_traits::{Signed, Zero};
use trigrasp::{evaluate::lp_test, evaluate::LP_TOLERANCE};
use trigrasp_core::{
    critical_half_angle_deg, ferrari_canny, wrench_test, wrench_verdict, Contact, Friction,
    FrictionCone, Grasp, TorqueFrame, Verdict,
};

/// A seeded xorshift stream of `u64`s.
fn stream(seed: u64) -> impl FnMut() -> u64 {
    let mut x = seed;
    move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    }
}

fn contact(x: f64, y: f64, nx: f64, ny: f64) -> Contact {
    Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap()
}

// ---------------------------------------------------------------------------------------
// The oracle: exact integer arithmetic, by another characterisation than the crate's.

/// A double as an exact integer multiple of `2^-1074` (every finite double is one).
fn int(x: f64) -> BigInt {
    if x == 0.0 {
        return BigInt::zero();
    }
    let bits = x.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i64;
    let fraction = bits & ((1 << 52) - 1);
    let (mantissa, shift) = if exponent == 0 {
        (fraction, 0)
    } else {
        (fraction | (1 << 52), exponent - 1)
    };
    let m = BigInt::from(mantissa) << shift as usize;
    if x < 0.0 {
        -m
    } else {
        m
    }
}

type V = [BigInt; 3];

fn cross(a: &V, b: &V) -> V {
    [
        &a[1] * &b[2] - &a[2] * &b[1],
        &a[2] * &b[0] - &a[0] * &b[2],
        &a[0] * &b[1] - &a[1] * &b[0],
    ]
}

fn dot(a: &V, b: &V) -> BigInt {
    &a[0] * &b[0] + &a[1] * &b[1] + &a[2] * &b[2]
}

fn is_zero(a: &V) -> bool {
    a.iter().all(Zero::is_zero)
}

/// The six primitive wrenches in exact integers, up to the positive diagonal scaling
/// `diag(S, S, S²)`, `S = 2^1074` (which changes no verdict): the cone edges exactly as
/// `FrictionCone::new` rounds them, at the contact points as given, torques about the
/// origin, every later step exact.
fn exact_wrenches(g: &Grasp) -> Vec<V> {
    let mut w = Vec::new();
    for c in &g.contacts {
        let cone = FrictionCone::new(c, &g.friction);
        for e in cone.edges {
            let (fx, fy) = (int(e.dir.x), int(e.dir.y));
            let (px, py) = (int(c.point.x), int(c.point.y));
            let tau = &px * &fy - &py * &fx;
            w.push([fx, fy, tau]);
        }
    }
    w
}

/// The verdict by Gordan's alternative and the polar cone `C = {u : u·w ≥ 0 ∀w}`:
///
/// ```text
/// force closure ⇔ rank 3 and C = {0}
/// none          ⇔ some u has u·w > 0 for every w ⇔ C is full-dimensional
///               ⇔ the sum of the candidate rays of C is strictly positive on every w
/// marginal      otherwise (0 ∈ conv(w) by Gordan)
/// ```
///
/// The candidate rays (a superset of C's extreme rays): `±(w_a × w_b)` at rank 3;
/// `±(n × w_a)` in the plane `n^⊥` of the wrenches at rank 2.
fn oracle(w: &[V]) -> Verdict {
    let mut normals = Vec::new();
    for a in 0..w.len() {
        for b in a + 1..w.len() {
            let n = cross(&w[a], &w[b]);
            if !is_zero(&n) {
                normals.push(n);
            }
        }
    }
    if normals.is_empty() {
        // Every pair parallel: the wrenches lie on one line. They span no plane, so
        // never force closure; the origin is in their hull when two point opposite ways.
        let opposite = w.iter().any(|a| w.iter().any(|b| dot(a, b).is_negative()));
        return if opposite {
            Verdict::Marginal
        } else {
            Verdict::None
        };
    }
    let rank3 = normals
        .iter()
        .any(|n| w.iter().any(|x| !dot(n, x).is_zero()));
    let candidates: Vec<V> = if rank3 {
        normals
    } else {
        let n = &normals[0];
        w.iter()
            .map(|x| cross(n, x))
            .filter(|m| !is_zero(m))
            .collect()
    };
    let mut rays = Vec::new();
    for u in candidates {
        let minus = [-&u[0], -&u[1], -&u[2]];
        for v in [u, minus] {
            if w.iter().all(|x| !dot(&v, x).is_negative()) {
                rays.push(v);
            }
        }
    }
    if rank3 && rays.is_empty() {
        return Verdict::ForceClosure;
    }
    let mut s: V = [BigInt::zero(), BigInt::zero(), BigInt::zero()];
    for r in &rays {
        for i in 0..3 {
            s[i] += &r[i];
        }
    }
    if !rays.is_empty() && w.iter().all(|x| dot(&s, x).is_positive()) {
        Verdict::None
    } else {
        Verdict::Marginal
    }
}

// ---------------------------------------------------------------------------------------
// The degenerate lattice.

/// Axis and diagonal inward normals (not normalised: `Contact::new` does it).
const NORMALS: [(f64, f64); 8] = [
    (1.0, 0.0),
    (0.0, 1.0),
    (-1.0, 0.0),
    (0.0, -1.0),
    (1.0, 1.0),
    (-1.0, 1.0),
    (-1.0, -1.0),
    (1.0, -1.0),
];

/// Half-angles at which cone edges of axis and diagonal normals align exactly with
/// each other or with the axes.
const HALF_ANGLES: [f64; 3] = [30.0, 45.0, 60.0];

/// `n` lattice grasps: integer points in [-2, 2]², axis/diagonal normals, with every
/// fourth grasp repeating a contact point (coincident contacts) and every fourth
/// putting its three points on one axis or diagonal line (collinear contacts); half of
/// them on the paper's trapezoid at arc-length multiples of 0.5 instead.
fn lattice(n: usize, seed: u64) -> Vec<Grasp> {
    let mut next = stream(seed);
    let trapezoid = trigrasp_core::paper_trapezoid();
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let friction = Friction::from_half_angle_deg(HALF_ANGLES[(next() % 3) as usize]).unwrap();
        let k = out.len();
        let contacts = if k % 2 == 1 {
            let arcs = [(); 3].map(|_| (next() % 30) as f64 * 0.5);
            let arcs = if k % 4 == 1 {
                [arcs[0], arcs[0], arcs[1]]
            } else {
                arcs
            };
            let c = arcs.map(|s| trapezoid.contact_at_arc(s));
            match c {
                [Ok(a), Ok(b), Ok(c)] => [a, b, c],
                _ => continue,
            }
        } else {
            let mut point = || ((next() % 5) as f64 - 2.0, (next() % 5) as f64 - 2.0);
            let mut p = [point(), point(), point()];
            match k % 8 {
                0 => p[2] = p[0],
                2 => {
                    // On one axis or diagonal line through p[0].
                    let (dx, dy) =
                        [(1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, -1.0)][(next() % 4) as usize];
                    let t = [(next() % 5) as f64 - 2.0, (next() % 5) as f64 - 2.0];
                    p[1] = (p[0].0 + t[0] * dx, p[0].1 + t[0] * dy);
                    p[2] = (p[0].0 + t[1] * dx, p[0].1 + t[1] * dy);
                }
                _ => {}
            }
            p.map(|(x, y)| {
                let (nx, ny) = NORMALS[(next() % 8) as usize];
                contact(x, y, nx, ny)
            })
        };
        out.push(Grasp::new(contacts, friction));
    }
    out
}

/// `n` grasps on integer points of one diagonal line through a lattice point, each
/// normal along the line (either way) half the time, else any lattice normal, at
/// half-angle 2.5e-15°: there a diagonal normal's two cone edges round to the normal
/// itself (an axis normal's keep the tiny sine exactly), so many of these grasps have
/// six wrenches on one line, and the others are nearly so.
fn rays_on_a_line(n: usize, seed: u64) -> Vec<Grasp> {
    let mut next = stream(seed);
    let friction = Friction::from_half_angle_deg(2.5e-15).unwrap();
    (0..n)
        .map(|_| {
            let (dx, dy) = [(1.0, 1.0), (1.0, -1.0)][(next() % 2) as usize];
            let (x0, y0) = ((next() % 5) as f64 - 2.0, (next() % 5) as f64 - 2.0);
            let contacts = [(); 3].map(|_| {
                let t = (next() % 5) as f64 - 2.0;
                let (nx, ny) = match next() % 4 {
                    0 => (dx, dy),
                    1 => (-dx, -dy),
                    _ => NORMALS[(next() % 8) as usize],
                };
                contact(x0 + t * dx, y0 + t * dy, nx, ny)
            });
            Grasp::new(contacts, friction)
        })
        .collect()
}

/// Regression: with cones rounded to rays, six wrenches on one line were force closure
/// (every pair skipped as parallel). Against the integer oracle, which takes a line of
/// wrenches for what it is.
#[test]
fn wrench_test_matches_exact_integer_arithmetic_where_cones_round_to_rays() {
    let (mut on_a_line, mut seen) = (0, [0usize; 3]);
    for g in rays_on_a_line(4_000, 0x005e_ed0f_4a75) {
        let w = exact_wrenches(&g);
        let want = oracle(&w);
        assert_eq!(wrench_test(&g).verdict, want, "{g:?}");
        assert_eq!(wrench_verdict(&g), want, "{g:?}");
        on_a_line += usize::from((0..6).all(|a| (a + 1..6).all(|b| is_zero(&cross(&w[a], &w[b])))));
        seen[want as usize] += 1;
    }
    // Many lines of wrenches; marginal and none in numbers (force closure is rare here:
    // it needs the few grasps whose axis normals keep a real cone).
    assert!(
        on_a_line > 500 && seen[1] > 500 && seen[2] > 500,
        "{on_a_line} {seen:?}"
    );
}

fn is_coincident(g: &Grasp) -> bool {
    let p = g.contacts.map(|c| c.point);
    p[0] == p[1] || p[0] == p[2] || p[1] == p[2]
}

fn is_collinear(g: &Grasp) -> bool {
    let p = g.contacts.map(|c| c.point);
    !is_coincident(g) && (p[1] - p[0]).perp(&(p[2] - p[0])) == 0.0
}

#[test]
fn wrench_test_matches_exact_integer_arithmetic_on_a_degenerate_lattice() {
    let grasps = lattice(6_000, 0x1a77_1ce5_eed0_0015);
    let mut seen = [0usize; 3];
    let (mut coincident, mut collinear) = (0, 0);
    let mut mismatches = Vec::new();
    for g in &grasps {
        let want = oracle(&exact_wrenches(g));
        let got = wrench_test(g).verdict;
        assert_eq!(wrench_verdict(g), got, "{g:?}");
        if got != want {
            mismatches.push((got, want, *g));
        }
        seen[want as usize] += 1;
        coincident += usize::from(is_coincident(g));
        collinear += usize::from(is_collinear(g));
    }
    assert!(
        mismatches.is_empty(),
        "{} mismatches, first {:?}",
        mismatches.len(),
        mismatches.first()
    );
    // Every verdict occurs, and the degenerate families are there in numbers.
    assert!(seen.iter().all(|&n| n > 200), "{seen:?}");
    assert!(
        coincident > 1_000 && collinear > 400,
        "{coincident} {collinear}"
    );
}

// ---------------------------------------------------------------------------------------
// The LP on random grasps.

/// Random grasps: half on the trapezoid, half free (points in a box, any normals).
fn random_grasps(n: usize, seed: u64) -> Vec<Grasp> {
    let mut next = stream(seed);
    let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
    let trapezoid = trigrasp_core::paper_trapezoid();
    let per = trapezoid.perimeter();
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let friction = Friction::from_half_angle_deg(5.0 + 40.0 * unit()).unwrap();
        let contacts = if out.len() % 2 == 0 {
            match [(); 3].map(|_| trapezoid.contact_at_arc(unit() * per)) {
                [Ok(a), Ok(b), Ok(c)] => [a, b, c],
                _ => continue,
            }
        } else {
            [(); 3].map(|_| {
                let a = unit() * std::f64::consts::TAU;
                contact(4.0 * unit() - 2.0, 4.0 * unit() - 2.0, a.cos(), a.sin())
            })
        };
        out.push(Grasp::new(contacts, friction));
    }
    out
}

#[test]
fn wrench_test_matches_the_lp_on_random_grasps_beyond_its_tolerance() {
    let grasps = random_grasps(24_000, 0x0001_9a55_0c1a_7e57);
    let (mut compared, mut closed) = (0, 0);
    for g in &grasps {
        let w = wrench_test(g);
        if w.margin.abs() <= LP_TOLERANCE {
            continue;
        }
        compared += 1;
        closed += usize::from(w.verdict == Verdict::ForceClosure);
        assert_eq!(lp_test(g), w.verdict, "margin {} {g:?}", w.margin);
    }
    assert!(compared >= 20_000, "{compared}");
    assert!(
        closed > 2_000 && compared - closed > 2_000,
        "{closed} of {compared}"
    );
}

// ---------------------------------------------------------------------------------------
// Invariance under transformations that round nothing.

/// A grasp moved by `f` (on points) and `g` (on normals).
fn mapped(
    g: &Grasp,
    f: impl Fn(Point2<f64>) -> Point2<f64>,
    n: impl Fn(Vector2<f64>) -> Vector2<f64>,
) -> Grasp {
    let c = g
        .contacts
        .map(|c| Contact::new(f(c.point), n(c.normal)).unwrap());
    Grasp::new(c, g.friction)
}

/// Whether `x + t` is exact (no bit of `x` or `t` lost).
fn adds_exactly(x: f64, t: f64) -> bool {
    let s = x + t;
    s - t == x && s - x == t
}

/// What must not change: the verdict and the signs of every measure (margin, ε about
/// the centroid of the contacts moved along, the critical angle against the grasp's own).
fn signature(g: &Grasp, frame: &TorqueFrame) -> (Verdict, i8, bool, bool, bool) {
    let w = wrench_test(g);
    let e = ferrari_canny(g, frame);
    let sign = |x: f64| {
        if x > 0.0 {
            1
        } else if x < 0.0 {
            -1
        } else {
            0
        }
    };
    let critical = critical_half_angle_deg(g);
    (
        w.verdict,
        sign(w.margin),
        e.l1 > 0.0,
        e.linf > 0.0,
        critical < g.friction.half_angle_deg(),
    )
}

#[test]
fn degenerate_verdicts_and_measure_signs_survive_every_exact_transformation() {
    let grasps = lattice(1_500, 0x0000_7a45_f0a7_0015);
    let mut checked = 0;
    for g in &grasps {
        let frame = TorqueFrame::new(Point2::new(0.5, -0.5), 1.0).unwrap();
        let want = signature(g, &frame);
        // Measures agree with the verdict.
        let fc = want.0 == Verdict::ForceClosure;
        assert_eq!(
            want.1,
            match want.0 {
                Verdict::ForceClosure => 1,
                Verdict::Marginal => 0,
                _ => -1,
            },
            "{g:?}"
        );
        assert_eq!((want.2, want.3), (fc, fc), "{g:?}");
        assert_eq!(want.4, fc, "critical angle vs verdict: {g:?}");
        let r = frame.reference;
        let mut variants: Vec<(Grasp, TorqueFrame)> = Vec::new();
        for t in [
            Vector2::new(0.5, 0.0),
            Vector2::new(1024.0, -1024.0),
            Vector2::new(-0.25, 2.0),
        ] {
            let exact = g
                .contacts
                .iter()
                .all(|c| adds_exactly(c.point.x, t.x) && adds_exactly(c.point.y, t.y));
            if exact {
                variants.push((
                    mapped(g, |p| p + t, |n| n),
                    TorqueFrame::new(r + t, 1.0).unwrap(),
                ));
            }
        }
        for k in [-3, 10] {
            let s = 2f64.powi(k);
            variants.push((
                mapped(g, |p| p * s, |n| n),
                TorqueFrame::new(r * s, s).unwrap(),
            ));
        }
        let quarter = |p: Point2<f64>| Point2::new(-p.y, p.x);
        variants.push((
            mapped(g, quarter, |n| Vector2::new(-n.y, n.x)),
            TorqueFrame::new(quarter(r), 1.0).unwrap(),
        ));
        let mirror = |p: Point2<f64>| Point2::new(-p.x, p.y);
        variants.push((
            mapped(g, mirror, |n| Vector2::new(-n.x, n.y)),
            TorqueFrame::new(mirror(r), 1.0).unwrap(),
        ));
        let c = g.contacts;
        for order in [[1, 0, 2], [2, 1, 0], [1, 2, 0]] {
            variants.push((Grasp::new(order.map(|i| c[i]), g.friction), frame));
        }
        for (v, f) in &variants {
            assert_eq!(signature(v, f), want, "{g:?} → {v:?}");
            checked += 1;
        }
    }
    assert!(checked > 10_000, "{checked}");
}

// ---------------------------------------------------------------------------------------
// The issue's example rows (`analyze` input: points, normals, half-angle, torque frame).

fn row(values: [f64; 16]) -> (Grasp, TorqueFrame) {
    let v = values;
    let g = Grasp::new(
        [
            contact(v[0], v[1], v[2], v[3]),
            contact(v[4], v[5], v[6], v[7]),
            contact(v[8], v[9], v[10], v[11]),
        ],
        Friction::from_half_angle_deg(v[12]).unwrap(),
    );
    (
        g,
        TorqueFrame::new(Point2::new(v[13], v[14]), v[15]).unwrap(),
    )
}

const H: f64 = 2.598076211353316;

#[test]
fn nearly_antiparallel_wrenches_no_longer_make_l5583_force_closure() {
    let (g, frame) = row([
        0.5,
        0.0,
        -0.0,
        1.0,
        0.25,
        0.4330127018922192,
        0.8660254037844387,
        -0.5,
        2.5,
        H,
        -0.0,
        -1.0,
        30.0,
        3.0,
        1.1547005383792515,
        1.0,
    ]);
    assert_eq!(oracle(&exact_wrenches(&g)), Verdict::None);
    let w = wrench_test(&g);
    assert_eq!(w.verdict, Verdict::None);
    assert!(w.margin < 0.0);
    assert_eq!(ferrari_canny(&g, &frame).l1, 0.0);
}

#[test]
fn a_rounded_frame_no_longer_decides_m4497_and_m2042() {
    let (m4497, _) = row([
        -1.0, -1.0, 1.0, 0.0, -2.0, 0.0, -1.0, 1.0, 0.0, 2.0, 0.0, 1.0, 45.0, 0.0, 0.0, 1.0,
    ]);
    let (m2042, _) = row([
        -2.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 45.0, 0.0, 0.0, 1.0,
    ]);
    for g in [m4497, m2042] {
        assert_eq!(oracle(&exact_wrenches(&g)), Verdict::None, "{g:?}");
        assert_eq!(wrench_test(&g).verdict, Verdict::None, "{g:?}");
        assert!(wrench_test(&g).margin < 0.0);
    }
}

#[test]
fn force_closure_l9478_has_positive_epsilon_and_margin() {
    let (g, frame) = row([
        2.0,
        H,
        -0.0,
        -1.0,
        0.5,
        0.0,
        -0.0,
        1.0,
        0.25,
        0.4330127018922192,
        0.8660254037844387,
        -0.5,
        30.0,
        3.0,
        1.1547005383792515,
        1.0,
    ]);
    assert_eq!(oracle(&exact_wrenches(&g)), Verdict::ForceClosure);
    let w = wrench_test(&g);
    assert_eq!(w.verdict, Verdict::ForceClosure);
    assert!(w.margin > 0.0);
    let e = ferrari_canny(&g, &frame);
    assert!(e.l1 > 0.0 && e.linf > 0.0, "{e:?}");
    assert!(critical_half_angle_deg(&g) < 30.0);
}
