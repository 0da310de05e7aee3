//! The calibration summary: how the simulated breaking loads compare with the
//! bounded-force capacity, over the pairs that were measured.

use serde::{Deserialize, Serialize};

use super::bisect::{BISECTION_STEPS, CAP_FACTOR, START_FACTOR};
use super::grasp::{GraspCalibration, PairFlag, SettleStatus};
use super::CalibrateConfig;
use crate::campaign::stats::{quantile, spearman};
use crate::input::Scenario;
use crate::sim::SimConfig;

/// A pair is below the capacity when its breaking load is under this many capacities.
pub const BELOW_CAPACITY: f64 = 0.9;

/// A pair is above the capacity when its breaking load is over this many capacities.
pub const ABOVE_CAPACITY: f64 = 1.1;

/// How many of the lowest ratios the summary lists.
pub const WORST_LISTED: usize = 5;

/// What one pair contributes to the summary and the chart.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairEntry {
    /// Its flag.
    pub flag: PairFlag,
    /// The capacity along its direction, force units.
    pub capacity: f64,
    /// Its breaking load (`ok` and `capped` pairs).
    pub breaking_load: Option<f64>,
    /// Hold trials simulated.
    pub trials: u64,
}

/// What one grasp contributes: `calibrate` journals one per grasp
/// (`.trigrasp-run/records.jsonl`), so that a resumed run's summary and chart cover the
/// grasps done before the interruption.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraspEntry {
    /// The grasp's id.
    pub id: String,
    /// Its settle phase.
    pub status: SettleStatus,
    /// Its directions, in order.
    pub pairs: Vec<PairEntry>,
}

impl GraspEntry {
    /// The contribution of a calibrated grasp.
    pub fn of(g: &GraspCalibration) -> Self {
        Self {
            id: g.id.clone(),
            status: g.status,
            pairs: g
                .pairs
                .iter()
                .map(|p| PairEntry {
                    flag: p.flag,
                    capacity: p.wrench.capacity,
                    breaking_load: p.breaking_load(),
                    trials: p.trials(),
                })
                .collect(),
        }
    }
}

/// One of the lowest breaking-load ratios.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorstPair {
    /// The grasp's id.
    pub grasp: String,
    /// The direction's index (validate's trial number).
    pub direction: usize,
    /// Breaking load over capacity.
    pub ratio: f64,
    /// The capacity over `F`.
    pub capacity_over_f: f64,
}

/// The search's settings, as run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BisectionSettings {
    /// The first upper end, in capacities.
    pub start: f64,
    /// The largest load tried, in capacities.
    pub cap: f64,
    /// Bisection steps.
    pub steps: u32,
    /// The breaking load's largest error, in capacities, below `2·start` capacities
    /// (twice that up to the cap), for a grip whose holding is monotone in the load.
    pub ratio_precision: f64,
}

/// Timing of the run (not reproducible; never in the files).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CalibrateTiming {
    /// Wall time of this invocation, s.
    pub elapsed_s: f64,
    /// Hold trials simulated by this invocation (a resumed run counts only its own).
    pub trials: u64,
    /// `trials / elapsed_s`.
    pub trials_per_s: f64,
}

/// What `calibrate` reports; `--json` prints it as one object. Ratios are breaking load
/// over capacity, over the counted pairs (`ok` and `capped`); NaN (JSON `null`) when
/// there are none.
#[derive(Clone, Debug, Serialize)]
pub struct CalibrateSummary {
    /// The scenario's name.
    pub scenario: String,
    /// Force-closure grasps calibrated.
    pub grasps: u64,
    /// Force-closure grasps asked for (`--grasps`): more than `grasps` when the scenario
    /// has fewer.
    pub grasps_requested: u64,
    /// Grasps looked at to find them (explicit or sampled, force closure or not).
    pub grasps_drawn: u64,
    /// Directions per grasp.
    pub directions: usize,
    /// The seed.
    pub seed: u64,
    /// The friction half-angle, degrees.
    pub half_angle_deg: f64,
    /// The fingers' force limit `F` (force units).
    pub force_limit: f64,
    /// Pairs in the statistics (`ok` and `capped`).
    pub pairs: u64,
    /// Pairs in all (`grasps × directions`).
    pub rows: u64,
    /// Counted pairs whose breaking load is the cap.
    pub capped: u64,
    /// Grasps that did not settle (their pairs are left out).
    pub unsettled_grasps: u64,
    /// Grasps whose settle phase failed (their pairs are left out).
    pub sim_error_grasps: u64,
    /// Pairs of settled grasps whose search failed (`sim_error`, left out).
    pub sim_error_pairs: u64,
    /// Pairs without a positive capacity (left out).
    pub no_capacity_pairs: u64,
    /// Spearman's rank correlation of breaking load with capacity (ties averaged).
    pub spearman: f64,
    /// The median ratio.
    pub median_ratio: f64,
    /// The ratio's first quartile.
    pub ratio_q1: f64,
    /// The ratio's third quartile.
    pub ratio_q3: f64,
    /// The smallest ratio.
    pub ratio_min: f64,
    /// The largest ratio.
    pub ratio_max: f64,
    /// Pairs whose ratio is below [`BELOW_CAPACITY`].
    pub below_capacity: u64,
    /// `below_capacity / pairs`.
    pub below_capacity_fraction: f64,
    /// Pairs whose ratio is above [`ABOVE_CAPACITY`].
    pub above_capacity: u64,
    /// `above_capacity / pairs`.
    pub above_capacity_fraction: f64,
    /// The lowest ratios, lowest first (at most [`WORST_LISTED`]).
    pub worst: Vec<WorstPair>,
    /// The search's settings.
    pub bisection: BisectionSettings,
    /// The physics used.
    pub simulation: SimConfig,
    /// Timing.
    pub timing: CalibrateTiming,
    #[serde(skip)]
    entries: Vec<GraspEntry>,
}

impl CalibrateSummary {
    pub(crate) fn new(
        scenario: &Scenario,
        config: &CalibrateConfig,
        force_limit: f64,
        drawn: u64,
    ) -> Self {
        Self {
            scenario: scenario.name.clone(),
            grasps: 0,
            grasps_requested: config.grasps,
            grasps_drawn: drawn,
            directions: config.directions,
            seed: config.seed,
            half_angle_deg: scenario.friction.half_angle_deg(),
            force_limit,
            pairs: 0,
            rows: 0,
            capped: 0,
            unsettled_grasps: 0,
            sim_error_grasps: 0,
            sim_error_pairs: 0,
            no_capacity_pairs: 0,
            spearman: f64::NAN,
            median_ratio: f64::NAN,
            ratio_q1: f64::NAN,
            ratio_q3: f64::NAN,
            ratio_min: f64::NAN,
            ratio_max: f64::NAN,
            below_capacity: 0,
            below_capacity_fraction: f64::NAN,
            above_capacity: 0,
            above_capacity_fraction: f64::NAN,
            worst: Vec::new(),
            bisection: BisectionSettings {
                start: START_FACTOR,
                cap: CAP_FACTOR,
                steps: BISECTION_STEPS,
                ratio_precision: START_FACTOR / f64::from(1u32 << (BISECTION_STEPS + 1)),
            },
            simulation: config.sim.clone(),
            timing: CalibrateTiming::default(),
            entries: Vec::new(),
        }
    }

    /// Adds one grasp (finished now, or read back from the journal).
    pub(crate) fn add(&mut self, e: GraspEntry) {
        self.grasps += 1;
        self.rows += e.pairs.len() as u64;
        match e.status {
            SettleStatus::Settled => {}
            SettleStatus::Unsettled => self.unsettled_grasps += 1,
            SettleStatus::SimError => self.sim_error_grasps += 1,
        }
        for p in &e.pairs {
            match p.flag {
                PairFlag::Ok => self.pairs += 1,
                PairFlag::Capped => {
                    self.pairs += 1;
                    self.capped += 1;
                }
                PairFlag::SimError if e.status == SettleStatus::Settled => {
                    self.sim_error_pairs += 1
                }
                PairFlag::NoCapacity => self.no_capacity_pairs += 1,
                PairFlag::SimError | PairFlag::Unsettled => {}
            }
        }
        self.entries.push(e);
    }

    /// The counted pairs as `(capacity, breaking load, capped)`, in grasp then direction
    /// order: what the chart plots.
    pub fn points(&self) -> Vec<(f64, f64, bool)> {
        self.counted()
            .map(|(_, _, p, b)| (p.capacity, b, p.flag == PairFlag::Capped))
            .collect()
    }

    fn counted(&self) -> impl Iterator<Item = (&str, usize, &PairEntry, f64)> {
        self.entries.iter().flat_map(|e| {
            e.pairs.iter().enumerate().filter_map(|(k, p)| {
                let b = p.breaking_load.filter(|_| p.flag.counted())?;
                Some((e.id.as_str(), k, p, b))
            })
        })
    }

    /// Computes the statistics once every grasp is in.
    pub(crate) fn finish(&mut self, elapsed_s: f64, trials: u64) {
        let pairs: Vec<(String, usize, f64, f64)> = self
            .counted()
            .map(|(id, k, p, b)| (id.to_string(), k, p.capacity, b))
            .collect();
        let caps: Vec<f64> = pairs.iter().map(|p| p.2).collect();
        let breaks: Vec<f64> = pairs.iter().map(|p| p.3).collect();
        self.spearman = spearman(&caps, &breaks);
        let mut ratios: Vec<f64> = pairs.iter().map(|p| p.3 / p.2).collect();
        let n = ratios.len() as f64;
        self.below_capacity = ratios.iter().filter(|&&r| r < BELOW_CAPACITY).count() as u64;
        self.above_capacity = ratios.iter().filter(|&&r| r > ABOVE_CAPACITY).count() as u64;
        self.below_capacity_fraction = self.below_capacity as f64 / n;
        self.above_capacity_fraction = self.above_capacity as f64 / n;
        let mut worst: Vec<WorstPair> = pairs
            .iter()
            .map(|(id, k, c, b)| WorstPair {
                grasp: id.clone(),
                direction: *k,
                ratio: b / c,
                capacity_over_f: c / self.force_limit,
            })
            .collect();
        // Stable: equal ratios keep grasp then direction order.
        worst.sort_by(|a, b| a.ratio.total_cmp(&b.ratio));
        worst.truncate(WORST_LISTED);
        self.worst = worst;
        ratios.sort_by(f64::total_cmp);
        self.median_ratio = quantile(&ratios, 0.5);
        self.ratio_q1 = quantile(&ratios, 0.25);
        self.ratio_q3 = quantile(&ratios, 0.75);
        self.ratio_min = ratios.first().copied().unwrap_or(f64::NAN);
        self.ratio_max = ratios.last().copied().unwrap_or(f64::NAN);
        self.timing = CalibrateTiming {
            elapsed_s,
            trials,
            trials_per_s: trials as f64 / elapsed_s.max(1e-9),
        };
    }

    /// The summary as a few lines of text.
    pub fn to_text(&self) -> String {
        let b = &self.bisection;
        let mut s = format!(
            "{}: {} force-closure grasps x {} directions (seed {}, {} grasps drawn, half-angle {}°), {} of {} pairs measured\n",
            self.scenario, self.grasps, self.directions, self.seed, self.grasps_drawn,
            self.half_angle_deg, self.pairs, self.rows
        );
        s += &format!(
            "  breaking load / capacity: median {:.4}, quartiles {:.4} .. {:.4}, range {:.4} .. {:.4}; Spearman {:.4}\n",
            self.median_ratio, self.ratio_q1, self.ratio_q3, self.ratio_min, self.ratio_max, self.spearman
        );
        s += &format!(
            "  below {BELOW_CAPACITY} x capacity: {} ({:.4}); above {ABOVE_CAPACITY} x: {} ({:.4}); capped at {} x: {}\n",
            self.below_capacity, self.below_capacity_fraction, self.above_capacity,
            self.above_capacity_fraction, b.cap, self.capped
        );
        s += &format!(
            "  left out: {} unsettled grasps, {} sim_error grasps, {} sim_error pairs, {} pairs without capacity\n",
            self.unsettled_grasps, self.sim_error_grasps, self.sim_error_pairs, self.no_capacity_pairs
        );
        if !self.worst.is_empty() {
            let w: Vec<String> = self
                .worst
                .iter()
                .map(|w| format!("grasp {} dir {}: {:.4}", w.grasp, w.direction, w.ratio))
                .collect();
            s += &format!("  lowest ratios: {}\n", w.join("; "));
        }
        s += &format!(
            "  bisection from [0, {}c], doubled up to {}c, {} steps (ratio within {}); {} trials in {:.1} s ({:.0} trials/s)\n",
            b.start, b.cap, b.steps, b.ratio_precision, self.timing.trials,
            self.timing.elapsed_s, self.timing.trials_per_s
        );
        s
    }
}

#[cfg(test)]
mod tests;
