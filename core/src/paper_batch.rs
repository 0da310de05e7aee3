//! The paper's verdict for many grasps at once: structure-of-arrays lanes, the floating-
//! point filters of [`BATCH_LANES`] grasps side by side, exact scalar code per lane where
//! they cannot decide.
// Lane loops index several arrays by the same lane index: that is what vectorises.
#![allow(clippy::needless_range_loop)]

use crate::disposition::{dispose_with, moment, MomentCache};
use crate::predicate::{lanes, Sign};
use crate::{paper_verdict, FrictionCone, Grasp, Verdict, MAX_CANDIDATE_COORDINATE};

/// How many grasps the batch path evaluates side by side (8 doubles: four SSE2
/// registers, two AVX2 registers, one AVX-512 register).
pub const BATCH_LANES: usize = 8;

type Lane<T> = [T; BATCH_LANES];

/// The ordered pairs of disposition H, `(i, j, k)`, in the order [`crate::dispose`]
/// applies them.
const H_PAIRS: [(usize, usize, usize); 6] = [
    (0, 1, 2),
    (0, 2, 1),
    (1, 0, 2),
    (1, 2, 0),
    (2, 0, 1),
    (2, 1, 0),
];

/// The candidate pairs `(j, k)` with the third contact `i`, in [`crate::paper_test`]'s order.
const CANDIDATE_PAIRS: [(usize, usize, usize); 3] = [(0, 1, 2), (0, 2, 1), (1, 2, 0)];

/// The tag of an edge that H did not move (tags are stored as doubles, so that every
/// array is a lane of doubles).
const UNTAGGED: f64 = 3.0;

/// The paper's verdicts of many grasps: `out[n]` is [`paper_verdict`]`(&grasps[n])`,
/// bit for bit, computed [`BATCH_LANES`] grasps at a time.
///
/// ```text
/// 1. the 12 moment signs of the untrimmed cones, every lane at once (filters only)
/// 2. the first pass of H, looked up from those 12 signs: the first pair that empties
///    a cone or trims one. Emptied → none (most random grasps end here). A trim, or a
///    sign the filter could not decide → the scalar H, starting from the known signs.
/// 3. the grasps H did not empty, gathered into full lanes: the 12 candidate points and
///    inequalities (4), (6), every lane at once. A lane with an undecided sign is
///    decided by the scalar test.
/// ```
///
/// Every sign used is exact (a lane filter decides only what is certain, see the
/// predicate kernel; everything else goes to the scalar code), so the verdicts are those
/// of the scalar test; `core/tests/batch.rs` checks them on a million grasps. Nothing is
/// allocated.
///
/// Panics if `out` and `grasps` differ in length (a caller's bug, not an input error).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_verdict, paper_verdicts, Contact, Friction, Grasp, Verdict};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let fig8a = Grasp::new([c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)], f);
/// let one_side = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)], f);
/// let grasps = [fig8a, one_side, fig8a];
/// let mut out = [Verdict::None; 3];
/// paper_verdicts(&grasps, &mut out);
/// assert_eq!(out, [Verdict::ForceClosure, Verdict::None, Verdict::ForceClosure]);
/// assert!(grasps.iter().zip(out).all(|(g, v)| paper_verdict(g) == v));
/// ```
pub fn paper_verdicts(grasps: &[Grasp], out: &mut [Verdict]) {
    assert_eq!(grasps.len(), out.len(), "one verdict per grasp");
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        #[allow(unsafe_code)]
        // SAFETY: the CPU has AVX2 (checked just above), the one requirement of calling
        // a `#[target_feature(enable = "avx2")]` function.
        unsafe {
            verdicts_avx2(grasps, out)
        };
        return;
    }
    verdicts(grasps, out);
}

/// [`verdicts`] compiled for AVX2 (four doubles per instruction instead of SSE2's two).
/// The results are the same bit for bit: the same IEEE operations in the same order
/// (Rust never fuses a multiply and an add on its own).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn verdicts_avx2(grasps: &[Grasp], out: &mut [Verdict]) {
    verdicts(grasps, out);
}

/// The body of [`paper_verdicts`], inlined into each compiled variant.
#[inline(always)]
fn verdicts(grasps: &[Grasp], out: &mut [Verdict]) {
    let mut survivors = Survivors::default();
    for (n, chunk) in grasps.chunks(BATCH_LANES).enumerate() {
        let base = n * BATCH_LANES;
        let lanes = ConeLanes::untrimmed(chunk);
        let (m, first) = lanes.first_pass();
        for (l, grasp) in chunk.iter().enumerate() {
            let index = base + l;
            if first[l] == FirstPass::Emptied {
                out[index] = Verdict::None;
                continue;
            }
            // The signs the filters decided (all twelve, unless undecided).
            let mut cache: MomentCache = std::array::from_fn(|c| {
                std::array::from_fn(|p| {
                    let s = [m[c][0][p][l], m[c][1][p][l]];
                    (c != p && !s[0].is_nan() && !s[1].is_nan()).then(|| s.map(lane_sign))
                })
            });
            let cones = if first[l] == FirstPass::Clean {
                grasp.cones()
            } else {
                let d = dispose_with(grasp.cones(), &mut cache);
                if d.emptied.is_some() {
                    out[index] = Verdict::None;
                    continue;
                }
                for c in 0..3 {
                    for p in (0..3).filter(|&p| p != c) {
                        moment(&mut cache, &d.cones, c, p);
                    }
                }
                d.cones
            };
            survivors.push(&cones, &cache, index);
            if survivors.len == BATCH_LANES {
                survivors.decide(grasps, out);
            }
        }
    }
    survivors.decide(grasps, out);
}

/// A decided lane sign as a [`Sign`] (never zero).
#[inline(always)]
fn lane_sign(s: f64) -> Sign {
    if lanes::is_positive(s) {
        Sign::Positive
    } else {
        Sign::Negative
    }
}

/// Three cones of each of [`BATCH_LANES`] grasps: apexes, edge directions and the tags of
/// H (`UNTAGGED` or the contact index).
#[derive(Clone, Copy, Default)]
struct ConeLanes {
    x: [Lane<f64>; 3],
    y: [Lane<f64>; 3],
    ex: [[Lane<f64>; 2]; 3],
    ey: [[Lane<f64>; 2]; 3],
    tag: [[Lane<f64>; 2]; 3],
}

/// `m[c][b][p]`: the moment of cone `c`'s edge `b` about contact `p` (`p ≠ c`; the
/// `p = c` entries are unused), as lane signs (stage 1) or as exact signs `-1, 0, 1`
/// (stage 3).
type MomentLanes = [[[Lane<f64>; 3]; 2]; 3];

impl ConeLanes {
    /// The untrimmed cones of up to [`BATCH_LANES`] grasps (the lanes after the last
    /// grasp repeat the first one), exactly as [`FrictionCone::new`] computes them.
    #[inline(always)]
    fn untrimmed(grasps: &[Grasp]) -> Self {
        let mut s = Self {
            tag: [[[UNTAGGED; BATCH_LANES]; 2]; 3],
            ..Self::default()
        };
        for l in 0..BATCH_LANES {
            let g = grasps.get(l).unwrap_or(&grasps[0]);
            let (sin, cos) = g.friction.sin_cos();
            for (c, contact) in g.contacts.iter().enumerate() {
                let (p, n) = (contact.point, contact.normal);
                s.x[c][l] = p.x;
                s.y[c][l] = p.y;
                // FrictionCone::new: e_b = R(∓a)·n, the same operations in the same order.
                for (b, sin) in [(0, -sin), (1, sin)] {
                    s.ex[c][b][l] = n.x * cos - n.y * sin;
                    s.ey[c][b][l] = n.x * sin + n.y * cos;
                }
            }
        }
        s
    }

    #[inline(always)]
    fn set(&mut self, l: usize, cones: &[FrictionCone; 3]) {
        for (c, cone) in cones.iter().enumerate() {
            self.x[c][l] = cone.apex.x;
            self.y[c][l] = cone.apex.y;
            for (b, e) in cone.edges.iter().enumerate() {
                self.ex[c][b][l] = e.dir.x;
                self.ey[c][b][l] = e.dir.y;
                self.tag[c][b][l] = e.along.map_or(UNTAGGED, |k| k as f64);
            }
        }
    }

    /// Stage 1 and 2 on untagged cones: the twelve moment lane signs, and what the first
    /// pass of H does in each lane.
    #[inline(always)]
    fn first_pass(&self) -> (MomentLanes, Lane<FirstPass>) {
        let mut m = [[[[f64::NAN; BATCH_LANES]; 3]; 2]; 3];
        // The sign pattern as a 12-bit number, and whether a sign is undecided.
        let mut code = [0u64; BATCH_LANES];
        let mut undecided = [false; BATCH_LANES];
        for (c, p) in SIGN_PAIRS {
            for b in 0..2 {
                let bit = sign_bit(c, b, p);
                let (xc, yc, xp, yp) = (&self.x[c], &self.y[c], &self.x[p], &self.y[p]);
                let (ex, ey) = (&self.ex[c][b], &self.ey[c][b]);
                let out = &mut m[c][b][p];
                for l in 0..BATCH_LANES {
                    let s = lanes::side(xc[l], yc[l], xp[l], yp[l], ex[l], ey[l]);
                    out[l] = s;
                    code[l] |= u64::from(lanes::is_positive(s)) << bit;
                    undecided[l] |= s.is_nan();
                }
            }
        }
        let first = std::array::from_fn(|l| {
            if undecided[l] {
                FirstPass::Continue
            } else {
                FIRST_PASS[code[l] as usize]
            }
        });
        (m, first)
    }
}

/// The `(cone, pivot)` pairs of the moment signs, in bit order.
const SIGN_PAIRS: [(usize, usize); 6] = [(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)];

/// The bit of the sign of cone `c`'s edge `b` about contact `p` in a sign pattern.
const fn sign_bit(c: usize, b: usize, p: usize) -> usize {
    let pair = c * 2 + if p > c { p - 1 } else { p };
    pair * 2 + b
}

/// What the first pass of H does to a lane.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum FirstPass {
    /// A cone is emptied before any trim: verdict none.
    Emptied,
    /// Nothing changes: H is done, the cones are the untrimmed ones.
    Clean,
    /// A trim comes first, or a sign was not decided: the scalar H takes over.
    Continue,
}

/// The first pass of [`crate::dispose`] for every pattern of twelve non-zero moment
/// signs (bit set: positive), as [`sign_bit`] numbers them.
const FIRST_PASS: [FirstPass; 4096] = first_pass_table();

const fn first_pass_table() -> [FirstPass; 4096] {
    let mut table = [FirstPass::Clean; 4096];
    let mut code = 0;
    while code < 4096 {
        let mut n = 0;
        while n < 6 {
            let (i, j, k) = H_PAIRS[n];
            // Cone i is one-sided about C_k when both its edges have one sign σ.
            let sigma = positive(code, i, 0, k);
            if positive(code, i, 1, k) == sigma {
                let w0 = positive(code, j, 0, k) == sigma;
                let w1 = positive(code, j, 1, k) == sigma;
                if w0 && w1 {
                    table[code] = FirstPass::Emptied;
                    break;
                }
                if w0 != w1 {
                    table[code] = FirstPass::Continue;
                    break;
                }
            }
            n += 1;
        }
        code += 1;
    }
    table
}

/// Whether the sign of cone `c`'s edge `b` about `p` is positive in pattern `code`.
const fn positive(code: usize, c: usize, b: usize, p: usize) -> bool {
    code >> sign_bit(c, b, p) & 1 == 1
}

/// Grasps that H did not empty, waiting for the candidate stage in full lanes.
#[derive(Default)]
struct Survivors {
    cones: ConeLanes,
    /// The exact, tag-aware moment signs of the final cones.
    m: MomentLanes,
    index: Lane<usize>,
    len: usize,
}

impl Survivors {
    #[inline(always)]
    fn push(&mut self, cones: &[FrictionCone; 3], cache: &MomentCache, index: usize) {
        let l = self.len;
        self.cones.set(l, cones);
        for (c, row) in cache.iter().enumerate() {
            for (p, e) in row.iter().enumerate() {
                if let Some(s) = e {
                    self.m[c][0][p][l] = f64::from(s[0].as_i8());
                    self.m[c][1][p][l] = f64::from(s[1].as_i8());
                }
            }
        }
        self.index[l] = index;
        self.len += 1;
    }

    /// The candidate stage on the gathered lanes; empties the queue.
    #[inline(always)]
    fn decide(&mut self, grasps: &[Grasp], out: &mut [Verdict]) {
        let (fc, marginal, unsure) = candidates(&self.cones, &self.m);
        for l in 0..self.len {
            let index = self.index[l];
            // A decided candidate satisfying (6) settles the lane whatever the others.
            out[index] = if fc[l] {
                Verdict::ForceClosure
            } else if unsure[l] {
                paper_verdict(&grasps[index])
            } else if marginal[l] {
                Verdict::Marginal
            } else {
                Verdict::None
            };
        }
        self.len = 0;
    }
}

/// Stage 3: the 12 candidate points of every lane and inequalities (4), (6), following
/// the cases of [`crate::paper_test`]'s `crossing`. Per lane: whether some candidate
/// satisfies (6), whether some satisfies (4), and whether a sign was left undecided
/// (then the scalar test decides the lane).
///
/// ```text
/// edge j tagged k   → the point is C_k (none if the two lines are one): signs −m_i·(C_k)
/// edge k tagged j   → the point is C_j, likewise
/// both tagged i     → the point is C_i: both signs zero (none if C_i, C_j, C_k collinear)
/// otherwise         → t = ((C_k − C_j) × e_k) / (e_j × e_k),  B = C_j + t·e_j,
///                     none unless |B| ≤ MAX_CANDIDATE_COORDINATE
/// ```
///
/// The scalar test also calls exactly parallel lines "none" before dividing; here the
/// division by `e_j × e_k` decides it: the exact cross product is zero only when the
/// two rounded products are equal, so the rounded one is `0.0` too, and `B` is then
/// infinite or NaN, which the coordinate bound rejects (as it does in the scalar test
/// for a rounded zero of a non-zero cross product).
#[inline(always)]
fn candidates(s: &ConeLanes, m: &MomentLanes) -> (Lane<bool>, Lane<bool>, Lane<bool>) {
    let mut fc = [false; BATCH_LANES];
    let mut marginal = [false; BATCH_LANES];
    let mut unsure = [false; BATCH_LANES];
    let mut collinear = [0.0f64; BATCH_LANES];
    for (l, o) in collinear.iter_mut().enumerate() {
        *o = lanes::orient(
            s.x[0][l], s.y[0][l], s.x[1][l], s.y[1][l], s.x[2][l], s.y[2][l],
        );
    }
    let far = MAX_CANDIDATE_COORDINATE;
    for (j, k, i) in CANDIDATE_PAIRS {
        let (ki, ji, ii) = (k as f64, j as f64, i as f64);
        for bj in 0..2 {
            for bk in 0..2 {
                for l in 0..BATCH_LANES {
                    let (ejx, ejy) = (s.ex[j][bj][l], s.ey[j][bj][l]);
                    let (ekx, eky) = (s.ex[k][bk][l], s.ey[k][bk][l]);
                    let (cjx, cjy) = (s.x[j][l], s.y[j][l]);
                    let t = ((s.x[k][l] - cjx) * eky - (s.y[k][l] - cjy) * ekx)
                        / (ejx * eky - ejy * ekx);
                    let (px, py) = (cjx + ejx * t, cjy + ejy * t);
                    let at = (px.abs() <= far) & (py.abs() <= far);
                    let (cix, ciy) = (s.x[i][l], s.y[i][l]);
                    let s0 = lanes::side(px, py, cix, ciy, s.ex[i][0][l], s.ey[i][0][l]);
                    let s1 = lanes::side(px, py, cix, ciy, s.ex[i][1][l], s.ey[i][1][l]);
                    // Both decided and of opposite signs: (6) holds at this point.
                    let opposite = (lanes::is_positive(s0) & lanes::is_negative(s1))
                        | (lanes::is_negative(s0) & lanes::is_positive(s1));
                    let (tj, tk) = (s.tag[j][bj][l], s.tag[k][bk][l]);
                    let on_k = tj == ki;
                    let on_j = !on_k & (tk == ji);
                    let on_i = !on_k & !on_j & (tj == ii) & (tk == ii);
                    let generic = !on_k & !on_j & !on_i;
                    let at_k = on_k & (m[k][bk][j][l] != 0.0);
                    let at_j = on_j & (m[j][bj][k][l] != 0.0);
                    let pk = m[i][0][k][l] * m[i][1][k][l];
                    let pj = m[i][0][j][l] * m[i][1][j][l];
                    let o = collinear[l];
                    fc[l] |= (at_k & (pk < 0.0)) | (at_j & (pj < 0.0)) | (generic & at & opposite);
                    marginal[l] |=
                        (at_k & (pk == 0.0)) | (at_j & (pj == 0.0)) | (on_i & !o.is_nan());
                    unsure[l] |= (on_i & o.is_nan()) | (generic & at & (s0.is_nan() | s1.is_nan()));
                }
            }
        }
    }
    (fc, marginal, unsure)
}
