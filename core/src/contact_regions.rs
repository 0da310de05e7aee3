//! Independent contact regions: one interval per contact's edge such that every choice
//! of one point per interval is force closure.

use thiserror::Error;

use crate::region_box::{BoxVerdict, EdgeGrasp};
use crate::BOUNDARY_TOLERANCE;

/// The precision of the regions' ends, as a fraction of their edge: each end found by
/// bisection is within this of the last certified position (`2^-17 ≈ 7.6e-6`).
pub const REGION_RESOLUTION: f64 = 1.0 / 131_072.0;

/// Why a grasp has no independent regions.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum RegionsError {
    /// An edge has (numerically) zero length or a non-finite end.
    #[error("edge of contact {contact} is degenerate")]
    DegenerateEdge {
        /// The contact (0-based).
        contact: usize,
    },
    /// A contact does not lie on the edge given for it.
    #[error("contact {contact} is not on its edge")]
    OffEdge {
        /// The contact (0-based).
        contact: usize,
    },
    /// The grasp itself is not certified force closure, so no box around it is.
    #[error("the grasp is not force closure (exact test), so it has no independent regions")]
    NotForceClosure,
}

/// Three intervals `[lo_i, hi_i]` of edge parameters (`0` = the edge's first end, `1` its
/// second, see [`EdgeGrasp`]), each containing its contact.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ContactRegions {
    /// The intervals, one per contact.
    pub intervals: [[f64; 2]; 3],
    /// The contacts' own parameters.
    pub contacts: [f64; 3],
    /// The largest uniform half-width found in the first stage (see [`contact_regions`]).
    pub uniform_fraction: f64,
}

impl ContactRegions {
    /// The smallest interval length as a fraction of its edge.
    ///
    /// ```
    /// use trigrasp_core::ContactRegions;
    /// let r = ContactRegions { intervals: [[0.2, 0.6], [0.5, 0.6], [0.0, 1.0]], contacts: [0.4, 0.55, 0.5], uniform_fraction: 0.05 };
    /// assert!((r.min_fraction() - 0.1).abs() < 1e-15);
    /// ```
    pub fn min_fraction(&self) -> f64 {
        self.intervals
            .iter()
            .map(|[lo, hi]| hi - lo)
            .fold(f64::INFINITY, f64::min)
    }
}

/// The maximal certified independent contact regions of a grasp on three edges.
///
/// Two stages, each a bisection to [`REGION_RESOLUTION`] over boxes checked by
/// [`EdgeGrasp::certify`] (only certified boxes are ever kept, so the result is always
/// certified):
///
/// ```text
/// 1. uniform:  the largest f with [u_i − f, u_i + f] ∩ [0, 1] certified for all i
/// 2. alone:    each end in turn (contact 1 low, high, contact 2 low, …) moved toward
///              its edge's end as far as the box stays certified
/// ```
///
/// Maximal in this sense: no single end can be moved outward by more than
/// [`REGION_RESOLUTION`] of its edge (unless it is already at the edge's end) with the
/// box still certified at the bisection's last test. Growing one end only shrinks what
/// the others could reach, so the order fixes which maximal box is returned, not whether
/// it is maximal. Where the certificate is tight (a refuting corner is what stops the
/// bisection) the step beyond the end really contains a grasp that is not force closure.
///
/// Edge cases: [`RegionsError::NotForceClosure`] when the grasp itself cannot be
/// certified (not force closure, or marginal); [`RegionsError::OffEdge`] when a contact
/// is farther than [`BOUNDARY_TOLERANCE`] × the edge's length from its edge;
/// [`RegionsError::DegenerateEdge`] for an edge of zero or non-finite length. Regions may
/// reach an edge's ends (the vertices), where the edge's normal is used.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp_core::{contact_regions, EdgeGrasp, Friction, Grasp, Polygon};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let t = Polygon::new(vec![Point2::new(0.0, 0.0), Point2::new(3.0, 0.0), Point2::new(1.5, h)]).unwrap();
/// let mid = |i| { let (a, b) = t.edge(i); t.contact_at_point(a + (b - a) * 0.5).unwrap() };
/// let g = EdgeGrasp {
///     edges: [t.edge(0), t.edge(1), t.edge(2)],
///     grasp: Grasp::new([mid(0), mid(1), mid(2)], Friction::from_half_angle_deg(15.0).unwrap()),
/// };
/// let r = contact_regions(&g).unwrap();
/// // Each contact may slide by r·tan 15° (r = √3/2 the inradius), a fraction of the side 3:
/// let half = 3f64.sqrt() / 2.0 * 15f64.to_radians().tan() / 3.0;
/// assert!((r.uniform_fraction - half).abs() < 1e-4);
/// // All three turned the same way is what stops it, so no end can grow alone.
/// assert!(r.intervals.iter().all(|&[lo, hi]| (0.5 - lo - half).abs() < 1e-4 && (hi - 0.5 - half).abs() < 1e-4));
/// ```
pub fn contact_regions(g: &EdgeGrasp) -> Result<ContactRegions, RegionsError> {
    let contacts = contact_parameters(g)?;
    let uniform = |f: f64| contacts.map(|u| [(u - f).max(0.0), (u + f).min(1.0)]);
    if g.certify(uniform(0.0)) != BoxVerdict::Certified {
        return Err(RegionsError::NotForceClosure);
    }
    let f = largest(0.0, 1.0, |f| g.certify(uniform(f)) == BoxVerdict::Certified);
    let mut intervals = uniform(f);
    for i in 0..3 {
        for end in 0..2 {
            let limit = end as f64;
            let start = intervals[i][end];
            let with = |x: f64| {
                let mut b = intervals;
                b[i][end] = x;
                b
            };
            // Parametrise the move as the distance t ∈ [0, |limit − start|] outward.
            let span = (limit - start).abs();
            let at = |t: f64| start + (limit - start).signum() * t;
            if span == 0.0 {
                continue;
            }
            let t = largest(0.0, span, |t| {
                g.certify(with(at(t).clamp(0.0, 1.0))) == BoxVerdict::Certified
            });
            intervals[i][end] = at(t).clamp(0.0, 1.0);
        }
    }
    Ok(ContactRegions {
        intervals,
        contacts,
        uniform_fraction: f,
    })
}

/// The contacts' parameters on their edges.
fn contact_parameters(g: &EdgeGrasp) -> Result<[f64; 3], RegionsError> {
    let mut u = [0.0; 3];
    for (i, (a, b)) in g.edges.iter().enumerate() {
        let d = b - a;
        let len2 = d.norm_squared();
        if !(len2.is_finite() && len2 > 0.0) {
            return Err(RegionsError::DegenerateEdge { contact: i });
        }
        let p = g.grasp.contacts[i].point - a;
        let t = p.dot(&d) / len2;
        let off = (p - d * t).norm();
        let tol = BOUNDARY_TOLERANCE * len2.sqrt();
        if !(t.is_finite()
            && (-BOUNDARY_TOLERANCE..=1.0 + BOUNDARY_TOLERANCE).contains(&t)
            && off <= tol)
        {
            return Err(RegionsError::OffEdge { contact: i });
        }
        u[i] = t.clamp(0.0, 1.0);
    }
    Ok(u)
}

/// The largest `x ∈ [lo, hi]` with `ok(x)`, by bisection to [`REGION_RESOLUTION`] (`ok(lo)`
/// is assumed); `hi` itself when `ok(hi)`.
fn largest(lo: f64, hi: f64, ok: impl Fn(f64) -> bool) -> f64 {
    if ok(hi) {
        return hi;
    }
    let (mut good, mut bad) = (lo, hi);
    while bad - good > REGION_RESOLUTION {
        let mid = good + (bad - good) / 2.0;
        if ok(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    good
}
