//! A point contact with its inward normal.

use nalgebra::{Point2, Vector2};

use crate::ContactError;

/// A point finger touching the object: where, and which way is into the object.
///
/// `normal` is a unit vector pointing **into** the object. Build one with
/// [`Contact::new`] (any non-zero normal, normalised for you) or take it from a polygon
/// with [`crate::Polygon::contact_at_point`] or [`crate::Polygon::contact_at_arc`].
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::Contact;
/// let c = Contact::new(Point2::new(1.5, 0.0), Vector2::new(0.0, 2.0))?;
/// assert_eq!(c.normal, Vector2::new(0.0, 1.0));
/// assert!(Contact::new(Point2::new(0.0, 0.0), Vector2::zeros()).is_err());
/// # Ok::<(), trigrasp_core::ContactError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Contact {
    /// The contact point.
    pub point: Point2<f64>,
    /// The unit inward normal.
    pub normal: Vector2<f64>,
}

impl Contact {
    /// A contact at `point` with inward normal along `normal` (any length but zero).
    ///
    /// Edge cases: a non-finite coordinate gives [`ContactError::NonFinite`], a zero
    /// normal [`ContactError::ZeroNormal`]. Normals with huge or tiny components are
    /// normalised without overflow.
    pub fn new(point: Point2<f64>, normal: Vector2<f64>) -> Result<Self, ContactError> {
        let finite = point.x.is_finite()
            && point.y.is_finite()
            && normal.x.is_finite()
            && normal.y.is_finite();
        if !finite {
            return Err(ContactError::NonFinite);
        }
        Ok(Self {
            point,
            normal: unit(normal).ok_or(ContactError::ZeroNormal)?,
        })
    }

    /// [`Contact::new`] of `N` contacts at once, contact `l` at `(px[l], py[l])` with
    /// normal along `(nx[l], ny[l])`: the same contacts bit for bit (the same operations,
    /// lane by lane, so that the compiler vectorises the normalisation across lanes).
    ///
    /// Edge cases: `None` if [`Contact::new`] refuses any of the `N` (a non-finite
    /// number or a zero normal); ask it which one and why.
    ///
    /// ```
    /// use nalgebra::Vector2;
    /// use trigrasp_core::Contact;
    /// let [a, b] = Contact::new_lanes(&[1.0, 0.0], &[2.0, 0.0], &[3.0, 0.0], &[4.0, -2.0]).unwrap();
    /// assert_eq!((a.point.x, a.point.y, a.normal), (1.0, 2.0, Vector2::new(0.6, 0.8)));
    /// assert_eq!(b.normal, Vector2::new(0.0, -1.0));
    /// assert!(Contact::new_lanes(&[1.0, 0.0], &[2.0, 0.0], &[3.0, 0.0], &[4.0, 0.0]).is_none());
    /// assert!(Contact::new_lanes(&[f64::NAN], &[2.0], &[3.0], &[4.0]).is_none());
    /// ```
    #[inline]
    #[allow(clippy::needless_range_loop)]
    pub fn new_lanes<const N: usize>(
        px: &[f64; N],
        py: &[f64; N],
        nx: &[f64; N],
        ny: &[f64; N],
    ) -> Option<[Self; N]> {
        let (ux, uy) = unit_lanes(nx, ny);
        // As `new` and `unit`: refused iff a number is not finite or a normal is zero,
        // that is iff a lane has a NaN here (x · 0 is ±0, NaN for ±∞ and NaN; a zero or
        // non-finite normal has a NaN component, 0/0 or ∞/∞, in `unit_lanes`; a valid
        // one is within [-1, 1]). Float arithmetic over all lanes, so that it vectorises.
        let mut sum = [0.0; N];
        for l in 0..N {
            sum[l] = (px[l] * 0.0 + py[l] * 0.0) + (ux[l] + uy[l]);
        }
        if sum.iter().any(|s| s.is_nan()) {
            return None;
        }
        Some(std::array::from_fn(|l| Self {
            point: Point2::new(px[l], py[l]),
            normal: Vector2::new(ux[l], uy[l]),
        }))
    }
}

/// `v / |v|`, computed without overflow or underflow; `None` for the zero vector. A vector
/// whose norm is already exactly 1 is returned unchanged, so that unit normals written
/// out and read back give bit-identical cones.
pub(crate) fn unit(v: Vector2<f64>) -> Option<Vector2<f64>> {
    let m = v.x.abs().max(v.y.abs());
    if m == 0.0 || !m.is_finite() {
        return None;
    }
    let ([x], [y]) = unit_lanes(&[v.x], &[v.y]);
    Some(Vector2::new(x, y))
}

/// The arithmetic of [`unit()`] without its branches, for lanes of vectors `(x[l], y[l])`
/// (NaN for the zero vector, which `unit` turns away first):
///
/// ```text
/// |v| = 1 exactly (rounded)  → v
/// otherwise                  → s / |s|,  s = v / max(|v.x|, |v.y|)
/// ```
///
/// One step at a time over all lanes, so that the compiler vectorises across lanes.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
pub(crate) fn unit_lanes<const N: usize>(x: &[f64; N], y: &[f64; N]) -> ([f64; N], [f64; N]) {
    let (mut norm, mut m) = ([0.0; N], [0.0; N]);
    for l in 0..N {
        norm[l] = (x[l] * x[l] + y[l] * y[l]).sqrt();
    }
    for l in 0..N {
        m[l] = x[l].abs().max(y[l].abs());
    }
    let (mut sx, mut sy, mut s) = ([0.0; N], [0.0; N], [0.0; N]);
    for l in 0..N {
        sx[l] = x[l] / m[l];
    }
    for l in 0..N {
        sy[l] = y[l] / m[l];
    }
    for l in 0..N {
        s[l] = (sx[l] * sx[l] + sy[l] * sy[l]).sqrt();
    }
    let (mut ux, mut uy) = ([0.0; N], [0.0; N]);
    for l in 0..N {
        ux[l] = if norm[l] == 1.0 { x[l] } else { sx[l] / s[l] };
    }
    for l in 0..N {
        uy[l] = if norm[l] == 1.0 { y[l] } else { sy[l] / s[l] };
    }
    (ux, uy)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `unit` as nalgebra writes it (what the crate computed before the lane form): the
    /// lane form must give the same bits, since cones and trims are built from it.
    fn unit_nalgebra(v: Vector2<f64>) -> Option<Vector2<f64>> {
        if v.norm() == 1.0 {
            return Some(v);
        }
        let m = v.x.abs().max(v.y.abs());
        if m == 0.0 || !m.is_finite() {
            return None;
        }
        let s = v / m;
        Some(s / s.norm())
    }

    #[test]
    fn unit_lanes_gives_nalgebras_bits() {
        let mut next = crate::predicate::tests::stream(0x0123_4567_89ab_cdef);
        let mut bits = 0x9e37_79b9_7f4a_7c15u64;
        for n in 0..400_000 {
            let v = match n % 4 {
                // Any bit pattern (huge, tiny, subnormal, non-finite).
                0 => {
                    bits ^= bits << 13;
                    bits ^= bits >> 7;
                    bits ^= bits << 17;
                    Vector2::new(f64::from_bits(bits), f64::from_bits(bits.rotate_left(29)))
                }
                // Unit vectors, whose norm may round to exactly 1.
                1 => {
                    let a = next() * std::f64::consts::PI;
                    Vector2::new(a.cos(), a.sin())
                }
                _ => Vector2::new(next(), next()) * 10f64.powf(40.0 * next()),
            };
            let as_bits = |u: Option<Vector2<f64>>| u.map(|u| (u.x.to_bits(), u.y.to_bits()));
            assert_eq!(as_bits(unit(v)), as_bits(unit_nalgebra(v)), "{v:?}");
        }
        let lanes = unit_lanes(&[3.0, 0.6, -1.0], &[4.0, 0.8, 0.0]);
        assert_eq!(lanes, ([0.6, 0.6, -1.0], [0.8, 0.8, 0.0]));
    }

    #[test]
    fn new_lanes_gives_news_contacts_and_refusals() {
        let mut bits = 0x2545_f491_4f6c_dd1du64;
        let mut next_bits = move || {
            bits ^= bits << 13;
            bits ^= bits >> 7;
            bits ^= bits << 17;
            bits
        };
        let mut next = crate::predicate::tests::stream(0x0bad_5eed_1234_5678);
        for n in 0..50_000 {
            let mut lane = [[0.0; 4]; 8];
            for (l, c) in lane.iter_mut().enumerate() {
                *c = [next(), next(), next(), next()].map(|x| x * 10f64.powf(40.0 * next()));
                // Some lanes with a zero normal, a non-finite number, any bit pattern.
                match (n + l) % 97 {
                    0 => (c[2], c[3]) = (0.0, -0.0),
                    1 => c[l % 4] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][n % 3],
                    2..=5 => *c = [(); 4].map(|_| f64::from_bits(next_bits())),
                    _ => {}
                }
            }
            let col = |k: usize| lane.map(|c| c[k]);
            let lanes = Contact::new_lanes(&col(0), &col(1), &col(2), &col(3));
            let one_by_one: Result<Vec<_>, _> = lane
                .iter()
                .map(|c| Contact::new(Point2::new(c[0], c[1]), Vector2::new(c[2], c[3])))
                .collect();
            let bits = |cs: &[Contact]| {
                cs.iter()
                    .map(|c| [c.point.x, c.point.y, c.normal.x, c.normal.y].map(f64::to_bits))
                    .collect::<Vec<_>>()
            };
            match (lanes, one_by_one) {
                (Some(a), Ok(b)) => assert_eq!(bits(&a), bits(&b), "{lane:?}"),
                (None, Err(_)) => {}
                (a, b) => panic!("{lane:?}: lanes {a:?}, one by one {b:?}"),
            }
        }
    }
}
