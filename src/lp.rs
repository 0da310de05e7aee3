//! The force-closure test a user would otherwise write: a linear program.

use microlp::{ComparisonOp, OptimizationDirection, Problem};
use trigrasp_core::{grasp_frame, primitive_wrenches, Grasp, Verdict};

/// The LP optimum below which the LP calls a grasp marginal rather than force closure:
/// the solver's own feasibility tolerance is 1e-7, so smaller optima are not resolved.
pub const LP_TOLERANCE: f64 = 1e-7;

/// Force closure by linear programming, the way a user would write it with an LP crate
/// (here `microlp`, a pure-Rust simplex solver): the benchmark baseline, and a third
/// opinion in tests. Unlike the exact test, its signs are decided with tolerances.
///
/// ```text
/// maximise t  subject to  Σ λ_k w_k = 0,  Σ λ_k = 1,  λ_k ≥ t,  λ_k ≥ 0
/// infeasible → none;  t* > LP_TOLERANCE → force closure;  otherwise marginal
/// ```
///
/// (the origin is strictly inside the hull of the six primitive wrenches exactly when it
/// is a convex combination of them with every weight positive).
///
/// Edge cases: a solver failure is reported as `None`, never as force closure.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{Contact, Friction, Grasp, Verdict};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// assert_eq!(trigrasp::lp_test(&g), Verdict::ForceClosure);
/// ```
pub fn lp_test(grasp: &Grasp) -> Verdict {
    let (o, l) = grasp_frame(grasp);
    let w = primitive_wrenches(grasp, o, l);
    let mut p = Problem::new(OptimizationDirection::Maximize);
    let t = p.add_var(1.0, (f64::NEG_INFINITY, 1.0));
    let lambda: Vec<_> = (0..6).map(|_| p.add_var(0.0, (0.0, 1.0))).collect();
    for axis in 0..3 {
        let row: Vec<_> = lambda
            .iter()
            .zip(&w)
            .map(|(&v, wk)| (v, wk[axis]))
            .collect();
        p.add_constraint(&row, ComparisonOp::Eq, 0.0);
    }
    let ones: Vec<_> = lambda.iter().map(|&v| (v, 1.0)).collect();
    p.add_constraint(&ones, ComparisonOp::Eq, 1.0);
    for &v in &lambda {
        p.add_constraint([(v, 1.0), (t, -1.0)], ComparisonOp::Ge, 0.0);
    }
    match p.solve().map(|s| s.into_solution()) {
        Ok(Ok(s)) if s.objective() > LP_TOLERANCE => Verdict::ForceClosure,
        Ok(Ok(_)) => Verdict::Marginal,
        _ => Verdict::None,
    }
}
