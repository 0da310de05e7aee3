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
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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

    /// Friction from the coefficient `mu = tan a`, strictly positive and finite.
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
        let a = mu.atan();
        if !(a > 0.0 && a < std::f64::consts::FRAC_PI_2) {
            // A subnormal mu has atan 0, a huge one rounds to 90°.
            return Err(FrictionError::HalfAngleOutOfRange {
                degrees: a.to_degrees(),
            });
        }
        Ok(Self::from_parts(a.to_degrees(), a))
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
    pub fn sin_cos(&self) -> (f64, f64) {
        (self.sin, self.cos)
    }
}
