//! The paper's force-closure measure α (Section III), computed exactly for unbounded S.

use nalgebra::{Point2, Vector2};

use crate::predicate::{cross_sign, side, Sign};
use crate::{grasp_frame, CandidatePoint, FrictionCone, Grasp, PaperOutcome, Verdict};

/// How long, relative to the grasp's size ([`grasp_frame`]), the crossing of a line of
/// action with S must be to count: shorter crossings are points of S's boundary, not
/// passages through it.
///
/// The test is made only on lines midway between two critical directions, where the
/// crossing length is either zero or bounded away from zero, so this tolerance decides
/// nothing but exact degeneracies (and, at worst, drops an angular gap narrower than the
/// rounding of its ends).
pub const MEASURE_LENGTH_TOLERANCE: f64 = 1e-9;

/// Spans closer than this, degrees, are merged: critical directions that coincide
/// exactly may round to angles a few ulps apart, and the sliver between them is not a gap.
pub const SPAN_MERGE_DEG: f64 = 1e-9;

/// The most spans an [`AngularSpans`] holds (one per gap between critical directions).
pub const MAX_SPANS: usize = 12;

/// Critical directions per contact: the two cone edges, the two other contacts, the four
/// crossings of their edge lines, and their four edge directions.
const MAX_CRITICAL: usize = 12;

/// A set of directions inside one trimmed cone, as disjoint, sorted spans of degrees
/// measured counter-clockwise from the cone's first edge.
///
/// ```
/// use trigrasp_core::AngularSpans;
/// let s = AngularSpans::default();
/// assert_eq!(s.width_deg(), 0.0);
/// assert!(s.as_slice().is_empty());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AngularSpans {
    spans: [(f64, f64); MAX_SPANS],
    len: usize,
}

impl AngularSpans {
    /// The spans `(from, to)`, degrees, sorted and disjoint.
    pub fn as_slice(&self) -> &[(f64, f64)] {
        &self.spans[..self.len]
    }

    /// Their total width, degrees.
    pub fn width_deg(&self) -> f64 {
        self.as_slice().iter().map(|(a, b)| b - a).sum()
    }

    /// Adds `[a, b]` (with `a` not below the last span's start), merging with the last
    /// span when they touch (within [`SPAN_MERGE_DEG`]).
    fn push(&mut self, a: f64, b: f64) {
        if self.len > 0 && self.spans[self.len - 1].1 + SPAN_MERGE_DEG >= a {
            self.spans[self.len - 1].1 = b;
        } else if self.len < MAX_SPANS {
            self.spans[self.len] = (a, b);
            self.len += 1;
        }
    }
}

/// α_i at one contact: which directions of its trimmed cone have lines of action that
/// cross S.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactMeasure {
    /// The trimmed cone (after disposition H).
    pub cone: FrictionCone,
    /// Its angular width, degrees (at most twice the half-angle).
    pub cone_width_deg: f64,
    /// The directions whose lines cross S, degrees from `cone.edges[0]`.
    pub spans: AngularSpans,
    /// α_i: the spans' total width, degrees.
    pub alpha_deg: f64,
}

/// The paper's measure α with its per-contact parts, for reporting and drawing.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PaperMeasure {
    /// α = min(α_1, α_2, α_3), degrees, in the paper's apex convention (the whole cone of
    /// half-angle a counts 2a); 0 unless the paper's verdict is force closure.
    pub alpha_deg: f64,
    /// α_i, contact by contact (`None` unless the paper's verdict is force closure).
    pub contacts: Option<[ContactMeasure; 3]>,
}

/// The paper's force-closure measure α, from the paper's test outcome.
///
/// S is the intersection of the three trimmed double cones. α_i is the angular width of
/// the directions d of trimmed cone i whose line of action `C_i + t·d, t ∈ ℝ` crosses S
/// along a segment of positive length; α = min α_i.
///
/// ```text
/// S ∩ line(C_i, d) = line ∩ DC_j ∩ DC_k          (the line lies in DC_i already)
/// DC_j = W_j⁺ ∪ W_j⁻,  W_j^s = { x : s·e_j1 × (x − C_j) ≥ 0,  s·(x − C_j) × e_j2 ≥ 0 }
/// on the line each wedge is an interval of t (possibly a ray or all of ℝ)
/// ```
///
/// Whether the crossing has positive length changes only at *critical directions*: where
/// the line passes through C_j, C_k or a crossing B_jk of their edge lines, or becomes
/// parallel to one of their edges. Between two consecutive critical directions it is
/// decided once, on the middle direction. Unbounded S is therefore exact, with no box:
/// intervals of t are allowed to be infinite, and the directions parallel to the edges of
/// cones j and k (S's recession directions) are among the critical ones. The only
/// approximations are the rounding of the angles (about 1e-13 degrees),
/// [`MEASURE_LENGTH_TOLERANCE`] and [`SPAN_MERGE_DEG`]: α is exact to 1e-9 degrees.
///
/// Edge cases: 0 when the paper's verdict is not force closure (S is then at most a
/// point), and 0 for a cone trimmed to a single ray.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_measure, paper_test, Contact, Friction, Grasp};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// // The paper's Fig. 8(a): α = 20.0, the whole 20° cone, although S is unbounded.
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// let m = paper_measure(&g, &paper_test(&g));
/// assert!((m.alpha_deg - 20.0).abs() < 1e-9);
/// ```
pub fn paper_measure(grasp: &Grasp, outcome: &PaperOutcome) -> PaperMeasure {
    let none = PaperMeasure {
        alpha_deg: 0.0,
        contacts: None,
    };
    if outcome.verdict != Verdict::ForceClosure {
        return none;
    }
    let Some(candidates) = outcome.trace.candidates else {
        return none;
    };
    let cones = outcome.trace.disposition.cones;
    let tol = MEASURE_LENGTH_TOLERANCE * grasp_frame(grasp).1;
    let contacts = [0, 1, 2].map(|i| {
        let crossings = candidates
            .iter()
            .filter(|c| c.third == i)
            .map(|c| match c.point {
                CandidatePoint::At(p) => Some(p),
                CandidatePoint::Contact(k) => Some(cones[k].apex),
                CandidatePoint::Parallel => None,
            });
        contact_measure(&cones, i, crossings, tol)
    });
    let alpha_deg = contacts
        .iter()
        .map(|c| c.alpha_deg)
        .fold(f64::INFINITY, f64::min);
    PaperMeasure {
        alpha_deg,
        contacts: Some(contacts),
    }
}

fn contact_measure(
    cones: &[FrictionCone; 3],
    i: usize,
    crossings: impl Iterator<Item = Option<Point2<f64>>>,
    tol: f64,
) -> ContactMeasure {
    let cone = cones[i];
    let [e1, e2] = cone.edges.map(|e| e.dir);
    let width = angle_deg(e1, e2);
    let mut out = ContactMeasure {
        cone,
        cone_width_deg: width,
        spans: AngularSpans::default(),
        alpha_deg: 0.0,
    };
    if cone.is_ray() {
        return out;
    }
    let (j, k) = ((i + 1) % 3, (i + 2) % 3);
    let mut critical = [0.0; MAX_CRITICAL];
    let mut n = 0;
    let mut add = |v: Vector2<f64>| {
        if let Some(d) = fold_into(&cone, v) {
            critical[n] = angle_deg(e1, d).clamp(0.0, width);
            n += 1;
        }
    };
    for p in [cones[j].apex, cones[k].apex]
        .into_iter()
        .map(Some)
        .chain(crossings)
        .flatten()
    {
        add(p - cone.apex);
    }
    for e in cones[j].edges.iter().chain(&cones[k].edges) {
        add(e.dir);
    }
    let critical = &mut critical[..n];
    critical.sort_by(f64::total_cmp);
    let mut from = 0.0;
    for to in critical.iter().copied().chain([width]) {
        if to > from {
            let mid = (from + to) / 2.0;
            if crosses_s(cones, i, rotate_deg(e1, mid), tol) {
                out.spans.push(from, to);
            }
            from = to;
        }
    }
    out.alpha_deg = out.spans.width_deg();
    out
}

/// `v` or `−v`, whichever lies in the (closed) cone; `None` if neither or `v = 0`.
fn fold_into(cone: &FrictionCone, v: Vector2<f64>) -> Option<Vector2<f64>> {
    let [e1, e2] = cone.edges.map(|e| e.dir);
    let inside = |d: Vector2<f64>| {
        cross_sign(e1, d) != Sign::Negative && cross_sign(d, e2) != Sign::Negative
    };
    if v == Vector2::zeros() {
        None
    } else if inside(v) {
        Some(v)
    } else if inside(-v) {
        Some(-v)
    } else {
        None
    }
}

/// The angle from `a` to `b`, counter-clockwise, degrees in (−180, 180].
fn angle_deg(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.perp(&b).atan2(a.dot(&b)).to_degrees()
}

fn rotate_deg(v: Vector2<f64>, deg: f64) -> Vector2<f64> {
    let (s, c) = deg.to_radians().sin_cos();
    let v = v.normalize();
    Vector2::new(v.x * c - v.y * s, v.x * s + v.y * c)
}

/// Whether the line `C_i + t·d` crosses `DC_j ∩ DC_k` along more than `tol`.
///
/// The four sign pairs `(s_j, s_k)` are tried in the order (+,+), (+,−), (−,+), (−,−);
/// each wedge's interval is computed once, when a pair first needs it.
fn crosses_s(cones: &[FrictionCone; 3], i: usize, d: Vector2<f64>, tol: f64) -> bool {
    let (j, k) = ((i + 1) % 3, (i + 2) % 3);
    let c = cones[i].apex;
    let overlaps = |(lo, hi): (f64, f64), (lo2, hi2): (f64, f64)| hi.min(hi2) - lo.max(lo2) > tol;
    let (jp, kp) = (
        wedge_interval(&cones[j], 1.0, c, d),
        wedge_interval(&cones[k], 1.0, c, d),
    );
    if overlaps(jp, kp) {
        return true;
    }
    let km = wedge_interval(&cones[k], -1.0, c, d);
    if overlaps(jp, km) {
        return true;
    }
    let jm = wedge_interval(&cones[j], -1.0, c, d);
    overlaps(jm, kp) || overlaps(jm, km)
}

/// The interval of t where `c + t·d` lies in the wedge `s·cone` (apex at the cone's apex).
fn wedge_interval(cone: &FrictionCone, s: f64, c: Point2<f64>, d: Vector2<f64>) -> (f64, f64) {
    let [e1, e2] = cone.edges.map(|e| e.dir * s);
    let r = c - cone.apex;
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    // Constraints  e1 × (r + t·d) ≥ 0  and  (r + t·d) × e2 ≥ 0,  i.e.  a + b·t ≥ 0,
    // with the signs of a and b exact.
    // The sign of `a` matters only on a parallel line (b = 0), so it is decided only there.
    let constraints = [
        (e1.perp(&r), e1.perp(&d), cross_sign(e1, d), e1, true),
        (r.perp(&e2), d.perp(&e2), cross_sign(d, e2), e2, false),
    ];
    for (a, b, b_sign, e, flip) in constraints {
        match b_sign {
            Sign::Positive => lo = lo.max(-a / b),
            Sign::Negative => hi = hi.min(-a / b),
            // Parallel: all of the line or none of it.
            Sign::Zero => {
                let a_sign = side(c, cone.apex, e);
                if (if flip { a_sign.flip() } else { a_sign }) == Sign::Negative {
                    return (0.0, f64::NEG_INFINITY);
                }
            }
        }
    }
    (lo, hi)
}
