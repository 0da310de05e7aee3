//! Both force-closure methods on one grasp.

use serde::Serialize;
use trigrasp_core::{
    paper_test, paper_verdict, paper_verdicts, wrench_test, wrench_verdict, wrench_verdicts, Grasp,
    TorqueFrame, Verdict,
};

use crate::evaluate::Measures;

/// The verdicts of the paper's method and of the exact wrench test on one grasp.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{Contact, Friction, Grasp, Verdict};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0), c(3.0, 0.0, 0.0, 1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// let e = trigrasp::evaluate::Evaluation::of(&g);
/// assert_eq!((e.paper, e.wrench), (Verdict::None, Verdict::None));
/// assert!(e.agrees());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub struct Evaluation {
    /// The paper's verdict.
    pub paper: Verdict,
    /// The exact wrench-space verdict.
    pub wrench: Verdict,
    /// The wrench test's signed margin.
    pub wrench_margin: f64,
}

impl Evaluation {
    /// Runs both methods.
    pub fn of(grasp: &Grasp) -> Self {
        let w = wrench_test(grasp);
        Self {
            paper: paper_test(grasp).verdict,
            wrench: w.verdict,
            wrench_margin: w.margin,
        }
    }

    /// Both verdicts only, by the verdict-only fast paths ([`paper_verdict`],
    /// [`wrench_verdict`]); `wrench_margin` is NaN (not computed).
    pub fn verdicts(grasp: &Grasp) -> Self {
        Self::verdicts_with_paper(grasp, paper_verdict(grasp))
    }

    /// [`Evaluation::verdicts`] with the paper's verdict already known (from the batch
    /// path, [`trigrasp_core::paper_verdicts`]): only the exact verdict is computed.
    ///
    /// ```
    /// use trigrasp::{evaluate::Evaluation, grasps::random_grasp};
    /// use trigrasp_core::paper_trapezoid;
    /// use trigrasp_core::{paper_verdict, Friction, Verdict};
    /// let f = Friction::from_half_angle_deg(10.0).unwrap();
    /// // Grasps 3 and 4 of seed 1 on the trapezoid: the first closes, the second does not.
    /// let (g3, g4) = (random_grasp(&paper_trapezoid(), f, 1, 3), random_grasp(&paper_trapezoid(), f, 1, 4));
    /// let e = Evaluation::verdicts_with_paper(&g3, paper_verdict(&g3));
    /// assert_eq!((e.paper, e.wrench), (Verdict::ForceClosure, Verdict::ForceClosure));
    /// let e = Evaluation::verdicts_with_paper(&g4, Verdict::None);
    /// assert_eq!((e.paper, e.wrench), (Verdict::None, Verdict::None));
    /// ```
    pub fn verdicts_with_paper(grasp: &Grasp, paper: Verdict) -> Self {
        Self {
            paper,
            wrench: wrench_verdict(grasp),
            wrench_margin: f64::NAN,
        }
    }

    /// [`Evaluation::verdicts`] of many grasps at once, by both batch paths
    /// ([`paper_verdicts`], [`wrench_verdicts`]): the same evaluations bit for bit.
    ///
    /// ```
    /// use trigrasp::{evaluate::Evaluation, grasps::random_grasp};
    /// use trigrasp_core::{paper_trapezoid, Friction, Verdict};
    /// let f = Friction::from_half_angle_deg(10.0).unwrap();
    /// let gs: Vec<_> = (0..20).map(|i| random_grasp(&paper_trapezoid(), f, 1, i)).collect();
    /// let batch = Evaluation::verdicts_of_all(&gs);
    /// // Grasps 3 and 4 of seed 1: the first closes, the second does not.
    /// assert_eq!((batch[3].wrench, batch[4].wrench), (Verdict::ForceClosure, Verdict::None));
    /// for (g, e) in gs.iter().zip(&batch) {
    ///     let one = Evaluation::verdicts(g);
    ///     assert_eq!((e.paper, e.wrench), (one.paper, one.wrench));
    ///     assert!(e.wrench_margin.is_nan());
    /// }
    /// ```
    pub fn verdicts_of_all(grasps: &[Grasp]) -> Vec<Self> {
        let mut paper = vec![Verdict::None; grasps.len()];
        let mut wrench = vec![Verdict::None; grasps.len()];
        paper_verdicts(grasps, &mut paper);
        wrench_verdicts(grasps, &mut wrench);
        paper
            .into_iter()
            .zip(wrench)
            .map(|(paper, wrench)| Self {
                paper,
                wrench,
                wrench_margin: f64::NAN,
            })
            .collect()
    }

    /// Runs both methods and the four measures (torques in `frame`).
    pub fn measured(grasp: &Grasp, frame: &TorqueFrame) -> (Self, Measures) {
        let p = paper_test(grasp);
        let w = wrench_test(grasp);
        let e = Self {
            paper: p.verdict,
            wrench: w.verdict,
            wrench_margin: w.margin,
        };
        (e, Measures::of(grasp, &p, w.verdict, frame))
    }

    /// Whether the two verdicts are the same.
    pub fn agrees(&self) -> bool {
        self.paper == self.wrench
    }
}
