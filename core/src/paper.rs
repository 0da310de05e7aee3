//! The paper's test: disposition H, the 12 candidate points, inequalities (4) and (6).

use nalgebra::Point2;

use crate::disposition::exact_edge;
use crate::paper_batch::{dispose_by_filters, Filtered};
use crate::predicate::{edge_cross, edge_moment, orient, PairDets, Sign};
use crate::{dispose, Degenerate, Disposition, FrictionCone, Grasp, Verdict};

/// The contact pairs `(j, k)` whose edge lines are crossed, with the third contact `i`
/// (the batch path's candidate stage follows the same order).
pub(crate) const PAIRS: [(usize, usize, usize); 3] = [(0, 1, 2), (0, 2, 1), (1, 2, 0)];

/// Where two edge lines of different double cones cross.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum CandidatePoint {
    /// The lines are exactly parallel (or the same line): no finite point.
    Parallel,
    /// Exactly the contact point with this index (a trimmed edge line passes through it).
    Contact(usize),
    /// A crossing point, rounded, for drawing and for the measures: the signs of the
    /// test are decided exactly from the two lines, never from this rounded point. A
    /// crossing beyond [`crate::MAX_CANDIDATE_COORDINATE`] is drawn on its line at that
    /// distance.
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
    /// `B` is the third contact itself (`B = C_i`, exactly): `C_iB` is the zero vector,
    /// where the paper's signs mean nothing (see [`Degenerate::CandidateAtThirdContact`]).
    pub at_third_contact: bool,
}

impl Candidate {
    /// Inequality (4): `B` is not outside the double cone at `C_i` (never for a
    /// degenerate candidate, `B = C_i`).
    pub fn satisfies_4(&self) -> bool {
        self.counts() && self.signs[0].as_i8() * self.signs[1].as_i8() <= 0
    }

    /// Inequality (6): `B` is strictly inside the double cone at `C_i` (never for a
    /// degenerate candidate).
    pub fn satisfies_6(&self) -> bool {
        self.counts() && self.signs[0].as_i8() * self.signs[1].as_i8() < 0
    }

    /// Whether the candidate takes part in (4) and (6): a finite point other than `C_i`.
    fn counts(&self) -> bool {
        self.point != CandidatePoint::Parallel && !self.at_third_contact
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
    /// Where the paper is silent on this grasp, if anywhere: the first coincident pair
    /// of contacts, else three collinear contacts, else the first candidate at its third
    /// contact.
    pub degenerate: Option<Degenerate>,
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
/// Every sign is exact on the inputs as given (the contact points, and the cone edges as
/// `FrictionCone::new` rounds them): a trimmed edge is the difference `±(C_t − C_c)`,
/// never its rounded unit direction, and a candidate point is never rounded — its side
/// of an edge line is the sign of a ratio of two exact polynomials (see the predicate
/// kernel's `paper_signs`). So the verdict does not depend on the frame: translating a
/// grasp by an amount that rounds no coordinate, scaling it by a power of two, rotating
/// it by 90° or mirroring it changes no verdict. The method is kept as the paper gives
/// it, even where it disagrees with the exact wrench-space test; the disagreements are
/// findings, documented in the README.
///
/// Edge cases: exactly parallel edge lines give no point; a trimmed edge line passes
/// through another contact, and its crossing with that contact's lines is that contact
/// exactly. The paper's Proposition 2 wants three non-zero forces, so a cone emptied by
/// H gives `None` even where a two-finger equilibrium exists. Where the paper is silent
/// (coincident contacts, three contacts on a line, a candidate at its own third
/// contact) the trace says so
/// ([`Degenerate`]); a candidate `B = C_i` satisfies neither (4) nor (6), so three
/// identical contacts (no equilibrium) give `None`.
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
    let cones = &disposition.cones;
    let coincident = PAIRS
        .iter()
        .find(|&&(j, k, _)| cones[j].apex == cones[k].apex)
        .map(|&(j, k, _)| Degenerate::CoincidentContacts(j, k))
        .or_else(|| {
            let [a, b, c] = cones.each_ref().map(|c| c.apex);
            (orient(a, b, c) == Sign::Zero).then_some(Degenerate::CollinearContacts)
        });
    if disposition.emptied.is_some() {
        return PaperOutcome {
            verdict: Verdict::None,
            trace: PaperTrace {
                disposition,
                candidates: None,
                certificate: None,
                degenerate: coincident,
            },
        };
    }
    let mut candidates = [Candidate {
        pair: (0, 0),
        edges: (0, 0),
        third: 0,
        point: CandidatePoint::Parallel,
        signs: [Sign::Zero; 2],
        at_third_contact: false,
    }; 12];
    let mut n = 0;
    for (j, k, i) in PAIRS {
        let dets = pair_dets(cones, j, k, i);
        for bj in 0..2 {
            for bk in 0..2 {
                let (found, signs, at_third_contact) = candidate(cones, &dets, (j, bj), (k, bk), i);
                let point = match found {
                    Found::Parallel => CandidatePoint::Parallel,
                    Found::Contact(m) => CandidatePoint::Contact(m),
                    Found::Crossing => {
                        CandidatePoint::At(drawn_crossing(&cones[j], bj, &cones[k], bk))
                    }
                };
                candidates[n] = Candidate {
                    pair: (j, k),
                    edges: (bj, bk),
                    third: i,
                    point,
                    signs,
                    at_third_contact,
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
    let at_third = candidates
        .iter()
        .position(|c| c.at_third_contact)
        .map(Degenerate::CandidateAtThirdContact);
    PaperOutcome {
        verdict,
        trace: PaperTrace {
            disposition,
            candidates: Some(candidates),
            certificate,
            degenerate: coincident.or(at_third),
        },
    }
}

/// The paper's verdict alone: the same answer as [`paper_test`], without the trace,
/// stopping at the first candidate point that satisfies (6).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_test, paper_verdict, Contact, Friction, Grasp, Verdict};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// // The paper's Fig. 8a at 10°: force closure, and the same answer as the full test.
/// assert_eq!(paper_verdict(&g), Verdict::ForceClosure);
/// assert_eq!(paper_verdict(&g), paper_test(&g).verdict);
/// // All three contacts on one edge: no force closure.
/// let line = Grasp::new(
///     [c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0), c(3.0, 0.0, 0.0, 1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// assert_eq!(paper_verdict(&line), Verdict::None);
/// ```
///
/// How: the batch path's first stage, for this one grasp (the twelve moment signs of
/// the untrimmed cones and the contacts' orientation by floating-point filters, then
/// disposition H from its table). When every sign H needs is decided, the table says
/// whether H empties a cone (verdict none) and which cones it leaves, and only the
/// candidate stage runs; otherwise the exact steps run from the start
/// ([`paper_verdict_unfiltered`]). The filters decide only exact signs and the table
/// holds `dispose`'s own answers, so the verdict is the same either way.
pub fn paper_verdict(grasp: &Grasp) -> Verdict {
    match dispose_by_filters(grasp) {
        Filtered::Emptied => Verdict::None,
        Filtered::Cones(cones) => candidate_verdict(&cones),
        Filtered::Undecided => paper_verdict_unfiltered(grasp),
    }
}

/// [`paper_verdict`] by the exact steps alone: disposition H on the cones, then the
/// candidate points, every sign through the predicate kernel. The batch path's scalar
/// fallback, and the tests' reference for the filters (which must never change it).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_verdict, paper_verdict_unfiltered, Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(0.5, 1.0, 0.0, -1.0)],
///     Friction::from_half_angle_deg(20.0).unwrap(),
/// );
/// assert_eq!(paper_verdict_unfiltered(&g), paper_verdict(&g));
/// ```
#[doc(hidden)]
pub fn paper_verdict_unfiltered(grasp: &Grasp) -> Verdict {
    let disposition = dispose(grasp.cones());
    if disposition.emptied.is_some() {
        return Verdict::None;
    }
    candidate_verdict(&disposition.cones)
}

/// The candidate stage of [`paper_verdict`] on the cones H left: force closure at the
/// first candidate point that satisfies (6), else marginal if one lies on its
/// boundary, else none.
fn candidate_verdict(cones: &[FrictionCone; 3]) -> Verdict {
    let mut marginal = false;
    for (j, k, i) in PAIRS {
        let dets = pair_dets(cones, j, k, i);
        for bj in 0..2 {
            for bk in 0..2 {
                let (found, signs, at_third_contact) = candidate(cones, &dets, (j, bj), (k, bk), i);
                if found == Found::Parallel || at_third_contact {
                    continue;
                }
                let product = signs[0].as_i8() * signs[1].as_i8();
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

/// The candidate point where edge line `bj` of cone `j` crosses edge line `bk` of cone
/// `k`, its two signs against cone `i` (the third contact), and whether it is `C_i`
/// itself, all exact.
///
/// ```text
/// edge j tagged k      → B = C_k (none if the two lines are one)
/// edge k tagged j      → B = C_j, likewise
/// both tagged i        → B = C_i (none if C_i, C_j, C_k are collinear)
/// e_j × e_k = 0        → none (parallel)
/// e_ib, e_j tagged each other (or e_ib, e_k): one line   → Sgn((B − C_i) × e_ib) = 0
/// otherwise            → Sgn((B − C_i) × e_ib) = −Sgn(det[w_ib; w_j; w_k])·Sgn(e_j × e_k)
/// B = C_i  ⇔  both lines pass through C_i (both moments about C_i zero)
/// ```
fn candidate(
    cones: &[FrictionCone; 3],
    dets: &PairDets,
    (j, bj): (usize, usize),
    (k, bk): (usize, usize),
    i: usize,
) -> (Found, [Sign; 2], bool) {
    let (cj, ck, ci) = (&cones[j], &cones[k], &cones[i]);
    let [ei, ej, ek] = &dets.edges;
    let (ej, ek) = (&ej[bj], &ek[bk]);
    let parallel = (Found::Parallel, [Sign::Zero; 2], false);
    // A tagged line passes through the contact it is tagged with. The two lines are the
    // same line exactly when the other one has zero moment about this one's apex.
    let at_contact = |m: usize| {
        let signs = ei.map(|e| {
            if m == i {
                Sign::Zero
            } else {
                // (C_m − C_i) × e = −(C_i − C_m) × e, the edge's moment about C_m.
                edge_moment(&e, cones[m].apex).flip()
            }
        });
        (Found::Contact(m), signs, cones[m].apex == ci.apex)
    };
    if cj.edges[bj].along == Some(k) {
        return if edge_moment(ek, cj.apex) == Sign::Zero {
            parallel
        } else {
            at_contact(k)
        };
    }
    if ck.edges[bk].along == Some(j) {
        return if edge_moment(ej, ck.apex) == Sign::Zero {
            parallel
        } else {
            at_contact(j)
        };
    }
    if cj.edges[bj].along == Some(i) && ck.edges[bk].along == Some(i) {
        return if orient(cj.apex, ck.apex, ci.apex) == Sign::Zero {
            parallel
        } else {
            at_contact(i)
        };
    }
    let cross = edge_cross(ej, ek);
    if cross == Sign::Zero {
        return parallel;
    }
    let signs = [0, 1].map(|b| {
        // B lies on L_j and L_k: on the edge line of i exactly when that line is one of
        // them, which the tags show at once for edges moved onto the line C_iC_m from
        // both ends (the frequent case; any other zero is found by the predicate).
        if on_one_line(cones, (i, b), (j, bj)) || on_one_line(cones, (i, b), (k, bk)) {
            return Sign::Zero;
        }
        dets.sign(b, bj, bk).flip().times(cross)
    });
    let at_third = signs == [Sign::Zero; 2]
        && edge_moment(ej, ci.apex) == Sign::Zero
        && edge_moment(ek, ci.apex) == Sign::Zero;
    (Found::Crossing, signs, at_third)
}

/// What [`candidate`] found where two edge lines cross (the point itself is drawn only
/// for the trace).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Found {
    /// No point: parallel lines, or one line.
    Parallel,
    /// Exactly this contact.
    Contact(usize),
    /// A crossing away from the contacts' tagged lines.
    Crossing,
}

/// The exact edges of cones `i`, `j`, `k` and the filter parts of their four line
/// determinants.
fn pair_dets(cones: &[FrictionCone; 3], j: usize, k: usize, i: usize) -> PairDets {
    let edges = |c: usize| [exact_edge(cones, c, 0), exact_edge(cones, c, 1)];
    PairDets::new([edges(i), edges(j), edges(k)])
}

/// Whether edge `a.1` of cone `a.0` and edge `m.1` of cone `m.0` were both moved by H
/// onto the line through their two contacts, each pointing at the other's contact: then
/// they span the same line `C_a C_m` (exact, from the tags alone).
pub(crate) fn on_one_line(cones: &[FrictionCone; 3], a: (usize, usize), m: (usize, usize)) -> bool {
    cones[a.0].edges[a.1].along == Some(m.0) && cones[m.0].edges[m.1].along == Some(a.0)
}

/// The crossing of two edge lines known not to be parallel, rounded, for drawing and the
/// measures (no sign is decided on it):
///
/// ```text
/// B = C_j + t·e_j,   t = ((C_k − C_j) × e_k) / (e_j × e_k),
/// |t| clamped to MAX_CANDIDATE_COORDINATE (NaN → that bound too) so that B stays finite
/// ```
fn drawn_crossing(cj: &FrictionCone, bj: usize, ck: &FrictionCone, bk: usize) -> Point2<f64> {
    let (ej, ek) = (cj.edges[bj].dir, ck.edges[bk].dir);
    let far = crate::MAX_CANDIDATE_COORDINATE;
    let t = (ck.apex - cj.apex).perp(&ek) / ej.perp(&ek);
    let t = if t.is_nan() { far } else { t.clamp(-far, far) };
    cj.apex + ej * t
}
