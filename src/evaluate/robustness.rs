//! `p_fc`: the probability of force closure under placement and friction error, for
//! `analyze`, `sample` and `check` (`docs/spec.md §7`).

use serde::{Deserialize, Serialize};
use trigrasp_core::{robust_fc, Grasp, Perturbation, Polygon, RobustFc, RobustnessError};

use crate::grasps::{GraspRng, StreamKey};
use crate::{Error, Setting};

/// The perturbed grasps per grasp when `--robust-samples` is not given.
pub const DEFAULT_ROBUST_SAMPLES: u32 = 256;

/// The most perturbed grasps per grasp (`--robust-samples`): about a second per grasp.
pub const MAX_ROBUST_SAMPLES: u32 = 1 << 20;

/// The largest `--placement-sigma` (in ρ): a standard deviation of a thousand object
/// sizes already spreads each contact uniformly over the boundary.
pub const MAX_PLACEMENT_SIGMA: f64 = 1e3;

/// The largest `--friction-sigma`, degrees (the half-angle itself lies in (0°, 90°)).
pub const MAX_FRICTION_SIGMA_DEG: f64 = 90.0;

/// The tag of the stream family of the perturbations ([`StreamKey::family`]): "rfc1".
pub const ROBUST_STREAM_TAG: u32 = 0x7266_6331;

/// What `--placement-sigma`, `--friction-sigma` and `--robust-samples` ask for.
///
/// ```text
/// placement:  δ ~ U[−√3·σ·ρ, √3·σ·ρ]     σ = placement_sigma, ρ = the object's size
/// friction:   η ~ U[−√3·σ_a, √3·σ_a]     σ_a = friction_sigma_deg, degrees
/// ```
///
/// ```
/// use trigrasp::evaluate::RobustnessConfig;
/// let c = RobustnessConfig::from_flags(Some(0.01), None, None)?.unwrap();
/// assert_eq!((c.placement_sigma, c.friction_sigma_deg, c.samples), (0.01, 0.0, 256));
/// assert!(RobustnessConfig::from_flags(None, None, None)?.is_none());
/// assert!(RobustnessConfig::from_flags(Some(-1.0), None, None).is_err());
/// # Ok::<(), trigrasp::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobustnessConfig {
    /// σ: the placement error's standard deviation along the boundary, in units of ρ.
    pub placement_sigma: f64,
    /// σ_a: the half-angle error's standard deviation, degrees.
    pub friction_sigma_deg: f64,
    /// N: perturbed grasps per grasp when `p_fc` is sampled.
    pub samples: u32,
}

impl Default for RobustnessConfig {
    /// No noise, [`DEFAULT_ROBUST_SAMPLES`].
    fn default() -> Self {
        Self {
            placement_sigma: 0.0,
            friction_sigma_deg: 0.0,
            samples: DEFAULT_ROBUST_SAMPLES,
        }
    }
}

impl RobustnessConfig {
    /// The configuration of the three flags, validated at the door: `None` when neither
    /// σ is given (no `p_fc` columns).
    ///
    /// Edge cases, each an [`Error::Usage`] naming the setting (exit 2): a σ that is
    /// negative, not finite or above [`MAX_PLACEMENT_SIGMA`] / [`MAX_FRICTION_SIGMA_DEG`];
    /// `--robust-samples` of 0 or above [`MAX_ROBUST_SAMPLES`], or given without a σ.
    pub fn from_flags(
        placement_sigma: Option<f64>,
        friction_sigma_deg: Option<f64>,
        samples: Option<u32>,
    ) -> Result<Option<Self>, Error> {
        let sigma = |setting: Setting, v: Option<f64>, max: f64, unit: &str| match v {
            Some(x) if !(x.is_finite() && (0.0..=max).contains(&x)) => Err(Error::usage(
                setting,
                format!("{x} is not a standard deviation in [0, {max}] ({unit})"),
            )),
            _ => Ok(v.unwrap_or(0.0)),
        };
        let p = sigma(
            Setting::PlacementSigma,
            placement_sigma,
            MAX_PLACEMENT_SIGMA,
            "in units of the object's size ρ",
        )?;
        let f = sigma(
            Setting::FrictionSigma,
            friction_sigma_deg,
            MAX_FRICTION_SIGMA_DEG,
            "degrees",
        )?;
        if let Some(n) = samples {
            if !(1..=MAX_ROBUST_SAMPLES).contains(&n) {
                return Err(Error::usage(
                    Setting::RobustSamples,
                    format!("{n} samples: give 1 to {MAX_ROBUST_SAMPLES}"),
                ));
            }
        }
        if placement_sigma.is_none() && friction_sigma_deg.is_none() {
            return match samples {
                Some(_) => Err(Error::usage(
                    Setting::RobustSamples,
                    "is used by p_fc only: give a placement or friction sigma too".into(),
                )),
                None => Ok(None),
            };
        }
        Ok(Some(Self {
            placement_sigma: p,
            friction_sigma_deg: f,
            samples: samples.unwrap_or(DEFAULT_ROBUST_SAMPLES),
        }))
    }

    /// The noise on a polygon of size `rho` ([`crate::sim::characteristic_length`]).
    ///
    /// ```
    /// let c = trigrasp::evaluate::RobustnessConfig { placement_sigma: 0.1, friction_sigma_deg: 2.0, samples: 8 };
    /// let p = c.perturbation(2.0);
    /// assert!((p.placement_half_width - 3f64.sqrt() * 0.2).abs() < 1e-15);
    /// assert!((p.friction_half_width_deg - 3f64.sqrt() * 2.0).abs() < 1e-15);
    /// ```
    pub fn perturbation(&self, rho: f64) -> Perturbation {
        Perturbation::from_sds(self.placement_sigma * rho, self.friction_sigma_deg)
    }

    /// The configuration as a run's identity records it (σ's as text, every bit).
    ///
    /// ```
    /// let c = trigrasp::evaluate::RobustnessConfig { placement_sigma: 0.1, ..Default::default() };
    /// assert_eq!(c.identity()["placement_sigma"], "0.1");
    /// assert_eq!(c.identity()["samples"], 256);
    /// ```
    pub fn identity(&self) -> serde_json::Value {
        serde_json::json!({
            "placement_sigma": self.placement_sigma.to_string(),
            "friction_sigma_deg": self.friction_sigma_deg.to_string(),
            "samples": self.samples,
        })
    }
}

/// `p_fc` of the grasps of one run: the polygon the contacts slide on, the noise, and the
/// stream family its draws come from.
///
/// Grasp `index` draws from stream `index` of the run seed's key in the family
/// [`ROBUST_STREAM_TAG`], so its `p_fc` depends on (seed, index, grasp, noise) only:
/// identical at any thread count and in any shard.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp::evaluate::{RobustEvaluator, RobustnessConfig};
/// use trigrasp_core::{paper_trapezoid, Friction, Grasp};
/// let t = paper_trapezoid();
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let at = |x, y| t.contact_at_point(Point2::new(x, y)).unwrap();
/// let g = Grasp::new([at(1.5, 0.0), at(4.5, 0.0), at(3.0, h)], Friction::from_half_angle_deg(10.0).unwrap());
/// // σ = 0.1: every contact within √3·0.1·ρ = 0.557 of its place, inside its regions.
/// let c = RobustnessConfig { placement_sigma: 0.1, ..Default::default() };
/// let r = RobustEvaluator::new(&t, c, 1).evaluate(&g, 0)?;
/// assert_eq!((r.p_fc, r.se, r.samples), (1.0, 0.0, 0));
/// // σ = 0.3: the bottom fingers may pass the vertices; sampled.
/// let c = RobustnessConfig { placement_sigma: 0.3, ..Default::default() };
/// let r = RobustEvaluator::new(&t, c, 1).evaluate(&g, 0)?;
/// assert!(r.samples == 256 && r.p_fc > 0.5 && r.p_fc < 1.0);
/// assert_eq!(r, RobustEvaluator::new(&t, c, 1).evaluate(&g, 0)?);
/// # Ok::<(), trigrasp_core::RobustnessError>(())
/// ```
#[derive(Clone, Debug)]
pub struct RobustEvaluator<'a> {
    polygon: &'a Polygon,
    noise: Perturbation,
    samples: u32,
    key: StreamKey,
}

impl<'a> RobustEvaluator<'a> {
    /// The evaluator of a run with seed `seed` on `polygon`, ρ its size.
    pub fn new(polygon: &'a Polygon, config: RobustnessConfig, seed: u64) -> Self {
        let rho = crate::sim::characteristic_length(polygon);
        Self {
            polygon,
            noise: config.perturbation(rho),
            samples: config.samples,
            key: StreamKey::new(seed).family(ROBUST_STREAM_TAG),
        }
    }

    /// `p_fc` of grasp number `index` of the run ([`trigrasp_core::robust_fc`]).
    pub fn evaluate(&self, grasp: &Grasp, index: u64) -> Result<RobustFc, RobustnessError> {
        let mut rng = GraspRng::with_key(&self.key, index);
        robust_fc(self.polygon, grasp, &self.noise, self.samples, || {
            rng.uniform()
        })
    }
}

/// The fields of [`ROBUST_COLUMNS`](crate::output::columns::ROBUST_COLUMNS) for one estimate (every bit of `p_fc` and its error).
///
/// ```
/// let r = trigrasp_core::RobustFc { p_fc: 0.75, se: 0.25, samples: 3 };
/// assert_eq!(trigrasp::evaluate::robust_fields(&r), ["0.75", "0.25", "3"]);
/// ```
pub fn robust_fields(r: &RobustFc) -> [String; 3] {
    [r.p_fc.to_string(), r.se.to_string(), r.samples.to_string()]
}
