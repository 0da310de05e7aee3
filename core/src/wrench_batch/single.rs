//! Whether the exact test closes one grasp, by the batch path's filter on one lane: the
//! critical angle's probes, which ask nothing else.

use nalgebra::Vector2;

use super::lanes::WrenchLanes;
use super::pairs;
use crate::predicate::{triple_signs, Sign};
use crate::wrench::wrenches_of_edges;
use crate::{wrench_verdict, Grasp, Verdict};

/// `wrench_verdict(grasp) == Verdict::ForceClosure`, by fewer steps where the filter
/// leaves only some determinants undecided (as it does near a critical angle, where one
/// or a few of them pass through zero).
///
/// ```text
/// 1. the 20 determinants by the lane filter (one lane): certain signs
/// 2. a pair certainly one-sided → no; every pair certainly split → yes
/// 3. otherwise the exact sign of each undecided determinant (the scalar kernel's);
///    with all 20 exact, force closure ⇔ every pair split, unless a pair has all
///    four zero (it may be parallel): then the scalar test decides
/// ```
///
/// The signs are the scalar test's (a certain filter sign is the exact sign), and with
/// no pair all zero no pair is parallel, so `classify` would split the same pairs: the
/// answer is the scalar test's. `core/tests/wrench_batch.rs` compares the two, at the
/// grasps' own half-angles and within units in the last place of their critical ones.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{wrench_force_closure, Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let fig8a = Grasp::new([c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)], f);
/// let one_side = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)], f);
/// assert!(wrench_force_closure(&fig8a));
/// assert!(!wrench_force_closure(&one_side));
/// ```
#[doc(hidden)]
pub fn force_closure(grasp: &Grasp) -> bool {
    let w = WrenchLanes::<1>::of(std::slice::from_ref(grasp));
    let (pos, neg) = triple_signs(&w.px, &w.py, &w.fx, &w.fy);
    let (mut pos, mut neg) = (pos[0], neg[0]);
    let (none, fc) = pairs::decide_one(pos, neg);
    if none || fc {
        return fc;
    }
    // The edges the lane already holds (the same rounding as the grasp's cones).
    let edge = |k: usize| Vector2::new(w.fx[k][0], w.fy[k][0]);
    let edges = [[edge(0), edge(1)], [edge(2), edge(3)], [edge(4), edge(5)]];
    let exact = wrenches_of_edges(grasp, edges);
    let mut undecided = !(pos | neg) & ((1 << 20) - 1);
    while undecided != 0 {
        let k = undecided.trailing_zeros() as usize;
        undecided &= undecided - 1;
        match exact.triple_sign(k) {
            Sign::Positive => pos |= 1 << k,
            Sign::Negative => neg |= 1 << k,
            Sign::Zero => {}
        }
    }
    pairs::exact_force_closure(pos, neg)
        .unwrap_or_else(|| wrench_verdict(grasp) == Verdict::ForceClosure)
}
