//! Several grasps of one polygon simulated together, in one world ([`simulate_many`]):
//! rapier's solver packs their contacts into its SIMD lanes, so a step of sixteen grasps
//! costs far less than sixteen steps, and every grasp gets the same bits as alone.

use nalgebra::Vector3;
use rapier2d_f64::prelude::PhysicsPipeline;
use trigrasp_core::{Grasp, Polygon};

use super::phase::{HoldPhase, SettleEnd, SettlePhase};
use super::{
    guarded, record, simulate, GraspSimulation, GraspWorld, Motion, SimConfig, TrialOutcome,
    MAX_RIGS,
};

/// [`simulate`] of each `(grasp, wrenches)` job, the grasps of up to [`MAX_RIGS`] jobs at a
/// time stepped together in one world: the same result as `simulate` of each job alone,
/// bit for bit, in the same order, several times faster.
///
/// ```text
/// world ← the jobs' grasps, one rig each
/// step them all, each through its settle phase, until one has settled
/// for trial k = 1, 2, …:   a clone of that world, in which
///     each settled rig runs hold trial k (its k-th wrench), each rig still settling
///     settles on and then runs trial k; a rig whose phase is over leaves the world
/// ```
///
/// A rig's motion depends on its own bodies only: rapier colours each contact from its own
/// bodies' other contacts (sorted by body, so not by discovery order), solves each SIMD
/// lane alone, and with at most 16 contacts a colour keeps every colour on its serial
/// path, in colour order. The tests check it against `simulate` on every bundled shape.
///
/// Edge cases: a job whose fingers touch another edge is not put into the world (its
/// record is `simulate`'s). Whenever anything fails in a shared world (a panic, a step
/// budget, a non-finite state or load) the jobs of that world are simulated alone instead,
/// so that each failure is reported exactly as `simulate` reports it. So are they when a
/// rig has two or more manifolds in rapier's serial overflow tail at once
/// (a finger's second manifold: fingers touching two convex pieces of a compound
/// object), the one case where the rigs' order could reach a rig's bits: a precaution
/// (on the L-shape at 30° and load 0.5, 6 of 125 worlds, whose grasps came out the same
/// bits without it). With
/// [`SimConfig::inject_fault`] set every job is simulated alone. Never panics.
///
/// ```
/// use nalgebra::Vector3;
/// use trigrasp::sim::{simulate, simulate_many, SimConfig};
/// use trigrasp_core::{paper_trapezoid, Contact, Friction, Grasp};
/// # use nalgebra::{Point2, Vector2};
/// let p = paper_trapezoid();
/// let f = Friction::from_half_angle_deg(10.0).unwrap();
/// let g = trigrasp::grasps::random_grasp(&p, f, 1, 0);
/// let h = trigrasp::grasps::random_grasp(&p, f, 1, 1);
/// let dirs = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 1.0)];
/// let config = SimConfig::default();
/// let both = simulate_many(&p, &config, &[(&g, &dirs[..]), (&h, &dirs[..1])]);
/// assert_eq!(format!("{:?}", both[0]), format!("{:?}", simulate(&p, &g, &config, &dirs)));
/// assert_eq!(format!("{:?}", both[1]), format!("{:?}", simulate(&p, &h, &config, &dirs[..1])));
/// ```
pub fn simulate_many(
    polygon: &Polygon,
    config: &SimConfig,
    jobs: &[(&Grasp, &[Vector3<f64>])],
) -> Vec<GraspSimulation> {
    let alone = |(g, dirs): &(&Grasp, &[Vector3<f64>])| simulate(polygon, g, config, dirs);
    if config.inject_fault.is_some() {
        return jobs.iter().map(alone).collect();
    }
    let mut out = Vec::with_capacity(jobs.len());
    for chunk in jobs.chunks(MAX_RIGS) {
        match guarded(|| together(polygon, config, chunk)) {
            Ok(Ok(sims)) => out.extend(sims),
            _ => out.extend(chunk.iter().map(alone)),
        }
    }
    out
}

/// What a job's grasp needs to start a hold trial.
struct Job<'a> {
    index: usize,
    grasp: &'a Grasp,
    dirs: &'a [Vector3<f64>],
    rho: f64,
    commanded: [f64; 3],
    force_limit: f64,
}

impl Job<'_> {
    /// Trial `k`'s load, as [`super::hold`] scales it.
    fn load(&self, k: usize, config: &SimConfig) -> Vector3<f64> {
        self.dirs[k] * config.load_ratio * self.force_limit
    }

    /// Its rig `r`'s trial `k`, from the rig's state in `world` now.
    fn hold(&self, world: &GraspWorld, r: usize, k: usize, config: &SimConfig) -> HoldPhase {
        let rig = (self.grasp, self.rho, self.commanded, self.force_limit);
        HoldPhase::start(world, r, rig, self.load(k, config), config)
    }
}

/// A rig's phase in one trial's world.
enum Stage {
    Settling(SettlePhase),
    Holding(HoldPhase),
    Gone,
}

/// The world when its first rig has settled, from which each trial's world is cloned.
struct Fork {
    world: GraspWorld,
    /// The phase of each rig still settling then (`None` for those whose phase was over).
    settling: Vec<Option<SettlePhase>>,
}

/// Why the jobs of a shared world are simulated alone instead (see [`simulate_many`]).
#[derive(Debug, PartialEq)]
enum Alone {
    /// A rig failed (or its load is not finite): its error is `simulate`'s to report.
    Failed,
    /// A rig had two or more overflow manifolds at once.
    Overflow,
}

/// The jobs (at most [`MAX_RIGS`]) in one world, or why they must be simulated alone.
fn together(
    polygon: &Polygon,
    config: &SimConfig,
    jobs: &[(&Grasp, &[Vector3<f64>])],
) -> Result<Vec<GraspSimulation>, Alone> {
    let mut sims = Vec::with_capacity(jobs.len());
    let mut rigs: Vec<Job> = Vec::new();
    let mut world = GraspWorld::empty(polygon, config);
    for (index, &(grasp, dirs)) in jobs.iter().enumerate() {
        match record(polygon, grasp, config, dirs.len()) {
            (done, false) => sims.push(done),
            (sim, true) => {
                world.add(polygon, grasp, &sim.fingers, config);
                rigs.push(Job {
                    index,
                    grasp,
                    dirs,
                    rho: sim.rho,
                    commanded: sim.commanded,
                    force_limit: sim.force_limit,
                });
                sims.push(sim);
            }
        }
    }
    let loads_finite = rigs
        .iter()
        .all(|j| (0..j.dirs.len()).all(|k| j.load(k, config).iter().all(|x| x.is_finite())));
    if !loads_finite {
        return Err(Alone::Failed);
    }
    let mut pipeline = PhysicsPipeline::new();
    let balanced: Vec<bool> = rigs
        .iter()
        .map(|j| sims[j.index].squeeze.balanced())
        .collect();
    let mut ends: Vec<Option<SettleEnd>> = vec![None; rigs.len()];
    let fork = settle_until_first(world, &mut pipeline, &rigs, &balanced, &mut ends, config)?;
    let trials = rigs.iter().map(|j| j.dirs.len()).max().unwrap_or(0);
    // Trial 0's world also finishes the settle phase of the rigs without trials.
    let by_trial = (0..trials.max(1))
        .map(|k| trial_world(&fork, &mut pipeline, &rigs, &mut ends, k, config))
        .collect::<Result<Vec<_>, _>>()?;
    for (r, j) in rigs.iter().enumerate() {
        let end = ends[r].take().ok_or(Alone::Failed)?;
        let sim = &mut sims[j.index];
        sim.settled = end.ok;
        sim.settle = end.motion;
        sim.mean_normal = end.mean_normal;
        sim.trials = if end.ok {
            (0..j.dirs.len())
                .map(|k| by_trial[k][r])
                .collect::<Option<Vec<_>>>()
                .ok_or(Alone::Failed)?
        } else {
            vec![(TrialOutcome::SlippedSettling, end.motion); j.dirs.len()]
        };
        sim.errors = vec![None; j.dirs.len()];
    }
    Ok(sims)
}

/// Steps every rig through its settle phase until one has settled (a settled rig must not
/// step again before its trials start), noting in `ends` each rig whose phase is over.
fn settle_until_first(
    mut world: GraspWorld,
    pipeline: &mut PhysicsPipeline,
    rigs: &[Job],
    balanced: &[bool],
    ends: &mut [Option<SettleEnd>],
    config: &SimConfig,
) -> Result<Fork, Alone> {
    let mut settling: Vec<Option<SettlePhase>> = rigs
        .iter()
        .enumerate()
        .map(|(r, j)| {
            let start = (j.rho, j.commanded, balanced[r]);
            Some(SettlePhase::start(&mut world, r, start))
        })
        .collect();
    loop {
        let (mut want, mut settled) = (false, false);
        for r in 0..rigs.len() {
            let Some(phase) = settling[r].as_mut() else {
                continue;
            };
            if phase.before(&mut world, config) {
                want = true;
                continue;
            }
            let end = phase.finish(&mut world, config);
            settling[r] = None;
            if end.error.is_some() {
                return Err(Alone::Failed);
            }
            settled |= end.ok;
            if !end.ok {
                world.remove(r);
            }
            ends[r] = Some(end);
        }
        if settled || !want {
            break;
        }
        world.step(pipeline);
        for (r, phase) in settling.iter_mut().enumerate() {
            if let Some(p) = phase {
                if world.overflow_manifolds(r) > 1 {
                    return Err(Alone::Overflow);
                }
                p.after(&world, config);
            }
        }
    }
    Ok(Fork { world, settling })
}

/// Trial `k` of every rig that has one, in a clone of the fork's world: each settled rig
/// runs it at once, each rig still settling settles on first (in trial 0's world always,
/// in the others only if it settled in trial 0's, which noted its end in `ends`). Each
/// rig leaves the world when its phase is over. Trial `k`'s outcome of each rig.
fn trial_world(
    fork: &Fork,
    pipeline: &mut PhysicsPipeline,
    rigs: &[Job],
    ends: &mut [Option<SettleEnd>],
    k: usize,
    config: &SimConfig,
) -> Result<Vec<Option<(TrialOutcome, Motion)>>, Alone> {
    let mut results = vec![None; rigs.len()];
    let has = |r: usize| k < rigs[r].dirs.len();
    let settled_ok = |e: &Option<SettleEnd>| e.as_ref().is_some_and(|e| e.ok);
    // Settled at the fork, with a trial k; or settling then and to be run on.
    let over = |r: usize| fork.settling[r].is_none();
    let holds = |r: usize, ends: &[Option<SettleEnd>]| over(r) && settled_ok(&ends[r]) && has(r);
    let settles = |r: usize, ends: &[Option<SettleEnd>]| {
        !over(r) && (k == 0 || (has(r) && settled_ok(&ends[r])))
    };
    if !(0..rigs.len()).any(|r| holds(r, ends) || settles(r, ends)) {
        return Ok(results);
    }
    let mut w = fork.world.clone();
    let mut stages: Vec<Stage> = (0..rigs.len())
        .map(|r| match &fork.settling[r] {
            _ if holds(r, ends) => Stage::Holding(rigs[r].hold(&w, r, k, config)),
            Some(p) if settles(r, ends) => Stage::Settling(p.clone()),
            _ => {
                w.remove(r);
                Stage::Gone
            }
        })
        .collect();
    loop {
        let mut want = false;
        for r in 0..rigs.len() {
            if let Stage::Settling(p) = &mut stages[r] {
                if p.before(&mut w, config) {
                    want = true;
                    continue;
                }
                let end = p.finish(&mut w, config);
                if end.error.is_some() {
                    return Err(Alone::Failed);
                }
                let ok = end.ok;
                ends[r].get_or_insert(end);
                stages[r] = if ok && has(r) {
                    Stage::Holding(rigs[r].hold(&w, r, k, config))
                } else {
                    w.remove(r);
                    Stage::Gone
                };
            }
            if let Stage::Holding(h) = &mut stages[r] {
                if h.before(&mut w, config) {
                    want = true;
                    continue;
                }
                let (outcome, m, error) = h.finish(&w, config);
                if error.is_some() || outcome == TrialOutcome::SimError {
                    return Err(Alone::Failed);
                }
                results[r] = Some((outcome, m));
                stages[r] = Stage::Gone;
                w.remove(r);
            }
        }
        if !want {
            return Ok(results);
        }
        w.step(pipeline);
        for (r, stage) in stages.iter_mut().enumerate() {
            if !matches!(stage, Stage::Gone) && w.overflow_manifolds(r) > 1 {
                return Err(Alone::Overflow);
            }
            match stage {
                Stage::Settling(p) => p.after(&w, config),
                Stage::Holding(h) => h.after(&w),
                Stage::Gone => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grasps::random_grasp;
    use trigrasp_core::Friction;

    /// A world where a rig has two overflow manifolds at once is simulated alone, with
    /// `simulate`'s records: the L-shape at 30° under half its grip, where fingers touch
    /// two convex pieces.
    #[test]
    fn a_rig_with_two_overflow_manifolds_sends_its_world_to_be_simulated_alone() {
        let p = Polygon::new(
            [
                (0.0, 0.0),
                (4.0, 0.0),
                (4.0, 1.0),
                (1.0, 1.0),
                (1.0, 4.0),
                (0.0, 4.0),
            ]
            .map(|(x, y)| nalgebra::Point2::new(x, y))
            .to_vec(),
        )
        .unwrap();
        let f = Friction::from_half_angle_deg(30.0).unwrap();
        let config = SimConfig {
            load_ratio: 0.5,
            ..SimConfig::default()
        };
        let dirs: Vec<_> = (0..4)
            .map(|k| {
                let a = k as f64 * 1.9;
                Vector3::new(a.cos(), a.sin(), 0.5 * (a * 0.3).sin()).normalize()
            })
            .collect();
        let mut found = false;
        for c in 0..60u64 {
            let grasps: Vec<_> = (0..MAX_RIGS as u64)
                .map(|i| random_grasp(&p, f, 5, c * MAX_RIGS as u64 + i))
                .collect();
            let jobs: Vec<_> = grasps.iter().map(|g| (g, &dirs[..])).collect();
            if together(&p, &config, &jobs).err() != Some(Alone::Overflow) {
                continue;
            }
            found = true;
            let many = simulate_many(&p, &config, &jobs);
            for (g, s) in grasps.iter().zip(&many) {
                let alone = simulate(&p, g, &config, &dirs);
                assert_eq!(format!("{s:?}"), format!("{alone:?}"));
            }
            break;
        }
        assert!(
            found,
            "no world of the L-shape met two overflow manifolds in a rig"
        );
    }
}
