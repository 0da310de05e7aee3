//! Coulomb friction, given as a half-angle or a coefficient.

use crate::FrictionError;

/// Coulomb friction at every contact of a grasp.
///
/// The friction cone at a contact is the set of forces within the **half-angle** `a` of
/// the inward normal:
///
/// ```text
/// mu = tan a,    cone = { f : angle(f, n) <= a },    0 < a < 90°
/// ```
///
/// **Convention.** Li, Jin & Liu speak of "a friction cone of 20°": that is the *apex*
/// angle `2a`, so their example uses the half-angle `a = 10°` (`mu = tan 10° ≈ 0.1763`).
/// Every input of this crate is the half-angle (or `mu`); the paper's measure α is
/// reported in the apex convention.
///
/// Edge cases: 0° (no friction) and 90° (unbounded cones) are rejected, as is anything
/// not finite.
///
/// ```
/// use trigrasp_core::Friction;
/// let f = Friction::from_half_angle_deg(10.0)?;
/// assert!((f.mu() - 0.176_326_980_708_464_97).abs() < 1e-15);
/// assert!(Friction::from_half_angle_deg(90.0).is_err());
/// # Ok::<(), trigrasp_core::FrictionError>(())
/// ```
///
/// With the `serde` feature it serialises as `{"half_angle_deg": a}` (the cached sine,
/// cosine and radians are not part of it) and deserialises from `{"half_angle_deg": a}`
/// or `{"mu": m}` through [`Friction::from_half_angle_deg`] / [`Friction::from_mu`], so
/// that a deserialised value is always valid and equal to the one serialised.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "FrictionRepr", into = "FrictionRepr")
)]
pub struct Friction {
    degrees: f64,
    half_angle: f64,
    sin: f64,
    cos: f64,
}

impl Friction {
    /// Friction from the half-angle in degrees, strictly between 0 and 90.
    ///
    /// ```
    /// use trigrasp_core::Friction;
    /// assert_eq!(Friction::from_half_angle_deg(30.0)?.half_angle_deg(), 30.0);
    /// assert!(Friction::from_half_angle_deg(0.0).is_err());
    /// # Ok::<(), trigrasp_core::FrictionError>(())
    /// ```
    pub fn from_half_angle_deg(degrees: f64) -> Result<Self, FrictionError> {
        if !degrees.is_finite() {
            return Err(FrictionError::NonFinite);
        }
        if !(degrees > 0.0 && degrees < 90.0) {
            return Err(FrictionError::HalfAngleOutOfRange { degrees });
        }
        Ok(Self::from_parts(degrees, degrees.to_radians()))
    }

    /// Friction from the coefficient `mu = tan a`, strictly positive and finite: the
    /// friction of the half-angle `atan(mu)` in degrees (so it reads back exactly from
    /// [`Friction::half_angle_deg`]).
    ///
    /// ```
    /// use trigrasp_core::Friction;
    /// let f = Friction::from_mu(1.0)?;
    /// assert!((f.half_angle_deg() - 45.0).abs() < 1e-12);
    /// assert!(Friction::from_mu(0.0).is_err());
    /// # Ok::<(), trigrasp_core::FrictionError>(())
    /// ```
    pub fn from_mu(mu: f64) -> Result<Self, FrictionError> {
        if !mu.is_finite() {
            return Err(FrictionError::NonFinite);
        }
        if mu <= 0.0 {
            return Err(FrictionError::MuOutOfRange { mu });
        }
        // Through the half-angle in degrees, the form every file states (CSV columns,
        // manifests, the serialised form): a friction read back from any of them is this
        // one bit for bit. A subnormal mu has atan 0, a huge one rounds to 90°: refused.
        Self::from_half_angle_deg(mu.atan().to_degrees())
    }

    fn from_parts(degrees: f64, half_angle: f64) -> Self {
        let (sin, cos) = half_angle.sin_cos();
        Self {
            degrees,
            half_angle,
            sin,
            cos,
        }
    }

    /// The half-angle in radians.
    pub fn half_angle(&self) -> f64 {
        self.half_angle
    }

    /// The half-angle in degrees, exactly as given to [`Friction::from_half_angle_deg`].
    pub fn half_angle_deg(&self) -> f64 {
        self.degrees
    }

    /// The coefficient `mu = tan a`.
    pub fn mu(&self) -> f64 {
        self.sin / self.cos
    }

    /// `(sin a, cos a)`, computed once.
    #[inline]
    pub fn sin_cos(&self) -> (f64, f64) {
        (self.sin, self.cos)
    }
}

/// The serialised form of [`Friction`]: exactly one of the two ways to give it.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct FrictionRepr {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    half_angle_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mu: Option<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<FrictionRepr> for Friction {
    type Error = FrictionError;
    fn try_from(r: FrictionRepr) -> Result<Self, FrictionError> {
        match (r.half_angle_deg, r.mu) {
            (Some(d), None) => Friction::from_half_angle_deg(d),
            (None, Some(mu)) => Friction::from_mu(mu),
            _ => Err(FrictionError::NotExactlyOne),
        }
    }
}

#[cfg(feature = "serde")]
impl From<Friction> for FrictionRepr {
    fn from(f: Friction) -> Self {
        Self {
            half_angle_deg: Some(f.degrees),
            mu: None,
        }
    }
}
