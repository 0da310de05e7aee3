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

use crate::predicate::{det3_sign, dot3, Sign};

/// Which wrench space: unit total normal force, or unit normal force per finger.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Space {
    /// `Q = conv{0, w_11, …, w_32}`.
    Sum,
    /// `Q = ⊕_i conv{0, w_i1, w_i2}`.
    PerFinger,
}

/// A candidate normal `u` (unit up to rounding) with the support values `h(u)` and
/// `h(−u)`, each within [`crate::predicate::DOT_RELATIVE_ERROR`] `+ 2ε` relative of the
/// exact support of the stored wrenches in the stored direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Facet {
    /// The direction `u`.
    pub(crate) normal: Vector3<f64>,
    /// `h(u)`.
    pub(crate) plus: f64,
    /// `h(−u)`.
    pub(crate) minus: f64,
}

/// The most candidates of either space: 30 (per finger) plus 21 in-plane ones.
const MAX_FACETS: usize = 51;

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
    /// `(h(u), h(−u))`: every `u·w` is computed by [`dot3`], so each is accurate to
    /// [`crate::predicate::DOT_RELATIVE_ERROR`] relative, and `h` (a maximum, or a sum of
    /// three non-negative terms) to that plus two roundings.
    pub(crate) fn support_pair(self, w: &[Vector3<f64>; 6], u: Vector3<f64>) -> (f64, f64) {
        let d = w.map(|x| dot3(u, x).1);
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

    /// `h(u)` alone.
    pub(crate) fn support(self, w: &[Vector3<f64>; 6], u: Vector3<f64>) -> f64 {
        self.support_pair(w, u).0
    }

    /// The candidate normals of `Q` (see the module documentation), each with both
    /// support values; normals that round to zero (parallel or coincident edges) are
    /// left out.
    pub(crate) fn facets(self, w: &[Vector3<f64>; 6]) -> Facets {
        let mut out = Facets::new();
        let mut push = |n: Vector3<f64>| {
            let len = n.norm();
            if len.is_finite() && len > 0.0 {
                let u = n / len;
                let (plus, minus) = self.support_pair(w, u);
                out.push(Facet {
                    normal: u,
                    plus,
                    minus,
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
