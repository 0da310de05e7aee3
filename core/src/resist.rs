//! Which external wrenches a grasp can resist, decided exactly.
//!
//! A grasp resists an external wrench `w` when some contact forces inside the friction
//! cones balance it: `−w` must lie in the convex cone spanned by the six primitive
//! wrenches. A force-closure grasp resists every wrench; any other grasp leaves some
//! directions unresisted, and [`escape_wrench`] finds one.

use nalgebra::{Point2, Vector2, Vector3};

use crate::predicate::{cross_sign, det3_sign, Sign};
use crate::{primitive_wrenches, Grasp};

/// Whether the grasp can balance the external wrench `w`: whether `−w` lies in the
/// closed convex cone of its six primitive wrenches (taken about `reference`, torques
/// divided by `torque_scale`, exactly as [`primitive_wrenches`]).
///
/// ```text
/// resists(w)  ⇔  −w = Σ λ_k g_k  with  λ_k ≥ 0,   g_k the six primitive wrenches
///             ⇔  −w is in the cone of ONE linearly independent subset of the g_k
///                (Carathéodory for cones: 3 generators with det ≠ 0, a non-parallel
///                pair with −w in their plane, one generator, or −w = 0)
/// ```
///
/// Every sign is taken with the exact predicate kernel, on the stored doubles: the
/// answer is exact for the rounded primitive wrenches (see [`crate::det3_sign`] for what
/// that means near the boundary).
///
/// Edge cases: `w = 0` is always resisted; a wrench on the cone's boundary counts as
/// resisted (the cone is closed), which is the marginal case physics decides either way.
/// `torque_scale` must be positive and finite (not checked here).
///
/// ```
/// use nalgebra::{Point2, Vector2, Vector3};
/// use trigrasp_core::{resists, Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// // Three fingers pushing up from below: nothing holds the object down.
/// let below = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)], f);
/// let o = Point2::new(1.0, 0.5);
/// assert!(resists(&below, o, 1.0, Vector3::new(0.0, -1.0, 0.0)));  // pressed down: held
/// assert!(!resists(&below, o, 1.0, Vector3::new(0.0, 1.0, 0.0)));  // pulled up: lost
/// assert!(resists(&below, o, 1.0, Vector3::zeros()));
/// ```
pub fn resists(grasp: &Grasp, reference: Point2<f64>, torque_scale: f64, w: Vector3<f64>) -> bool {
    let g = primitive_wrenches(grasp, reference, torque_scale);
    in_cone(&g, -w)
}

/// A unit external wrench that the grasp cannot resist, or `None` when there is none
/// (force closure) or when rounding leaves no direction that provably escapes.
///
/// The wrench is `w = −u` for a direction `u` of the polar cone (`u · g ≤ 0` for every
/// primitive wrench `g`): then `−w = u` is outside the cone, since `u = Σ λ g` would give
/// `u · u = Σ λ u · g ≤ 0`. Among the polar directions it takes the normalised sum of the
/// unit normals of every supporting plane through two primitive wrenches, which lies
/// inside the polar cone, away from its boundary when the polar cone has a non-empty
/// interior; it falls back to the single best supporting normal. Every candidate is
/// confirmed with the exact [`resists`] before it is returned.
///
/// ```text
/// supporting normal of (a, b):   n = ±(a × b)/|a × b|  with  n · g ≤ 0  for all g
/// escape:                        w = −normalise(Σ n)
/// ```
///
/// Coordinates are those of [`primitive_wrenches`]: `(f_x, f_y, τ / torque_scale)`, the
/// torque about `reference`.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{escape_wrench, resists, Contact, Friction, Grasp};
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// let below = Grasp::new([c(0.0, 0.0, 0.0, 1.0), c(1.0, 0.0, 0.0, 1.0), c(2.0, 0.0, 0.0, 1.0)], f);
/// let o = Point2::new(1.0, 0.5);
/// let w = escape_wrench(&below, o, 1.0).unwrap();
/// assert!(!resists(&below, o, 1.0, w));
/// assert!(w.y > 0.0); // it pulls the object off the fingers
/// assert!((w.norm() - 1.0).abs() < 1e-12);
/// ```
pub fn escape_wrench(
    grasp: &Grasp,
    reference: Point2<f64>,
    torque_scale: f64,
) -> Option<Vector3<f64>> {
    let g = primitive_wrenches(grasp, reference, torque_scale);
    let unit: Vec<Vector3<f64>> = g
        .iter()
        .map(|v| v / v.norm().max(f64::MIN_POSITIVE))
        .collect();
    let mut sum = Vector3::zeros();
    let mut best: Option<(f64, Vector3<f64>)> = None;
    for a in 0..6 {
        for b in a + 1..6 {
            let n = g[a].cross(&g[b]);
            let len = n.norm();
            if !(len.is_finite() && len > 0.0) {
                continue;
            }
            let n = n / len;
            // det(g_a, g_b, g_k) = (g_a × g_b) · g_k, exactly: +n supports the cone when
            // no other wrench is strictly on its positive side, −n when none is negative.
            let signs: Vec<Sign> = (0..6)
                .filter(|&k| k != a && k != b)
                .map(|k| det3_sign(g[a], g[b], g[k]))
                .collect();
            for (u, against) in [(n, Sign::Positive), (-n, Sign::Negative)] {
                if signs.iter().all(|&s| s != against) {
                    sum += u;
                    let worst = unit.iter().map(|x| u.dot(x)).fold(f64::MIN, f64::max);
                    if best.is_none_or(|(s, _)| worst < s) {
                        best = Some((worst, u));
                    }
                }
            }
        }
    }
    let mut candidates = Vec::with_capacity(2);
    if sum.norm() > 0.0 {
        candidates.push(sum / sum.norm());
    }
    if let Some((_, u)) = best {
        candidates.push(u);
    }
    candidates
        .into_iter()
        .map(|u| -u)
        .find(|w| !in_cone(&g, -w))
}

/// Whether `x` lies in the closed convex cone of the generators (exact; see [`resists`]).
pub(crate) fn in_cone(g: &[Vector3<f64>; 6], x: Vector3<f64>) -> bool {
    if x == Vector3::zeros() {
        return true;
    }
    let n = g.len();
    for a in 0..n {
        if same_ray(g[a], x) {
            return true;
        }
        for b in a + 1..n {
            if in_pair_cone(g[a], g[b], x) {
                return true;
            }
            for c in b + 1..n {
                let full = det3_sign(g[a], g[b], g[c]);
                if full == Sign::Zero {
                    continue;
                }
                let ok = |s: Sign| s == full || s == Sign::Zero;
                if ok(det3_sign(x, g[b], g[c]))
                    && ok(det3_sign(g[a], x, g[c]))
                    && ok(det3_sign(g[a], g[b], x))
                {
                    return true;
                }
            }
        }
    }
    false
}

/// The 2×2 minor of `a, b` on coordinates `(i, j)`, as an exact sign.
fn minor(a: Vector3<f64>, b: Vector3<f64>, i: usize, j: usize) -> Sign {
    cross_sign(Vector2::new(a[i], a[j]), Vector2::new(b[i], b[j]))
}

/// `x` is a positive multiple of `a` (both non-zero): exactly parallel, and a non-zero
/// component has the same sign in both.
fn same_ray(a: Vector3<f64>, x: Vector3<f64>) -> bool {
    let parallel = [(0, 1), (1, 2), (0, 2)]
        .iter()
        .all(|&(i, j)| minor(a, x, i, j) == Sign::Zero);
    parallel && (0..3).any(|i| a[i] != 0.0 && x[i] != 0.0 && (a[i] > 0.0) == (x[i] > 0.0))
}

/// `x` is in the 2D cone of the non-parallel pair `a, b`: exactly in their plane, and,
/// in a coordinate plane where their shadows are independent (a linear bijection of the
/// plane), between them.
fn in_pair_cone(a: Vector3<f64>, b: Vector3<f64>, x: Vector3<f64>) -> bool {
    if det3_sign(a, b, x) != Sign::Zero {
        return false;
    }
    for (i, j) in [(0, 1), (1, 2), (0, 2)] {
        let full = minor(a, b, i, j);
        if full == Sign::Zero {
            continue;
        }
        let ok = |s: Sign| s == full || s == Sign::Zero;
        return ok(minor(a, x, i, j)) && ok(minor(x, b, i, j));
    }
    false // a and b are parallel: handled by `same_ray`
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{wrench_test, Contact, Friction, Verdict};

    fn c(x: f64, y: f64, nx: f64, ny: f64) -> Contact {
        Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap()
    }

    #[test]
    fn force_closure_resists_every_axis_wrench_and_has_no_escape() {
        let h = 3.0 * 3f64.sqrt() / 2.0;
        let g = Grasp::new(
            [
                c(1.5, 0.0, 0.0, 1.0),
                c(4.5, 0.0, 0.0, 1.0),
                c(3.0, h, 0.0, -1.0),
            ],
            Friction::from_half_angle_deg(10.0).unwrap(),
        );
        assert_eq!(wrench_test(&g).verdict, Verdict::ForceClosure);
        let o = Point2::new(3.0, 1.2);
        for k in 0..3 {
            for s in [-1.0, 1.0] {
                let mut w = Vector3::zeros();
                w[k] = s;
                assert!(resists(&g, o, 3.0, w), "axis {k} sign {s}");
            }
        }
        assert_eq!(escape_wrench(&g, o, 3.0), None);
    }

    #[test]
    fn the_escape_of_a_non_closure_grasp_is_not_resisted() {
        // Two opposed fingers and a third on the side: a marginal-or-worse grasp.
        let f = Friction::from_half_angle_deg(5.0).unwrap();
        let g = Grasp::new(
            [
                c(0.0, 0.0, 0.0, 1.0),
                c(0.3, 1.0, 0.0, -1.0),
                c(1.0, 0.5, -1.0, 0.0),
            ],
            f,
        );
        assert_ne!(wrench_test(&g).verdict, Verdict::ForceClosure);
        let o = Point2::new(0.5, 0.5);
        let w = escape_wrench(&g, o, 1.0).expect("an escape");
        assert!(!resists(&g, o, 1.0, w));
    }
}
