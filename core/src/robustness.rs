//! `p_fc`, the probability of force closure under placement and friction error: the
//! exactness shortcut and the Monte Carlo estimate (`docs/spec.md §7`).

use crate::perturbation::{boundary_position, perturbed_grasp, BoundaryPosition, Perturbation};
use crate::region_box::{BoxVerdict, EdgeGrasp};
use crate::{wrench_verdict, Contact, Friction, Grasp, Polygon, Verdict};

/// Whether every grasp the noise can produce is force closure, proved: the exactness
/// shortcut of [`robust_fc`].
///
/// ```text
/// support_i = [u_i + (−w)/|e_i|, u_i + w/|e_i|] ⊂ [0, 1]   (no contact can leave its edge)
/// a_min     = the half-angle for v = 0                       (its lowest)
/// certified ⇔ EdgeGrasp::certify(support at a_min) = Certified
/// ```
///
/// The bounds are computed with the same operations as each perturbed parameter
/// `u_i + δ_i/|e_i|`, and rounding is monotone, so every sampled parameter lies in the
/// box. The certificate covers the box at `a_min`; a larger half-angle only helps:
/// the cones at `a' ≥ a_min` contain those at `a_min`, so the hull of the primitive
/// wrenches contains the hull at `a_min`, and an origin strictly inside stays strictly
/// inside (force closure is monotone in friction, `docs/spec.md §4`). With `w = 0` the
/// contacts are the grasp's own, and the check is the exact verdict at `a_min`.
///
/// Edge cases: `false` (not proved, sample instead) when a support reaches past an
/// edge's end, when a contact is not on its polygon, or when the box is refuted or
/// undecided.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::{support_certified, paper_trapezoid, Friction, Grasp, Perturbation};
/// let t = paper_trapezoid();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let at = |x, y| t.contact_at_point(Point2::new(x, y)).unwrap();
/// let g = Grasp::new([at(1.5, 0.0), at(4.5, 0.0), at(3.0, h)], Friction::from_half_angle_deg(10.0).unwrap());
/// let small = Perturbation { placement_half_width: 0.1, friction_half_width_deg: 1.0 };
/// assert!(support_certified(&t, &g, &small));
/// let large = Perturbation { placement_half_width: 1.0, friction_half_width_deg: 0.0 };
/// assert!(!support_certified(&t, &g, &large));
/// ```
pub fn support_certified(polygon: &Polygon, grasp: &Grasp, noise: &Perturbation) -> bool {
    let a_min = noise.half_angle_deg(grasp.friction.half_angle_deg(), 0.0);
    let friction = if noise.friction_half_width_deg == 0.0 {
        grasp.friction
    } else {
        match Friction::from_half_angle_deg(a_min) {
            Ok(f) => f,
            Err(_) => return false,
        }
    };
    let lowest = grasp.with_friction(friction);
    let w = noise.placement_half_width;
    if w == 0.0 {
        return wrench_verdict(&lowest) == Verdict::ForceClosure;
    }
    let Some(positions) = positions_of(polygon, grasp) else {
        return false;
    };
    let mut bounds = [[0.0; 2]; 3];
    let mut edge_grasp = EdgeGrasp {
        edges: [polygon.edge(0); 3],
        grasp: lowest,
    };
    for (i, p) in positions.iter().enumerate() {
        let (a, b) = polygon.edge(p.edge);
        let l = (b - a).norm();
        bounds[i] = [p.u + (-w) / l, p.u + w / l];
        if !(bounds[i][0] >= 0.0 && bounds[i][1] <= 1.0) {
            return false;
        }
        edge_grasp.edges[i] = (a, b);
        edge_grasp.grasp.contacts[i] = Contact {
            point: a + (b - a) * p.u,
            normal: polygon.inward_normal(p.edge),
        };
    }
    edge_grasp.certify(bounds) == BoxVerdict::Certified
}

/// The positions of a grasp's three contacts ([`boundary_position`]), `None` when one is
/// off the polygon.
fn positions_of(polygon: &Polygon, grasp: &Grasp) -> Option<[BoundaryPosition; 3]> {
    let p = grasp.contacts.map(|c| boundary_position(polygon, c.point));
    Some([p[0]?, p[1]?, p[2]?])
}

/// The estimate of `p_fc` for one grasp.
///
/// ```
/// let r = trigrasp_core::RobustFc { p_fc: 0.5, se: 0.25, samples: 4 };
/// assert_eq!(r.se, (r.p_fc * (1.0 - r.p_fc) / f64::from(r.samples)).sqrt());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RobustFc {
    /// The probability of force closure: exact (`samples == 0`) or the fraction of
    /// force-closure samples.
    pub p_fc: f64,
    /// Its standard error `√(p(1 − p)/N)`; 0 when exact (and, as a plug-in estimate,
    /// when every sample agreed: then `3/N` bounds `1 − p_fc` at 95%).
    pub se: f64,
    /// The perturbed grasps evaluated, `N`; 0 when `p_fc` is exact (no noise, or the
    /// support certified by [`support_certified`]).
    pub samples: u32,
}

/// Why `p_fc` cannot be estimated.
///
/// ```
/// let e = trigrasp_core::RobustnessError::OffPolygon { contact: 2 };
/// assert!(e.to_string().starts_with("contact 2 is not on the polygon"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum RobustnessError {
    /// A contact is not on the polygon the noise moves it along.
    #[error("contact {contact} is not on the polygon's boundary (p_fc moves it along it)")]
    OffPolygon {
        /// The contact, 1-based as in the CSV columns.
        contact: usize,
    },
    /// No sample was asked for.
    #[error("p_fc needs at least one sample")]
    NoSamples,
}

/// The probability that the grasp is force closure (exact test) under `noise`.
///
/// ```text
/// no noise                      p_fc = [verdict = force_closure], exact
/// support_certified             p_fc = 1, exact
/// otherwise                     p_fc = (1/N) Σ_k [wrench_verdict(g_k) = force_closure]
///                               se = √(p_fc (1 − p_fc) / N)
/// ```
///
/// `g_k` is [`perturbed_grasp`] of the `k`-th four draws of `uniform` (placement of
/// contacts 1, 2, 3, then friction), which must return numbers in `[0, 1)`. The `N`
/// perturbed grasps are built first, then evaluated in one pass.
///
/// Edge cases: [`RobustnessError::OffPolygon`] when placement noise is asked for and a
/// contact is off the polygon; [`RobustnessError::NoSamples`] for `samples = 0` when
/// sampling is needed.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::{robust_fc, paper_trapezoid, Friction, Grasp, Perturbation};
/// let t = paper_trapezoid();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let at = |x, y| t.contact_at_point(Point2::new(x, y)).unwrap();
/// let g = Grasp::new([at(1.5, 0.0), at(4.5, 0.0), at(3.0, h)], Friction::from_half_angle_deg(10.0).unwrap());
/// let mut x = 0.0f64;
/// let mut uniform = || { x = (x + 0.618_033_988_749_895) % 1.0; x };
/// let exact = robust_fc(&t, &g, &Perturbation { placement_half_width: 0.1, friction_half_width_deg: 0.0 }, 64, &mut uniform).unwrap();
/// assert_eq!((exact.p_fc, exact.samples), (1.0, 0));
/// let wide = robust_fc(&t, &g, &Perturbation { placement_half_width: 2.0, friction_half_width_deg: 0.0 }, 64, &mut uniform).unwrap();
/// assert!(wide.samples == 64 && wide.p_fc < 1.0 && wide.se > 0.0);
/// ```
pub fn robust_fc(
    polygon: &Polygon,
    grasp: &Grasp,
    noise: &Perturbation,
    samples: u32,
    mut uniform: impl FnMut() -> f64,
) -> Result<RobustFc, RobustnessError> {
    let exact = |p: f64| RobustFc {
        p_fc: p,
        se: 0.0,
        samples: 0,
    };
    if noise.is_zero() {
        let fc = wrench_verdict(grasp) == Verdict::ForceClosure;
        return Ok(exact(if fc { 1.0 } else { 0.0 }));
    }
    let positions = if noise.placement_half_width == 0.0 {
        [BoundaryPosition { edge: 0, u: 0.0 }; 3]
    } else {
        let p = grasp.contacts.map(|c| boundary_position(polygon, c.point));
        for (i, q) in p.iter().enumerate() {
            if q.is_none() {
                return Err(RobustnessError::OffPolygon { contact: i + 1 });
            }
        }
        p.map(|q| q.unwrap_or(BoundaryPosition { edge: 0, u: 0.0 }))
    };
    if support_certified(polygon, grasp, noise) {
        return Ok(exact(1.0));
    }
    if samples == 0 {
        return Err(RobustnessError::NoSamples);
    }
    let perturbed: Vec<Grasp> = (0..samples)
        .map(|_| {
            let v = [uniform(), uniform(), uniform(), uniform()];
            perturbed_grasp(polygon, grasp, &positions, noise, v)
        })
        .collect();
    let hits = perturbed
        .iter()
        .filter(|g| wrench_verdict(g) == Verdict::ForceClosure)
        .count();
    let n = f64::from(samples);
    let p = hits as f64 / n;
    Ok(RobustFc {
        p_fc: p,
        se: (p * (1.0 - p) / n).sqrt(),
        samples,
    })
}
