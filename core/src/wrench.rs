//! The exact wrench-space reference test (Mishra–Schwartz–Sharir).

use nalgebra::{Point2, Vector2, Vector3};

mod margin;

use margin::min_plane_margin;

use crate::predicate::{cross_sign, ExactSigns, Sign, WrenchSigns, TRIPLES};
use crate::{Grasp, Verdict};

/// The 15 unordered pairs of the six primitive wrenches. The three same-finger pairs come
/// first: their plane holds every wrench of a force at that finger, and the other fingers'
/// wrenches all on one side of it (all moments about the finger of one sign) is the most
/// common way to fail, so the verdict-only test usually stops at once.
pub(crate) const PAIRS: [(usize, usize); 15] = [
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

/// For each pair `(a, b)` of [`PAIRS`]: the bits (in a mask over the predicate kernel's
/// `TRIPLES`) of the four triples holding it, and those of them in which
/// `det[w_a; w_b; w_c]` is the triple's determinant negated (`a < c < b`: one
/// transposition sorts `(a, b, c)`; for `c < a` and `c > b` the sorting permutation is
/// even).
pub(crate) const PAIR_MASKS: [(u32, u32); 15] = pair_masks();

const fn pair_masks() -> [(u32, u32); 15] {
    let mut masks = [(0, 0); 15];
    let mut p = 0;
    while p < 15 {
        let (a, b) = PAIRS[p];
        let mut k = 0;
        while k < 20 {
            let (x, y, z) = TRIPLES[k];
            if holds((x, y, z), a) && holds((x, y, z), b) {
                masks[p].0 |= 1 << k;
                let c = x + y + z - a - b;
                if a < c && c < b {
                    masks[p].1 |= 1 << k;
                }
            }
            k += 1;
        }
        p += 1;
    }
    masks
}

/// Whether wrench `v` is one of a triple's.
const fn holds((x, y, z): (usize, usize, usize), v: usize) -> bool {
    x == v || y == v || z == v
}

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
/// **Exact on the inputs as given.** The wrenches are the unit cone edges exactly as
/// [`crate::FrictionCone::new`] rounds them, acting at the contact points as given, with
/// torques `p × f` about the origin of the user's coordinates; every sign the test takes
/// is the exact sign of a determinant of those (the torque entering as the exact product,
/// see the predicate kernel), with no rounded change of frame before it. The verdict
/// therefore does not depend on the torque reference or on finger order, and
/// translating the grasp by an amount that rounds no coordinate, scaling it by a power
/// of two or rotating it by 90° changes no verdict.
///
/// ```text
/// force closure  ⇔  the six wrenches positively span R³
///                ⇔  some pair has a × b ≠ 0, and for every pair (a, b) with
///                   a × b ≠ 0 the other four have det(a, b, w) of both strict signs
/// (a cone whose two edges round to one ray, at half-angles below about 1e-14°, can
/// leave all six wrenches on one line: no pair spans a plane, no force closure)
///
/// marginal       ⇔  not force closure, but 0 ∈ conv(w):  0 is in a segment, triangle or
///                   tetrahedron of the wrenches (Carathéodory), tested exactly
///
/// margin = min over pairs (a, b) of  min( max_w u·ŵ , −min_w u·ŵ ),   u = (a×b)/|a×b|
/// ```
///
/// The margin is a floating-point measure, taken in the grasp's own frame
/// ([`grasp_frame`], so that it is invariant under rigid motion and scaling): the
/// smallest, over the planes through two wrenches, of how far the less occupied side is
/// occupied (as the sine of an angle, with the wrenches normalised). Planes of two
/// wrenches within [`MARGIN_PLANE_MIN_SINE`] of parallel are left out (their rounded
/// normal is meaningless). Its **sign is the verdict's, exactly**: positive for force
/// closure, `0.0` for marginal, negative for none; where the rounded value has another
/// sign (it is then within rounding of 0) or none can be formed, it is reported as
/// `±f64::MIN_POSITIVE`.
///
/// Edge cases: a plane with the other wrenches strictly on one side proves `None` at
/// once; only when every supporting plane also contains a third wrench is the
/// Carathéodory enumeration run. Coincident contacts give wrenches in one plane through
/// the origin: never force closure.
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
/// // Three contacts on one line pushing the same way: none, and a negative margin.
/// let line = Grasp::new(
///     [c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// assert_eq!(wrench_test(&line).verdict, Verdict::None);
/// assert!(wrench_test(&line).margin < 0.0);
/// ```
pub fn wrench_test(grasp: &Grasp) -> WrenchOutcome {
    let verdict = classify(&exact_wrenches(grasp));
    let margin = min_plane_margin(&frame_wrenches(grasp));
    WrenchOutcome {
        verdict,
        margin: signed_like(margin, verdict),
    }
}

/// Two wrenches whose normalised cross product is shorter than this span no plane for
/// [`wrench_test`]'s margin: the rounded normal of such a pair is off by about
/// `ε / sine`, so at `1e-8` a plane's margin is still good to about `1e-8`.
///
/// ```text
/// |w_a × w_b| ≤ MARGIN_PLANE_MIN_SINE · |w_a|·|w_b|   →   the plane (a, b) is left out
/// ```
pub const MARGIN_PLANE_MIN_SINE: f64 = 1e-8;

/// The margin `m` with the sign of `verdict`: unchanged when it agrees, else the
/// smallest normal double of the right sign (`0.0` for marginal).
fn signed_like(m: f64, verdict: Verdict) -> f64 {
    match verdict {
        Verdict::ForceClosure if m > 0.0 && m.is_finite() => m,
        Verdict::ForceClosure => f64::MIN_POSITIVE,
        Verdict::Marginal => 0.0,
        _ if m < 0.0 => m,
        _ => -f64::MIN_POSITIVE,
    }
}

/// The exact test's verdict alone: [`wrench_test`]'s answer, without the margin.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{wrench_test, wrench_verdict, Contact, Friction, Grasp, Verdict};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0), c(3.0, 0.0, 0.0, 1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// // Three contacts on one line, all pushing up: no force closure, as the full test says.
/// assert_eq!(wrench_verdict(&g), Verdict::None);
/// assert_eq!(wrench_verdict(&g), wrench_test(&g).verdict);
/// // The paper's Fig. 8a at 10°: force closure.
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let fig8a = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// assert_eq!(wrench_verdict(&fig8a), Verdict::ForceClosure);
/// ```
pub fn wrench_verdict(grasp: &Grasp) -> Verdict {
    classify(&exact_wrenches(grasp))
}

fn frame_wrenches(grasp: &Grasp) -> [Vector3<f64>; 6] {
    let (o, l) = grasp_frame(grasp);
    primitive_wrenches(grasp, o, l)
}

/// The wrenches for exact signs: the rounded cone edges at the given points; the
/// filter's torques about the contacts' centroid (any double would do: see the kernel).
fn exact_wrenches(grasp: &Grasp) -> WrenchSigns {
    let edges = grasp.cones().map(|c| c.edges.map(|e| e.dir));
    wrenches_of_edges(grasp, edges)
}

/// [`exact_wrenches`] from the grasp's cone edges already computed (`edges[i][b]`, as
/// [`crate::FrictionCone::new`] rounds them).
pub(crate) fn wrenches_of_edges(grasp: &Grasp, edges: [[Vector2<f64>; 2]; 3]) -> WrenchSigns {
    let p = grasp.contacts.map(|c| c.point);
    let o = Point2::from((p[0].coords + p[1].coords + p[2].coords) / 3.0);
    WrenchSigns::new(p, edges, o)
}

/// The verdict from the pair planes; `None` at the first plane that has the other four
/// wrenches strictly on one side (no later plane can change that answer).
fn classify(w: &WrenchSigns) -> Verdict {
    let mut known = ExactSigns::default();
    // No plane at all (every pair parallel: the wrenches on one line) is no force closure.
    let (mut force_closure, mut planes) = (true, false);
    for (a, b) in PAIRS {
        if w.parallel(a, b) {
            continue;
        }
        planes = true;
        let (mut pos, mut neg, mut zero) = (false, false, false);
        let plane = w.plane(a, b);
        for c in 0..6 {
            if c == a || c == b {
                continue;
            }
            match plane.side(w, c, &mut known) {
                Sign::Positive => pos = true,
                Sign::Negative => neg = true,
                Sign::Zero => zero = true,
            }
            if pos && neg {
                break;
            }
        }
        if !(pos && neg) {
            if !zero {
                return Verdict::None;
            }
            force_closure = false;
        }
    }
    if force_closure && planes {
        Verdict::ForceClosure
    } else if w.origin_in_hull() {
        Verdict::Marginal
    } else {
        Verdict::None
    }
}

/// Whether `a × b = 0` exactly for two rounded wrenches (each 2×2 minor is zero); the
/// bounded-force capacity's facets use it on their own wrenches.
pub(crate) fn parallel(a: Vector3<f64>, b: Vector3<f64>) -> bool {
    let minor = |i: usize, j: usize| cross_sign(Vector2::new(a[i], a[j]), Vector2::new(b[i], b[j]));
    minor(0, 1) == Sign::Zero && minor(1, 2) == Sign::Zero && minor(0, 2) == Sign::Zero
}
