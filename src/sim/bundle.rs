//! Up to [`MAX_RIGS`] grasps settled together in one world, and hold trials from it: the
//! shared steps of [`super::simulate_many`] and of `calibrate`'s bundles.

use nalgebra::Vector3;
use rapier2d_f64::prelude::PhysicsPipeline;
use trigrasp_core::{Grasp, Polygon};

use super::phase::{HoldPhase, SettleEnd, SettlePhase};
use super::{record, GraspSimulation, GraspWorld, Motion, SimConfig, TrialOutcome, MAX_RIGS};

/// Why the grasps of a shared world are simulated alone instead (see
/// [`super::simulate_many`]).
#[derive(Debug, PartialEq)]
pub(crate) enum Alone {
    /// A rig failed (or its load is not finite): its error is the lone path's to report.
    Failed,
    /// A rig had two or more overflow manifolds at once.
    Overflow,
}

/// What a rig's grasp needs to start a hold trial.
struct Rig<'a> {
    grasp: &'a Grasp,
    rho: f64,
    commanded: [f64; 3],
    force_limit: f64,
}

/// A rig's phase in one trial's world.
enum Stage {
    Settling(SettlePhase),
    Holding(HoldPhase),
    Gone,
}

/// Each rig's hold trial in one world (`None`: it had none, or did not settle), and the
/// settle ends that world found (those of rigs still settling at the fork).
pub(crate) type TrialWorld = (Vec<Option<(TrialOutcome, Motion)>>, Vec<Option<SettleEnd>>);

/// A grasp's record as [`super::simulate`] starts it, and its rig in a [`Bundle`] (`None`
/// when it is not in the world).
pub(crate) type Record = (GraspSimulation, Option<usize>);

/// Grasps of one polygon settled together: the world when the first of them has settled,
/// from which every trial's world is cloned.
///
/// ```text
/// settle   step every rig through its settle phase until one has settled (a settled
///          rig must not step again before its trials start): the fork
/// trial    a clone of the fork in which each settled rig with a load runs its hold
///          trial, and each rig still settling settles on first (always with `finish`,
///          otherwise only if its settle is known to succeed); a rig whose phase is
///          over leaves the world
/// ```
///
/// Every rig gets the bits it gets alone ([`super::settle`], then [`super::hold_load`]
/// from a clone of its settled world): see [`super::simulate_many`] for why, and the
/// failures that return [`Alone`] instead.
pub(crate) struct Bundle<'a> {
    rigs: Vec<Rig<'a>>,
    world: GraspWorld,
    /// The phase of each rig still settling at the fork (`None` for those whose phase was
    /// over).
    settling: Vec<Option<SettlePhase>>,
    /// How each rig's settle phase ended, once known.
    ends: Vec<Option<SettleEnd>>,
}

impl<'a> Bundle<'a> {
    /// Each grasp's record as [`super::simulate`] starts it (`trials` of them for the
    /// errors of one whose fingers touch another edge), with its rig in the bundle (`None`
    /// for such a grasp, which is not put into the world), and the bundle settled up to
    /// its fork. At most [`MAX_RIGS`] grasps.
    pub(crate) fn settle(
        polygon: &Polygon,
        config: &SimConfig,
        grasps: &[(&'a Grasp, usize)],
        pipeline: &mut PhysicsPipeline,
    ) -> Result<(Self, Vec<Record>), Alone> {
        debug_assert!(grasps.len() <= MAX_RIGS);
        let mut world = GraspWorld::empty(polygon, config);
        let mut rigs = Vec::new();
        let mut records = Vec::with_capacity(grasps.len());
        let mut balanced = Vec::new();
        for &(grasp, trials) in grasps {
            let (sim, ready) = record(polygon, grasp, config, trials);
            let rig = ready.then(|| {
                world.add(polygon, grasp, &sim.fingers, config);
                rigs.push(Rig {
                    grasp,
                    rho: sim.rho,
                    commanded: sim.commanded,
                    force_limit: sim.force_limit,
                });
                balanced.push(sim.squeeze.balanced());
                rigs.len() - 1
            });
            records.push((sim, rig));
        }
        let mut bundle = Self {
            settling: Vec::new(),
            ends: vec![None; rigs.len()],
            rigs,
            world,
        };
        bundle.settle_until_first(pipeline, &balanced, config)?;
        Ok((bundle, records))
    }

    /// How rig `r`'s settle phase ended, once known (always after a [`Bundle::trial`] with
    /// `finish` and [`Bundle::learn`] of its ends).
    pub(crate) fn end(&self, r: usize) -> Option<&SettleEnd> {
        self.ends[r].as_ref()
    }

    /// Notes the settle ends a trial's world found (the first one noted for a rig stays:
    /// each world finds the same).
    pub(crate) fn learn(&mut self, ends: Vec<Option<SettleEnd>>) {
        for (mine, found) in self.ends.iter_mut().zip(ends) {
            if mine.is_none() {
                *mine = found;
            }
        }
    }

    /// Steps every rig through its settle phase until one has settled, noting each rig
    /// whose phase is over.
    fn settle_until_first(
        &mut self,
        pipeline: &mut PhysicsPipeline,
        balanced: &[bool],
        config: &SimConfig,
    ) -> Result<(), Alone> {
        let world = &mut self.world;
        let mut settling: Vec<Option<SettlePhase>> = self
            .rigs
            .iter()
            .enumerate()
            .map(|(r, j)| {
                let start = (j.rho, j.commanded, balanced[r]);
                Some(SettlePhase::start(world, r, start))
            })
            .collect();
        loop {
            let (mut want, mut settled) = (false, false);
            for (r, phase) in settling.iter_mut().enumerate() {
                let Some(p) = phase.as_mut() else {
                    continue;
                };
                if p.before(world, config) {
                    want = true;
                    continue;
                }
                let end = p.finish(world, config);
                *phase = None;
                if end.error.is_some() {
                    return Err(Alone::Failed);
                }
                settled |= end.ok;
                if !end.ok {
                    world.remove(r);
                }
                self.ends[r] = Some(end);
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
                    p.after(world, config);
                }
            }
        }
        self.settling = settling;
        Ok(())
    }

    /// One trial's world, cloned from the fork: rig `r` runs a hold trial under
    /// `loads[r]` (in force units, as [`super::hold_load`] takes it) when it has one and
    /// has settled or settles in this world; a rig still settling at the fork settles on
    /// here when `finish` is set, or when it has a load and its settle is known to
    /// succeed. Each rig leaves the world when its phase is over. `loads` has one entry
    /// per rig. A non-finite load, a failed settle or trial (a step budget, a non-finite
    /// state) and a rig with two overflow manifolds at once return [`Alone`] instead.
    pub(crate) fn trial(
        &self,
        loads: &[Option<Vector3<f64>>],
        finish: bool,
        pipeline: &mut PhysicsPipeline,
        config: &SimConfig,
    ) -> Result<TrialWorld, Alone> {
        let n = self.rigs.len();
        let mut results = vec![None; n];
        let mut found = vec![None; n];
        if loads
            .iter()
            .flatten()
            .any(|l| !l.iter().all(|x| x.is_finite()))
        {
            return Err(Alone::Failed);
        }
        let settled_ok = |r: usize| self.ends[r].as_ref().is_some_and(|e| e.ok);
        let over = |r: usize| self.settling[r].is_none();
        let holds = |r: usize| over(r) && settled_ok(r) && loads[r].is_some();
        let settles = |r: usize| !over(r) && (finish || (loads[r].is_some() && settled_ok(r)));
        if !(0..n).any(|r| holds(r) || settles(r)) {
            return Ok((results, found));
        }
        let mut w = self.world.clone();
        let mut stages: Vec<Stage> = (0..n)
            .map(|r| match (&self.settling[r], loads[r]) {
                (_, Some(load)) if holds(r) => Stage::Holding(self.hold(&w, r, load, config)),
                (Some(p), _) if settles(r) => Stage::Settling(p.clone()),
                _ => {
                    w.remove(r);
                    Stage::Gone
                }
            })
            .collect();
        loop {
            let mut want = false;
            for (r, stage) in stages.iter_mut().enumerate() {
                if let Stage::Settling(p) = stage {
                    if p.before(&mut w, config) {
                        want = true;
                        continue;
                    }
                    let end = p.finish(&mut w, config);
                    if end.error.is_some() {
                        return Err(Alone::Failed);
                    }
                    let ok = end.ok;
                    found[r] = Some(end);
                    *stage = match loads[r] {
                        Some(load) if ok => Stage::Holding(self.hold(&w, r, load, config)),
                        _ => {
                            w.remove(r);
                            Stage::Gone
                        }
                    };
                }
                if let Stage::Holding(h) = stage {
                    if h.before(&mut w, config) {
                        want = true;
                        continue;
                    }
                    let (outcome, m, error) = h.finish(&w, config);
                    if error.is_some() || outcome == TrialOutcome::SimError {
                        return Err(Alone::Failed);
                    }
                    results[r] = Some((outcome, m));
                    *stage = Stage::Gone;
                    w.remove(r);
                }
            }
            if !want {
                return Ok((results, found));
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

    /// Rig `r`'s hold trial under `load`, from its state in `world` now.
    fn hold(
        &self,
        world: &GraspWorld,
        r: usize,
        load: Vector3<f64>,
        config: &SimConfig,
    ) -> HoldPhase {
        let j = &self.rigs[r];
        let rig = (j.grasp, j.rho, j.commanded, j.force_limit);
        HoldPhase::start(world, r, rig, load, config)
    }
}
