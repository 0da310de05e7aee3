//! One simulated grasp: the polygon as a dynamic rapier2d body and three finger balls,
//! each on a prismatic joint along its contact normal, driven by a force-limited motor.

use nalgebra::{Point2, Vector2};
use rapier2d_f64::prelude::{
    CCDSolver, CoefficientCombineRule, ColliderBuilder, ColliderHandle, ColliderSet,
    DefaultBroadPhase, Group, ImpulseJointHandle, ImpulseJointSet, IntegrationParameters,
    InteractionGroups, InteractionTestMode, IslandManager, MotorModel, MultibodyJointSet,
    NarrowPhase, PhysicsPipeline, Pose, PrismaticJointBuilder, RigidBodyBuilder, RigidBodyHandle,
    RigidBodySet, SharedShape, SoftBodySet, SpringCoefficients, Vector,
};
use trigrasp_core::{Grasp, Polygon};

use super::fingers::{characteristic_length, FingerForce, FingerPlacement};
use super::SimConfig;

/// Two contact normals more than this apart (radians) are different contacts: a finger
/// whose solver contact normal differs this much from its intended normal (rotated with
/// the object) touches another feature, an *extra contact*.
///
/// Only a manifold that touches counts: one of its points pushed during the step (a
/// positive normal impulse) or penetrates (distance at most 0). rapier also keeps
/// *speculative* contacts across a gap within its prediction distance, which push only
/// if the gap closes within the step; such a manifold with no impulse is not a contact of
/// the simulated grasp.
///
/// ```text
/// extra contact ⇔ n·n_want < cos(EXTRA_CONTACT_ANGLE)
///                 and some point p of the manifold has impulse(p) > 0 or dist(p) ≤ 0
/// ```
///
/// Counting every solver manifold (before 2026-12-25) gave the L-shape's 64 held trials
/// of its first 300 grasps (4 grasps, every trial of each) an extra contact: each a
/// speculative manifold with no impulse, 0.004–0.058 (0.15–2.0% of ρ) from the ball:
/// the L's other edge at its reflex vertex (two grasps), or a second convex piece's
/// corner at the L's vertex (0, 0) (two).
pub const EXTRA_CONTACT_ANGLE: f64 = 0.05;

/// The integral gain of the fingers' force tracking ([`GraspWorld::track_forces`]): the
/// fraction of a finger's force error corrected per step. Measured on 120 trapezoid
/// (grasp, direction) pairs by bisection on the breaking load (as `trigrasp calibrate`
/// does), with the contacts at 30 Hz: 0 left the median breaking load at 0.93 of the
/// capacity (the contact compliance estimate is low), 0.1 gave 0.99; larger gains let
/// the rolling mode of grasps with two contacts on one edge line grow. `tests/grip.rs`
/// holds it on 27 other pairs at 30 Hz: median 0.95 with the gain (0.93 before the settle
/// tracked its preload, [`PRELOAD_TOLERANCE`](super::PRELOAD_TOLERANCE)), 0.76 with 0.
pub const FORCE_TRACKING_GAIN: f64 = 0.1;

/// The most grasps one [`GraspWorld`] holds: each takes two of rapier's 32 collision
/// groups (its object's and its fingers').
pub const MAX_RIGS: usize = 16;

mod control;

/// The state of simulated grasps of one polygon: a rapier2d world holding, for each grasp
/// (a *rig*, numbered `r` from 0 in the order added), the object and three fingers.
///
/// Each finger is a dynamic ball on a prismatic joint (to a fixed anchor) along its
/// contact normal, so it can only move towards or away from the object; the joint's motor
/// is the finger's actuator (see [`SimConfig`] for the grip model). Cloning the world
/// snapshots the whole simulation state (bodies, joints and their motors, contacts with
/// their warm-start impulses), so one settled grasp can be loaded K times.
///
/// Several rigs in one world are several grasps simulated at once: rapier packs their
/// contacts into the lanes of its SIMD solver, so a step of sixteen costs far less than
/// sixteen steps, and each rig moves exactly as it would alone (see
/// [`simulate_many`](super::simulate_many); tests compare the bits). The methods that take
/// a rig's index `r` panic when it is not below [`GraspWorld::rigs`], as slice indexing
/// does.
#[derive(Clone)]
pub struct GraspWorld {
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd_solver: CCDSolver,
    rigs: Vec<Rig>,
}

/// One grasp's bodies in a [`GraspWorld`]: the object, its three fingers on their joints,
/// and the fingers' drive. The rigs of one world never touch each other (each has its own
/// pair of collision groups), and rapier solves each from its own bodies' state alone, so a
/// rig's motion is bit for bit what it would be alone in its world (see [`GraspWorld::add`]).
#[derive(Clone, Debug)]
struct Rig {
    object: RigidBodyHandle,
    object_collider: ColliderHandle,
    finger_bodies: [RigidBodyHandle; 3],
    fingers: [ColliderHandle; 3],
    bodies: Vec<RigidBodyHandle>,
    joints: [ImpulseJointHandle; 3],
    anchors: [Point2<f64>; 3],
    hold: Option<Hold>,
    normals: [Vector2<f64>; 3],
    origin: Point2<f64>,
    mu: f64,
    removed: bool,
}

impl GraspWorld {
    /// Builds the world with one grasp, rig 0: gravity off; the object one dynamic body with its
    /// area centroid at its origin, `can_sleep(false)`, mass [`SimConfig::mass`], shape the polygon
    /// (a compound of its exact convex pieces when it is not convex); three dynamic finger balls of
    /// mass `finger_mass·mass` at `fingers` (touching their contacts), each on a prismatic joint
    /// along its normal, fingers not colliding with each other; their motors off until
    /// [`GraspWorld::press`]; friction exactly `mu` and restitution 0 on every collider with the
    /// `Max` combine rule on both sides (so the combined coefficient is `max(mu, mu) = mu`, bit for
    /// bit); both soft-contact settings (dynamic and static) from the configuration; contact
    /// recycling off, so contact points are recomputed every step; `length_unit = ρ`.
    ///
    /// Edge cases: a piece that parry rejects (it cannot, for a valid polygon with exact
    /// pieces) is skipped.
    pub fn new(
        polygon: &Polygon,
        grasp: &Grasp,
        fingers: &[FingerPlacement; 3],
        config: &SimConfig,
    ) -> Self {
        let mut world = Self::empty(polygon, config);
        world.add(polygon, grasp, fingers, config);
        world
    }

    /// A world for grasps of `polygon` with no grasp in it yet: its parameters depend only
    /// on the polygon's size and the configuration (see [`GraspWorld::new`]).
    pub(crate) fn empty(polygon: &Polygon, config: &SimConfig) -> Self {
        let rho = characteristic_length(polygon);
        let soft =
            SpringCoefficients::new(config.contact_frequency_hz, config.contact_damping_ratio);
        let params = IntegrationParameters {
            dt: config.dt,
            num_solver_iterations: config.substeps,
            num_internal_stabilization_iterations: config.stabilization_iterations(),
            // Friction stays out of the biased pass (rapier's default): solved there too,
            // it reacted to the penetration-correcting velocities at the L-shape's
            // convex-piece seams and let 22 of 6,898 predicted holds slip.
            contact_softness: soft,
            static_contact_softness: soft,
            length_unit: rho,
            contact_recycling: false,
            // A contact's force grows from zero penetration: no dead zone, so that the
            // fingers' contact compliance is one number (see `hold_fingers`).
            normalized_allowed_linear_error: 0.0,
            ..IntegrationParameters::default()
        };
        Self {
            params,
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::default(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd_solver: CCDSolver::new(),
            rigs: Vec::new(),
        }
    }

    /// Adds one more grasp of the world's polygon, as [`GraspWorld::new`] builds its one,
    /// and returns its index (the rig's `r` in the other methods): at most [`MAX_RIGS`].
    ///
    /// Rig `r`'s object is in collision group `r` and meets only group `16 + r`, its
    /// fingers' group: the rigs all sit at the polygon's own place (the same coordinates,
    /// so the same rounding) without touching each other. Its bodies are inserted in the
    /// same order as a lone rig's, so that rapier colours its contacts in the same order.
    pub(crate) fn add(
        &mut self,
        polygon: &Polygon,
        grasp: &Grasp,
        fingers: &[FingerPlacement; 3],
        config: &SimConfig,
    ) -> usize {
        let slot = self.rigs.len();
        assert!(slot < MAX_RIGS, "at most {MAX_RIGS} grasps in one world");
        let rho = characteristic_length(polygon);
        let origin = polygon.centroid();
        let mu = grasp.friction.mu();
        let (bodies, colliders) = (&mut self.bodies, &mut self.colliders);
        let object = bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(vec(origin.coords))
                .can_sleep(false),
        );
        let local = |i: usize| vec(polygon.vertices()[i] - origin);
        let shape = if polygon.is_convex() {
            SharedShape::convex_polyline((0..polygon.len()).map(local).collect())
        } else {
            let parts: Vec<(Pose, SharedShape)> =
                super::pieces_cache::cached_convex_pieces(polygon)
                    .iter()
                    .filter_map(|p| {
                        SharedShape::convex_polyline(p.iter().map(|&i| local(i)).collect())
                    })
                    .map(|s| (Pose::IDENTITY, s))
                    .collect();
            Some(SharedShape::compound(parts))
        };
        let material = |b: ColliderBuilder| {
            b.friction(mu)
                .friction_combine_rule(CoefficientCombineRule::Max)
                .restitution(0.0)
                .restitution_combine_rule(CoefficientCombineRule::Max)
        };
        let shape = shape.unwrap_or_else(|| SharedShape::ball(rho));
        let object_group = Group::from_bits_truncate(1 << slot);
        let finger_group = Group::from_bits_truncate(1 << (MAX_RIGS + slot));
        // The object meets its own fingers only, and the fingers only their object: two
        // fingers never touch each other, nor another rig.
        let object_collider = colliders.insert_with_parent(
            material(ColliderBuilder::new(shape))
                .mass(config.mass)
                .collision_groups(InteractionGroups::new(
                    object_group,
                    finger_group,
                    InteractionTestMode::And,
                )),
            object,
            bodies,
        );
        let radius = config.finger_radius * rho;
        let finger_groups =
            InteractionGroups::new(finger_group, object_group, InteractionTestMode::And);
        let finger_bodies = fingers.map(|f| {
            bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(vec(f.centre.coords))
                    .can_sleep(false),
            )
        });
        let collider_handles = std::array::from_fn(|k| {
            colliders.insert_with_parent(
                material(ColliderBuilder::ball(radius))
                    .mass(config.finger_mass * config.mass)
                    .collision_groups(finger_groups),
                finger_bodies[k],
                bodies,
            )
        });
        let mut all = vec![object];
        all.extend(finger_bodies);
        let joints = std::array::from_fn(|k| {
            let f = fingers[k];
            let anchor = bodies.insert(RigidBodyBuilder::fixed().translation(vec(f.centre.coords)));
            all.push(anchor);
            let joint = PrismaticJointBuilder::new(vec(f.normal))
                .motor_model(MotorModel::ForceBased)
                .motor_max_force(0.0);
            self.impulse_joints
                .insert(anchor, finger_bodies[k], joint, true)
        });
        self.rigs.push(Rig {
            object,
            object_collider,
            finger_bodies,
            fingers: collider_handles,
            bodies: all,
            joints,
            anchors: fingers.map(|f| f.centre),
            hold: None,
            normals: grasp.contacts.map(|c| c.normal),
            origin,
            mu,
            removed: false,
        });
        slot
    }

    /// How many grasps the world holds (removed ones included).
    pub fn rigs(&self) -> usize {
        self.rigs.len()
    }

    /// Takes rig `r`'s bodies, colliders and joints out of the world: the others go on
    /// as before, faster. Its methods must not be called again. Does nothing twice.
    pub(crate) fn remove(&mut self, r: usize) {
        let rig = &mut self.rigs[r];
        if std::mem::replace(&mut rig.removed, true) {
            return;
        }
        for &b in &rig.bodies {
            self.bodies.remove(
                b,
                &mut self.islands,
                &mut self.colliders,
                &mut self.impulse_joints,
                &mut self.multibody_joints,
                &mut self.soft_bodies,
                true,
            );
        }
    }

    /// Rig `r`'s finger `k`'s joint coordinate: how far it has moved along its normal from
    /// where it first touched the object.
    pub fn finger_position(&self, r: usize, k: usize) -> f64 {
        let rig = &self.rigs[r];
        let t = self.bodies[rig.finger_bodies[k]].translation();
        (Vector2::new(t.x, t.y) - rig.anchors[k].coords).dot(&rig.normals[k])
    }

    /// Rig `r`'s object's area centroid in the world frame at rest (its initial pose).
    pub fn origin(&self, r: usize) -> Point2<f64> {
        self.rigs[r].origin
    }

    /// Rig `r`'s object's linear velocity and its angular velocity.
    pub fn velocity(&self, r: usize) -> (Vector2<f64>, f64) {
        let b = &self.bodies[self.rigs[r].object];
        let v = b.linvel();
        (Vector2::new(v.x, v.y), b.angvel())
    }

    /// Advances every rig one step of `dt` (zero gravity).
    pub fn step(&mut self, pipeline: &mut PhysicsPipeline) {
        pipeline.step(
            Vector::ZERO,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd_solver,
            &(),
            &(),
        );
    }

    /// Rig `r`'s object's displacement from its initial pose: `(translation of the
    /// centroid, rotation in radians)`.
    pub fn displacement(&self, r: usize) -> (Vector2<f64>, f64) {
        let rig = &self.rigs[r];
        let b = &self.bodies[rig.object];
        let t = b.translation();
        (
            Vector2::new(t.x - rig.origin.x, t.y - rig.origin.y),
            b.rotation().angle(),
        )
    }

    /// Whether rig `r`'s object's pose, velocities and applied load are all finite.
    pub fn state_is_finite(&self, r: usize) -> bool {
        let b = &self.bodies[self.rigs[r].object];
        let (t, v, f) = (b.translation(), b.linvel(), b.user_force());
        [
            t.x,
            t.y,
            b.rotation().angle(),
            v.x,
            v.y,
            b.angvel(),
            f.x,
            f.y,
            b.user_torque(),
        ]
        .iter()
        .all(|x| x.is_finite())
    }

    /// Sets the external wrench on rig `r`'s object, persistent until changed: `force`
    /// through the centroid and `torque` (counter-clockwise positive).
    pub fn set_load(&mut self, r: usize, force: Vector2<f64>, torque: f64) {
        let b = &mut self.bodies[self.rigs[r].object];
        b.reset_forces(true);
        b.reset_torques(true);
        b.add_force(vec(force), true);
        b.add_torque(torque, true);
    }

    /// The friction coefficient on every contact of rig `r`.
    pub fn mu(&self, r: usize) -> f64 {
        self.rigs[r].mu
    }

    /// How many of rig `r`'s contact manifolds in the last step rapier solved after all
    /// its colours, in its serial "overflow" tail: a finger's second and later manifolds
    /// with solver contacts (a finger touching two convex pieces of a compound object).
    ///
    /// Two or more of one rig are the one case where the rig's motion could depend on the
    /// other rigs of its world: their order in that tail moves when another rig's
    /// manifold leaves it, and both push on the rig's object.
    pub(crate) fn overflow_manifolds(&self, r: usize) -> usize {
        let rig = &self.rigs[r];
        rig.fingers
            .iter()
            .filter_map(|&f| self.narrow_phase.contact_pair(f, rig.object_collider))
            .map(|pair| {
                let active = pair
                    .manifolds()
                    .iter()
                    .filter(|m| !m.data.solver_contacts.is_empty());
                active.count().saturating_sub(1)
            })
            .sum()
    }

    /// The force of each of rig `r`'s fingers during the last step, from the solver
    /// impulses divided by `dt`, with its extra contacts counted (see
    /// [`EXTRA_CONTACT_ANGLE`]).
    pub fn finger_forces(&self, r: usize) -> [FingerForce; 3] {
        let rig = &self.rigs[r];
        let angle = self.bodies[rig.object].rotation().angle();
        let (s, c) = angle.sin_cos();
        let dt = self.params.dt;
        let mut out = [FingerForce::default(); 3];
        for (k, &finger) in rig.fingers.iter().enumerate() {
            let Some(pair) = self.narrow_phase.contact_pair(finger, rig.object_collider) else {
                continue;
            };
            // The manifold normal points from collider1 out to collider2.
            let sign = if pair.collider1 == finger { 1.0 } else { -1.0 };
            let n0 = rig.normals[k];
            let want = Vector2::new(c * n0.x - s * n0.y, s * n0.x + c * n0.y);
            for m in pair.manifolds() {
                if m.data.solver_contacts.is_empty() {
                    continue;
                }
                let n = Vector2::new(m.data.normal.x, m.data.normal.y) * sign;
                let touches = m
                    .points
                    .iter()
                    .any(|p| p.data.impulse > 0.0 || p.dist <= 0.0);
                if touches && n.dot(&want) < EXTRA_CONTACT_ANGLE.cos() {
                    out[k].extra_contacts += 1;
                }
                for p in &m.points {
                    out[k].normal += p.data.impulse / dt;
                    // Checked against equilibrium: under a load f the read-back forces sum to −f.
                    out[k].tangent -= sign * p.data.tangent_impulse[0] / dt;
                }
            }
        }
        out
    }
}

/// The fingers' impedance mode (see [`GraspWorld::hold_fingers`]).
#[derive(Clone, Copy, Debug)]
struct Hold {
    at: [f64; 3],
    base: [f64; 3],
    offset: [f64; 3],
    trim: [f64; 3],
    compliance: [f64; 3],
    stiffness: f64,
    damping: f64,
    limit: f64,
}

fn vec(v: Vector2<f64>) -> Vector {
    Vector::new(v.x, v.y)
}
