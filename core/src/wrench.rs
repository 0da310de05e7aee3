//! The exact wrench-space reference test (Mishra–Schwartz–Sharir).

use nalgebra::{Point2, Vector2, Vector3};

use crate::predicate::{cross_sign, det3_sign, orient4_sign, Sign, SpanPlane};
use crate::{Grasp, Verdict};

/// The 15 unordered pairs of the six primitive wrenches. The three same-finger pairs come
/// first: their plane holds every wrench of a force at that finger, and the other fingers'
/// wrenches all on one side of it (all moments about the finger of one sign) is the most
/// common way to fail, so the verdict-only test usually stops at once.
const PAIRS: [(usize, usize); 15] = [
    (0, 1),
    (2, 3),
    (4, 5),
    (0, 2),
    (0, 3),
    (0, 4),
    (0, 5),
    (1, 2),
    (1, 3),
    (1, 4),
    (1, 5),
    (2, 4),
    (2, 5),
    (3, 4),
    (3, 5),
];
/// The exact test's verdict and a signed margin.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WrenchOutcome {
    /// The verdict, from exact signs.
    pub verdict: Verdict,
    /// A signed, dimensionless margin: positive for force closure, zero or negative
    /// otherwise (up to rounding when the verdict is marginal). See [`wrench_test`].
    pub margin: f64,
}

/// The six primitive wrenches `(f, (c − o) × f / scale)` of a grasp's untrimmed cone edges,
/// in the order (finger 1 edge 1, finger 1 edge 2, finger 2 edge 1, …).
///
/// ```text
/// w_ib = ( e_ib.x,  e_ib.y,  ((C_i − o) × e_ib) / torque_scale )
/// ```
///
/// Edge cases: `torque_scale` must be positive; no check is made here (the callers
/// validate it at the door).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{primitive_wrenches, Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.0, 0.0, 0.0, 1.0), c(0.0, 1.0, 1.0, 0.0), c(-1.0, 0.0, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// let w = primitive_wrenches(&g, Point2::origin(), 2.0);
/// // Finger 1 pushes up at (1, 0): torque about the origin (1, 0) × e / 2.
/// assert!((w[0].z - w[0].y / 2.0).abs() < 1e-15);
/// ```
pub fn primitive_wrenches(
    grasp: &Grasp,
    reference: Point2<f64>,
    torque_scale: f64,
) -> [Vector3<f64>; 6] {
    let cones = grasp.cones();
    let mut w = [Vector3::zeros(); 6];
    for (i, cone) in cones.iter().enumerate() {
        let r: Vector2<f64> = cone.apex - reference;
        for (b, e) in cone.edges.iter().enumerate() {
            w[2 * i + b] = Vector3::new(e.dir.x, e.dir.y, r.perp(&e.dir) / torque_scale);
        }
    }
    w
}

/// The natural frame of a grasp: the centroid of its contacts — or, when two contacts
/// are at exactly the same point, that point — and the largest distance of a contact
/// from it (1 when all three coincide). Wrenches taken in this frame are invariant under
/// rigid motion and uniform scaling of the grasp.
///
/// Why the shared point: the wrenches of forces at one point lie exactly in one plane
/// through the origin, and the exact predicates must see that. With the reference at the
/// point their torques are exactly 0, so the plane is exact; about any other point the
/// rounded torques would tilt it by a few ulps, and the verdict (and its monotonicity in
/// friction) would be decided by rounding.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{grasp_frame, Contact, Friction, Grasp};
/// let c = |x, y| Contact::new(Point2::new(x, y), Vector2::new(0.0, 1.0)).unwrap();
/// let g = Grasp::new([c(0.0, 0.0), c(2.0, 0.0), c(4.0, 0.0)], Friction::from_mu(0.5).unwrap());
/// assert_eq!(grasp_frame(&g), (Point2::new(2.0, 0.0), 2.0));
/// let twin = Grasp::new([c(1.0, 0.0), c(4.0, 0.0), c(1.0, 0.0)], Friction::from_mu(0.5).unwrap());
/// assert_eq!(grasp_frame(&twin), (Point2::new(1.0, 0.0), 3.0));
/// ```
pub fn grasp_frame(grasp: &Grasp) -> (Point2<f64>, f64) {
    let p = grasp.contacts.map(|c| c.point);
    let shared = [(0, 1), (0, 2), (1, 2)]
        .iter()
        .find(|&&(a, b)| p[a] == p[b])
        .map(|&(a, _)| p[a]);
    let o = shared.unwrap_or_else(|| Point2::from((p[0].coords + p[1].coords + p[2].coords) / 3.0));
    let l = p.iter().map(|q| (q - o).norm()).fold(0.0, f64::max);
    (o, if l > 0.0 && l.is_finite() { l } else { 1.0 })
}

/// The exact reference: is the origin strictly inside the convex hull of the six
/// primitive wrenches?
///
/// The wrenches are taken in the grasp's own frame ([`grasp_frame`]); the verdict does
/// not depend on the frame, the margin is invariant under rigid motion and scaling.
///
/// ```text
/// force closure  ⇔  the six wrenches positively span R³
///                ⇔  for every pair (a, b) with a × b ≠ 0, the other four have
///                   det(a, b, w) of both strict signs
/// (the wrenches always span at least R², since each cone has two distinct edges)
///
/// marginal       ⇔  not force closure, but 0 ∈ conv(w):  0 is in a segment, triangle or
///                   tetrahedron of the wrenches (Carathéodory), tested exactly
///
/// margin = min over pairs (a, b) of  min( max_w u·ŵ , −min_w u·ŵ ),   u = (a×b)/|a×b|
/// ```
///
/// The margin is the smallest, over the planes through two wrenches, of how far the less
/// occupied side is occupied (as the sine of an angle, with the wrenches normalised):
/// positive exactly when every such plane has wrenches strictly on both sides.
///
/// Edge cases: a plane with the other wrenches strictly on one side proves `None` at
/// once; only when every supporting plane also contains a third wrench is the
/// Carathéodory enumeration run. Coincident contacts give zero torques: never force
/// closure.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{wrench_test, Contact, Friction, Grasp, Verdict};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// let out = wrench_test(&g);
/// assert_eq!(out.verdict, Verdict::ForceClosure);
/// assert!(out.margin > 0.0);
/// ```
pub fn wrench_test(grasp: &Grasp) -> WrenchOutcome {
    let w = frame_wrenches(grasp);
    let verdict = classify(&w, false);
    let inv = w.map(|x| 1.0 / x.norm());
    let margin = PAIRS
        .iter()
        .filter(|&&(a, b)| !parallel(w[a], w[b]))
        .map(|&(a, b)| plane_margin(&w, &inv, a, b))
        .fold(f64::INFINITY, f64::min);
    WrenchOutcome {
        verdict,
        margin: if margin.is_finite() { margin } else { 0.0 },
    }
}

/// The exact test's verdict alone: the same answer as [`wrench_test`], without the
/// margin, and stopping at the first plane that proves the answer `None`.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{wrench_test, wrench_verdict, Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0), c(3.0, 0.0, 0.0, 1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// assert_eq!(wrench_verdict(&g), wrench_test(&g).verdict);
/// ```
pub fn wrench_verdict(grasp: &Grasp) -> Verdict {
    classify(&frame_wrenches(grasp), true)
}

fn frame_wrenches(grasp: &Grasp) -> [Vector3<f64>; 6] {
    let (o, l) = grasp_frame(grasp);
    primitive_wrenches(grasp, o, l)
}

/// The verdict from the pair planes; with `early`, returns `None` at the first plane that
/// has the other four wrenches strictly on one side.
fn classify(w: &[Vector3<f64>; 6], early: bool) -> Verdict {
    let mut force_closure = true;
    let mut strictly_supported = false;
    for (a, b) in PAIRS {
        if parallel(w[a], w[b]) {
            continue;
        }
        let (mut pos, mut neg, mut zero) = (false, false, false);
        let plane = SpanPlane::new(w[a], w[b]);
        for (c, wc) in w.iter().enumerate() {
            if c == a || c == b {
                continue;
            }
            match plane.side(*wc) {
                Sign::Positive => pos = true,
                Sign::Negative => neg = true,
                Sign::Zero => zero = true,
            }
            if pos && neg {
                break;
            }
        }
        if !(pos && neg) {
            force_closure = false;
            strictly_supported |= !zero;
            if early && strictly_supported {
                return Verdict::None;
            }
        }
    }
    if force_closure {
        Verdict::ForceClosure
    } else if !strictly_supported && origin_in_hull(w) {
        Verdict::Marginal
    } else {
        Verdict::None
    }
}

/// Whether `a × b = 0` exactly (each 2×2 minor is zero).
pub(crate) fn parallel(a: Vector3<f64>, b: Vector3<f64>) -> bool {
    let minor = |i: usize, j: usize| cross_sign(Vector2::new(a[i], a[j]), Vector2::new(b[i], b[j]));
    minor(0, 1) == Sign::Zero && minor(1, 2) == Sign::Zero && minor(0, 2) == Sign::Zero
}

fn plane_margin(w: &[Vector3<f64>; 6], inv_norm: &[f64; 6], a: usize, b: usize) -> f64 {
    let n = w[a].cross(&w[b]);
    let len = n.norm();
    if len.is_nan() || len <= 0.0 {
        return f64::INFINITY;
    }
    let u = n / len;
    let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
    for (c, wc) in w.iter().enumerate() {
        if c != a && c != b {
            let v = u.dot(wc) * inv_norm[c];
            hi = hi.max(v);
            lo = lo.min(v);
        }
    }
    hi.min(-lo)
}

/// Whether the origin is in the closed convex hull of the wrenches, by Carathéodory:
/// it is then in a segment, a triangle or a tetrahedron of them, each tested exactly.
fn origin_in_hull(w: &[Vector3<f64>; 6]) -> bool {
    let z = Vector3::zeros();
    let n = w.len();
    for a in 0..n {
        for b in a + 1..n {
            if in_segment(w[a], w[b]) {
                return true;
            }
            for c in b + 1..n {
                if in_triangle(w[a], w[b], w[c]) {
                    return true;
                }
                for d in c + 1..n {
                    let full = orient4_sign(w[a], w[b], w[c], w[d]);
                    if full == Sign::Zero {
                        continue;
                    }
                    let ok = |s: Sign| s == full || s == Sign::Zero;
                    if ok(orient4_sign(z, w[b], w[c], w[d]))
                        && ok(orient4_sign(w[a], z, w[c], w[d]))
                        && ok(orient4_sign(w[a], w[b], z, w[d]))
                        && ok(orient4_sign(w[a], w[b], w[c], z))
                    {
                        return true;
                    }
                }
            }
        }
    }
    false
}

/// The origin lies on the segment `ab` (with `a ≠ 0 ≠ b`): they are exactly parallel and
/// point opposite ways.
fn in_segment(a: Vector3<f64>, b: Vector3<f64>) -> bool {
    if !parallel(a, b) {
        return false;
    }
    // Exactly parallel: compare the signs of a non-zero component.
    (0..3).any(|i| a[i] != 0.0 && b[i] != 0.0 && (a[i] > 0.0) != (b[i] > 0.0))
}

/// The origin lies in the triangle `abc` (non-degenerate and in a plane through 0): in
/// the coordinate plane where the triangle's shadow is non-degenerate, the origin's
/// barycentric signs are those of the shadow's orientation.
fn in_triangle(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) -> bool {
    if det3_sign(a, b, c) != Sign::Zero {
        return false;
    }
    for (i, j) in [(0, 1), (1, 2), (0, 2)] {
        let p = |v: Vector3<f64>| Vector2::new(v[i], v[j]);
        let (pa, pb, pc) = (p(a), p(b), p(c));
        let full = crate::predicate::orient(pa.into(), pb.into(), pc.into());
        if full == Sign::Zero {
            continue;
        }
        let ok = |s: Sign| s == full || s == Sign::Zero;
        let o = Point2::origin();
        return ok(crate::predicate::orient(o, pb.into(), pc.into()))
            && ok(crate::predicate::orient(pa.into(), o, pc.into()))
            && ok(crate::predicate::orient(pa.into(), pb.into(), o));
    }
    false
}
