//! The half-angles of a sweep: `--half-angles FROM:TO:STEP` or a list `A,B,C`, or the
//! same in friction coefficients with `--mu`.

use serde::{Deserialize, Serialize};

use crate::{Error, Setting};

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
/// let h = trigrasp::campaign::sweep::HalfAngles::parse("5:15:5")?;
/// assert_eq!(h.values(), &[5.0, 10.0, 15.0]);
/// assert_eq!(trigrasp::campaign::sweep::HalfAngles::parse("0.1:0.3:0.1")?.values(), &[0.1, 0.2, 0.3]);
/// assert!(trigrasp::campaign::sweep::HalfAngles::parse("0:10:1").is_err());
/// assert!(trigrasp::campaign::sweep::HalfAngles::parse("10:5:1").is_err());
/// # Ok::<(), trigrasp::Error>(())
/// ```
///
/// A list `A,B,C` (strictly ascending, each in (0, 90); a single `A` too) is taken as
/// given, and [`HalfAngles::parse_mu`] reads either form as friction coefficients:
///
/// ```
/// let h = trigrasp::campaign::sweep::HalfAngles::parse("5,10,30")?;
/// assert_eq!((h.values(), h.step), (&[5.0, 10.0, 30.0][..], 0.0));
/// assert!(trigrasp::campaign::sweep::HalfAngles::parse("10,5").is_err());
/// let m = trigrasp::campaign::sweep::HalfAngles::parse_mu("1")?;
/// assert!((m.values()[0] - 45.0).abs() < 1e-12);
/// assert_eq!(trigrasp::campaign::sweep::HalfAngles::parse_mu("0.1:0.3:0.1")?.values().len(), 3);
/// # Ok::<(), trigrasp::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HalfAngles {
    /// The first half-angle.
    pub from: f64,
    /// The last half-angle allowed.
    pub to: f64,
    /// The step (0 for a list, or for coefficients given with `--mu`).
    pub step: f64,
    values: Vec<f64>,
}

impl HalfAngles {
    /// Parses and validates `FROM:TO:STEP` or a list `A,B,C`; errors name
    /// [`Setting::HalfAngles`].
    pub fn parse(spec: &str) -> Result<Self, Error> {
        if !spec.contains(':') {
            let values = list(
                spec,
                Setting::HalfAngles,
                "half-angles in degrees, in (0, 90)",
                |x| x > 0.0 && x < 90.0,
            )?;
            return Ok(Self::of_values(values));
        }
        Self::parse_range(spec)
    }

    /// Parses friction coefficients `FROM:TO:STEP` or `A,B,C` (each > 0, finite) into the
    /// half-angles `atan(mu)` in degrees; errors name [`Setting::Mu`].
    pub fn parse_mu(spec: &str) -> Result<Self, Error> {
        let mus = if spec.contains(':') {
            let parts: Vec<&str> = spec.split(':').collect();
            let bad = |problem: String| Error::Usage {
                setting: Setting::Mu,
                problem,
            };
            let [from, to, step] = parts[..] else {
                return Err(bad(format!("{spec:?} is not FROM:TO:STEP or a list A,B,C")));
            };
            let num = |s: &str| s.trim().parse::<f64>().ok().filter(|x| x.is_finite());
            let (Some(from), Some(to), Some(step)) = (num(from), num(to), num(step)) else {
                return Err(bad(format!(
                    "{spec:?}: FROM, TO and STEP must be finite numbers"
                )));
            };
            if !(from > 0.0 && from <= to && step > 0.0) {
                return Err(bad(format!("need 0 < FROM ≤ TO and STEP > 0, got {spec}")));
            }
            let n = ((to - from) / step + 1e-9).floor() + 1.0;
            if n > MAX_HALF_ANGLES as f64 {
                return Err(bad(format!(
                    "{spec} gives {n} values, at most {MAX_HALF_ANGLES}"
                )));
            }
            (0..n as usize)
                .map(|k| (((from + k as f64 * step) * 1e9).round() / 1e9).clamp(from, to))
                .collect()
        } else {
            list(spec, Setting::Mu, "friction coefficients, positive", |x| {
                x > 0.0
            })?
        };
        let values = mus
            .iter()
            .map(|&mu| {
                trigrasp_core::Friction::from_mu(mu)
                    .map(|f| f.half_angle_deg())
                    .map_err(|e| Error::Usage {
                        setting: Setting::Mu,
                        problem: format!("{mu}: {e}"),
                    })
            })
            .collect::<Result<Vec<f64>, Error>>()?;
        if values.windows(2).any(|w| w[0] >= w[1]) {
            return Err(Error::Usage {
                setting: Setting::Mu,
                problem: format!("{spec}: two coefficients give the same half-angle"),
            });
        }
        Ok(Self::of_values(values))
    }

    fn of_values(values: Vec<f64>) -> Self {
        Self {
            from: values[0],
            to: values[values.len() - 1],
            step: 0.0,
            values,
        }
    }

    /// Parses and validates `FROM:TO:STEP`.
    fn parse_range(spec: &str) -> Result<Self, Error> {
        let bad = |problem: String| Error::Usage {
            setting: Setting::HalfAngles,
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

/// A list `A,B,C` of strictly ascending numbers that `ok` accepts (`what` says which),
/// at most [`MAX_HALF_ANGLES`]; errors name `setting`.
fn list(
    spec: &str,
    setting: Setting,
    what: &str,
    ok: impl Fn(f64) -> bool,
) -> Result<Vec<f64>, Error> {
    let bad = |problem: String| Error::Usage { setting, problem };
    let mut values = Vec::new();
    for s in spec.split(',') {
        match s.trim().parse::<f64>() {
            Ok(x) if x.is_finite() && ok(x) => values.push(x),
            _ => {
                return Err(bad(format!(
                    "{s:?} is not valid: give FROM:TO:STEP or a list A,B,C of {what}"
                )))
            }
        }
    }
    if values.windows(2).any(|w| w[0] >= w[1]) {
        return Err(bad(format!("{spec}: the list must be strictly ascending")));
    }
    if values.len() > MAX_HALF_ANGLES {
        return Err(bad(format!(
            "{} values, at most {MAX_HALF_ANGLES}",
            values.len()
        )));
    }
    Ok(values)
}
