//! Disposition H: trimming the friction cones to the parts that can take part in an
//! equilibrium (the paper's formula (3) and Fig. 4, as read in `docs/spec.md` §2.1).

use nalgebra::Point2;

use crate::contact::unit;
use crate::predicate::{edge_moment, EdgeKind, ExactEdge, Sign};
use crate::{ConeEdge, FrictionCone};

/// The ordered pairs `(i, j)` with `k` the third contact, in the order they are applied
/// (the batch path applies them in the same order).
pub(crate) const PAIRS: [(usize, usize, usize); 6] = [
    (0, 1, 2),
    (0, 2, 1),
    (1, 0, 2),
    (1, 2, 0),
    (2, 0, 1),
    (2, 1, 0),
];

/// An upper bound on the passes the fixpoint needs (see [`dispose`]); reaching it without
/// settling is reported through [`Disposition::converged`], never by a panic.
pub const MAX_PASSES: u8 = 16;

/// The three cones after disposition H.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Disposition {
    /// The trimmed cones, in finger order.
    pub cones: [FrictionCone; 3],
    /// `Some(j)` when both edges of cone `j` were wrong: no equilibrium is possible.
    pub emptied: Option<usize>,
    /// How many edges were moved.
    pub trims: u8,
    /// How many passes over the six pairs were made.
    pub passes: u8,
    /// Whether a pass ended with nothing to change (always, unless [`MAX_PASSES`] was hit).
    pub converged: bool,
}

/// Applies disposition H to the three cones until nothing changes.
///
/// For each ordered pair `(i, j)` with `k` the third contact: only `f_i` and `f_j` have a
/// moment about `C_k`, so by equation (1) those moments must have opposite signs.
///
/// ```text
/// if  Sgn(C_kC_i × n_i1) · Sgn(C_kC_i × n_i2) ≥ 0        (cone i on one side of C_kC_i)
///     σ = the non-zero one of the two signs
///     edge n_jb of cone j is wrong  ⇔  Sgn(C_kC_j × n_jb) · σ > 0
///     both wrong  → cone j is empty: no equilibrium
///     one wrong   → replace it by ±(C_k − C_j)/|C_k − C_j|, the sign that lies in cone j
///                   (the paper's "positive" or "negative" cone)
/// ```
///
/// One trim can make another cone one-sided, so the six pairs are applied in a fixed
/// order until a whole pass changes nothing. Every trim strictly shrinks a cone and the
/// possible edge directions are finitely many (the two original edges and the four
/// directions to the other contacts), so this terminates; [`MAX_PASSES`] is a safety
/// bound far above what that argument allows. Moved edges are tagged with the contact
/// they point at, so their moment about it is exactly zero; their moment about the third
/// contact is signed exactly on the difference `C_t − C_c` (an orientation of three
/// contacts), never on the rounded unit direction stored for drawing.
///
/// Edge cases: a cone with both edges on the line `C_kC_i` (a ray through `C_k`) gives no
/// sign σ and trims nothing. Coincident contacts (where the paper is silent: it assumes
/// three distinct points) give exactly zero moments about each other, so a pivot that
/// coincides with a contact trims nothing: H is literally applied and blind there. When
/// the other edge of cone `j` already lies on the line, the cone becomes that ray.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{dispose, Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// // Three contacts on one edge, pushing the same way: no equilibrium.
/// let g = Grasp::new(
///     [c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// assert!(dispose(g.cones()).emptied.is_some());
/// ```
pub fn dispose(mut cones: [FrictionCone; 3]) -> Disposition {
    let mut trims = 0u8;
    let mut passes = 0u8;
    let mut converged = false;
    // moments[i][k]: the moment signs of cone i's two edges about C_k (k ≠ i), computed
    // when first needed and forgotten when cone i is trimmed: most grasps are emptied
    // after a few pairs, and no sign is computed twice.
    let mut moments: [[Option<[Sign; 2]>; 3]; 3] = [[None; 3]; 3];
    while passes < MAX_PASSES {
        passes += 1;
        let mut changed = false;
        for (i, j, k) in PAIRS {
            let Some(sigma) = one_sided_sign(moment(&mut moments, &cones, i, k)) else {
                continue;
            };
            let m = moment(&mut moments, &cones, j, k);
            match wrong_edges(sigma, m) {
                (true, true) => {
                    return Disposition {
                        cones,
                        emptied: Some(j),
                        trims,
                        passes,
                        converged: true,
                    }
                }
                (false, false) => {}
                (w0, _) => {
                    let wrong = if w0 { 0 } else { 1 };
                    let ck = cones[k].apex;
                    trim(&mut cones[j], wrong, m, ck, k);
                    moments[j] = [None; 3];
                    trims = trims.saturating_add(1);
                    changed = true;
                }
            }
        }
        if !changed {
            converged = true;
            break;
        }
    }
    Disposition {
        cones,
        emptied: None,
        trims,
        passes,
        converged,
    }
}

/// The moment signs of cone `i`'s edges about `C_k`, from the cache or computed into it.
fn moment(
    moments: &mut [[Option<[Sign; 2]>; 3]; 3],
    cones: &[FrictionCone; 3],
    i: usize,
    k: usize,
) -> [Sign; 2] {
    *moments[i][k].get_or_insert_with(|| {
        let pivot = cones[k].apex;
        // An edge moved onto the line to C_k has moment exactly 0 about it (the tag says
        // so at once); any other edge is signed exactly.
        let sign = |b: usize| {
            if cones[i].edges[b].along == Some(k) {
                Sign::Zero
            } else {
                edge_moment(&exact_edge(cones, i, b), pivot)
            }
        };
        [sign(0), sign(1)]
    })
}

/// Edge `b` of cone `c` as the paper's test signs it, exactly: an untrimmed edge as
/// given, a trimmed one (tagged `t`) as the difference `±(C_t − C_c)` itself, never its
/// rounded unit direction.
///
/// ```text
/// along = None      → Given(dir)
/// along = Some(t)   → Toward { to: C_t, forward }, forward ⇔ dir points the way of C_t − C_c
/// ```
///
/// Every tagged edge lies exactly on the line `C_c C_t` with `C_t ≠ C_c` (H trims only
/// against a non-zero moment about `C_t`, and a ray keeps an edge whose moment about `C_t`
/// is exactly zero), so the sense is read off exactly from the signs of the larger
/// component of the rounded difference `fl(C_t − C_c)` and of the stored direction
/// (rounding never changes the sign of a difference, and `unit` keeps component signs).
#[inline]
pub(crate) fn exact_edge(cones: &[FrictionCone; 3], c: usize, b: usize) -> ExactEdge {
    let cone = &cones[c];
    let e = cone.edges[b];
    let kind = match e.along {
        None => EdgeKind::Given(e.dir),
        Some(t) => {
            let to = cones[t].apex;
            let d = to - cone.apex;
            let forward = if d.x.abs() >= d.y.abs() {
                (d.x > 0.0) == (e.dir.x > 0.0)
            } else {
                (d.y > 0.0) == (e.dir.y > 0.0)
            };
            EdgeKind::Toward { to, forward }
        }
    };
    ExactEdge {
        apex: cone.apex,
        kind,
    }
}

/// `Some(σ)` when every force of a cone, whose edges have these moment signs about a
/// pivot, has a moment of sign σ (or zero). (`const`: the batch path builds its table
/// of H from this rule.)
pub(crate) const fn one_sided_sign(moments: [Sign; 2]) -> Option<Sign> {
    match (moments[0], moments[1]) {
        (Sign::Zero, Sign::Zero) => None,
        (s, Sign::Zero) | (Sign::Zero, s) => Some(s),
        (Sign::Positive, Sign::Positive) => Some(Sign::Positive),
        (Sign::Negative, Sign::Negative) => Some(Sign::Negative),
        _ => None,
    }
}

/// Which edges of cone `j`, whose moment signs about the pivot are `m`, are wrong when
/// its partner is one-sided with sign `sigma`: those of that same sign.
pub(crate) const fn wrong_edges(sigma: Sign, m: [Sign; 2]) -> (bool, bool) {
    (m[0].same_as(sigma), m[1].same_as(sigma))
}

/// How [`trim`] moves the wrong edge of cone `j` onto the line `C_j C_k`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Trim {
    /// The other edge already lies on the line: the cone shrinks to that ray, both edges
    /// tagged `k`.
    Ray,
    /// The edge becomes `u = (C_k − C_j)/|C_k − C_j|` (`forward`) or `−u`, tagged `k`.
    Toward {
        /// Whether the new edge is `u` rather than `−u`.
        forward: bool,
    },
}

/// Which [`Trim`] moves edge `wrong` of a cone whose edges have moment signs `m` about
/// `C_k` (`const`: the batch path's table of H applies the same rule).
///
/// ```text
/// m[other] = 0            → Ray
/// otherwise, u = C_k − C_j: since (C_j − C_k) × e = −(u × e), u lies in the cone
/// [e1, e2] (u×e1 ≤ 0 ≤ u×e2) exactly when m = (+, −); otherwise −u does.
/// ```
pub(crate) const fn trim_rule(m: [Sign; 2], wrong: usize) -> Trim {
    if m[1 - wrong].same_as(Sign::Zero) {
        return Trim::Ray;
    }
    Trim::Toward {
        forward: m[0].same_as(Sign::Positive) && m[1].same_as(Sign::Negative),
    }
}

/// Moves edge `wrong` of `cone` onto the line from its apex to `ck`, given the moment
/// signs `m` of its two edges about `ck`, by [`trim_rule`].
fn trim(cone: &mut FrictionCone, wrong: usize, m: [Sign; 2], ck: Point2<f64>, k: usize) {
    match trim_rule(m, wrong) {
        Trim::Ray => {
            let ray = ConeEdge {
                dir: cone.edges[1 - wrong].dir,
                along: Some(k),
            };
            cone.edges = [ray, ray];
        }
        Trim::Toward { forward } => {
            let Some(u) = unit(ck - cone.apex) else {
                return;
            };
            cone.edges[wrong] = ConeEdge {
                dir: if forward { u } else { -u },
                along: Some(k),
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Contact, Friction, Grasp};
    use nalgebra::Vector2;

    fn contact(x: f64, y: f64, nx: f64, ny: f64) -> Contact {
        Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap()
    }

    #[test]
    fn fig8a_needs_no_trim() {
        // Every cone lies on the side its partner needs, about every third contact.
        let h = 3.0 * 3f64.sqrt() / 2.0;
        let g = Grasp::new(
            [
                contact(1.5, 0.0, 0.0, 1.0),
                contact(4.5, 0.0, 0.0, 1.0),
                contact(3.0, h, 0.0, -1.0),
            ],
            Friction::from_half_angle_deg(10.0).unwrap(),
        );
        let d = dispose(g.cones());
        assert!(d.converged);
        assert_eq!((d.emptied, d.trims, d.passes), (None, 0, 1));
        assert_eq!(d.cones, g.cones());
    }

    #[test]
    fn a_trimmed_edge_points_at_the_third_contact_and_stays_in_its_cone() {
        // C1 pushes up at (0,0); C2 at (1,0) pushes up-left with a wide cone; about C3 the
        // cone at C1 is one-sided, so the part of cone 2 with the same moment goes.
        let g = Grasp::new(
            [
                contact(0.0, 0.0, 0.0, 1.0),
                contact(1.0, 0.0, -1.0, 1.0),
                contact(0.5, 1.0, 0.0, -1.0),
            ],
            Friction::from_half_angle_deg(40.0).unwrap(),
        );
        let before = g.cones();
        let d = dispose(before);
        assert!(d.converged);
        assert!(d.trims > 0, "{d:?}");
        for (cone, orig) in d.cones.iter().zip(before) {
            for e in cone.edges {
                assert!(
                    orig.edges[0].dir.perp(&e.dir) >= -1e-15
                        && e.dir.perp(&orig.edges[1].dir) >= -1e-15,
                    "trimmed edge {e:?} left its cone {orig:?}"
                );
                if let Some(k) = e.along {
                    let to_k = (d.cones[k].apex - cone.apex).normalize();
                    assert!(to_k.perp(&e.dir).abs() < 1e-15);
                }
            }
        }
    }
}
