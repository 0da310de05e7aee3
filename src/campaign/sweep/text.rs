//! The readable summary of a sweep.

use super::SweepReport;

impl SweepReport {
    /// A table, one line per half-angle.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{}: {} {}grasps per half-angle, seed {}, {} half-angles in {:.2} s\n",
            self.scenario,
            self.grasps,
            if self.explicit { "explicit " } else { "" },
            self.seed,
            self.rows.len(),
            self.elapsed_s
        );
        let sim = self.rows.iter().any(|r| r.sim.is_some());
        s += "  half-angle  fc paper  fc wrench  disagree  mean α (deg)  mean ε";
        if sim {
            s += "  held (sim)  disagree (sim) [95%]";
        }
        let regions = self.rows.iter().any(|r| r.regions.is_some());
        if regions {
            s += "  regions: grasps  median size";
        }
        s.push('\n');
        for r in &self.rows {
            s += &format!(
                "  {:>10}  {:>8.4}  {:>9.4}  {:>8}  {:>12.4}  {:>6.4}",
                r.half_angle_deg,
                r.fc_fraction_paper(),
                r.fc_fraction_wrench(),
                r.tally.disagreements(),
                r.measure_deg.mean,
                r.epsilon.mean
            );
            if let Some(m) = &r.sim {
                s += &format!(
                    "  {:>10.4}  {:.4} [{:.4}, {:.4}]",
                    m.held_fraction,
                    m.disagreement_rate,
                    m.disagreement_rate_lo,
                    m.disagreement_rate_hi
                );
            }
            if let Some(d) = &r.regions {
                s += &format!("  {:>15}  {:>11.4}", d.count, d.median);
            }
            s.push('\n');
        }
        s += &format!(
            "  critical half-angle: 0 for {} grasps (any friction closes them), none below 90° for {}\n",
            self.critical_zero, self.critical_infinite
        );
        s
    }
}
