//! The replayable scenario of a grasp that disagreed with the simulation
//! (`disagreements/NNNNNN-id.toml`).

use super::{GraspRecord, ValidateConfig};
use crate::input::Scenario;

/// A replayable scenario for one disagreeing grasp: the object, friction, seed, the
/// physics and the grasp itself, headed by comments saying what disagreed and how to
/// replay it (`trigrasp validate FILE --wrenches K` gives the same wrenches: they depend
/// on the seed and the grasp id only).
pub fn disagreement_scenario(
    r: &GraspRecord,
    scenario: &Scenario,
    config: &ValidateConfig,
) -> String {
    let mut s = String::new();
    s += &format!(
        "# Disagreement found by `trigrasp validate` on scenario {:?}, grasp {:?}.\n",
        scenario.name, r.id
    );
    s += &format!(
        "# paper: {}, wrench: {}, sim_margin {}; simulation: {}.\n",
        r.evaluation.paper,
        r.evaluation.wrench,
        r.margin,
        r.outcome().as_str(),
    );
    let load = config.sim.load_ratio * r.sim.force_limit;
    for (k, p) in r.capacity_disagreements(config) {
        let (w, (o, m)) = (&r.wrenches[k], &r.sim.trials[k]);
        let f = &m.forces;
        s += &format!(
            "# trial {k} ({}): direction ({}, {}, {}), load {} = {} x capacity {} (band {}): predicted {}, but {} ({}). Final state: displacement {}, rotation {} rad, {} steps, finger normal forces {}, {}, {} (limit {}).\n",
            w.kind.as_str(),
            w.dir.x,
            w.dir.y,
            w.dir.z,
            load,
            if w.capacity > 0.0 { load / w.capacity } else { f64::INFINITY },
            w.capacity,
            config.band,
            p.as_str(),
            o.as_str(),
            match p {
                super::Prediction::Hold => "hold_slipped: it slipped below the capacity",
                _ => "slip_held: it held above the capacity",
            },
            m.displacement,
            m.rotation,
            m.steps,
            f[0].normal,
            f[1].normal,
            f[2].normal,
            r.sim.force_limit
        );
    }
    s += &format!(
        "# Replay: trigrasp validate THIS_FILE --wrenches {}\n",
        config.wrenches
    );
    s += &format!(
        "name = {}\n",
        toml_str(&format!("{}-{}", scenario.name, r.id))
    );
    s += "\n[object]\nvertices = [";
    let v: Vec<String> = scenario
        .polygon
        .vertices()
        .iter()
        .map(|p| format!("[{:?}, {:?}]", p.x, p.y))
        .collect();
    s += &v.join(", ");
    s += "]\n\n[friction]\n";
    s += &format!(
        "half_angle_deg = {:?}\n",
        scenario.friction.half_angle_deg()
    );
    s += &format!("\n[sampling]\nseed = {}\n", config.seed);
    s += "\n[simulation]\n";
    s += &toml::to_string(&config.sim).unwrap_or_default();
    s += "\n[[grasps]]\n";
    s += &format!("id = {}\n", toml_str(&r.id));
    let c: Vec<String> = r
        .grasp
        .contacts
        .iter()
        .map(|c| format!("[{:?}, {:?}]", c.point.x, c.point.y))
        .collect();
    s += &format!("contacts = [{}]\n", c.join(", "));
    s
}

/// A TOML basic string.
fn toml_str(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out += "\\\"",
            '\\' => out += "\\\\",
            c if c.is_control() => out += &format!("\\u{:04X}", c as u32),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
