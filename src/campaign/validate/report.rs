//! The validation summary: what was simulated, each method's matrices and rates, the
//! timing; built grasp by grasp.

use serde::Serialize;

use super::bins::{margin_bins, BinEntry, MarginBin, SummaryEntry, MARGIN_BINS};
use super::matrix::{CapacityReport, MethodReport, SettlingReport, WrenchMatrix};
use super::{GraspRecord, ValidateConfig};
use crate::campaign::GateReport;
use crate::input::Scenario;
use crate::sim::SimConfig;

/// Timing of the run (not reproducible; never in the CSVs).
#[derive(Clone, Debug, Default, Serialize)]
pub struct Timing {
    /// Wall time of the simulation, s.
    pub elapsed_s: f64,
    /// All trials per second (those decided by a failed settle included).
    pub trials_per_s: f64,
    /// Simulated hold trials per second.
    pub simulated_trials_per_s: f64,
}

/// What `validate` reports; `--json` prints it as one object.
#[derive(Clone, Debug, Serialize)]
pub struct ValidateSummary {
    /// The scenario's name.
    pub scenario: String,
    /// Grasps validated.
    pub grasps: u64,
    /// Random wrenches per grasp (plus one escape wrench per grasp that is not force
    /// closure by the exact test).
    pub wrenches_per_grasp: usize,
    /// The seed.
    pub seed: u64,
    /// The friction half-angle, degrees.
    pub half_angle_deg: f64,
    /// The physics used.
    pub simulation: SimConfig,
    /// Trials in all.
    pub trials: u64,
    /// Trials actually simulated (the others were decided by a failed settle).
    pub simulated_trials: u64,
    /// Grasps that slipped while settling, and their unrun trials.
    pub slipped_settling: SettlingReport,
    /// Grasps with a finger whose clearance is at most 0 (an extra contact is possible).
    pub clearance_flagged_grasps: u64,
    /// Trials in which the solver made an extra contact.
    pub extra_contact_trials: u64,
    /// Held trials whose read-back forces were outside a friction cone.
    pub held_outside_cones: u64,
    /// Grasps whose simulation failed (`sim_error`): left out of the confusion matrices.
    pub sim_error_grasps: u64,
    /// Trials that failed (`sim_error`): left out of the per-wrench matrix.
    pub sim_error_trials: u64,
    /// Both methods against the simulation.
    pub methods: Methods,
    /// The exact per-wrench prediction against the trials.
    pub per_wrench: WrenchMatrix,
    /// The exact method's per-grasp disagreement rate.
    pub disagreement_rate: f64,
    /// The exact per-wrench disagreement rate.
    pub wrench_disagreement_rate: f64,
    /// The force-closure grasps (exact test) in equal-count quantile bins of ε, the
    /// Ferrari–Canny measure (L1) in the simulation's wrench metric — torques about the
    /// area centroid divided by `ρ` (see [`super::grasp_margin`]) — deciles, lowest
    /// first.
    pub by_margin: Vec<MarginBin>,
    /// The grasps that are not force closure, as one bin (their margin is ≤ 0).
    pub nonfc: MarginBin,
    /// Disagreeing grasps written as scenarios.
    pub disagreement_files: u64,
    /// Timing.
    pub timing: Timing,
    /// The convergence check, with `--convergence`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub convergence: Option<super::Convergence>,
    /// With `--regions`: the corners of the force-closure grasps' independent contact
    /// regions, simulated, under the capacity's prediction.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub regions: Option<super::RegionsSummary>,
    /// The gate's result, when the scenario has validate keys in `[expect]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expect: Option<GateReport>,
    #[serde(skip)]
    entries: Vec<BinEntry>,
}

/// The two methods.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Methods {
    /// Li, Jin & Liu.
    pub paper: MethodReport,
    /// The exact wrench test.
    pub wrench: MethodReport,
    /// The bounded-force capacity (per-finger limit, the simulation's grip).
    pub capacity: CapacityReport,
}

impl ValidateSummary {
    pub(crate) fn new(scenario: &Scenario, config: &ValidateConfig) -> Self {
        Self {
            scenario: scenario.name.clone(),
            grasps: 0,
            wrenches_per_grasp: config.wrenches,
            seed: config.seed,
            half_angle_deg: scenario.friction.half_angle_deg(),
            simulation: config.sim.clone(),
            trials: 0,
            simulated_trials: 0,
            slipped_settling: SettlingReport::default(),
            clearance_flagged_grasps: 0,
            extra_contact_trials: 0,
            held_outside_cones: 0,
            sim_error_grasps: 0,
            sim_error_trials: 0,
            methods: Methods {
                capacity: CapacityReport {
                    band: config.band,
                    ..CapacityReport::default()
                },
                ..Methods::default()
            },
            per_wrench: WrenchMatrix::default(),
            disagreement_rate: 0.0,
            wrench_disagreement_rate: 0.0,
            by_margin: Vec::new(),
            nonfc: MarginBin::default(),
            disagreement_files: 0,
            timing: Timing::default(),
            convergence: None,
            regions: config.regions.then(super::RegionsSummary::default),
            expect: None,
            entries: Vec::new(),
        }
    }

    pub(super) fn add(&mut self, r: &GraspRecord) {
        self.add_entry(&SummaryEntry::of(
            r,
            self.methods.capacity.band,
            self.simulation.load_ratio * r.sim.force_limit,
        ));
    }

    /// Adds one grasp's contribution (from a finished grasp, or replayed from the journal
    /// of a resumed run).
    pub(crate) fn add_entry(&mut self, e: &SummaryEntry) {
        self.grasps += 1;
        if e.sim_error {
            self.sim_error_grasps += 1;
        } else {
            self.methods.paper.per_grasp.add(e.paper_fc, e.held);
            self.methods.wrench.per_grasp.add(e.wrench_fc, e.held);
        }
        self.sim_error_trials += e.sim_error_trials;
        let c = &mut self.methods.capacity;
        c.per_trial.merge(&e.capacity);
        c.shifted += e.shifted;
        if let Some(h) = e.capacity_holds {
            c.per_grasp.add(h, e.held);
        }
        if !e.settled && !e.sim_error {
            let s = &mut self.slipped_settling;
            s.grasps += 1;
            s.force_closure += u64::from(e.wrench_fc);
            s.trials += e.wrenches;
            s.resistible += e.resistible;
        }
        self.clearance_flagged_grasps += u64::from(e.clearance_flagged);
        self.trials += e.wrenches;
        let w = &mut self.per_wrench;
        w.resistible_held += e.per_wrench.resistible_held;
        w.resistible_slipped += e.per_wrench.resistible_slipped;
        w.unresistible_held += e.per_wrench.unresistible_held;
        w.unresistible_slipped += e.per_wrench.unresistible_slipped;
        self.simulated_trials += e.per_wrench.trials();
        self.extra_contact_trials += e.extra_contact_trials;
        self.held_outside_cones += e.held_outside_cones;
        if let (Some(s), Some(c)) = (&mut self.regions, &e.regions) {
            s.counts.add(c);
        }
        if !e.sim_error {
            self.entries.push(BinEntry {
                margin: f64::from_bits(e.margin_bits),
                fc: e.wrench_fc,
                paper: e.paper_disagrees,
                wrench: e.wrench_disagrees,
                trials: e.binned_trials,
                trial_disagreements: e.trial_disagreements,
                capacity: e.capacity,
            });
        }
    }

    pub(crate) fn finish(&mut self, elapsed_s: f64) {
        let rate = |n: u64, d: u64| if d == 0 { 0.0 } else { n as f64 / d as f64 };
        for m in [&mut self.methods.paper, &mut self.methods.wrench] {
            m.disagreements = m.per_grasp.disagreements();
            m.disagreement_rate = rate(m.disagreements, self.grasps);
        }
        self.disagreement_rate = self.methods.wrench.disagreement_rate;
        let c = &mut self.methods.capacity;
        c.disagreement_rate = rate(c.per_trial.disagreements(), c.per_trial.decided());
        c.disagreements = c.per_grasp.disagreements();
        let g = &c.per_grasp;
        c.per_grasp_disagreement_rate = rate(
            c.disagreements,
            g.fc_held + g.fc_slipped + g.nonfc_held + g.nonfc_slipped,
        );
        self.wrench_disagreement_rate =
            rate(self.per_wrench.disagreements(), self.per_wrench.trials());
        if let Some(s) = &mut self.regions {
            *s = super::RegionsSummary::of(s.counts);
        }
        let (fc, other): (Vec<BinEntry>, Vec<BinEntry>) = self.entries.iter().partition(|e| e.fc);
        self.by_margin = margin_bins(&fc, MARGIN_BINS);
        self.nonfc = margin_bins(&other, 1).pop().unwrap_or_default();
        self.timing = Timing {
            elapsed_s,
            trials_per_s: self.trials as f64 / elapsed_s.max(1e-9),
            simulated_trials_per_s: self.simulated_trials as f64 / elapsed_s.max(1e-9),
        };
    }
}
