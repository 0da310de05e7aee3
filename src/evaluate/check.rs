//! `trigrasp check`: the verdicts and measures of a scenario's explicit grasps.

use serde::Serialize;
use trigrasp_core::{Friction, Grasp, Verdict};

use crate::input::csvrow::{framed_grasp_columns, grasp_fields};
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
        .map(|g| {
            let grasp = Grasp::new(g.contacts, friction);
            let (evaluation, measures) = Evaluation::measured(&grasp, &scenario.torque);
            CheckedGrasp {
                id: g.id.clone(),
                grasp,
                evaluation,
                measures,
                expect: g.expect,
            }
        })
        .collect::<Vec<CheckedGrasp>>();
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

    /// The rows for [`CheckReport::csv_columns`].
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
        }
        if let Some(g) = &self.expect {
            s += &g.to_text();
        }
        s
    }
}
