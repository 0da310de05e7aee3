//! What `sample` reports: counts, fractions, the measures' quartiles, the gate.

use std::collections::BTreeMap;

use serde::Serialize;
use trigrasp_core::{Friction, TorqueFrame, Verdict};

use crate::campaign::{fraction, GateReport, Tally};
use crate::evaluate::MeasureSummary;

/// What `sample` reports; `--json` prints it as one object.
#[derive(Clone, Debug, Serialize)]
pub struct SampleSummary {
    /// The scenario's name.
    pub scenario: String,
    /// Grasps drawn.
    pub grasps: u64,
    /// The campaign seed.
    pub seed: u64,
    /// The friction half-angle in degrees (the paper's "20° cone" is half-angle 10°).
    pub half_angle_deg: f64,
    /// Force-closure grasps by the paper's method.
    pub force_closure: u64,
    /// Marginal grasps by the paper's method.
    pub marginal: u64,
    /// `force_closure / grasps`. NaN (`null` in `--json`) over no grasp (a shard with none).
    pub fc_fraction: f64,
    /// Its binomial standard error. NaN (`null` in `--json`) over no grasp (a shard with none).
    pub fc_stderr: f64,
    /// Force-closure grasps by the exact wrench test.
    pub wrench_force_closure: u64,
    /// Marginal grasps by the exact wrench test.
    pub wrench_marginal: u64,
    /// `wrench_force_closure / grasps`. NaN (`null` in `--json`) over no grasp (a shard with none).
    pub wrench_fc_fraction: f64,
    /// Its binomial standard error. NaN (`null` in `--json`) over no grasp (a shard with none).
    pub wrench_fc_stderr: f64,
    /// Grasps where the two verdicts differ.
    pub disagreements: u64,
    /// The disagreements by kind, `paper=…,wrench=…`.
    pub disagreement_kinds: BTreeMap<String, u64>,
    /// The torque reference point of ε, `[x, y]`.
    pub torque_reference: [f64; 2],
    /// The torque scale of ε.
    pub torque_scale: f64,
    /// Mean and quartiles of each measure over the force-closure grasps (α over the
    /// paper's, the others over the exact test's); absent with `--verdicts-only`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measures: Option<MeasureSummary>,
    /// The gate's result, when the scenario has an `[expect]` table.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expect: Option<GateReport>,
}

impl SampleSummary {
    pub(crate) fn new(
        scenario: &str,
        seed: u64,
        friction: Friction,
        t: &Tally,
        torque: &TorqueFrame,
        measures: Option<MeasureSummary>,
    ) -> Self {
        let n = t.grasps();
        let fc = t.paper(Verdict::ForceClosure);
        let wfc = t.wrench(Verdict::ForceClosure);
        // A fraction of no grasp does not exist: NaN here, `null` in the JSON (serde_json
        // writes a non-finite number as null), never a made-up 0.
        let of = |k: u64| {
            if n == 0 {
                (f64::NAN, f64::NAN)
            } else {
                fraction(k, n)
            }
        };
        let (fc_fraction, fc_stderr) = of(fc);
        let (wrench_fc_fraction, wrench_fc_stderr) = of(wfc);
        Self {
            scenario: scenario.to_string(),
            grasps: n,
            seed,
            half_angle_deg: friction.half_angle_deg(),
            force_closure: fc,
            marginal: t.paper(Verdict::Marginal),
            fc_fraction,
            fc_stderr,
            wrench_force_closure: wfc,
            wrench_marginal: t.wrench(Verdict::Marginal),
            wrench_fc_fraction,
            wrench_fc_stderr,
            disagreements: t.disagreements(),
            disagreement_kinds: t.kinds(),
            torque_reference: [torque.reference.x, torque.reference.y],
            torque_scale: torque.scale,
            measures,
            expect: None,
        }
    }

    /// A few readable lines.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{}: {} grasps, seed {}, friction half-angle {}° (apex {}°)\n",
            self.scenario,
            self.grasps,
            self.seed,
            crate::output::short(self.half_angle_deg),
            crate::output::short(2.0 * self.half_angle_deg)
        );
        s += &format!(
            "  paper:  {} force closure ({:.4} ± {:.4}), {} marginal\n",
            self.force_closure, self.fc_fraction, self.fc_stderr, self.marginal
        );
        s += &format!(
            "  wrench: {} force closure ({:.4} ± {:.4}), {} marginal\n",
            self.wrench_force_closure,
            self.wrench_fc_fraction,
            self.wrench_fc_stderr,
            self.wrench_marginal
        );
        s += &format!("  disagreements: {}", self.disagreements);
        for (k, n) in &self.disagreement_kinds {
            s += &format!("  [{k}: {n}]");
        }
        s.push('\n');
        if let Some(m) = &self.measures {
            s += "  over force-closure grasps      mean       q1   median       q3\n";
            for (name, d) in [
                ("alpha (deg, paper)", &m.measure_deg),
                ("epsilon L1", &m.epsilon),
                ("epsilon Linf", &m.epsilon_linf),
                ("critical half-angle (deg)", &m.critical_half_angle_deg),
            ] {
                s += &format!(
                    "    {name:<26} {:>8.4} {:>8.4} {:>8.4} {:>8.4}\n",
                    d.mean, d.q1, d.median, d.q3
                );
            }
        }
        if let Some(g) = &self.expect {
            s += &g.to_text();
        }
        s
    }
}
