//! Many grasps calibrated at once: up to [`MAX_RIGS`] settled in one world, and each round
//! of their bisections run in one world per direction.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::Vector3;
use rapier2d_f64::prelude::PhysicsPipeline;
use rayon::prelude::*;
use trigrasp_core::{Grasp, Polygon};

use super::bisect::Search;
use super::grasp::{
    bisectable, calibrate_grasp, unsettled_reason, GraspCalibration, PairFlag, PairRecord,
};
use super::SettleStatus;
use crate::campaign::stop::until_stopped;
use crate::campaign::validate::{plan_wrenches, PlannedWrench, WrenchPlan};
use crate::sim::{catch_trial, Alone, Bundle, SimConfig, MAX_RIGS};

/// [`calibrate_grasp`] of each `(id, grasp)`, in order: the same records, bit for bit,
/// several times faster.
///
/// ```text
/// per chunk of MAX_RIGS grasps (fewer when threads outnumber the directions), in parallel:
///     settle them together in one world, until the first has settled (the fork)
///     direction 0's first trials first, in a clone of the fork that also finishes the
///     settle phase of the grasps still settling there; then round after round, until
///     every search is over: for each direction k, one clone of the fork in which every
///     grasp runs the trial its search of direction k asks for next (the directions'
///     worlds in parallel)
/// ```
///
/// Each grasp's trials are those `calibrate_grasp` runs alone, from the same settled
/// state ([`crate::sim::simulate_many`] says why the bits are the same), and a search's
/// next load depends only on its own outcomes.
///
/// `stop` (SIGINT, SIGTERM) is looked at before each round: a bundle under way when it
/// becomes true is abandoned (its grasps are left for a resume), and the grasps are
/// returned up to the first one not finished (none when `stop` is already true).
///
/// Edge cases: a grasp whose fingers touch another edge is calibrated alone. Whenever a
/// shared world fails (a panic, a failed settle or trial, a step budget, two overflow
/// manifolds in a rig), its chunk's grasps are calibrated alone instead, so that every
/// failure is recorded as `calibrate_grasp` records it; with [`SimConfig::inject_fault`]
/// set, every grasp is. Never panics.
///
/// ```
/// use trigrasp::campaign::calibrate::{calibrate_grasp, calibrate_grasps, CalibrateConfig};
/// use trigrasp_core::{paper_trapezoid, wrench_verdict, Friction};
/// let p = paper_trapezoid();
/// let f = Friction::from_half_angle_deg(20.0).unwrap();
/// let grasps: Vec<_> = (0..40)
///     .map(|i| (i.to_string(), trigrasp::grasps::random_grasp(&p, f, 1, i)))
///     .filter(|(_, g)| wrench_verdict(g).is_force_closure())
///     .take(3)
///     .collect();
/// let config = CalibrateConfig { grasps: 3, directions: 2, seed: 1, sim: Default::default() };
/// let plan = config.wrench_plan(&p);
/// let stop = std::sync::atomic::AtomicBool::new(false);
/// let together = calibrate_grasps(&p, &grasps, &plan, &config.sim, &stop);
/// for ((id, g), c) in grasps.iter().zip(&together) {
///     let alone = calibrate_grasp(&p, id, g, &plan, &config.sim);
///     assert_eq!(format!("{c:?}"), format!("{alone:?}"));
/// }
/// ```
pub fn calibrate_grasps(
    polygon: &Polygon,
    grasps: &[(String, Grasp)],
    plan: &WrenchPlan,
    sim: &SimConfig,
    stop: &AtomicBool,
) -> Vec<GraspCalibration> {
    let alone = |chunk: &[(String, Grasp)]| -> Vec<GraspCalibration> {
        until_stopped(chunk.par_iter(), stop, |(id, g)| {
            calibrate_grasp(polygon, id, g, plan, sim)
        })
    };
    if sim.inject_fault.is_some() {
        return alone(grasps);
    }
    let size = bundle_size(plan.count, rayon::current_num_threads());
    let done: Vec<Vec<GraspCalibration>> = grasps
        .par_chunks(size)
        .map(|chunk| {
            if stop.load(Ordering::SeqCst) {
                return Vec::new();
            }
            match catch_trial(|| together(polygon, chunk, plan, sim, stop)) {
                Ok(Ok(Some(done))) => done,
                Ok(Ok(None)) => Vec::new(),
                _ => alone(chunk),
            }
        })
        .collect();
    // The grasps up to the first one not finished.
    let mut out = Vec::with_capacity(grasps.len());
    for (done, chunk) in done.into_iter().zip(grasps.chunks(size)) {
        let whole = done.len() == chunk.len();
        out.extend(done);
        if !whole {
            break;
        }
    }
    out
}

/// Grasps per bundle: [`MAX_RIGS`], or fewer where the directions alone would leave
/// threads idle (each round runs one world per direction), so that the bundles times the
/// directions cover the threads.
///
/// ```text
/// size = ⌈MAX_RIGS / max(1, ⌊threads / directions⌋)⌉
/// ```
fn bundle_size(directions: usize, threads: usize) -> usize {
    let bundles = (threads / directions.max(1)).max(1);
    MAX_RIGS.div_ceil(bundles)
}

/// A chunk's grasps calibrated in one bundle (`None` when `stop` came first), or why they
/// must be calibrated alone.
fn together(
    polygon: &Polygon,
    chunk: &[(String, Grasp)],
    plan: &WrenchPlan,
    sim: &SimConfig,
    stop: &AtomicBool,
) -> Result<Option<Vec<GraspCalibration>>, Alone> {
    let mut pipeline = PhysicsPipeline::new();
    let grasps: Vec<_> = chunk.iter().map(|(_, g)| (g, 0)).collect();
    let (mut bundle, records) = Bundle::settle(polygon, sim, &grasps, &mut pipeline)?;
    let rig_of: Vec<Option<usize>> = records.iter().map(|(_, r)| *r).collect();
    // Each rig's grasp, and its directions.
    let job: Vec<usize> = (0..chunk.len()).filter(|&i| rig_of[i].is_some()).collect();
    let wrenches: Vec<Vec<PlannedWrench>> = job
        .par_iter()
        .map(|&i| plan_wrenches(&chunk[i].1, &chunk[i].0, true, plan))
        .collect();
    let directions = wrenches.iter().map(Vec::len).max().unwrap_or(0);
    // One search per rig and direction with a capacity.
    let mut searches: Vec<Vec<Option<Search>>> = wrenches
        .iter()
        .map(|ws| {
            ws.iter()
                .map(|w| bisectable(w).then(|| Search::new(w.capacity)))
                .collect()
        })
        .collect();
    let loads = |searches: &[Vec<Option<Search>>], k: usize| -> Vec<Option<Vector3<f64>>> {
        (0..searches.len())
            .map(|r| {
                let s = searches[r].get(k)?.as_ref()?;
                s.next_load().map(|size| wrenches[r][k].dir * size)
            })
            .collect()
    };
    // The first world finishes every settle phase; then a rig that did not settle runs
    // no trial.
    let first = bundle.trial(&loads(&searches, 0), true, &mut pipeline, sim)?;
    bundle.learn(first.1);
    for (r, s) in searches.iter_mut().enumerate() {
        match bundle.end(r) {
            Some(e) if e.ok => {}
            Some(_) => s.iter_mut().for_each(|s| *s = None),
            None => return Err(Alone::Failed),
        }
    }
    let mut round = vec![(0, first.0)];
    loop {
        for (k, outcomes) in round {
            for (r, outcome) in outcomes.into_iter().enumerate() {
                let Some(s) = searches[r].get_mut(k).and_then(Option::as_mut) else {
                    continue;
                };
                let (o, _) = outcome.ok_or(Alone::Failed)?;
                s.record(o, None);
            }
        }
        // Every direction's next trial (direction 0's second one, after the first
        // world, with the others' first).
        let ks: Vec<_> = (0..directions)
            .map(|k| (k, loads(&searches, k)))
            .filter(|(_, l)| l.iter().any(Option::is_some))
            .collect();
        if ks.is_empty() {
            break;
        }
        if stop.load(Ordering::SeqCst) {
            return Ok(None);
        }
        let bundle = &bundle;
        round = ks
            .into_par_iter()
            .map_init(PhysicsPipeline::new, |pipeline, (k, loads)| {
                let t = catch_trial(|| bundle.trial(&loads, false, pipeline, sim));
                Ok((k, t.map_err(|_| Alone::Failed)??.0))
            })
            .collect::<Result<Vec<_>, Alone>>()?;
    }
    let mut out = Vec::with_capacity(chunk.len());
    let mut rig_searches = searches.into_iter().zip(wrenches);
    for (i, (id, g)) in chunk.iter().enumerate() {
        let Some(r) = rig_of[i] else {
            out.push(calibrate_grasp(polygon, id, g, plan, sim));
            continue;
        };
        let (searches, wrenches) = rig_searches.next().ok_or(Alone::Failed)?;
        let end = bundle.end(r).ok_or(Alone::Failed)?;
        let (status, reason) = if end.ok {
            (SettleStatus::Settled, String::new())
        } else {
            (SettleStatus::Unsettled, unsettled_reason(&end.motion, sim))
        };
        let pairs = searches
            .into_iter()
            .zip(wrenches)
            .map(|(search, wrench)| pair(wrench, search, status, &reason))
            .collect();
        out.push(GraspCalibration {
            id: id.clone(),
            grasp: *g,
            status,
            pairs,
        });
    }
    Ok(Some(out))
}

/// A direction's record, as `calibrate_grasp` makes it.
fn pair(
    wrench: PlannedWrench,
    search: Option<Search>,
    status: SettleStatus,
    reason: &str,
) -> PairRecord {
    if status != SettleStatus::Settled {
        return PairRecord::skipped(wrench, PairFlag::Unsettled, reason.to_string());
    }
    match search {
        Some(search) => PairRecord::bisected(wrench, search.finish()),
        None => PairRecord::no_capacity(wrench),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::calibrate::{calibration_grasps, CalibrateConfig};
    use crate::input::Scenario;

    fn scenario(name: &str, deg: f64) -> Scenario {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml"));
        let mut s = Scenario::load(&path).unwrap();
        s.friction = trigrasp_core::Friction::from_half_angle_deg(deg).unwrap();
        s
    }

    /// The bundles themselves, not their fallback, give `calibrate_grasp`'s records: on
    /// the trapezoid, and on the L with a low rest speed, where settled grasps settle at
    /// different steps (so some are still settling at the fork and settle in the first
    /// world).
    #[test]
    fn bundles_give_the_lone_records_without_falling_back() {
        for (name, deg, rest_speed) in [
            ("paper-trapezoid", 20.0, None),
            ("l-shape", 30.0, Some(0.0005)),
        ] {
            let s = scenario(name, deg);
            let mut sim = s.simulation.clone();
            if let Some(v) = rest_speed {
                sim.rest_speed = v;
            }
            let config = CalibrateConfig {
                grasps: MAX_RIGS as u64,
                directions: 2,
                seed: 9,
                sim: sim.clone(),
            };
            let grasps = calibration_grasps(&s, &config).unwrap().0;
            let plan = config.wrench_plan(&s.polygon);
            let stop = AtomicBool::new(false);
            let together = together(&s.polygon, &grasps, &plan, &sim, &stop)
                .expect("no fallback")
                .expect("not stopped");
            for ((id, g), c) in grasps.iter().zip(&together) {
                let alone = calibrate_grasp(&s.polygon, id, g, &plan, &sim);
                assert_eq!(format!("{c:?}"), format!("{alone:?}"), "{name} {id}");
            }
            let steps: std::collections::BTreeSet<u64> = grasps
                .iter()
                .map(|(_, g)| crate::sim::settled(&s.polygon, g, &sim, 0).1)
                .filter(|r| r.settled)
                .map(|r| r.settle.steps)
                .collect();
            if rest_speed.is_some() {
                assert!(steps.len() >= 2, "{name}: settled at {steps:?} steps only");
            }
            assert!(together
                .iter()
                .any(|c| c.pairs.iter().any(|p| p.flag == PairFlag::Ok)));
        }
    }

    #[test]
    fn bundles_cover_the_threads() {
        assert_eq!(bundle_size(8, 2), 16);
        assert_eq!(bundle_size(1, 2), 8);
        assert_eq!(bundle_size(3, 16), 4);
        assert_eq!(bundle_size(1, 64), 1);
        assert_eq!(bundle_size(0, 1), 16);
    }
}
