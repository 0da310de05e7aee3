//! `trigrasp best`: the grasp of a polygon that maximises an objective, searched over
//! every triple of edges.

mod report;
mod scenario;
mod search;

use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use trigrasp_core::{
    contact_regions, critical_half_angle_deg, ferrari_canny_with_verdict, wrench_verdict,
    EdgeGrasp, Friction,
};

pub use report::{BestGrasp, BestReport};
use search::{triples, Score, Search, TripleBest};

use crate::evaluate::{edge_intervals, RobustEvaluator, RobustnessConfig};
use crate::input::Scenario;
use crate::output::Progress;
use crate::{Error, Setting};

/// How close to a vertex a contact may be placed, as a fraction of its edge: a contact
/// at a vertex has no normal.
pub const EDGE_MARGIN: f64 = 1e-6;

/// The resolution at which the `critical` objective compares critical half-angles,
/// degrees: closer ones are ties (broken by ε). The roots of the critical angle's cubics
/// are rounded, so a grasp that closes with no friction can come out at 1e-15° beside one
/// at exactly 0°; without this, that rounding, not ε, would rank them.
pub const CRITICAL_RESOLUTION_DEG: f64 = 1e-9;

/// The pattern search's smallest step for the `critical` objective, as a fraction of each
/// edge: each evaluation is a critical-angle computation (microseconds to a fraction of a
/// millisecond), and finer steps move the angle by less than it is computed to.
pub const CRITICAL_TOLERANCE: f64 = 1e-7;

/// The pattern search's smallest step for the `region` and `p_fc` objectives, as a
/// fraction of each edge (`2^-12`): each evaluation certifies regions (about half a
/// millisecond), whose own ends are found to `trigrasp_core::REGION_RESOLUTION`
/// (`2^-17`), or runs N exact tests (`p_fc`, a step function of the contacts).
pub const REGION_TOLERANCE: f64 = 1.0 / 4096.0;

/// What the best grasp maximises.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Ferrari–Canny ε (L1 grip) at the scenario's friction, in its torque frame.
    #[default]
    Epsilon,
    /// The critical friction half-angle, minimised (ties, such as the many grasps that
    /// close with no friction, broken by the larger ε).
    Critical,
    /// `p_fc`, the probability of force closure under placement and friction error
    /// ([`BestConfig::robustness`]; ties, such as the many grasps at 1, broken by ε).
    /// Every candidate is perturbed by the same draws (stream 0 of the scenario's seed),
    /// so that two candidates are compared on common noise, not on sampling luck.
    #[serde(rename = "p_fc")]
    PFc,
    /// The independent contact regions' smallest interval as a fraction of its edge
    /// (`min_fraction`), at the scenario's friction (ties broken by the larger ε).
    Region,
}

impl Objective {
    /// Its name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Objective::Epsilon => "epsilon",
            Objective::Critical => "critical",
            Objective::Region => "region",
            Objective::PFc => "p_fc",
        }
    }
}

/// How the search runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BestConfig {
    /// The objective.
    pub objective: Objective,
    /// Grid points per edge of the first stage (`grid³` grasps per triple).
    pub grid: usize,
    /// Grid points each triple refines, best first.
    pub starts: usize,
    /// The pattern search stops when its step, as a fraction of each edge, is below this.
    pub tolerance: f64,
    /// The noise of the `p_fc` objective (required by it, reported for any objective when
    /// given).
    pub robustness: Option<RobustnessConfig>,
}

impl Default for BestConfig {
    fn default() -> Self {
        Self {
            objective: Objective::Epsilon,
            grid: 8,
            starts: 3,
            tolerance: 1e-9,
            robustness: None,
        }
    }
}

/// The grasp of the scenario's polygon that maximises `config.objective` at `friction`,
/// over every triple of edges (with repetition), with its certificate: the exact verdict,
/// ε, the critical angle and the independent regions.
///
/// ```text
/// for each triple (i ≤ j ≤ k):  grid u ∈ {(m + ½)/G}³  →  the best `starts` points
///                               → pattern search over the 26 directions of {−1, 0, 1}³
///                                 (step 1/2G, halved to `tolerance`)
/// best = the largest score over all triples (ties: the first triple in order)
/// ```
///
/// The search is exhaustive over triples and local within one: the answer is a local
/// optimum of its triple to `tolerance` in each edge parameter, started from the grid's
/// best points, not a proof of the global optimum (ε is not concave in the contacts).
/// Deterministic: no randomness, and the same answer at any thread count. Cost: about
/// `C(n + 2, 3)·(G³ + refinement)` evaluations of the objective.
///
/// Edge cases: contacts stay [`EDGE_MARGIN`] away from the vertices; two contacts at one
/// point are never ranked; when no grid point of any triple is force closure (ε,
/// region), closes at any friction (critical) or has a `p_fc` (p_fc), the report has no
/// grasp. The `p_fc` objective without [`BestConfig::robustness`] is an
/// [`Error::Usage`] naming [`Setting::PlacementSigma`].
///
/// ```
/// use trigrasp::evaluate::{best, BestConfig};
/// let s = trigrasp::input::Scenario::parse(r#"
///     name = "triangle"
///     [object]
///     vertices = [[0, 0], [3, 0], [1.5, 2.598076211353316]]
///     [friction]
///     half_angle_deg = 15
/// "#, "t.toml")?;
/// let r = best(&s, s.friction, &BestConfig::default(), &trigrasp::output::Progress::hidden())?;
/// let g = r.grasp.expect("the triangle has force-closure grasps");
/// // The symmetric optimum: one finger at the middle of each side.
/// assert_eq!(g.edges, [0, 1, 2]);
/// assert!(g.parameters.iter().all(|u| (u - 0.5).abs() < 1e-6), "{:?}", g.parameters);
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn best(
    scenario: &Scenario,
    friction: Friction,
    config: &BestConfig,
    progress: &Progress,
) -> Result<BestReport, Error> {
    let start = Instant::now();
    if config.objective == Objective::PFc && config.robustness.is_none() {
        return Err(Error::usage(
            Setting::PlacementSigma,
            "the p_fc objective needs a placement or friction sigma".into(),
        ));
    }
    let search = Search {
        polygon: &scenario.polygon,
        friction,
        frame: &scenario.torque,
        config: *config,
        robust: config
            .robustness
            .map(|c| RobustEvaluator::new(&scenario.polygon, c, scenario.sampling.seed)),
    };
    let all = triples(scenario.polygon.len());
    let results: Vec<TripleBest> = all
        .par_iter()
        .map(|&t| {
            let r = search.triple(t);
            progress.inc(1);
            r
        })
        .collect();
    let evaluations = results.iter().map(|r| r.1).sum();
    let mut found: Option<(Score, [usize; 3], [f64; 3])> = None;
    for (&edges, (r, _)) in all.iter().zip(&results) {
        if let Some((s, u)) = *r {
            if found.is_none_or(|(b, _, _)| s > b) {
                found = Some((s, edges, u));
            }
        }
    }
    let mut report = BestReport {
        scenario: scenario.name.clone(),
        objective: config.objective,
        half_angle_deg: friction.half_angle_deg(),
        grasp: None,
        value: None,
        wrench: None,
        epsilon: None,
        critical_half_angle_deg: None,
        regions: Vec::new(),
        min_fraction: None,
        p_fc: None,
        p_fc_se: None,
        triples: all.len() as u64,
        evaluations,
        seconds: 0.0,
    };
    if let Some((_, edges, u)) = found {
        certify(&search, &mut report, edges, u);
    }
    report.seconds = start.elapsed().as_secs_f64();
    Ok(report)
}

/// Fills in the best grasp and its certificate.
fn certify(search: &Search, report: &mut BestReport, edges: [usize; 3], u: [f64; 3]) {
    let g = search.grasp(edges, u);
    let verdict = wrench_verdict(&g);
    let epsilon = ferrari_canny_with_verdict(&g, search.frame, verdict).l1;
    let critical = critical_half_angle_deg(&g);
    let eg = EdgeGrasp {
        edges: edges.map(|e| search.polygon.edge(e)),
        grasp: g,
    };
    let regions = contact_regions(&eg).ok();
    if let Some(r) = search.robust.as_ref().and_then(|r| r.evaluate(&g, 0).ok()) {
        report.p_fc = Some(r.p_fc);
        report.p_fc_se = Some(r.se);
    }
    report.grasp = Some(BestGrasp {
        contacts: g.contacts.map(|c| [c.point.x, c.point.y]),
        edges,
        parameters: u,
    });
    report.wrench = Some(verdict);
    report.epsilon = Some(epsilon);
    report.critical_half_angle_deg = critical.is_finite().then_some(critical);
    report.min_fraction = regions.map(|r| r.min_fraction());
    report.value = match search.config.objective {
        Objective::Epsilon => Some(epsilon),
        Objective::Critical => report.critical_half_angle_deg,
        Objective::Region => report.min_fraction,
        Objective::PFc => report.p_fc,
    };
    if let Some(r) = regions {
        report.regions = edge_intervals(search.polygon, edges, &r);
    }
}
