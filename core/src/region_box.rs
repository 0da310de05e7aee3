//! The certificate that every grasp in a box of contact positions is force closure.

use nalgebra::{Point2, Vector2, Vector3};

use crate::predicate::{cross_sign, Sign, SpanPlane};
// The 15 unordered pairs of the six primitive wrenches (finger `i` owns `2i`, `2i + 1`),
// in the exact test's order: one table for both.
use crate::wrench::{primitive_wrenches, PAIRS};
use crate::{wrench_verdict, Contact, Grasp, Verdict};

/// How many times a box is halved (along its widest side) before an undecided box is
/// given up as not certified: at most `2^MAX_SPLIT_DEPTH` leaf boxes (262,144; in practice
/// a box is refuted or certified after a few dozen).
pub const MAX_SPLIT_DEPTH: u32 = 18;

/// A grasp whose three contacts slide on three fixed edges: contact `i` is
///
/// ```text
/// p_i(u) = a_i + u · (b_i − a_i),   u ∈ [0, 1],   with the constant normal n_i of its edge
/// ```
///
/// `a_i`, `b_i` are the edge's ends as given (any order); the friction is the grasp's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeGrasp {
    /// The three edges `(a_i, b_i)`.
    pub edges: [(Point2<f64>, Point2<f64>); 3],
    /// The grasp whose normals and friction every point of a box shares; its contact
    /// points fix the torque frame the box's wrenches are taken in.
    pub grasp: Grasp,
}

/// What the check of a box found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoxVerdict {
    /// Every grasp in the box is force closure (proved, see [`EdgeGrasp::certify`]).
    Certified,
    /// A corner of a sub-box is not force closure by the exact test: a real
    /// counter-example.
    Refuted,
    /// Neither within [`MAX_SPLIT_DEPTH`] halvings.
    Undecided,
}

impl EdgeGrasp {
    /// The grasp with contact `i` at parameter `u[i]` of its edge.
    pub fn at(&self, u: [f64; 3]) -> Grasp {
        let mut g = self.grasp;
        for (i, c) in g.contacts.iter_mut().enumerate() {
            let (a, b) = self.edges[i];
            *c = Contact {
                point: a + (b - a) * u[i],
                normal: self.grasp.contacts[i].normal,
            };
        }
        g
    }

    /// Decides whether every grasp with `u_i ∈ [lo_i, hi_i]` (all `i`, independently) is
    /// force closure.
    ///
    /// Why checking corners covers the box. The exact test ([`crate::wrench_test`]) says
    /// force closure exactly when, for each of the 15 pairs `(a, b)` of the six primitive
    /// wrenches, some other wrench has `det(w_a, w_b, w_c) > 0` and some `< 0` (a pair with
    /// `w_a × w_b = 0` is skipped there; a strict sign of `det` excludes it here, so the
    /// condition below is only stronger). The sign of a determinant does not depend on
    /// the torque frame (moving the reference point adds a multiple of the force columns
    /// to the torque column, a positive scale multiplies it), so one fixed frame serves
    /// the whole box. In it, with `w = (f, τ)` and `f` the constant cone edge of the
    /// contact's edge,
    ///
    /// ```text
    /// τ(u_i) = (a_i − o) × f + u_i · ((b_i − a_i) × f)            affine in u_i
    /// det(w_a, w_b, w_c) = τ_a (f_b × f_c) − τ_b (f_a × f_c) + τ_c (f_a × f_b)
    /// ```
    ///
    /// is linear in the torque column with constant coefficients, hence affine in
    /// `(u_1, u_2, u_3)` jointly (also when `a` and `b` are the same finger's). An affine
    /// function's extremes over a box are at its corners, so
    ///
    /// ```text
    /// det(w_a, w_b, w_c) > 0 at all 8 corners  ⇒  > 0 on the whole box
    /// ```
    ///
    /// and a box is certified when every pair has one witness `c` positive at all eight
    /// corners and one `d` negative at all eight: then every point of the box passes the
    /// exact test. A pair whose two forces are parallel (two contacts with the same
    /// normal, or antipodal ones) can become parallel as wrenches inside the box, where
    /// every determinant of the pair is zero and the exact test skips it; such a pair is
    /// decided from its constant force signs instead (`parallel_forces_pass`). Each sign at a corner is decided exactly by the predicate kernel
    /// ([`SpanPlane`]) on the corner's wrenches. When no common witness exists the box is
    /// halved along its widest side (relative to its edge) and both halves are checked,
    /// up to [`MAX_SPLIT_DEPTH`] times; a corner that is not force closure by the exact
    /// test refutes the box. Every strictly force-closure point has a neighbourhood
    /// with common witnesses (the signs are continuous), so a box inside the open set of
    /// force-closure grasps is certified once its pieces are small enough.
    ///
    /// Edge cases: the corners' contact points and torques are rounded doubles; the
    /// argument holds for the real affine functions through the rounded corner values,
    /// as every verdict of this crate holds for its inputs as stored. An empty or
    /// inverted interval (`lo > hi`) or a bound outside `[0, 1]` is never certified.
    ///
    /// ```
    /// use nalgebra::Point2;
    /// use trigrasp_core::{BoxVerdict, EdgeGrasp, Friction, Grasp, Polygon};
    /// let h = 3.0 * 3f64.sqrt() / 2.0;
    /// let t = Polygon::new(vec![Point2::new(0.0, 0.0), Point2::new(3.0, 0.0), Point2::new(1.5, h)]).unwrap();
    /// let mid = |i| { let (a, b) = t.edge(i); t.contact_at_point(a + (b - a) * 0.5).unwrap() };
    /// let g = EdgeGrasp {
    ///     edges: [t.edge(0), t.edge(1), t.edge(2)],
    ///     grasp: Grasp::new([mid(0), mid(1), mid(2)], Friction::from_half_angle_deg(15.0).unwrap()),
    /// };
    /// // Each contact may slide by r·tan 15° = 0.232 (r the inradius), 0.0774 of a side:
    /// assert_eq!(g.certify([[0.43, 0.57]; 3]), BoxVerdict::Certified);
    /// // 0.08 is too far: three contacts turned the same way lose force closure.
    /// assert_eq!(g.certify([[0.42, 0.58]; 3]), BoxVerdict::Refuted);
    /// ```
    pub fn certify(&self, bounds: [[f64; 2]; 3]) -> BoxVerdict {
        let valid = bounds
            .iter()
            .all(|&[lo, hi]| (0.0..=1.0).contains(&lo) && (0.0..=1.0).contains(&hi) && lo <= hi);
        if !valid {
            return BoxVerdict::Undecided;
        }
        let frame = crate::grasp_frame(&self.grasp);
        self.certify_in(bounds, frame, MAX_SPLIT_DEPTH)
    }

    fn certify_in(
        &self,
        bounds: [[f64; 2]; 3],
        frame: (Point2<f64>, f64),
        depth: u32,
    ) -> BoxVerdict {
        let corners = corners(bounds);
        if corners
            .iter()
            .any(|&u| wrench_verdict(&self.at(u)) != Verdict::ForceClosure)
        {
            return BoxVerdict::Refuted;
        }
        let w = corners.map(|u| primitive_wrenches(&self.at(u), frame.0, frame.1));
        if common_witnesses(&w) {
            return BoxVerdict::Certified;
        }
        if depth == 0 {
            return BoxVerdict::Undecided;
        }
        let axis = (0..3)
            .max_by(|&i, &j| {
                let (wi, wj) = (bounds[i][1] - bounds[i][0], bounds[j][1] - bounds[j][0]);
                wi.total_cmp(&wj)
            })
            .unwrap_or(0);
        let [lo, hi] = bounds[axis];
        let mid = lo + (hi - lo) / 2.0;
        if !(lo < mid && mid < hi) {
            return BoxVerdict::Undecided;
        }
        let (mut low, mut high) = (bounds, bounds);
        low[axis] = [lo, mid];
        high[axis] = [mid, hi];
        match self.certify_in(low, frame, depth - 1) {
            BoxVerdict::Certified => self.certify_in(high, frame, depth - 1),
            other => other,
        }
    }
}

/// The eight corners of a box, corner `k` taking `hi` on axis `i` when bit `i` of `k` is set.
fn corners(b: [[f64; 2]; 3]) -> [[f64; 3]; 8] {
    std::array::from_fn(|k| std::array::from_fn(|i| b[i][(k >> i) & 1]))
}

/// Whether every pair has a witness of each strict sign common to all corners, or is a
/// pair of parallel forces whose other forces turn both ways (see [`parallel_forces_pass`]).
fn common_witnesses(w: &[[Vector3<f64>; 6]; 8]) -> bool {
    PAIRS.iter().all(|&(a, b)| {
        if parallel_forces_pass(&w[0], a, b) {
            return true;
        }
        let planes = w.map(|c| SpanPlane::new(c[a], c[b]));
        let all = |c: usize, s: Sign| planes.iter().zip(w).all(|(p, wk)| p.side(wk[c]) == s);
        let others = (0..6).filter(|&c| c != a && c != b);
        others.clone().any(|c| all(c, Sign::Positive))
            && others.into_iter().any(|c| all(c, Sign::Negative))
    })
}

/// The pair of a box whose two wrenches may become parallel: their forces are parallel
/// (the forces are constant on the edges, so this holds at every point of the box or at
/// none), `f_a = λ f_b`. Then, with the torque column expanded,
///
/// ```text
/// det(w_a, w_b, w_c) = (τ_a − λ τ_b) · (f_b × f_c)
/// ```
///
/// an affine factor that vanishes exactly where `w_a × w_b = 0` (where the exact test
/// skips the pair) times a constant. So the pair passes at every point of the box when
/// the constants `f_b × f_c` of the other four forces have both strict signs, decided
/// exactly by [`cross_sign`]. (Otherwise the corner test decides, and fails wherever the
/// pair is not skipped, as the exact test does.)
fn parallel_forces_pass(w: &[Vector3<f64>; 6], a: usize, b: usize) -> bool {
    let f = |k: usize| Vector2::new(w[k].x, w[k].y);
    if cross_sign(f(a), f(b)) != Sign::Zero {
        return false;
    }
    let signs = (0..6)
        .filter(|&c| c != a && c != b)
        .map(|c| cross_sign(f(b), f(c)));
    let (mut pos, mut neg) = (false, false);
    for s in signs {
        pos |= s == Sign::Positive;
        neg |= s == Sign::Negative;
    }
    pos && neg
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{paper_trapezoid, Friction};

    /// The Fig. 8(a) grasp's bottom fingers have antipodal cone edges to the top finger's:
    /// inside this box a bottom edge's line passes through the top contact, where the two
    /// wrenches are parallel and every determinant of the pair is zero. Before pairs of
    /// parallel forces were decided by their constant signs, no split could certify it.
    #[test]
    fn antipodal_cone_edges_do_not_block_the_certificate() {
        let t = paper_trapezoid();
        let h = 3.0 * 3f64.sqrt() / 2.0;
        let at = |x, y| t.contact_at_point(Point2::new(x, y)).unwrap();
        let g = EdgeGrasp {
            edges: [t.edge(0), t.edge(0), t.edge(2)],
            grasp: Grasp::new(
                [at(1.5, 0.0), at(4.5, 0.0), at(3.0, h)],
                Friction::from_half_angle_deg(10.0).unwrap(),
            ),
        };
        let b = [[0.0, 0.37], [0.634, 1.0], [0.384, 0.616]];
        assert_eq!(g.certify(b), BoxVerdict::Certified);
        // And a box reaching the far vertex with the top finger far off-centre is not.
        assert_eq!(
            g.certify([[0.0, 1.0], [0.634, 1.0], [0.0, 0.616]]),
            BoxVerdict::Refuted
        );
    }
}
