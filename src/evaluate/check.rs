//! `trigrasp check`: the verdicts and measures of a scenario's explicit grasps.

use serde::Serialize;
use trigrasp_core::{Friction, Grasp, Verdict};

use crate::evaluate::{robust_fields, RobustEvaluator, RobustnessConfig};
use crate::input::csvrow::{framed_grasp_columns, grasp_fields};
use crate::output::columns::ROBUST_COLUMNS;
use crate::{
    evaluate::Evaluation, evaluate::Measures, input::Scenario, output::columns::MEASURE_COLUMNS,
    Error,
};

/// One explicit grasp, evaluated.
#[derive(Clone, Debug, Serialize)]
pub struct CheckedGrasp {
    /// The grasp's id from the scenario.
    pub id: String,
    /// The grasp (contacts with the polygon's normals, and the friction used).
    #[serde(skip)]
    pub grasp: Grasp,
    /// Both verdicts and the exact test's margin.
    #[serde(flatten)]
    pub evaluation: Evaluation,
    /// The four measures.
    #[serde(flatten)]
    pub measures: Measures,
    /// `p_fc` (with `--placement-sigma` / `--friction-sigma` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p_fc: Option<f64>,
    /// Its standard error (0 when exact).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p_fc_se: Option<f64>,
    /// The perturbed grasps it was estimated from (0 when exact).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p_fc_samples: Option<u32>,
    /// The exact verdict its `[[grasps]]` entry expects, if it says.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expect: Option<Verdict>,
}

/// The per-grasp gate of `check`: every grasp whose `[[grasps]]` entry says `expect =
/// "…"` has that exact (wrench) verdict.
#[derive(Clone, Debug, Serialize)]
pub struct VerdictGate {
    /// Whether every grasp has its expected verdict.
    pub passed: bool,
    /// The grasps that say what they expect, in scenario order.
    pub checks: Vec<VerdictCheck>,
}

/// One grasp's expected verdict and what the exact test says.
#[derive(Clone, Debug, Serialize)]
pub struct VerdictCheck {
    /// The grasp's id.
    pub id: String,
    /// The verdict its entry expects.
    pub expected: Verdict,
    /// The exact test's verdict.
    pub wrench: Verdict,
    /// Whether they are equal.
    pub passed: bool,
}

impl VerdictGate {
    /// One line per grasp checked.
    pub fn to_text(&self) -> String {
        self.checks
            .iter()
            .map(|c| {
                format!(
                    "  expect {} wrench = {}: {} ({})\n",
                    c.id,
                    c.expected,
                    c.wrench,
                    if c.passed { "ok" } else { "FAILED" }
                )
            })
            .collect()
    }
}

/// What `check` reports.
#[derive(Clone, Debug, Serialize)]
pub struct CheckReport {
    /// The scenario's name.
    pub scenario: String,
    /// The friction half-angle used, degrees.
    pub half_angle_deg: f64,
    /// The torque reference point of ε.
    pub torque_reference: [f64; 2],
    /// The torque scale of ε.
    pub torque_scale: f64,
    /// The noise of `p_fc` (`None` without `--placement-sigma` / `--friction-sigma`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robustness: Option<RobustnessConfig>,
    /// The grasps, in scenario order.
    pub grasps: Vec<CheckedGrasp>,
    /// The per-grasp gate (`None` when no grasp says `expect`, or with `--no-expect`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expect: Option<VerdictGate>,
}

/// Evaluates every `[[grasps]]` entry of the scenario with `friction`, and the gate of the
/// entries that say `expect` ([`CheckReport::expect`]).
///
/// Errors when the scenario has no explicit grasps.
pub fn check(scenario: &Scenario, friction: Friction, file: &str) -> Result<CheckReport, Error> {
    check_with(scenario, friction, file, None)
}

/// [`check`], with `p_fc` of each grasp when `robust` is given (`robust.0` the noise as
/// the report records it, `robust.1` its evaluator): the `[[grasps]]` entry at position
/// `k` (0-based) is grasp `k` of the evaluator's run.
///
/// ```
/// let sc = trigrasp::input::Scenario::load(std::path::Path::new("scenarios/paper-fig8a.toml"))?;
/// let c = trigrasp::evaluate::RobustnessConfig { placement_sigma: 0.01, ..Default::default() };
/// let r = trigrasp::evaluate::RobustEvaluator::new(&sc.polygon, c, sc.sampling.seed);
/// let report = trigrasp::evaluate::check_with(&sc, sc.friction, "fig8a.toml", Some((c, &r)))?;
/// assert_eq!(report.grasps[0].p_fc, Some(1.0)); // the support is inside its regions
/// assert_eq!(report.grasps[0].p_fc_samples, Some(0));
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn check_with(
    scenario: &Scenario,
    friction: Friction,
    file: &str,
    robust: Option<(RobustnessConfig, &RobustEvaluator)>,
) -> Result<CheckReport, Error> {
    if scenario.grasps.is_empty() {
        return Err(Error::Key {
            file: file.to_string(),
            key: "[[grasps]]".into(),
            problem: "the scenario has no explicit grasps to check".into(),
        });
    }
    let grasps = scenario
        .grasps
        .iter()
        .enumerate()
        .map(|(k, g)| {
            let grasp = Grasp::new(g.contacts, friction);
            let (evaluation, measures) = Evaluation::measured(&grasp, &scenario.torque);
            let p = match robust {
                Some((_, r)) => Some(r.evaluate(&grasp, k as u64).map_err(|e| Error::Key {
                    file: file.to_string(),
                    key: format!("[[grasps]] {}", g.id),
                    problem: e.to_string(),
                })?),
                None => None,
            };
            Ok(CheckedGrasp {
                id: g.id.clone(),
                grasp,
                evaluation,
                measures,
                p_fc: p.map(|p| p.p_fc),
                p_fc_se: p.map(|p| p.se),
                p_fc_samples: p.map(|p| p.samples),
                expect: g.expect,
            })
        })
        .collect::<Result<Vec<CheckedGrasp>, Error>>()?;
    let checks: Vec<VerdictCheck> = grasps
        .iter()
        .filter_map(|g| {
            g.expect.map(|expected| VerdictCheck {
                id: g.id.clone(),
                expected,
                wrench: g.evaluation.wrench,
                passed: g.evaluation.wrench == expected,
            })
        })
        .collect();
    let expect = (!checks.is_empty()).then(|| VerdictGate {
        passed: checks.iter().all(|c| c.passed),
        checks,
    });
    Ok(CheckReport {
        scenario: scenario.name.clone(),
        half_angle_deg: friction.half_angle_deg(),
        torque_reference: [scenario.torque.reference.x, scenario.torque.reference.y],
        torque_scale: scenario.torque.scale,
        robustness: robust.map(|(c, _)| c),
        grasps,
        expect,
    })
}

impl CheckReport {
    /// The CSV columns: the `analyze` input columns with the torque frame of ε
    /// ([`framed_grasp_columns`]), the verdicts, the measures.
    pub fn csv_columns() -> Vec<&'static str> {
        let mut c = framed_grasp_columns();
        c.extend(["paper", "wrench", "wrench_margin"]);
        c.extend(MEASURE_COLUMNS);
        c
    }

    /// This report's CSV columns: [`CheckReport::csv_columns`], then [`ROBUST_COLUMNS`]
    /// when it has `p_fc`.
    pub fn columns(&self) -> Vec<&'static str> {
        let mut c = Self::csv_columns();
        if self.robustness.is_some() {
            c.extend(ROBUST_COLUMNS);
        }
        c
    }

    /// The rows for [`CheckReport::columns`].
    pub fn csv_rows(&self) -> Vec<Vec<String>> {
        let [rx, ry] = self.torque_reference;
        let frame = [
            rx.to_string(),
            ry.to_string(),
            self.torque_scale.to_string(),
        ];
        self.grasps
            .iter()
            .map(|g| {
                let mut row = vec![g.id.clone()];
                row.extend(grasp_fields(&g.grasp));
                row.extend(frame.iter().cloned());
                let e = &g.evaluation;
                row.extend([
                    e.paper.to_string(),
                    e.wrench.to_string(),
                    e.wrench_margin.to_string(),
                ]);
                row.extend(g.measures.fields());
                if let (Some(p_fc), Some(se), Some(samples)) = (g.p_fc, g.p_fc_se, g.p_fc_samples) {
                    row.extend(robust_fields(&trigrasp_core::RobustFc {
                        p_fc,
                        se,
                        samples,
                    }));
                }
                row
            })
            .collect()
    }

    /// A readable table.
    pub fn to_text(&self) -> String {
        let [rx, ry] = self.torque_reference;
        let mut s = format!(
            "{}: friction half-angle {}° (apex {}°); ε with torque about ({rx:.4}, {ry:.4}) / {}\n",
            self.scenario,
            crate::output::short(self.half_angle_deg),
            crate::output::short(2.0 * self.half_angle_deg),
            crate::output::short(self.torque_scale)
        );
        let w = self.grasps.iter().map(|g| g.id.len()).fold(2, usize::max);
        // The headings are the CSV's column names (`--csv`).
        s += &format!(
            "{:<w$}  {:<13}  {:<13}  {:>11}  {:>8}  {:>12}  {:>23}\n",
            "id",
            "paper",
            "wrench",
            "measure_deg",
            "epsilon",
            "epsilon_linf",
            "critical_half_angle_deg"
        );
        if self.robustness.is_some() {
            s.pop();
            s += &format!("  {:>8}  {:>8}\n", "p_fc", "p_fc_se");
        }
        // Rounded to the digits shown, without a `-0`.
        let fixed = |x: f64, d: usize| {
            let t = format!("{x:.d$}");
            if t.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                t.trim_start_matches('-').to_string()
            } else {
                t
            }
        };
        for g in &self.grasps {
            let (e, m) = (&g.evaluation, &g.measures);
            s += &format!(
                "{:<w$}  {:<13}  {:<13}  {:>11}  {:>8}  {:>12}  {:>23}\n",
                g.id,
                e.paper.to_string(),
                e.wrench.to_string(),
                fixed(m.measure_deg, 4),
                fixed(m.epsilon, 4),
                fixed(m.epsilon_linf, 4),
                fixed(m.critical_half_angle_deg, 6)
            );
            if let (Some(p), Some(se)) = (g.p_fc, g.p_fc_se) {
                s.pop();
                s += &format!("  {:>8}  {:>8}\n", fixed(p, 4), fixed(se, 4));
            }
        }
        if let Some(c) = &self.robustness {
            s += &format!(
                "p_fc: placement sd {}·ρ, half-angle sd {}°, {} samples a grasp (exact, 0 samples, where the noise's support is certified)\n",
                crate::output::short(c.placement_sigma),
                crate::output::short(c.friction_sigma_deg),
                c.samples
            );
        }
        if let Some(g) = &self.expect {
            s += &g.to_text();
        }
        s
    }
}
