//! The closed convex cone of a grasp's six primitive wrenches, prepared once for many
//! exact membership tests (what [`crate::resists`] decides for one wrench).

use nalgebra::Vector3;

use crate::predicate::{Sign, SpanPlane};
use crate::resist::in_cone;
use crate::wrench::parallel;

/// The closed convex cone of the six primitive wrenches, for exact membership.
///
/// ```text
/// All:    the wrenches positively span R³ (every pair plane has wrenches strictly on
///         both sides): every direction is inside
/// Faces:  full-dimensional, not all of R³: x ∈ cone ⇔ x is on the inner closed side of
///         every supporting plane through two wrenches (the facets are among them)
/// Flat:   all six in one plane through 0: the general exact test (`resists`'s)
/// ```
///
/// Every side is an exact [`SpanPlane::side`]; the answers are those of
/// [`crate::resists`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Cone {
    shape: Shape,
    /// The supporting planes (`Faces`), each with the side no wrench is strictly on.
    faces: [(SpanPlane, Sign); 15],
    len: usize,
}

/// See [`Cone`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    All,
    Faces,
    Flat,
}

impl Cone {
    /// The cone of `w`: its shape, and its supporting planes when it has faces.
    pub(crate) fn new(w: &[Vector3<f64>; 6]) -> Self {
        let zero = (
            SpanPlane::new(Vector3::zeros(), Vector3::zeros()),
            Sign::Zero,
        );
        let mut cone = Cone {
            shape: Shape::All,
            faces: [zero; 15],
            len: 0,
        };
        for a in 0..6 {
            for b in a + 1..6 {
                if parallel(w[a], w[b]) {
                    continue;
                }
                let plane = SpanPlane::new(w[a], w[b]);
                let (mut pos, mut neg) = (false, false);
                for (c, wc) in w.iter().enumerate() {
                    if c != a && c != b {
                        match plane.side(*wc) {
                            Sign::Positive => pos = true,
                            Sign::Negative => neg = true,
                            Sign::Zero => {}
                        }
                    }
                }
                let outer = match (pos, neg) {
                    (true, true) => continue,
                    (false, false) => {
                        cone.shape = Shape::Flat;
                        return cone;
                    }
                    (true, false) => Sign::Negative,
                    (false, true) => Sign::Positive,
                };
                cone.faces[cone.len] = (plane, outer);
                cone.len += 1;
                cone.shape = Shape::Faces;
            }
        }
        cone
    }

    /// Whether `x` is in the closed cone (exact).
    pub(crate) fn contains(&self, w: &[Vector3<f64>; 6], x: Vector3<f64>) -> bool {
        match self.shape {
            Shape::All => true,
            Shape::Faces => self.faces[..self.len]
                .iter()
                .all(|(plane, outer)| plane.side(x) != *outer),
            Shape::Flat => in_cone(w, x),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicate::tests::stream;

    #[test]
    fn membership_agrees_with_the_caratheodory_enumeration() {
        // Random generator sets: general, with the last generator in the plane of two others
        // (a face holding three generators), half-space-like (all z ≥ 0), and flat (z = 0).
        let mut next = stream(0xc0_11e5);
        let mut shapes = [0usize; 3];
        for n in 0..4_000 {
            let mut w = [(); 6].map(|_| Vector3::new(next(), next(), next()));
            match n % 4 {
                1 => w[5] = w[0] * 0.5 + w[1] * 2.0,
                2 => w.iter_mut().for_each(|x| x.z = x.z.abs()),
                3 => w.iter_mut().for_each(|x| x.z = 0.0),
                _ => {}
            }
            let cone = Cone::new(&w);
            shapes[cone.shape as usize] += 1;
            let mut probes: Vec<Vector3<f64>> = (0..8)
                .map(|_| Vector3::new(next(), next(), next()))
                .collect();
            probes.extend(w.iter().copied());
            probes.extend(w.iter().map(|x| -x));
            probes.push(w[0] + w[1]);
            probes.push(Vector3::new(next(), next(), 0.0));
            for x in probes {
                assert_eq!(cone.contains(&w, x), in_cone(&w, x), "{w:?} {x:?}");
            }
        }
        assert!(shapes.iter().all(|&k| k > 100), "{shapes:?}");
    }
}
