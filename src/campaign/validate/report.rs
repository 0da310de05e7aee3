//! The validation summary: confusion matrices, disagreement rates, the breakdown by
//! margin, and the `[expect]` gate.

use serde::{Deserialize, Serialize};
use trigrasp_core::Verdict;

use super::{GraspRecord, Prediction, ValidateConfig};
use crate::sim::{SimConfig, TrialOutcome};
use crate::{campaign::GateCheck, campaign::GateReport, input::Scenario};

/// How many margin quantile bins the summary has (deciles), fewer when there are fewer
/// grasps.
pub const MARGIN_BINS: usize = 10;

/// A method's per-grasp confusion matrix against the simulation (a grasp is "held" when
/// it held under every wrench; marginal verdicts count as not force closure).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct GraspMatrix {
    /// Force closure, held.
    pub fc_held: u64,
    /// Force closure, slipped (under a load or while settling).
    pub fc_slipped: u64,
    /// Not force closure, held.
    pub nonfc_held: u64,
    /// Not force closure, slipped.
    pub nonfc_slipped: u64,
}

impl GraspMatrix {
    fn add(&mut self, fc: bool, held: bool) {
        match (fc, held) {
            (true, true) => self.fc_held += 1,
            (true, false) => self.fc_slipped += 1,
            (false, true) => self.nonfc_held += 1,
            (false, false) => self.nonfc_slipped += 1,
        }
    }

    /// `fc_slipped + nonfc_held`.
    pub fn disagreements(&self) -> u64 {
        self.fc_slipped + self.nonfc_held
    }
}

/// The per-wrench confusion matrix of the exact prediction (resistible ⇔ −w in the cone
/// of the primitive wrenches) against the simulated trials: those of grasps that settled.
/// A grasp that slips while settling never gets a load; its trials are counted apart
/// (`SettlingReport`, the summary's `slipped_settling`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct WrenchMatrix {
    /// Predicted resistible, held.
    pub resistible_held: u64,
    /// Predicted resistible, slipped.
    pub resistible_slipped: u64,
    /// Predicted unresistible, held.
    pub unresistible_held: u64,
    /// Predicted unresistible, slipped.
    pub unresistible_slipped: u64,
}

impl WrenchMatrix {
    fn add(&mut self, resistible: bool, outcome: TrialOutcome) {
        match (resistible, outcome.held()) {
            (true, true) => self.resistible_held += 1,
            (true, false) => self.resistible_slipped += 1,
            (false, true) => self.unresistible_held += 1,
            (false, false) => self.unresistible_slipped += 1,
        }
    }

    /// All trials.
    pub fn trials(&self) -> u64 {
        self.resistible_held
            + self.resistible_slipped
            + self.unresistible_held
            + self.unresistible_slipped
    }

    /// `resistible_slipped + unresistible_held`.
    pub fn disagreements(&self) -> u64 {
        self.resistible_slipped + self.unresistible_held
    }
}

/// The per-trial confusion matrix of the bounded-force capacity's prediction
/// ([`Prediction`]) against the simulated trials (those of grasps that settled; a
/// `shifted` trial counts as held).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CapacityMatrix {
    /// Predicted to hold, held.
    pub hold_held: u64,
    /// Predicted to hold, slipped: a true disagreement.
    pub hold_slipped: u64,
    /// Predicted to slip, held: a true disagreement.
    pub slip_held: u64,
    /// Predicted to slip, slipped.
    pub slip_slipped: u64,
    /// Within the band around the capacity: either outcome is expected.
    pub borderline: u64,
}

impl CapacityMatrix {
    fn add(&mut self, p: Prediction, held: bool) {
        match (p, held) {
            (Prediction::Hold, true) => self.hold_held += 1,
            (Prediction::Hold, false) => self.hold_slipped += 1,
            (Prediction::Slip, true) => self.slip_held += 1,
            (Prediction::Slip, false) => self.slip_slipped += 1,
            (Prediction::Borderline, _) => self.borderline += 1,
        }
    }

    fn merge(&mut self, o: &CapacityMatrix) {
        self.hold_held += o.hold_held;
        self.hold_slipped += o.hold_slipped;
        self.slip_held += o.slip_held;
        self.slip_slipped += o.slip_slipped;
        self.borderline += o.borderline;
    }

    /// `hold_slipped + slip_held`.
    pub fn disagreements(&self) -> u64 {
        self.hold_slipped + self.slip_held
    }

    /// The trials that are not borderline.
    pub fn decided(&self) -> u64 {
        self.hold_held + self.hold_slipped + self.slip_held + self.slip_slipped
    }
}

/// The bounded-force capacity against the simulation: the prediction that compares like
/// with like (a finite grip against a finite grip).
#[derive(Clone, Debug, Default, Serialize)]
pub struct CapacityReport {
    /// The relative band around the capacity whose trials are borderline.
    pub band: f64,
    /// Per-trial confusion matrix.
    pub per_trial: CapacityMatrix,
    /// `(hold_slipped + slip_held) / (hold_held + hold_slipped + slip_held +
    /// slip_slipped)`.
    pub disagreement_rate: f64,
    /// Trials that held only after shifting (counted as held in `per_trial`).
    pub shifted: u64,
    /// Per-grasp confusion matrix: a grasp is predicted to hold ("fc" here) when every
    /// trial is predicted to hold, to slip when some trial is predicted to slip; grasps
    /// with a borderline trial and none predicted to slip are left out.
    pub per_grasp: GraspMatrix,
    /// `fc_slipped + nonfc_held` of `per_grasp`.
    pub disagreements: u64,
    /// `disagreements` over the grasps in `per_grasp`.
    pub per_grasp_disagreement_rate: f64,
}

/// The grasps that slipped while settling (the squeeze alone pushed them out), with the
/// trials that were therefore never run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct SettlingReport {
    /// Grasps that slipped while settling.
    pub grasps: u64,
    /// Of them, force closure by the exact test.
    pub force_closure: u64,
    /// Their trials, never run.
    pub trials: u64,
    /// Of those, predicted resistible.
    pub resistible: u64,
}

/// One analytic method against the simulation.
#[derive(Clone, Debug, Default, Serialize)]
pub struct MethodReport {
    /// Per-grasp confusion matrix.
    pub per_grasp: GraspMatrix,
    /// `fc_slipped + nonfc_held`.
    pub disagreements: u64,
    /// `disagreements / grasps`.
    pub disagreement_rate: f64,
}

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
struct BinEntry {
    margin: f64,
    fc: bool,
    paper: bool,
    wrench: bool,
    trials: u64,
    trial_disagreements: u64,
    capacity: CapacityMatrix,
}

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
        let (fc, other): (Vec<BinEntry>, Vec<BinEntry>) = self.entries.iter().partition(|e| e.fc);
        self.by_margin = margin_bins(&fc, MARGIN_BINS);
        self.nonfc = margin_bins(&other, 1).pop().unwrap_or_default();
        self.timing = Timing {
            elapsed_s,
            trials_per_s: self.trials as f64 / elapsed_s.max(1e-9),
            simulated_trials_per_s: self.simulated_trials as f64 / elapsed_s.max(1e-9),
        };
    }

    /// A few readable lines.
    pub fn to_text(&self) -> String {
        let g = |m: &MethodReport| {
            let p = &m.per_grasp;
            format!(
                "fc held {} / fc slipped {} / nonfc held {} / nonfc slipped {}  (disagreement {:.4})",
                p.fc_held, p.fc_slipped, p.nonfc_held, p.nonfc_slipped, m.disagreement_rate
            )
        };
        let w = &self.per_wrench;
        let mut s = format!(
            "{}: {} grasps x {} wrenches (+ escapes), seed {}, half-angle {}°, load ratio {}\n",
            self.scenario,
            self.grasps,
            self.wrenches_per_grasp,
            self.seed,
            crate::output::short(self.half_angle_deg),
            crate::output::short(self.simulation.load_ratio)
        );
        s += &format!("  paper  per grasp: {}\n", g(&self.methods.paper));
        s += &format!("  wrench per grasp: {}\n", g(&self.methods.wrench));
        let c = &self.methods.capacity;
        let t = &c.per_trial;
        s += &format!(
            "  capacity per trial (band {}): hold held {} / hold slipped {} / slip held {} / slip slipped {} / borderline {}  (disagreement {:.4}; {} shifted)\n",
            c.band, t.hold_held, t.hold_slipped, t.slip_held, t.slip_slipped, t.borderline, c.disagreement_rate, c.shifted
        );
        s += &format!(
            "  per wrench (settled grasps): resistible held {} / slipped {}; unresistible held {} / slipped {}  (disagreement {:.4})\n",
            w.resistible_held,
            w.resistible_slipped,
            w.unresistible_held,
            w.unresistible_slipped,
            self.wrench_disagreement_rate,
        );
        if self.sim_error_grasps > 0 {
            s += &format!(
                "  sim_error: {} grasps, {} trials (left out of the matrices)\n",
                self.sim_error_grasps, self.sim_error_trials
            );
        }
        s += &format!(
            "  slipped settling: {} grasps ({} force closure), {} trials not run\n",
            self.slipped_settling.grasps,
            self.slipped_settling.force_closure,
            self.slipped_settling.trials
        );
        s += "  force closure by decile of epsilon (torque/rho) [lo..hi: capacity disagreements/decided trials; wrench: disagreeing grasps/grasps]:\n   ";
        for b in &self.by_margin {
            s += &format!(
                " [{:.3}..{:.3}: {}/{}; {}/{}]",
                b.lo,
                b.hi,
                b.capacity_disagreements,
                b.capacity_trials,
                b.wrench_disagreements,
                b.grasps
            );
        }
        s += &format!(
            "\n  not force closure: {}/{} grasps disagree, {}/{} trials",
            self.nonfc.wrench_disagreements,
            self.nonfc.grasps,
            self.nonfc.trial_disagreements,
            self.nonfc.trials
        );
        s += &format!(
            "\n  {} trials ({} simulated) in {:.2} s: {:.0} trials/s, {:.0} simulated/s\n",
            self.trials,
            self.simulated_trials,
            self.timing.elapsed_s,
            self.timing.trials_per_s,
            self.timing.simulated_trials_per_s
        );
        if let Some(c) = &self.convergence {
            s += &format!(
                "  convergence (first {} grasps at dt {:.6} s, {} substeps): {} of {} trials flip ({:.4}); of those not borderline {} of {} ({:.4}); {} grasps settle differently\n",
                c.grasps, c.dt, c.substeps, c.flips, c.trials, c.flip_rate, c.decided_flips, c.decided_trials, c.decided_flip_rate, c.settle_flips
            );
        }
        if let Some(e) = &self.expect {
            s += &e.to_text();
        }
        s
    }
}

/// `bins` equal-count bins of margin (ties broken by grasp order), lowest first; fewer
/// when there are fewer entries.
fn margin_bins(entries: &[BinEntry], bins: usize) -> Vec<MarginBin> {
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

/// Checks the summary against the validate keys of `[expect]`
/// (`max_disagreement_rate`, `max_wrench_disagreement_rate`,
/// `max_capacity_disagreement_rate`); `None` when none is set.
pub fn check_validate_expect(
    expect: &crate::input::Expect,
    s: &ValidateSummary,
) -> Option<GateReport> {
    let mut checks = Vec::new();
    for (key, bound, value) in [
        (
            "max_disagreement_rate",
            expect.max_disagreement_rate,
            s.disagreement_rate,
        ),
        (
            "max_wrench_disagreement_rate",
            expect.max_wrench_disagreement_rate,
            s.wrench_disagreement_rate,
        ),
        (
            "max_capacity_disagreement_rate",
            expect.max_capacity_disagreement_rate,
            s.methods.capacity.disagreement_rate,
        ),
    ] {
        if let Some(max) = bound {
            checks.push(GateCheck {
                key: key.into(),
                bound: format!("<= {max}"),
                value,
                passed: value <= max,
            });
        }
    }
    if checks.is_empty() {
        return None;
    }
    Some(GateReport {
        passed: checks.iter().all(|c| c.passed),
        checks,
    })
}
