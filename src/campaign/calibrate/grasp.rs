//! One grasp's calibration: settled once, then the breaking load along each of its
//! directions.

use nalgebra::Vector3;
use rapier2d_f64::prelude::PhysicsPipeline;
use serde::{Deserialize, Serialize};
use trigrasp_core::{Grasp, Polygon};

use super::bisect::{bisect, Bisection, BisectionEnd};
use crate::sim::{catch_trial, hold_load, settled, FaultKind, Motion, SimConfig, TrialOutcome};
use crate::{
    campaign::validate::plan_wrenches, campaign::validate::PlannedWrench,
    campaign::validate::WrenchPlan,
};

/// What became of one (grasp, direction) pair: the `flag` column of `calibration.csv`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PairFlag {
    /// The breaking load was bracketed and bisected.
    Ok,
    /// The load [`super::CAP_FACTOR`] × capacity held: the breaking load is reported as
    /// that (a lower bound). Counted in the statistics.
    Capped,
    /// The grasp did not settle (it slipped under the squeeze alone): no trial was run.
    Unsettled,
    /// The simulation failed (while settling, or in a trial): see the `error` column.
    SimError,
    /// The capacity along the direction is not positive and finite: nothing to compare.
    NoCapacity,
}

impl PairFlag {
    /// The word in `calibration.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            PairFlag::Ok => "ok",
            PairFlag::Capped => "capped",
            PairFlag::Unsettled => "unsettled",
            PairFlag::SimError => "sim_error",
            PairFlag::NoCapacity => "no_capacity",
        }
    }

    /// Whether the pair is in the statistics (`ok` and `capped`).
    pub fn counted(self) -> bool {
        matches!(self, PairFlag::Ok | PairFlag::Capped)
    }
}

/// How a grasp's settle phase went.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SettleStatus {
    /// It settled: its directions were bisected.
    Settled,
    /// It slipped while settling.
    Unsettled,
    /// Building or settling the world failed.
    SimError,
}

/// One direction of a calibrated grasp.
#[derive(Clone, Debug)]
pub struct PairRecord {
    /// Validate's planned wrench (direction and capacity).
    pub wrench: PlannedWrench,
    /// The search, `None` when it was not run (the grasp did not settle, or no capacity).
    pub bisection: Option<Bisection>,
    /// What became of it.
    pub flag: PairFlag,
    /// Why it failed, when it did (empty otherwise).
    pub error: String,
}

impl PairRecord {
    /// A direction that was not bisected: why (`flag`, `error`).
    pub(super) fn skipped(wrench: PlannedWrench, flag: PairFlag, error: String) -> Self {
        Self {
            wrench,
            bisection: None,
            flag,
            error,
        }
    }

    /// A direction of a settled grasp that is not [`bisectable`]: `no_capacity`, with its
    /// capacity as the reason.
    pub(super) fn no_capacity(wrench: PlannedWrench) -> Self {
        let error = format!("capacity {}", wrench.capacity);
        Self::skipped(wrench, PairFlag::NoCapacity, error)
    }

    /// A direction's record from its bisection: `ok`, `capped`, or `sim_error` with the
    /// failed trial's reason.
    pub(super) fn bisected(wrench: PlannedWrench, b: Bisection) -> Self {
        let (flag, error) = match &b.end {
            BisectionEnd::Bracketed => (PairFlag::Ok, String::new()),
            BisectionEnd::Capped => (PairFlag::Capped, String::new()),
            BisectionEnd::Failed(e) => (PairFlag::SimError, e.clone()),
        };
        Self {
            wrench,
            bisection: Some(b),
            flag,
            error,
        }
    }

    /// The breaking load (`ok` and `capped` pairs only).
    pub fn breaking_load(&self) -> Option<f64> {
        if !self.flag.counted() {
            return None;
        }
        self.bisection.as_ref().and_then(Bisection::breaking_load)
    }

    /// Hold trials simulated for this pair.
    pub fn trials(&self) -> u64 {
        self.bisection.as_ref().map_or(0, |b| b.steps.len() as u64)
    }
}

/// One calibrated grasp.
#[derive(Clone, Debug)]
pub struct GraspCalibration {
    /// Its id: the explicit id, or the sample index.
    pub id: String,
    /// The grasp.
    pub grasp: Grasp,
    /// Its settle phase.
    pub status: SettleStatus,
    /// One per direction, in order.
    pub pairs: Vec<PairRecord>,
}

/// Whether a settled grasp's direction is bisected: its capacity is positive and finite
/// (the bisection starts from it).
pub(super) fn bisectable(w: &PlannedWrench) -> bool {
    w.capacity.is_finite() && w.capacity > 0.0
}

/// The `error` of the pairs of a grasp that slipped while settling, from its motion.
pub(super) fn unsettled_reason(motion: &Motion, sim: &SimConfig) -> String {
    format!(
        "slipped while settling: moved {:.4e} (rotation {:.4e} rad), tolerance {}·ρ",
        motion.displacement, motion.rotation, sim.settle_tolerance
    )
}

/// Calibrates one force-closure grasp: its directions are validate's
/// ([`plan_wrenches`] with `plan`, so direction `k` is validate's trial `k`), the grasp
/// is settled once, and each direction's breaking load is searched by [`bisect`] from a
/// clone of the settled world, every trial with [`hold_load`] on this thread (the result
/// is the same whatever the thread count).
///
/// Edge cases: a grasp that does not settle gives `unsettled` pairs, a failed settle
/// phase `sim_error` pairs, both with the reason; a panic in a trial is caught
/// ([`catch_trial`]) and ends that direction as `sim_error`. `[simulation]
/// inject_fault` applies to direction `trial` of every grasp (testing only).
pub fn calibrate_grasp(
    polygon: &Polygon,
    id: &str,
    grasp: &Grasp,
    plan: &WrenchPlan,
    sim: &SimConfig,
) -> GraspCalibration {
    let wrenches = plan_wrenches(grasp, id, true, plan);
    let (s, record) = settled(polygon, grasp, sim, 1);
    let (status, reason) = match &s {
        None => (
            SettleStatus::SimError,
            record.error().unwrap_or("settling failed").to_string(),
        ),
        Some(s) if s.error.is_some() => {
            (SettleStatus::SimError, s.error.clone().unwrap_or_default())
        }
        Some(s) if !s.ok => (SettleStatus::Unsettled, unsettled_reason(&s.motion, sim)),
        Some(_) => (SettleStatus::Settled, String::new()),
    };
    let mut pipeline = PhysicsPipeline::new();
    let pairs = wrenches
        .into_iter()
        .enumerate()
        .map(|(k, wrench)| {
            let skipped = |flag, error: &str| PairRecord::skipped(wrench, flag, error.to_string());
            let s = match (&s, status) {
                (Some(s), SettleStatus::Settled) => s,
                (_, SettleStatus::Unsettled) => return skipped(PairFlag::Unsettled, &reason),
                _ => return skipped(PairFlag::SimError, &reason),
            };
            if !bisectable(&wrench) {
                return PairRecord::no_capacity(wrench);
            }
            let c = wrench.capacity;
            let fault = sim
                .inject_fault
                .as_ref()
                .filter(|f| f.trial == k)
                .map(|f| f.kind);
            let b = bisect(c, |size| {
                let load = match fault {
                    Some(FaultKind::Slip) => return (TrialOutcome::Slipped, None),
                    Some(FaultKind::NonFinite) => Vector3::new(f64::NAN, 0.0, 0.0),
                    _ => wrench.dir * size,
                };
                let r = catch_trial(|| {
                    if fault == Some(FaultKind::Panic) {
                        panic!("fault injected into direction {k}");
                    }
                    hold_load(s, load, sim, &mut pipeline)
                });
                match r {
                    Ok((o, _, e)) => (o, e),
                    Err(e) => {
                        pipeline = PhysicsPipeline::new();
                        (TrialOutcome::SimError, Some(e))
                    }
                }
            });
            PairRecord::bisected(wrench, b)
        })
        .collect();
    GraspCalibration {
        id: id.to_string(),
        grasp: *grasp,
        status,
        pairs,
    }
}
