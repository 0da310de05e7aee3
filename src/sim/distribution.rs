//! The contact forces the fingers are commanded to press with: the squeeze before any
//! load, and the distribution that balances a planned load.

use microlp::{ComparisonOp, OptimizationDirection, Problem};
use nalgebra::{Point2, Vector2, Vector3};
use trigrasp_core::Grasp;

/// A squeeze margin at most this (relative to the largest normal force) counts as no
/// margin: the grasp has no internal force strictly inside its cones (it is not force
/// closure) and gets [`ForceDistribution::equal`] instead. The LP solver's own
/// feasibility tolerance is 1e-7.
pub const MIN_SQUEEZE_MARGIN: f64 = 1e-6;

/// Contact forces for the three fingers, chosen by a linear program: the most robust
/// ones, those farthest from the edges of their friction cones.
///
/// ```text
/// f_i = N_i·n_i + T_i·t_i,   t_i = n_i turned by +90°,   r_i = (C_i − o) / ρ
/// maximise m  subject to  Σ f_i + L_f = 0,  Σ r_i × f_i + L_τ = 0,
///                         μ·N_i − |T_i| ≥ m,   0 ≤ N_i ≤ limit
/// ```
///
/// `L = (L_f, L_τ)` is the external load in the coordinates `(f_x, f_y, τ/ρ)` (torque
/// about `o`). The margin `m` is the smallest distance of a finger force to the edges of
/// its cone, in force units (`μN − |T|`). With `L = 0` this is the **squeeze**: it has
/// `m > 0` exactly when the grasp is force closure (three contacts, Coulomb friction),
/// and its scale is free (normalised to `max N_i = 1`). With a load, `m ≥ 0` exactly
/// when the load is resistible with every normal force at most `limit` (the per-finger
/// capacity's model); when it is not, the solution is the one that violates the cones
/// least (`m < 0`), and the object cannot be held.
///
/// ```
/// use nalgebra::{Point2, Vector3};
/// use trigrasp::sim::ForceDistribution;
/// use trigrasp_core::{paper_trapezoid, Friction, Grasp};
/// let p = paper_trapezoid();
/// let at = |x, y| p.contact_at_point(Point2::new(x, y)).unwrap();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let g = Grasp::new([at(1.5, 0.0), at(4.5, 0.0), at(3.0, h)], Friction::from_half_angle_deg(10.0).unwrap());
/// let s = ForceDistribution::squeeze(&g, p.centroid(), 1.0);
/// assert!(s.balanced());
/// // Two fingers below, one above the centre: the top one carries both lower ones.
/// assert!((s.normal[2] - 1.0).abs() < 1e-9 && (s.normal[0] - 0.5).abs() < 1e-9);
/// assert!((s.margin - 0.5 * 10f64.to_radians().tan()).abs() < 1e-9);
/// // Pressing the object down with 1 needs more from the lower fingers only.
/// let d = ForceDistribution::balancing(&g, p.centroid(), 1.0, Vector3::new(0.0, -1.0, 0.0), 10.0);
/// assert!((d.normal[0] + d.normal[1] - d.normal[2] - 1.0).abs() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceDistribution {
    /// Normal force per finger.
    pub normal: [f64; 3],
    /// Tangential force per finger, signed along `t_i`.
    pub tangent: [f64; 3],
    /// The margin `m` (0 for [`ForceDistribution::equal`]).
    pub margin: f64,
}

impl ForceDistribution {
    /// Equal normal forces 1 and no friction: the squeeze of a grasp with no balanced
    /// squeeze strictly inside its cones (it is not force closure, and will usually
    /// slip while settling).
    pub fn equal() -> Self {
        Self {
            normal: [1.0; 3],
            tangent: [0.0; 3],
            margin: 0.0,
        }
    }

    /// Whether the forces balance strictly inside the cones (`margin > 0`).
    pub fn balanced(&self) -> bool {
        self.margin > 0.0
    }

    /// The squeeze of largest margin, normalised to `max N_i = 1` (the LP also asks
    /// `Σ N_i ≥ 1`, so that it is never the zero force); torques about `centre` divided
    /// by `rho`.
    ///
    /// Edge cases: a grasp with no squeeze of margin above [`MIN_SQUEEZE_MARGIN`] (it is
    /// not force closure) gets [`ForceDistribution::equal`], and usually slips while
    /// settling. This includes the grasps that can be in equilibrium only with some force
    /// on the edge of its cone (two opposed fingers and an idle third, say): such an
    /// equilibrium slides at the least disturbance, and simulating loads on it measured
    /// nothing but that (on the triangle, 20 of 20 such trials far below their capacity
    /// slipped).
    pub fn squeeze(grasp: &Grasp, centre: Point2<f64>, rho: f64) -> Self {
        match solve(grasp, centre, rho, Vector3::zeros(), 1.0, -1.0) {
            Some(s) if s.margin > MIN_SQUEEZE_MARGIN => {
                let top = s.normal.iter().copied().fold(0.0, f64::max);
                Self {
                    normal: s.normal.map(|x| x / top),
                    tangent: s.tangent.map(|x| x / top),
                    margin: s.margin / top,
                }
            }
            _ => Self::equal(),
        }
    }

    /// The most robust forces that balance the external `load` `(f_x, f_y, τ/rho)`
    /// (torque about `centre`) with every normal force in `[0, limit]`; when the load
    /// cannot be balanced inside the cones, the least violating ones (`margin < 0`). Falls
    /// back to `limit` on every finger, margin −∞, if the solver fails.
    pub fn balancing(
        grasp: &Grasp,
        centre: Point2<f64>,
        rho: f64,
        load: Vector3<f64>,
        limit: f64,
    ) -> Self {
        solve(grasp, centre, rho, load, limit, f64::NEG_INFINITY).unwrap_or(Self {
            normal: [limit; 3],
            tangent: [0.0; 3],
            margin: f64::NEG_INFINITY,
        })
    }
}

/// The LP of [`ForceDistribution`], with `m ≥ floor` and `m ≤ limit`; for the squeeze
/// (a zero load) also `Σ N_i ≥ limit`.
fn solve(
    grasp: &Grasp,
    centre: Point2<f64>,
    rho: f64,
    load: Vector3<f64>,
    limit: f64,
    floor: f64,
) -> Option<ForceDistribution> {
    let mu = grasp.friction.mu();
    let c = grasp.contacts;
    let mut p = Problem::new(OptimizationDirection::Maximize);
    let m = p.add_var(1.0, (floor, limit));
    let n: Vec<_> = (0..3).map(|_| p.add_var(0.0, (0.0, limit))).collect();
    let t: Vec<_> = (0..3)
        .map(|_| p.add_var(0.0, (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    let tangent = |i: usize| Vector2::new(-c[i].normal.y, c[i].normal.x);
    for axis in 0..3 {
        let mut row = Vec::with_capacity(6);
        for i in 0..3 {
            let r = (c[i].point - centre) / rho;
            let (nn, tt) = (c[i].normal, tangent(i));
            let (an, at) = match axis {
                0 => (nn.x, tt.x),
                1 => (nn.y, tt.y),
                _ => (r.perp(&nn), r.perp(&tt)),
            };
            row.push((n[i], an));
            row.push((t[i], at));
        }
        p.add_constraint(&row, ComparisonOp::Eq, -load[axis]);
    }
    if load == Vector3::zeros() {
        p.add_constraint(
            [(n[0], 1.0), (n[1], 1.0), (n[2], 1.0)],
            ComparisonOp::Ge,
            limit,
        );
    }
    for i in 0..3 {
        p.add_constraint([(n[i], mu), (t[i], -1.0), (m, -1.0)], ComparisonOp::Ge, 0.0);
        p.add_constraint([(n[i], mu), (t[i], 1.0), (m, -1.0)], ComparisonOp::Ge, 0.0);
    }
    let s = p.solve().ok()?.into_solution().ok()?;
    Some(ForceDistribution {
        normal: [s[n[0]], s[n[1]], s[n[2]]],
        tangent: [s[t[0]], s[t[1]], s[t[2]]],
        margin: s[m],
    })
}
