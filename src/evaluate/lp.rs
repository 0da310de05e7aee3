//! The force-closure test a user would otherwise write: a linear program.

use microlp::{ComparisonOp, OptimizationDirection, Problem};
use nalgebra::Vector3;
use trigrasp_core::{grasp_frame, primitive_wrenches, ForceLimit, Grasp, TorqueFrame, Verdict};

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
/// assert_eq!(trigrasp::evaluate::lp_test(&g), Verdict::ForceClosure);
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

/// The bounded-force capacity by linear programming: an independent opinion on
/// [`trigrasp_core::WrenchCapacity::along`], written from the definition (forces in the
/// cones, normal forces bounded) with no candidate normals and no exact signs.
///
/// ```text
/// maximise s  subject to  Σ λ_ib ŵ_ib + s·û = 0,   λ ≥ 0,  s ≥ 0
///   TotalNormal{B}:  Σ λ_ib ≤ B          PerFinger{F}:  λ_i1 + λ_i2 ≤ F  (each finger)
/// ŵ_ib = w_ib / cos a  (unit normal component, so λ_ib is a normal force),
/// û = direction / |direction|
/// ```
///
/// Edge cases: `None` for a zero or non-finite direction, a bound that is not positive
/// and finite, or a solver failure. Its signs and its optimum carry the solver's
/// tolerance ([`LP_TOLERANCE`]): a direction within about that of the cone's boundary may
/// get a positive value outside the cone.
///
/// ```
/// use nalgebra::{Point2, Vector2, Vector3};
/// use trigrasp_core::{Contact, ForceLimit, Friction, Grasp, TorqueFrame};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// let below = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)], f);
/// let frame = TorqueFrame::new(Point2::new(1.0, 0.5), 1.0).unwrap();
/// let per = ForceLimit::PerFinger { limit: 3.0 };
/// // Pressed down: all three fingers push with 3 each.
/// let s = trigrasp::evaluate::lp_capacity(&below, &frame, per, Vector3::new(0.0, -1.0, 0.0)).unwrap();
/// assert!((s - 9.0).abs() < 1e-9);
/// let up = trigrasp::evaluate::lp_capacity(&below, &frame, per, Vector3::new(0.0, 1.0, 0.0)).unwrap();
/// assert!(up.abs() < 1e-9);
/// ```
pub fn lp_capacity(
    grasp: &Grasp,
    frame: &TorqueFrame,
    limit: ForceLimit,
    direction: Vector3<f64>,
) -> Option<f64> {
    let norm = direction.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return None;
    }
    let u = direction / norm;
    let cos = grasp.friction.sin_cos().1;
    let w = primitive_wrenches(grasp, frame.reference, frame.scale).map(|x| x / cos);
    let mut p = Problem::new(OptimizationDirection::Maximize);
    let s = p.add_var(1.0, (0.0, f64::INFINITY));
    let lambda: Vec<_> = (0..6)
        .map(|_| p.add_var(0.0, (0.0, f64::INFINITY)))
        .collect();
    for axis in 0..3 {
        let mut row: Vec<_> = lambda
            .iter()
            .zip(&w)
            .map(|(&v, wk)| (v, wk[axis]))
            .collect();
        row.push((s, u[axis]));
        p.add_constraint(&row, ComparisonOp::Eq, 0.0);
    }
    match limit {
        ForceLimit::TotalNormal { budget } if budget.is_finite() && budget > 0.0 => {
            let all: Vec<_> = lambda.iter().map(|&v| (v, 1.0)).collect();
            p.add_constraint(&all, ComparisonOp::Le, budget);
        }
        ForceLimit::PerFinger { limit } if limit.is_finite() && limit > 0.0 => {
            for pair in lambda.chunks(2) {
                p.add_constraint([(pair[0], 1.0), (pair[1], 1.0)], ComparisonOp::Le, limit);
            }
        }
        _ => return None,
    }
    let solution = p.solve().ok()?.into_solution().ok()?;
    Some(solution.objective())
}
