//! The batch path's queue of grasps that H did not empty, and the cones H left them,
//! rebuilt in full lanes for the candidate stage.

use super::candidates::candidates;
use super::cones::{o, other, sign_bit, ConeLanes, FirstPass, MomentLanes};
use super::source::GraspSource;
use super::table::{target, trimmed_moment, Disposition, DISPOSITIONS, ORIENTATION_BIT, UNTRIMMED};
use super::{Lane, BATCH_LANES};
use crate::predicate::Sign;
use crate::Verdict;

/// The tag of an edge that H did not move (tags are stored as doubles, so that every
/// array is a lane of doubles).
pub(super) const UNTAGGED: f64 = 3.0;

/// Grasps that H did not empty, waiting for the candidate stage: each one's index and
/// sign pattern. Queuing copies two words; the cones are rebuilt from the grasps when
/// [`BATCH_LANES`] of them are decided at once.
///
/// Room for two batches: a whole chunk of lanes is written unconditionally and the
/// length advances by the lanes that survive (no branch per lane: which ones survive
/// is unpredictable).
pub(super) struct Survivors {
    index: [usize; 2 * BATCH_LANES],
    code: [u32; 2 * BATCH_LANES],
    len: usize,
    // The lanes being decided, rebuilt in place for each batch.
    cones: ConeLanes,
    tag: [[Lane<f64>; 2]; 3],
    m: MomentLanes,
}

impl Default for Survivors {
    fn default() -> Self {
        Self {
            index: [0; 2 * BATCH_LANES],
            code: [0; 2 * BATCH_LANES],
            len: 0,
            cones: ConeLanes::default(),
            tag: [[[UNTAGGED; BATCH_LANES]; 2]; 3],
            m: [[[[0.0; BATCH_LANES]; 2]; 2]; 3],
        }
    }
}

impl Survivors {
    /// Queues the lanes of `first` that survive H (lane `l` is grasp `base + l`; the
    /// first `n` lanes are grasps), then decides a full batch if there is one.
    #[inline(always)]
    pub(super) fn push<S: GraspSource + ?Sized>(
        &mut self,
        first: &FirstPass,
        base: usize,
        n: usize,
        grasps: &S,
        out: &mut [Verdict],
    ) {
        for l in 0..BATCH_LANES {
            let to = self.len;
            self.index[to] = base + l;
            self.code[to] = first.code[l];
            self.len += usize::from(first.survives[l] & (l < n));
        }
        if self.len >= BATCH_LANES {
            self.decide(grasps, out);
        }
    }

    /// Whether grasps are queued.
    pub(super) fn pending(&self) -> bool {
        self.len > 0
    }

    /// The candidate stage on the first [`BATCH_LANES`] queued grasps (or all of them,
    /// if fewer); the rest move to the front.
    #[inline(always)]
    pub(super) fn decide<S: GraspSource + ?Sized>(&mut self, grasps: &S, out: &mut [Verdict]) {
        let n = self.len.min(BATCH_LANES);
        if n == 0 {
            return;
        }
        // The lanes after the last queued grasp repeat the first one.
        for l in n..BATCH_LANES {
            (self.index[l], self.code[l]) = (self.index[0], self.code[0]);
        }
        let index: Lane<usize> = std::array::from_fn(|l| self.index[l]);
        self.rebuild(grasps, &index);
        let (fc, marginal, unsure) = candidates(&self.cones, &self.tag, &self.m);
        for l in 0..n {
            // A decided candidate satisfying (6) settles the lane whatever the others.
            let v = if marginal[l] {
                Verdict::Marginal
            } else {
                Verdict::None
            };
            out[index[l]] = if fc[l] { Verdict::ForceClosure } else { v };
        }
        if (0..n).any(|l| unsure[l] & !fc[l]) {
            for l in (0..n).filter(|&l| unsure[l] & !fc[l]) {
                out[index[l]] = grasps.scalar_verdict(index[l]);
            }
        }
        self.index.copy_within(BATCH_LANES.., 0);
        self.code.copy_within(BATCH_LANES.., 0);
        self.len -= n;
    }

    /// Sets the lanes to the cones H left the grasps `index` of `grasps` (one per lane, with the queued
    /// sign patterns), their tags and their exact moment signs: the untrimmed cones and the
    /// signs every lane at once, then the trimmed edges lane by lane.
    ///
    /// ```text
    /// untrimmed edge:                   the stage-1 signs (the pattern's bits)
    /// edge ±(C_t − C_c) tagged t:       moment 0 about C_t,
    ///                                   ±orient(C_p, C_c, C_t) about the third contact C_p
    /// ```
    #[inline(always)]
    fn rebuild<S: GraspSource + ?Sized>(&mut self, grasps: &S, index: &Lane<usize>) {
        grasps.set_cones(&mut self.cones, index);
        self.tag = [[[UNTAGGED; BATCH_LANES]; 2]; 3];
        let (cones, tag, m, code) = (&mut self.cones, &mut self.tag, &mut self.m, &self.code);
        let d: Lane<Disposition> = std::array::from_fn(|l| DISPOSITIONS[code[l] as usize]);
        for c in 0..3 {
            for b in 0..2 {
                for slot in 0..2 {
                    let bit = sign_bit(c, b, other(c, slot));
                    for l in 0..BATCH_LANES {
                        m[c][b][slot][l] = pm(code[l] as usize >> bit);
                    }
                }
            }
        }
        for l in 0..BATCH_LANES {
            if d[l].trimmed() {
                trim_lane(
                    cones,
                    tag,
                    m,
                    d[l],
                    pm(code[l] as usize >> ORIENTATION_BIT),
                    l,
                );
            }
        }
    }
}

/// Lane `l` gets the trimmed edges of disposition `d`, its contacts having the decided
/// orientation `orientation` (`±1`).
#[inline(always)]
fn trim_lane(
    cones: &mut ConeLanes,
    tag: &mut [[Lane<f64>; 2]; 3],
    m: &mut MomentLanes,
    d: Disposition,
    orientation: f64,
    l: usize,
) {
    for c in 0..3 {
        for b in 0..2 {
            let e = d.edge(c, b);
            if e == UNTRIMMED {
                continue;
            }
            let (t, forward) = target(c, e);
            // The filter force of the edge ±(C_t − C_c): the rounded difference itself
            // (the exact predicates never use the rounded unit direction).
            let sense = if forward { 1.0 } else { -1.0 };
            cones.ex[c][b][l] = sense * (cones.x[t][l] - cones.x[c][l]);
            cones.ey[c][b][l] = sense * (cones.y[t][l] - cones.y[c][l]);
            tag[c][b][l] = t as f64;
            // trimmed_moment: 0 about C_t (the tag), tabulated about the third contact.
            m[c][b][o(c, t)][l] = 0.0;
            m[c][b][o(c, 3 - c - t)][l] = ABOUT_THIRD[c][t][usize::from(forward)] * orientation;
        }
    }
}

/// `ABOUT_THIRD[c][t][forward]`: [`trimmed_moment`] of cone `c`'s edge moved toward
/// contact `t`, about the third contact, for a positive orientation (as `±1.0`; times the
/// orientation's sign for the other). Tabulated so that the trims of a lane are arithmetic.
const ABOUT_THIRD: [[[f64; 2]; 3]; 3] = about_third();

const fn about_third() -> [[[f64; 2]; 3]; 3] {
    let mut table = [[[0.0; 2]; 3]; 3];
    let mut c = 0;
    while c < 3 {
        let mut t = 0;
        while t < 3 {
            if t != c {
                let mut f = 0;
                while f < 2 {
                    let s = trimmed_moment(c, (t, f == 1), 3 - c - t, Sign::Positive);
                    table[c][t][f] = match s {
                        Sign::Positive => 1.0,
                        Sign::Negative => -1.0,
                        Sign::Zero => 0.0,
                    };
                    f += 1;
                }
            }
            t += 1;
        }
        c += 1;
    }
    table
}

/// `1.0` when the lowest bit of `bits` is set, else `-1.0` (arithmetic, not a branch).
#[inline(always)]
fn pm(bits: usize) -> f64 {
    f64::from((bits & 1) as u32) * 2.0 - 1.0
}
