//! The validation summary as the few readable lines `validate` prints.

use super::matrix::MethodReport;
use super::report::ValidateSummary;

impl ValidateSummary {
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
        if let Some(r) = &self.regions {
            let c = &r.counts;
            s += &format!(
                "  region corners: {} corners of {} grasps with regions; {} trials predicted to hold, {} held ({:.4}); {} disagreements, {} borderline, {} corners slipped settling, {} sim_error trials\n",
                c.corners, c.grasps, r.predicted_holds, r.predicted_holds_held, r.predicted_holds_held_fraction,
                r.disagreements, c.capacity.borderline, c.slipped_settling, c.sim_error_trials
            );
        }
        if let Some(e) = &self.expect {
            s += &e.to_text();
        }
        s
    }
}
