//! The paper's test: disposition H, the 12 candidate points, inequalities (4) and (6).

use nalgebra::Point2;

use crate::predicate::{cross_sign, orient, side, Sign};
use crate::{dispose, Disposition, FrictionCone, Grasp, Verdict};

/// The contact pairs `(j, k)` whose edge lines are crossed, with the third contact `i`.
const PAIRS: [(usize, usize, usize); 3] = [(0, 1, 2), (0, 2, 1), (1, 2, 0)];

/// Where two edge lines of different double cones cross.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum CandidatePoint {
    /// The lines are parallel (or the same line), or cross beyond the range of `f64`: no
    /// finite point.
    Parallel,
    /// Exactly the contact point with this index (a trimmed edge line passes through it).
    Contact(usize),
    /// A computed crossing point.
    At(Point2<f64>),
}

/// One of the 12 candidate points `B_jk` and its test against the third double cone.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Candidate {
    /// The contacts `(j, k)` whose edge lines cross here.
    pub pair: (usize, usize),
    /// Which edge of cone `j` and which of cone `k`.
    pub edges: (usize, usize),
    /// The third contact `i`.
    pub third: usize,
    /// The crossing.
    pub point: CandidatePoint,
    /// `Sgn(C_iB × n_i1)` and `Sgn(C_iB × n_i2)` (both `Zero` for a parallel pair).
    pub signs: [Sign; 2],
}

impl Candidate {
    /// Inequality (4): `B` is not outside the double cone at `C_i`.
    pub fn satisfies_4(&self) -> bool {
        self.point != CandidatePoint::Parallel && self.signs[0].as_i8() * self.signs[1].as_i8() <= 0
    }

    /// Inequality (6): `B` is strictly inside the double cone at `C_i`.
    pub fn satisfies_6(&self) -> bool {
        self.point != CandidatePoint::Parallel && self.signs[0].as_i8() * self.signs[1].as_i8() < 0
    }
}

/// What the paper's test did, for drawing and for explaining a verdict.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PaperTrace {
    /// The cones after disposition H.
    pub disposition: Disposition,
    /// The 12 candidate points, pair by pair (`None` when H emptied a cone).
    pub candidates: Option<[Candidate; 12]>,
    /// The index of the first candidate that decided the verdict: the first satisfying
    /// (6) for force closure, else the first satisfying (4) for marginal.
    pub certificate: Option<usize>,
}

/// The paper's verdict with its trace.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PaperOutcome {
    /// The verdict.
    pub verdict: Verdict,
    /// How it was reached.
    pub trace: PaperTrace,
}

/// The three-finger test of Li, Jin & Liu (ICRA 2003), faithful to the paper as read in
/// `docs/spec.md` §2.
///
/// ```text
/// 1. disposition H on the three cones, to a fixpoint        (see `dispose`)
/// 2. the 12 points B_jk where an edge line of the double cone at C_j crosses one of C_k
/// 3. (6)  Sgn(C_iB × n_i1) · Sgn(C_iB × n_i2) < 0  for some B  →  force closure
///    (4)  Sgn(C_iB × n_i1) · Sgn(C_iB × n_i2) ≤ 0  for some B  →  marginal
///    otherwise, or if H emptied a cone                         →  none
/// ```
///
/// Every sign is exact (see the predicate kernel). The method is kept as the paper gives
/// it, even where it disagrees with the exact wrench-space test; the disagreements are
/// findings, documented in the README.
///
/// Edge cases: parallel edge lines give no point; a trimmed edge line passes through
/// another contact, and its crossing with that contact's lines is that contact exactly.
/// The paper's Proposition 2 wants three non-zero forces, so a cone emptied by H gives
/// `None` even where a two-finger equilibrium exists.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_test, Contact, Friction, Grasp, Verdict};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// // The paper's Fig. 8(a).
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// assert_eq!(paper_test(&g).verdict, Verdict::ForceClosure);
/// ```
pub fn paper_test(grasp: &Grasp) -> PaperOutcome {
    let disposition = dispose(grasp.cones());
    if disposition.emptied.is_some() {
        return PaperOutcome {
            verdict: Verdict::None,
            trace: PaperTrace {
                disposition,
                candidates: None,
                certificate: None,
            },
        };
    }
    let cones = &disposition.cones;
    let mut candidates = [Candidate {
        pair: (0, 0),
        edges: (0, 0),
        third: 0,
        point: CandidatePoint::Parallel,
        signs: [Sign::Zero; 2],
    }; 12];
    let mut n = 0;
    for (j, k, i) in PAIRS {
        for bj in 0..2 {
            for bk in 0..2 {
                let point = crossing(cones, (j, bj), (k, bk), i);
                let signs = match point {
                    CandidatePoint::Parallel => [Sign::Zero; 2],
                    _ => [
                        sign_in_cone(cones, i, 0, point),
                        sign_in_cone(cones, i, 1, point),
                    ],
                };
                candidates[n] = Candidate {
                    pair: (j, k),
                    edges: (bj, bk),
                    third: i,
                    point,
                    signs,
                };
                n += 1;
            }
        }
    }
    let (verdict, certificate) = if let Some(c) = candidates.iter().position(Candidate::satisfies_6)
    {
        (Verdict::ForceClosure, Some(c))
    } else if let Some(c) = candidates.iter().position(Candidate::satisfies_4) {
        (Verdict::Marginal, Some(c))
    } else {
        (Verdict::None, None)
    };
    PaperOutcome {
        verdict,
        trace: PaperTrace {
            disposition,
            candidates: Some(candidates),
            certificate,
        },
    }
}

/// The paper's verdict alone: the same answer as [`paper_test`], without the trace,
/// stopping at the first candidate point that satisfies (6).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_test, paper_verdict, Contact, Friction, Grasp};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// assert_eq!(paper_verdict(&g), paper_test(&g).verdict);
/// ```
pub fn paper_verdict(grasp: &Grasp) -> Verdict {
    let disposition = dispose(grasp.cones());
    if disposition.emptied.is_some() {
        return Verdict::None;
    }
    let cones = &disposition.cones;
    let mut marginal = false;
    for (j, k, i) in PAIRS {
        for bj in 0..2 {
            for bk in 0..2 {
                let point = crossing(cones, (j, bj), (k, bk), i);
                if point == CandidatePoint::Parallel {
                    continue;
                }
                let product = sign_in_cone(cones, i, 0, point).as_i8()
                    * sign_in_cone(cones, i, 1, point).as_i8();
                if product < 0 {
                    return Verdict::ForceClosure;
                }
                marginal |= product == 0;
            }
        }
    }
    if marginal {
        Verdict::Marginal
    } else {
        Verdict::None
    }
}

/// The crossing of edge line `bj` of cone `j` with edge line `bk` of cone `k`; `i` is the
/// third contact.
fn crossing(
    cones: &[FrictionCone; 3],
    (j, bj): (usize, usize),
    (k, bk): (usize, usize),
    i: usize,
) -> CandidatePoint {
    let (cj, ck) = (&cones[j], &cones[k]);
    let (ej, ek) = (cj.edges[bj], ck.edges[bk]);
    // A tagged line passes through the contact it is tagged with. The two lines are the
    // same line exactly when the other one has zero moment about this one's apex.
    if ej.along == Some(k) {
        return if ck.moment_sign(bk, cj.apex, j) == Sign::Zero {
            CandidatePoint::Parallel
        } else {
            CandidatePoint::Contact(k)
        };
    }
    if ek.along == Some(j) {
        return if cj.moment_sign(bj, ck.apex, k) == Sign::Zero {
            CandidatePoint::Parallel
        } else {
            CandidatePoint::Contact(j)
        };
    }
    if ej.along == Some(i) && ek.along == Some(i) {
        return if orient(cj.apex, ck.apex, cones[i].apex) == Sign::Zero {
            CandidatePoint::Parallel
        } else {
            CandidatePoint::Contact(i)
        };
    }
    if cross_sign(ej.dir, ek.dir) == Sign::Zero {
        return CandidatePoint::Parallel;
    }
    // C_j + t·e_j with t = ((C_k − C_j) × e_k) / (e_j × e_k).
    // Nearly parallel lines can put the point beyond MAX_CANDIDATE_COORDINATE (or the
    // range of f64, or give NaN): it is then a point at infinity, as for parallel lines.
    let t = (ck.apex - cj.apex).perp(&ek.dir) / ej.dir.perp(&ek.dir);
    let p = cj.apex + ej.dir * t;
    let far = crate::MAX_CANDIDATE_COORDINATE;
    if p.x.abs() <= far && p.y.abs() <= far {
        CandidatePoint::At(p)
    } else {
        CandidatePoint::Parallel
    }
}

/// `Sgn(C_iB × n_ib)` for the candidate point `B`.
fn sign_in_cone(cones: &[FrictionCone; 3], i: usize, b: usize, point: CandidatePoint) -> Sign {
    let ci = &cones[i];
    match point {
        CandidatePoint::Parallel => Sign::Zero,
        CandidatePoint::Contact(m) if m == i => Sign::Zero,
        // (C_m − C_i) × e = −(C_i − C_m) × e, the edge's moment about C_m (tag-aware).
        CandidatePoint::Contact(m) => ci.moment_sign(b, cones[m].apex, m).flip(),
        CandidatePoint::At(p) => side(p, ci.apex, ci.edges[b].dir),
    }
}
