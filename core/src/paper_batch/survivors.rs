//! The batch path's queue of grasps that H did not empty, and the cones H left them,
//! rebuilt in full lanes for the candidate stage.

use super::candidates::candidates;
use super::classes::CLASSES;
use super::cones::{ConeLanes, FirstPass};
use super::source::GraspSource;
use super::table::{target, Disposition, DISPOSITIONS, UNTRIMMED};
use super::{Lane, BATCH_LANES};
use crate::Verdict;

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
    // The lanes being decided, rebuilt in place for each batch, and their classes.
    cones: ConeLanes,
    class: Lane<u64>,
}

impl Default for Survivors {
    fn default() -> Self {
        Self {
            index: [0; 2 * BATCH_LANES],
            code: [0; 2 * BATCH_LANES],
            len: 0,
            cones: ConeLanes::default(),
            class: [0; BATCH_LANES],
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
        let (fc, marginal, unsure) = candidates(&self.cones, &self.class);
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

    /// Sets the lanes to the cones H left the grasps `index` of `grasps` (one per lane,
    /// with the queued sign patterns), and their classes: the untrimmed cones every lane
    /// at once, then the trimmed edges lane by lane.
    ///
    /// ```text
    /// untrimmed edge:                   the cone's edge (filter force)
    /// edge ±(C_t − C_c) tagged t:       the rounded difference ±fl(C_t − C_c)
    /// ```
    #[inline(always)]
    fn rebuild<S: GraspSource + ?Sized>(&mut self, grasps: &S, index: &Lane<usize>) {
        grasps.set_cones(&mut self.cones, index);
        let code = &self.code;
        self.class = std::array::from_fn(|l| CLASSES[code[l] as usize & (CLASSES.len() - 1)]);
        for l in 0..BATCH_LANES {
            let d = DISPOSITIONS[code[l] as usize & (DISPOSITIONS.len() - 1)];
            if d.trimmed() {
                trim_lane(&mut self.cones, d, l);
            }
        }
    }
}

/// Lane `l` gets the trimmed edges of disposition `d`.
#[inline(always)]
fn trim_lane(cones: &mut ConeLanes, d: Disposition, l: usize) {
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
        }
    }
}
