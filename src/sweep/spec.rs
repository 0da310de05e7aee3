//! The `--half-angles FROM:TO:STEP` range of a sweep.

use serde::{Deserialize, Serialize};

use crate::Error;

/// The most half-angles one sweep evaluates.
pub const MAX_HALF_ANGLES: usize = 1000;

/// The half-angles of a sweep, degrees: `FROM, FROM + STEP, …` up to `TO`.
///
/// ```text
/// 0 < FROM ≤ TO < 90,  STEP > 0,  n = ⌊(TO − FROM)/STEP + 1e-9⌋ + 1 ≤ MAX_HALF_ANGLES
/// value k = FROM + k·STEP, rounded to 9 decimals (so 0.1 steps print as 0.3, not
/// 0.30000000000000004)
/// ```
///
/// ```
/// let h = trigrasp::HalfAngles::parse("5:15:5")?;
/// assert_eq!(h.values(), &[5.0, 10.0, 15.0]);
/// assert_eq!(trigrasp::HalfAngles::parse("0.1:0.3:0.1")?.values(), &[0.1, 0.2, 0.3]);
/// assert!(trigrasp::HalfAngles::parse("0:10:1").is_err());
/// assert!(trigrasp::HalfAngles::parse("10:5:1").is_err());
/// # Ok::<(), trigrasp::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HalfAngles {
    /// The first half-angle.
    pub from: f64,
    /// The last half-angle allowed.
    pub to: f64,
    /// The step.
    pub step: f64,
    values: Vec<f64>,
}

impl HalfAngles {
    /// Parses and validates `FROM:TO:STEP`; errors name `--half-angles`.
    pub fn parse(spec: &str) -> Result<Self, Error> {
        let bad = |problem: String| Error::Usage {
            option: "--half-angles".into(),
            problem,
        };
        let parts: Vec<&str> = spec.split(':').collect();
        let [from, to, step] = parts[..] else {
            return Err(bad(format!(
                "{spec:?} is not FROM:TO:STEP (three numbers, degrees)"
            )));
        };
        let num = |name: &str, s: &str| -> Result<f64, Error> {
            match s.trim().parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(bad(format!("{name} {s:?} is not a finite number"))),
            }
        };
        let (from, to, step) = (num("FROM", from)?, num("TO", to)?, num("STEP", step)?);
        if !(from > 0.0 && from <= to && to < 90.0) {
            return Err(bad(format!(
                "need 0 < FROM ≤ TO < 90 (half-angles in degrees), got {from}:{to}:{step}"
            )));
        }
        if step <= 0.0 {
            return Err(bad(format!("STEP must be positive, got {step}")));
        }
        let n = ((to - from) / step + 1e-9).floor() + 1.0;
        if n > MAX_HALF_ANGLES as f64 {
            return Err(bad(format!(
                "{from}:{to}:{step} gives {n} half-angles, at most {MAX_HALF_ANGLES}"
            )));
        }
        let values = (0..n as usize)
            .map(|k| {
                let v = from + k as f64 * step;
                let r = (v * 1e9).round() / 1e9;
                if r > 0.0 {
                    r.min(to)
                } else {
                    v
                }
            })
            .collect();
        Ok(Self {
            from,
            to,
            step,
            values,
        })
    }

    /// The half-angles, ascending.
    pub fn values(&self) -> &[f64] {
        &self.values
    }
}
