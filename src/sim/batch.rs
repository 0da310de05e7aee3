//! Several grasps of one polygon simulated together, in one world ([`simulate_many`]):
//! rapier's solver packs their contacts into its SIMD lanes, so a step of sixteen grasps
//! costs far less than sixteen steps, and every grasp gets the same bits as alone.

use nalgebra::Vector3;
use rapier2d_f64::prelude::PhysicsPipeline;
use trigrasp_core::{Grasp, Polygon};

use super::bundle::{Alone, Bundle};
use super::{guarded, simulate, GraspSimulation, SimConfig, TrialOutcome, MAX_RIGS};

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

/// The jobs (at most [`MAX_RIGS`]) in one world, or why they must be simulated alone.
fn together(
    polygon: &Polygon,
    config: &SimConfig,
    jobs: &[(&Grasp, &[Vector3<f64>])],
) -> Result<Vec<GraspSimulation>, Alone> {
    let mut pipeline = PhysicsPipeline::new();
    let grasps: Vec<_> = jobs.iter().map(|&(g, dirs)| (g, dirs.len())).collect();
    let (mut bundle, records) = Bundle::settle(polygon, config, &grasps, &mut pipeline)?;
    // Each rig's job.
    let job: Vec<usize> = records
        .iter()
        .enumerate()
        .filter_map(|(i, (_, rig))| rig.map(|_| i))
        .collect();
    let trials = job.iter().map(|&i| jobs[i].1.len()).max().unwrap_or(0);
    // Trial 0's world also finishes the settle phase of the rigs without trials.
    let mut by_trial = Vec::with_capacity(trials.max(1));
    for k in 0..trials.max(1) {
        // Trial k's load, as `hold` scales it.
        let loads: Vec<_> = job
            .iter()
            .map(|&i| {
                let (sim, dirs) = (&records[i].0, jobs[i].1);
                dirs.get(k).map(|d| d * config.load_ratio * sim.force_limit)
            })
            .collect();
        let (outcomes, ends) = bundle.trial(&loads, k == 0, &mut pipeline, config)?;
        bundle.learn(ends);
        by_trial.push(outcomes);
    }
    let mut sims: Vec<GraspSimulation> = records.into_iter().map(|(s, _)| s).collect();
    for (r, &i) in job.iter().enumerate() {
        let end = bundle.end(r).ok_or(Alone::Failed)?;
        let (sim, n) = (&mut sims[i], jobs[i].1.len());
        sim.settled = end.ok;
        sim.settle = end.motion;
        sim.mean_normal = end.mean_normal;
        sim.trials = if end.ok {
            (0..n)
                .map(|k| by_trial[k][r])
                .collect::<Option<Vec<_>>>()
                .ok_or(Alone::Failed)?
        } else {
            vec![(TrialOutcome::SlippedSettling, end.motion); n]
        };
        sim.errors = vec![None; n];
    }
    Ok(sims)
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
