//! The batch path's disposition H after a first trim, in lockstep over full lanes.

use nalgebra::{Point2, Vector2};

use super::candidates::Survivors;
use super::cones::o;
use super::{Lane, Queue, BATCH_LANES, H_PAIRS};
use crate::contact::unit;
use crate::predicate::side;
use crate::{paper_verdict, Grasp, Verdict, MAX_PASSES};

/// Grasps whose first pass of H trims a cone: H carried on for [`BATCH_LANES`] of them in
/// lockstep, pass after pass, exactly as [`crate::dispose`] does for each.
///
/// ```text
/// every pair (i, j, k) in order, every lane at once:
///   σ from cone i's moments about C_k; both edges of cone j of sign σ → emptied (none)
///   one edge wrong → trim it, per lane, by the same code as `dispose` (one new exact
///   moment sign: the moved edge's about C_i)
/// until a pass changes no lane, or MAX_PASSES
/// ```
///
/// A lane whose trim finds coincident contacts is decided by the scalar test instead.
#[derive(Default)]
pub(super) struct Trimming {
    pub(super) queue: Queue,
}

impl Trimming {
    /// Disposition H on the gathered lanes, then each lane to its verdict or to the
    /// candidate stage; empties the queue.
    #[inline(always)]
    pub(super) fn dispose(
        &mut self,
        grasps: &[Grasp],
        out: &mut [Verdict],
        survivors: &mut Survivors,
    ) {
        let n = self.queue.len;
        let mut live: Lane<bool> = std::array::from_fn(|l| l < n);
        let mut emptied = [false; BATCH_LANES];
        let mut scalar = [false; BATCH_LANES];
        let mut passes = 0;
        while passes < MAX_PASSES {
            passes += 1;
            let mut changed = [false; BATCH_LANES];
            for (i, j, k) in H_PAIRS {
                let mut trim = [false; BATCH_LANES];
                let mut first_wrong = [false; BATCH_LANES];
                for l in 0..BATCH_LANES {
                    let m = &self.queue.m;
                    let (mi0, mi1) = (m[i][0][o(i, k)][l], m[i][1][o(i, k)][l]);
                    let (mj0, mj1) = (m[j][0][o(j, k)][l], m[j][1][o(j, k)][l]);
                    // `one_sided_sign`: 0 when cone i has moments of both signs (or none).
                    // (The signs are -1, 0, 1: a product < 0 is "both signs".)
                    let sum = (mi0 + mi1).clamp(-1.0, 1.0);
                    let sigma = if mi0 * mi1 < 0.0 { 0.0 } else { sum };
                    let (w0, w1) = (
                        (sigma != 0.0) & (mj0 == sigma),
                        (sigma != 0.0) & (mj1 == sigma),
                    );
                    emptied[l] |= live[l] & w0 & w1;
                    live[l] &= !(w0 & w1);
                    trim[l] = live[l] & (w0 != w1);
                    first_wrong[l] = w0;
                }
                if !trim.contains(&true) {
                    continue;
                }
                for l in (0..BATCH_LANES).filter(|&l| trim[l]) {
                    let wrong = if first_wrong[l] { 0 } else { 1 };
                    if !self.trim(l, (i, j, k), wrong) {
                        scalar[l] = true;
                        live[l] = false;
                    }
                }
                for l in 0..BATCH_LANES {
                    changed[l] |= trim[l];
                }
            }
            if !(0..BATCH_LANES).any(|l| changed[l] & live[l]) {
                break;
            }
        }
        // The lanes H left, packed without a branch per lane (`out` already says none
        // for every lane of the queue: `verdicts` writes it first).
        let mut left = [0usize; BATCH_LANES];
        let mut n_left = 0;
        for l in 0..n {
            left[n_left] = l;
            n_left += usize::from(!emptied[l] & !scalar[l]);
        }
        for &l in &left[..n_left] {
            let index = self.queue.index[l];
            if survivors
                .queue
                .push(&self.queue.cones, &self.queue.signs(l), l, index)
            {
                survivors.decide(grasps, out);
            }
        }
        for l in (0..n).filter(|&l| scalar[l]) {
            let index = self.queue.index[l];
            out[index] = paper_verdict(&grasps[index]);
        }
        self.queue.len = 0;
    }

    /// `dispose`'s `trim` on lane `l`: edge `wrong` of cone `j` onto the line to `C_k`,
    /// and the moment signs of the trimmed cone. False when the contacts coincide (the
    /// scalar code then decides the lane).
    ///
    /// Only one sign is new: the moved edge's about the third contact `i`. About `C_k`
    /// the moved edge is tagged (exactly zero) and the other edge keeps its sign; a ray
    /// (the other edge already on the line) has both edges tagged `k`, zero about `C_k`
    /// and one new sign about `C_i`.
    fn trim(&mut self, l: usize, (i, j, k): (usize, usize, usize), wrong: usize) -> bool {
        let (s, m) = (&mut self.queue.cones, &mut self.queue.m);
        let other = 1 - wrong;
        let tag = k as f64;
        let apex = |s: &super::ConeLanes, c: usize| Point2::new(s.x[c][l], s.y[c][l]);
        if m[j][other][o(j, k)][l] == 0.0 {
            // The other edge already lies on the line: the cone shrinks to that ray, both
            // edges tagged k (the other edge may have had another tag, so its sign about
            // C_i is computed again, as `dispose` would).
            let dir = Vector2::new(s.ex[j][other][l], s.ey[j][other][l]);
            s.ex[j][wrong][l] = dir.x;
            s.ey[j][wrong][l] = dir.y;
            s.tag[j][0][l] = tag;
            s.tag[j][1][l] = tag;
            let about_i = f64::from(side(apex(s, j), apex(s, i), dir).as_i8());
            for b in 0..2 {
                m[j][b][o(j, k)][l] = 0.0;
                m[j][b][o(j, i)][l] = about_i;
            }
            return true;
        }
        let Some(u) = unit(Vector2::new(s.x[k][l] - s.x[j][l], s.y[k][l] - s.y[j][l])) else {
            return false;
        };
        let dir = if [m[j][0][o(j, k)][l], m[j][1][o(j, k)][l]] == [1.0, -1.0] {
            u
        } else {
            -u
        };
        s.ex[j][wrong][l] = dir.x;
        s.ey[j][wrong][l] = dir.y;
        s.tag[j][wrong][l] = tag;
        m[j][wrong][o(j, k)][l] = 0.0;
        // `moment_sign` of the moved edge about C_i (its tag is k, not i).
        m[j][wrong][o(j, i)][l] = f64::from(side(apex(s, j), apex(s, i), dir).as_i8());
        true
    }
}
