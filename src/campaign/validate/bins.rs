//! One summary entry per grasp, and the breakdown of the disagreements by margin
//! (quantile bins of the exact test's margin).

use serde::{Deserialize, Serialize};
use trigrasp_core::Verdict;

use super::matrix::{CapacityMatrix, WrenchMatrix};
use super::{GraspRecord, Prediction};
use crate::sim::TrialOutcome;

/// How many margin quantile bins the summary has (deciles), fewer when there are fewer
/// grasps.
pub const MARGIN_BINS: usize = 10;

/// One bin of grasps by margin (see [`super::grasp_margin`]): a quantile bin of the
/// force-closure grasps (by the exact test), or all the others together.
#[derive(Clone, Debug, Default, Serialize)]
pub struct MarginBin {
    /// Smallest |margin| in the bin.
    pub lo: f64,
    /// Largest |margin| in the bin.
    pub hi: f64,
    /// Grasps in the bin.
    pub grasps: u64,
    /// Of them, force closure by the exact test.
    pub force_closure: u64,
    /// Grasps where the exact method disagrees with the simulation.
    pub wrench_disagreements: u64,
    /// Grasps where the paper's method disagrees with the simulation.
    pub paper_disagreements: u64,
    /// Simulated trials in the bin.
    pub trials: u64,
    /// Trials whose exact prediction disagrees with the outcome.
    pub trial_disagreements: u64,
    /// `wrench_disagreements / grasps`.
    pub disagreement_rate: f64,
    /// `trial_disagreements / trials`.
    pub trial_disagreement_rate: f64,
    /// Trials in the bin that the capacity does not call borderline.
    pub capacity_trials: u64,
    /// Of them, true disagreements with the capacity.
    pub capacity_disagreements: u64,
}

/// Everything one grasp contributes to the summary: what `validate` journals per grasp
/// (one JSON line in `.trigrasp-run/records.jsonl`) so that a resumed run's summary
/// covers the grasps done before the interruption.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SummaryEntry {
    /// Paper verdict is force closure.
    pub paper_fc: bool,
    /// Exact verdict is force closure.
    pub wrench_fc: bool,
    /// Held under every wrench.
    pub held: bool,
    /// Settled.
    pub settled: bool,
    /// Some trial (or the settle phase) failed with `sim_error`.
    pub sim_error: bool,
    /// Trials that are `sim_error`.
    pub sim_error_trials: u64,
    /// Wrenches (trials, run or not).
    pub wrenches: u64,
    /// Of them, predicted resistible.
    pub resistible: u64,
    /// A finger has clearance at most 0.
    pub clearance_flagged: bool,
    /// The simulated trials' confusion matrix (sim errors left out).
    pub per_wrench: WrenchMatrix,
    /// Simulated trials with an extra contact.
    pub extra_contact_trials: u64,
    /// Held trials with forces outside a cone.
    pub held_outside_cones: u64,
    /// The margin's bits (exact round trip through JSON).
    pub margin_bits: u64,
    /// The paper's verdict disagrees with the simulation.
    pub paper_disagrees: bool,
    /// The exact verdict disagrees with the simulation.
    pub wrench_disagrees: bool,
    /// The capacity's per-trial matrix.
    #[serde(default)]
    pub capacity: CapacityMatrix,
    /// Trials that shifted.
    #[serde(default)]
    pub shifted: u64,
    /// The capacity's per-grasp prediction: `Some(true)` every trial predicted to hold,
    /// `Some(false)` some trial predicted to slip, `None` otherwise.
    #[serde(default)]
    pub capacity_holds: Option<bool>,
    /// Trials counted in the margin bins.
    pub binned_trials: u64,
    /// Of them, disagreeing with their prediction.
    pub trial_disagreements: u64,
    /// With `--regions`, what the grasp's region corners came to (absent without the
    /// flag and for a grasp without regions, so that such records are what they were).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regions: Option<super::CornerCounts>,
}

impl SummaryEntry {
    /// Whether the grasp's run wrote a disagreement file: some trial is a true
    /// disagreement with the capacity's prediction (see
    /// [`super::GraspRecord::capacity_disagreements`]).
    pub fn has_disagreement_file(&self) -> bool {
        self.capacity.disagreements() > 0
    }

    /// The contribution of a finished grasp.
    pub fn of(r: &GraspRecord, band: f64, load: f64) -> Self {
        let mu = r.grasp.friction.mu();
        let mut e = SummaryEntry {
            paper_fc: r.evaluation.paper == Verdict::ForceClosure,
            wrench_fc: r.evaluation.wrench == Verdict::ForceClosure,
            held: r.outcome().held(),
            settled: r.sim.settled,
            sim_error: r.outcome() == TrialOutcome::SimError,
            wrenches: r.wrenches.len() as u64,
            resistible: r.wrenches.iter().filter(|w| w.resistible).count() as u64,
            clearance_flagged: r.sim.fingers.iter().any(|f| f.clearance <= 0.0),
            margin_bits: r.margin.to_bits(),
            paper_disagrees: r.disagrees(r.evaluation.paper),
            wrench_disagrees: r.disagrees(r.evaluation.wrench),
            binned_trials: if r.sim.settled {
                r.sim.trials.len() as u64
            } else {
                0
            },
            trial_disagreements: r.wrench_disagreements() as u64,
            regions: (!r.corners.is_empty())
                .then(|| super::CornerCounts::of(&r.corners, band, load)),
            ..SummaryEntry::default()
        };
        for (w, (o, m)) in r.wrenches.iter().zip(&r.sim.trials) {
            match o {
                TrialOutcome::SimError => e.sim_error_trials += 1,
                TrialOutcome::SlippedSettling => {}
                _ => {
                    e.capacity.add(w.prediction(load, band), o.held());
                    e.shifted += u64::from(*o == TrialOutcome::Shifted);
                    e.per_wrench.add(w.resistible, *o);
                    e.extra_contact_trials += u64::from(m.extra_contacts() > 0);
                    e.held_outside_cones += u64::from(o.held() && !m.in_cones(mu));
                }
            }
        }
        if r.sim.settled && r.sim.error().is_none() {
            let p: Vec<Prediction> = r
                .wrenches
                .iter()
                .map(|w| w.prediction(load, band))
                .collect();
            e.capacity_holds = if p.contains(&Prediction::Slip) {
                Some(false)
            } else if p.iter().all(|&x| x == Prediction::Hold) {
                Some(true)
            } else {
                None
            };
        }
        e
    }
}

/// What a grasp contributes to the margin bins.
#[derive(Clone, Copy, Debug)]
pub(super) struct BinEntry {
    pub(super) margin: f64,
    pub(super) fc: bool,
    pub(super) paper: bool,
    pub(super) wrench: bool,
    pub(super) trials: u64,
    pub(super) trial_disagreements: u64,
    pub(super) capacity: CapacityMatrix,
}

/// `bins` equal-count bins of margin (ties broken by grasp order), lowest first; fewer
/// when there are fewer entries.
pub(super) fn margin_bins(entries: &[BinEntry], bins: usize) -> Vec<MarginBin> {
    if entries.is_empty() {
        return Vec::new();
    }
    let mut order: Vec<usize> = (0..entries.len()).collect();
    order.sort_by(|&a, &b| {
        entries[a]
            .margin
            .total_cmp(&entries[b].margin)
            .then(a.cmp(&b))
    });
    let bins = bins.min(entries.len());
    (0..bins)
        .map(|b| {
            let lo = b * entries.len() / bins;
            let hi = (b + 1) * entries.len() / bins;
            let mut bin = MarginBin {
                lo: entries[order[lo]].margin,
                hi: entries[order[hi - 1]].margin,
                ..MarginBin::default()
            };
            for &i in &order[lo..hi] {
                let e = &entries[i];
                bin.grasps += 1;
                bin.force_closure += u64::from(e.fc);
                bin.wrench_disagreements += u64::from(e.wrench);
                bin.paper_disagreements += u64::from(e.paper);
                bin.trials += e.trials;
                bin.trial_disagreements += e.trial_disagreements;
                bin.capacity_trials += e.capacity.decided();
                bin.capacity_disagreements += e.capacity.disagreements();
            }
            bin.disagreement_rate = bin.wrench_disagreements as f64 / bin.grasps as f64;
            bin.trial_disagreement_rate = if bin.trials == 0 {
                0.0
            } else {
                bin.trial_disagreements as f64 / bin.trials as f64
            };
            bin
        })
        .collect()
}
