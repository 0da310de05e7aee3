//! What `best` reports, and its text form.

use serde::Serialize;
use trigrasp_core::Verdict;

use super::Objective;
use crate::evaluate::EdgeInterval;

/// The best grasp found, with its certificate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BestGrasp {
    /// The contact points.
    pub contacts: [[f64; 2]; 3],
    /// Each contact's edge, 0-based (edge `i` runs from vertex `i` to `i + 1`).
    pub edges: [usize; 3],
    /// Each contact's parameter along its edge, in (0, 1).
    pub parameters: [f64; 3],
}

/// What `best` reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BestReport {
    /// The scenario's name.
    pub scenario: String,
    /// The objective.
    pub objective: Objective,
    /// The friction half-angle, degrees.
    pub half_angle_deg: f64,
    /// The best grasp (`None` when no triple has a force-closure grasp on its grid).
    pub grasp: Option<BestGrasp>,
    /// The objective's value there (ε, the critical half-angle in degrees, or the
    /// regions' `min_fraction`).
    pub value: Option<f64>,
    /// The exact test's verdict at the scenario's friction.
    pub wrench: Option<Verdict>,
    /// ε at the scenario's friction, in its torque frame.
    pub epsilon: Option<f64>,
    /// The exact critical half-angle, degrees.
    pub critical_half_angle_deg: Option<f64>,
    /// The independent contact regions at the scenario's friction (empty when none).
    pub regions: Vec<EdgeInterval>,
    /// Their smallest interval as a fraction of its edge.
    pub min_fraction: Option<f64>,
    /// `p_fc` of the grasp found, when a noise was given (`BestConfig::robustness`).
    pub p_fc: Option<f64>,
    /// Its standard error (0 when exact).
    pub p_fc_se: Option<f64>,
    /// Edge triples searched (with repetition, in any order once).
    pub triples: u64,
    /// Grasps evaluated.
    pub evaluations: u64,
    /// Wall-clock time of the search, seconds.
    pub seconds: f64,
}

impl BestReport {
    /// A readable summary.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "best grasp of {} by {} at half-angle {}°: {} edge triples, {} grasps evaluated in {:.3} s\n",
            self.scenario,
            self.objective.name(),
            self.half_angle_deg,
            self.triples,
            self.evaluations,
            self.seconds
        );
        let Some(g) = &self.grasp else {
            s += "no grasp found: no triple of edges has a grasp the objective can rank\n";
            return s;
        };
        for i in 0..3 {
            s += &format!(
                "  finger {}: ({}, {}) on edge {} at {:.9} of its length\n",
                i + 1,
                g.contacts[i][0],
                g.contacts[i][1],
                g.edges[i],
                g.parameters[i]
            );
        }
        let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| v.to_string());
        s += &format!(
            "  value {}; verdict {}; epsilon {}; critical half-angle {}°; regions min_fraction {}\n",
            opt(self.value),
            self.wrench.map_or("-".to_string(), |v| v.to_string()),
            opt(self.epsilon),
            opt(self.critical_half_angle_deg),
            opt(self.min_fraction)
        );
        if let (Some(p), Some(se)) = (self.p_fc, self.p_fc_se) {
            s += &format!("  p_fc {p} ± {se}\n");
        }
        s
    }
}
