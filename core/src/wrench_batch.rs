//! The exact wrench test's verdict for many grasps at once: structure-of-arrays lanes,
//! the determinant filter of [`BATCH_LANES`] grasps side by side, the exact scalar test
//! per lane where the filter cannot decide.
// Lane loops index several arrays by the same lane index: that is what vectorises.
#![allow(clippy::needless_range_loop)]

mod lanes;
pub(crate) mod pairs;
mod single;

use crate::batch_body::{compiled_copies, Body};
use crate::paper_batch::BATCH_LANES;
use crate::predicate::triple_signs;
use crate::{wrench_verdict, Grasp, Verdict};
use lanes::WrenchLanes;
pub use single::force_closure as wrench_force_closure;

/// The exact wrench test's verdicts of many grasps: `out[n]` is
/// [`wrench_verdict`]`(&grasps[n])`, bit for bit, computed [`BATCH_LANES`] grasps at a
/// time.
///
/// ```text
/// 1. the six primitive wrenches of every lane: the untrimmed cone edges exactly as
///    `FrictionCone::new` rounds them, at the contacts as given
/// 2. the 20 determinants det[w_a; w_b; w_c], a < b < c, every lane at once, by one
///    filter with a bound uniform over the grasp (`WRENCH_LANE_BOUND`, proved in the
///    predicate kernel): each sign certain or undecided
/// 3. per pair of wrenches, its four determinants from those (with the permutation's
///    sign): a pair with all four certainly of one sign → none; every pair with both
///    signs certain → force closure; otherwise the scalar test decides the lane
/// The body is compiled three times (baseline, AVX2, AVX-512), one chosen at run time.
/// ```
///
/// The sign function is the scalar test's: the exact signs of the determinants of the
/// wrenches `(f, p × f)` of the rounded edges at the given points, in the user's frame
/// (a certain filter sign is that exact sign). So the verdicts are [`wrench_verdict`]'s;
/// `core/tests/wrench_batch.rs` checks them on more than a million grasps. Nothing is
/// allocated. Grasps outside the documented coordinate range
/// ([`crate::MAX_COORDINATE`]) are left to the scalar test.
///
/// Panics if `out` and `grasps` differ in length (a caller's bug, not an input error).
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{wrench_verdict, wrench_verdicts, Contact, Friction, Grasp, Verdict};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let fig8a = Grasp::new([c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)], f);
/// let one_side = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)], f);
/// // Three fingers at one point, balancing forces: marginal (the scalar test decides it).
/// let r = 3f64.sqrt() / 2.0;
/// let marginal = Grasp::new([c(0.0, 0.0, 1.0, 0.0), c(0.0, 0.0, -0.5, r), c(0.0, 0.0, -0.5, -r)], f);
/// let grasps = [fig8a, one_side, marginal, fig8a];
/// let mut out = [Verdict::None; 4];
/// wrench_verdicts(&grasps, &mut out);
/// assert_eq!(out, [Verdict::ForceClosure, Verdict::None, Verdict::Marginal, Verdict::ForceClosure]);
/// assert!(grasps.iter().zip(out).all(|(g, v)| wrench_verdict(g) == v));
/// ```
pub fn wrench_verdicts(grasps: &[Grasp], out: &mut [Verdict]) {
    assert_eq!(grasps.len(), out.len(), "one verdict per grasp");
    run(Body::best(), grasps, out);
}

compiled_copies!(run, &[Grasp], verdicts);

/// The body of [`wrench_verdicts`], inlined into each compiled variant.
#[inline(always)]
fn verdicts(grasps: &[Grasp], out: &mut [Verdict]) {
    for (chunk, out) in grasps.chunks(BATCH_LANES).zip(out.chunks_mut(BATCH_LANES)) {
        let w: WrenchLanes = WrenchLanes::of(chunk);
        let (pos, neg) = triple_signs(&w.px, &w.py, &w.fx, &w.fy);
        let (none, force_closure) = pairs::decide(&pos, &neg);
        for (l, (grasp, v)) in chunk.iter().zip(out.iter_mut()).enumerate() {
            *v = if none[l] {
                Verdict::None
            } else if force_closure[l] {
                Verdict::ForceClosure
            } else {
                wrench_verdict(grasp)
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every compiled copy of the body this CPU can run gives the scalar verdicts (the
    /// public function takes only the best one).
    #[test]
    fn every_body_matches_the_scalar_test() {
        let grasps = crate::batch_body::tests::grasps(0x5851_f42d_4c95_7f2d, (0.5, 89.9));
        let scalar: Vec<Verdict> = grasps.iter().map(wrench_verdict).collect();
        let mut ran = 0;
        for body in Body::ALL.into_iter().filter(|b| b.supported()) {
            let mut out = vec![Verdict::Marginal; grasps.len()];
            run(body, &grasps, &mut out);
            for ((g, a), b) in grasps.iter().zip(&out).zip(&scalar) {
                assert_eq!(a, b, "{body:?} {g:?}");
            }
            ran += 1;
        }
        assert!(ran >= 1);
        let fc = scalar
            .iter()
            .filter(|&&v| v == Verdict::ForceClosure)
            .count();
        assert!(fc > 5_000, "{fc}");
    }
}
