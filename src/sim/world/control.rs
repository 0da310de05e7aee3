//! The fingers' drive: the squeeze, the hold's force-limited motors and the force
//! tracking that keeps each finger on its commanded force.

use rapier2d_f64::prelude::JointAxis;

use super::{GraspWorld, Hold, FORCE_TRACKING_GAIN};

impl GraspWorld {
    /// Force mode: rig `r`'s finger `k`'s motor pushes it towards the object with exactly
    /// `force[k]` (a velocity motor towards the object whose force saturates at that
    /// value while the finger is blocked by the object), whatever the finger's position.
    pub fn press(&mut self, r: usize, force: [f64; 3], rho: f64) {
        for (k, &f) in force.iter().enumerate() {
            if let Some(j) = self.impulse_joints.get_mut(self.rigs[r].joints[k], true) {
                // Target speed one object size per second, with a gain that saturates the
                // motor at its force for any speed error above 1e-3 of that.
                let speed = rho;
                j.data
                    .set_motor_velocity(JointAxis::LinX, speed, 1e3 * f / speed)
                    .set_motor_max_force(JointAxis::LinX, f);
            }
        }
    }

    /// Impedance mode: from now on rig `r`'s finger `k` is held about where it is now, `x_k`, by a
    /// spring of stiffness `stiffness` and damping `damping` whose force there is
    /// `force[k]`, never more than `limit`:
    ///
    /// ```text
    /// motor force = clamp( stiffness · (x_k + o_k − x) − damping · ẋ,  ±limit ),  o_k = force_k / stiffness
    /// ```
    ///
    /// The contact is a spring in series with the motor's: the contact compliance is
    /// estimated here as the travel since it first touched per unit of force (`x_j /
    /// force_j`) of the finger `j` that presses hardest, and [`GraspWorld::track_forces`] then moves `o_k` to
    /// make the force read back follow a command.
    pub fn hold_fingers(
        &mut self,
        r: usize,
        force: [f64; 3],
        stiffness: f64,
        damping: f64,
        limit: f64,
    ) {
        let at: [f64; 3] = std::array::from_fn(|k| self.finger_position(r, k));
        // The three contacts are alike (same ball, same mass): the compliance is read off
        // the finger that presses hardest, whose travel is measured best.
        let j = (0..3).fold(0, |j, k| if force[k] > force[j] { k } else { j });
        let contact = (at[j] / force[j]).clamp(0.0, 1e3 / stiffness);
        let compliance = [1.0 / stiffness + contact; 3];
        self.rigs[r].hold = Some(Hold {
            at,
            base: force,
            offset: force.map(|f| f / stiffness),
            trim: [0.0; 3],
            compliance,
            stiffness,
            damping,
            limit,
        });
        self.apply_hold(r);
    }

    /// In impedance mode, moves each of rig `r`'s fingers' spring so that the finger presses with
    /// `force`: a feed-forward part moves the spring's rest point by the change of force
    /// from the hold's, times the series compliance of the motor's spring and the contact
    /// (the contact's estimated by [`GraspWorld::hold_fingers`]), and a slow integral
    /// part trims it by [`FORCE_TRACKING_GAIN`] of the remaining force error per call. The fingers stay position-held at high frequency: a fast force
    /// loop would leave the object free to roll wherever two contacts share an edge
    /// line. Does nothing before [`GraspWorld::hold_fingers`].
    ///
    /// ```text
    /// rest point_k = x_k + base_k / stiffness + (force_k − base_k) · c + trim_k,
    /// trim_k += g · (force_k − N_k) · c,   base_k the force at the hold, N_k read back
    /// ```
    pub fn track_forces(&mut self, r: usize, force: [f64; 3]) {
        let Some(mut h) = self.rigs[r].hold else {
            return;
        };
        let now = self.finger_forces(r);
        for k in 0..3 {
            h.trim[k] += FORCE_TRACKING_GAIN * (force[k] - now[k].normal) * h.compliance[k];
            h.offset[k] =
                h.base[k] / h.stiffness + (force[k] - h.base[k]) * h.compliance[k] + h.trim[k];
        }
        self.rigs[r].hold = Some(h);
        self.apply_hold(r);
    }

    fn apply_hold(&mut self, r: usize) {
        let Some(h) = self.rigs[r].hold else {
            return;
        };
        for k in 0..3 {
            if let Some(j) = self.impulse_joints.get_mut(self.rigs[r].joints[k], true) {
                j.data
                    .set_motor_position(
                        JointAxis::LinX,
                        h.at[k] + h.offset[k],
                        h.stiffness,
                        h.damping,
                    )
                    .set_motor_max_force(JointAxis::LinX, h.limit);
            }
        }
    }
}
