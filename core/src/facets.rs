//! The candidate facet normals of a grasp wrench space and its support function: the
//! finite set of directions over which [`crate::WrenchCapacity`] minimises.
//!
//! ```text
//! Sum:        Q = conv{0, w_11, …, w_32}           h(u) = max(0, max_ib u·w_ib)
//! PerFinger:  Q = ⊕_i conv{0, w_i1, w_i2}          h(u) = Σ_i max(0, u·w_i1, u·w_i2)
//! ```
//!
//! The candidates contain every facet normal of `Q` (as [`crate::ferrari_canny`] lists
//! them):
//! - Sum: `±(w_b − w_a) × (w_c − w_a)` for the 20 triples of wrenches (the facets that do
//!   not contain 0; those through 0 never stop a ray that starts at 0 inside the cone);
//! - PerFinger (facets of a Minkowski sum of triangles): `±(w_i1 × w_i2)` for each finger,
//!   and `±(g × g')` for an edge `g` of one finger's triangle and `g'` of another's, the
//!   edges being `w_i1`, `w_i2` and `w_i2 − w_i1`;
//! - when the six wrenches lie exactly in one plane `Π` through 0 (all three contacts at
//!   one point, the torques exactly those of that point), `Q` is flat and its facets, as
//!   a polygon of `Π`, have the in-plane normals `±n_Π × g` for `g` every wrench and
//!   every difference of two.
//!
//! Each normal is stored as rounded (and normalised); nothing requires it to be exact:
//! for **any** `u`, `h(u)` bounds `Q` (see [`crate::WrenchCapacity::along`]).

use nalgebra::Vector3;

use crate::predicate::{accurate, det3_sign, dot3, dot3_norm_bound, filtered, Sign};

/// Which wrench space: unit total normal force, or unit normal force per finger.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Space {
    /// `Q = conv{0, w_11, …, w_32}`.
    Sum,
    /// `Q = ⊕_i conv{0, w_i1, w_i2}`.
    PerFinger,
}

/// A candidate normal `u` (unit up to rounding) with the support values `h(u)` and
/// `h(−u)` as the floating-point dot products give them, and whether each is known to be
/// within [`crate::predicate::dot::DOT_RELATIVE_ERROR`] `+ 2ε` relative of the exact support
/// of the stored wrenches in the stored direction. A side that is not (its support is 0
/// up to rounding: a plane through 0 that nearly supports `Q`) is made exact on demand
/// ([`Space::side_support`]), so that preparing costs only floating-point dot products.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Facet {
    /// The direction `u`.
    pub(crate) normal: Vector3<f64>,
    /// `h(u)` (approximate unless `accurate[0]`).
    pub(crate) plus: f64,
    /// `h(−u)` (approximate unless `accurate[1]`).
    pub(crate) minus: f64,
    /// Whether `plus`, `minus` are accurate.
    pub(crate) accurate: [bool; 2],
}

/// The most candidates of either space: 30 (per finger) plus 21 in-plane ones.
pub(crate) const MAX_FACETS: usize = 51;

/// The candidates of one space, stored inline (no allocation per grasp).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Facets {
    items: [Facet; MAX_FACETS],
    len: usize,
}

impl Facets {
    fn new() -> Self {
        let zero = Facet {
            normal: Vector3::zeros(),
            plus: 0.0,
            minus: 0.0,
            accurate: [true; 2],
        };
        Self {
            items: [zero; MAX_FACETS],
            len: 0,
        }
    }

    fn push(&mut self, f: Facet) {
        // At most 20 or 30 candidates plus 21 in-plane ones: never full.
        if let Some(slot) = self.items.get_mut(self.len) {
            *slot = f;
            self.len += 1;
        }
    }

    /// The candidates.
    pub(crate) fn as_slice(&self) -> &[Facet] {
        &self.items[..self.len]
    }
}

impl Space {
    /// `(h(u), h(−u))` by floating-point dot products (`nu` the norm of `u` and `norms`
    /// the wrenches', as computed: [`crate::predicate::dot3_norm_bound`] covers their
    /// rounding), and whether each is within
    /// [`crate::predicate::dot::DOT_RELATIVE_ERROR`] (plus two roundings) of the support of
    /// the stored wrenches in the stored direction: whether its error bound is that small
    /// against it.
    ///
    /// ```text
    /// Sum:        h = max(0, max_k u·w_k)          error ≤ max_k e_k
    /// PerFinger:  h = Σ_i max(0, u·w_i1, u·w_i2)   error ≤ Σ_i max(e_i1, e_i2)
    /// (e_k = DOT3_BOUND·‖u‖·‖w_k‖ the bound of u·w_k, 0 for a term max(0, ·) certainly
    /// 0; max is 1-Lipschitz)
    /// ```
    pub(crate) fn support_fast(
        self,
        w: &[Vector3<f64>; 6],
        norms: &[f64; 6],
        u: Vector3<f64>,
        nu: f64,
    ) -> (f64, f64, [bool; 2]) {
        let dots = w.map(|x| u.dot(&x));
        let bounds = norms.map(|n| dot3_norm_bound(nu, n));
        let (plus, minus) = self.combine_values(&dots);
        // Nearly always accurate with every term's bound; the finer bound (which drops
        // the terms that are certainly 0) only when not.
        let crude = match self {
            Space::Sum => bounds.iter().fold(0.0, |m: f64, &e| m.max(e)),
            Space::PerFinger => (0..3).map(|i| bounds[2 * i].max(bounds[2 * i + 1])).sum(),
        };
        if accurate(plus, crude) && accurate(minus, crude) {
            return (plus, minus, [true; 2]);
        }
        let (plus, minus, e_plus, e_minus) = self.combine(&dots, &bounds);
        (
            plus,
            minus,
            [accurate(plus, e_plus), accurate(minus, e_minus)],
        )
    }

    /// `(h(u), h(−u))`, each within [`crate::predicate::dot::DOT_RELATIVE_ERROR`] (plus two
    /// roundings): [`Space::support_fast`] when that is accurate, else every `u·w` by
    /// [`dot3`].
    pub(crate) fn support_pair(self, w: &[Vector3<f64>; 6], u: Vector3<f64>) -> (f64, f64) {
        // A computed norm is within 2ε of the true one: `dot3_norm_bound`'s room.
        match self.support_fast(w, &w.map(|x| x.norm()), u, u.norm()) {
            (plus, minus, [true, true]) => (plus, minus),
            _ => self.support_exact(w, u),
        }
    }

    /// `(h(u), h(−u))` from every `u·w` by [`dot3`].
    fn support_exact(self, w: &[Vector3<f64>; 6], u: Vector3<f64>) -> (f64, f64) {
        self.combine_values(&w.map(|x| dot3(u, x).1))
    }

    /// The accurate support of the candidate on the side `sign` (`h(u)` for `Positive`,
    /// `h(−u)` otherwise): the stored value when it is accurate, else computed exactly.
    pub(crate) fn side_support(self, w: &[Vector3<f64>; 6], f: &Facet, sign: Sign) -> f64 {
        let side = usize::from(sign != Sign::Positive);
        let stored = [f.plus, f.minus][side];
        if f.accurate[side] {
            stored
        } else {
            let (plus, minus) = self.support_exact(w, f.normal);
            [plus, minus][side]
        }
    }

    /// `(h(u), h(−u))` from the six dot products.
    fn combine_values(self, d: &[f64; 6]) -> (f64, f64) {
        match self {
            Space::Sum => d
                .iter()
                .fold((0.0, 0.0), |(p, m), &x| (f64::max(p, x), f64::max(m, -x))),
            Space::PerFinger => (0..3).fold((0.0, 0.0), |(p, m), i| {
                let (a, b) = (d[2 * i], d[2 * i + 1]);
                (p + a.max(b).max(0.0), m + (-a).max(-b).max(0.0))
            }),
        }
    }

    /// `(h(u), h(−u))` and their error bounds from the six dot products and theirs. A term
    /// `max(0, x)` with `x` certainly negative (`x + e < 0`) is exactly 0, and carries no
    /// error: so a direction that every wrench is certainly on one side of gets an exact
    /// zero support on that side.
    fn combine(self, d: &[f64; 6], e: &[f64; 6]) -> (f64, f64, f64, f64) {
        // The errors of max(0, x) and max(0, −x): 0 when that side is certainly negative.
        let err = |k: usize| match filtered(d[k], e[k]) {
            Some(Sign::Negative) => (0.0, e[k]),
            Some(Sign::Positive) => (e[k], 0.0),
            _ => (e[k], e[k]),
        };
        match self {
            Space::Sum => {
                let (mut p, mut m, mut ep, mut em) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
                for (k, &x) in d.iter().enumerate() {
                    let (a, b) = err(k);
                    (p, m, ep, em) = (p.max(x), m.max(-x), ep.max(a), em.max(b));
                }
                (p, m, ep, em)
            }
            Space::PerFinger => {
                let (mut p, mut m, mut ep, mut em) = (0.0, 0.0, 0.0, 0.0);
                for i in 0..3 {
                    let (x, y) = (d[2 * i], d[2 * i + 1]);
                    let ((a1, b1), (a2, b2)) = (err(2 * i), err(2 * i + 1));
                    p += x.max(y).max(0.0);
                    m += (-x).max(-y).max(0.0);
                    ep += a1.max(a2);
                    em += b1.max(b2);
                }
                (p, m, ep, em)
            }
        }
    }

    /// `h(u)` alone.
    pub(crate) fn support(self, w: &[Vector3<f64>; 6], u: Vector3<f64>) -> f64 {
        self.support_pair(w, u).0
    }

    /// The candidate normals of `Q` (see the module documentation), each with both
    /// support values; normals that round to zero (parallel or coincident edges) are
    /// left out.
    pub(crate) fn facets(self, w: &[Vector3<f64>; 6]) -> Facets {
        let mut out = Facets::new();
        let norms = w.map(|x| x.norm());
        let mut push = |n: Vector3<f64>| {
            let len = n.norm();
            if len.is_finite() && len > 0.0 {
                let u = n / len;
                // u = n / fl(‖n‖) is a unit vector within 3ε: `dot3_norm_bound`'s room.
                let (plus, minus, accurate) = self.support_fast(w, &norms, u, 1.0);
                out.push(Facet {
                    normal: u,
                    plus,
                    minus,
                    accurate,
                });
            }
        };
        match self {
            Space::Sum => {
                for a in 0..6 {
                    for b in a + 1..6 {
                        for c in b + 1..6 {
                            push((w[b] - w[a]).cross(&(w[c] - w[a])));
                        }
                    }
                }
            }
            Space::PerFinger => {
                let edges = |i: usize| [w[2 * i], w[2 * i + 1], w[2 * i + 1] - w[2 * i]];
                for i in 0..3 {
                    push(w[2 * i].cross(&w[2 * i + 1]));
                    for j in i + 1..3 {
                        for g in edges(i) {
                            for g2 in edges(j) {
                                push(g.cross(&g2));
                            }
                        }
                    }
                }
            }
        }
        if let Some(n) = flat_normal(w) {
            for k in 0..6 {
                push(n.cross(&w[k]));
                for j in k + 1..6 {
                    push(n.cross(&(w[j] - w[k])));
                }
            }
        }
        out
    }
}

/// A normal of the plane through 0 that holds all six wrenches, when there is one
/// (decided exactly: every triple has determinant exactly zero), else `None`.
fn flat_normal(w: &[Vector3<f64>; 6]) -> Option<Vector3<f64>> {
    for a in 0..6 {
        for b in a + 1..6 {
            for c in b + 1..6 {
                if det3_sign(w[a], w[b], w[c]) != Sign::Zero {
                    return None;
                }
            }
        }
    }
    // The longest cross product of two wrenches is the best-conditioned normal.
    let mut best = Vector3::zeros();
    for a in 0..6 {
        for b in a + 1..6 {
            let n = w[a].cross(&w[b]);
            if n.norm() > best.norm() {
                best = n;
            }
        }
    }
    best.norm().is_finite().then_some(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wrenches() -> [Vector3<f64>; 6] {
        // Three fingers with arbitrary but fixed wrenches, spanning R³.
        [
            Vector3::new(0.17, 0.98, 0.3),
            Vector3::new(-0.17, 0.98, -0.2),
            Vector3::new(0.9, -0.4, 0.5),
            Vector3::new(0.7, -0.7, -0.6),
            Vector3::new(-0.8, -0.5, 0.1),
            Vector3::new(-0.95, 0.2, 0.7),
        ]
    }

    #[test]
    fn support_values_are_those_of_the_definitions() {
        let w = wrenches();
        let u = Vector3::new(0.6, 0.0, 0.8);
        let dots: Vec<f64> = w.iter().map(|x| u.dot(x)).collect();
        let sum = dots.iter().cloned().fold(0.0, f64::max);
        let per: f64 = (0..3)
            .map(|i| dots[2 * i].max(dots[2 * i + 1]).max(0.0))
            .sum();
        let (p, m) = Space::Sum.support_pair(&w, u);
        assert!((p - sum).abs() < 1e-15);
        assert!((m - dots.iter().map(|x| -x).fold(0.0, f64::max)).abs() < 1e-15);
        assert!((Space::PerFinger.support(&w, u) - per).abs() < 1e-15);
    }

    #[test]
    fn candidate_counts_and_no_flat_extras_for_a_spanning_set() {
        let w = wrenches();
        assert_eq!(Space::Sum.facets(&w).as_slice().len(), 20);
        assert_eq!(Space::PerFinger.facets(&w).as_slice().len(), 30);
        assert_eq!(flat_normal(&w), None);
    }

    #[test]
    fn a_flat_set_gets_in_plane_normals() {
        // All wrenches in the plane z = 0.
        let mut w = wrenches();
        for x in &mut w {
            x.z = 0.0;
        }
        let n = flat_normal(&w).expect("flat");
        assert_eq!((n.x, n.y), (0.0, 0.0));
        let facets = Space::Sum.facets(&w);
        let facets = facets.as_slice();
        assert_eq!(facets.len(), 20 + 21);
        assert!(facets[20..].iter().all(|f| f.normal.z == 0.0));
    }
}
