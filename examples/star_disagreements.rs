//! Which side the physics takes where the paper's method and the exact test disagree on
//! the agreement study's random star-shaped (non-convex) polygons.
//!
//! ```text
//! cargo run --release --example star_disagreements -- [GRASPS] [OUT_DIR]
//! ```
//!
//! Scans `GRASPS` grasps of the `star` family (seed 1, half-angles 1°–60°, as
//! `trigrasp agree`), and for every disagreement simulates the grasp on its polygon with
//! 16 random wrenches and the escape wrench, at load ratios 0.02 and 0.1. With `OUT_DIR`,
//! writes each as a replayable scenario (`trigrasp validate FILE --wrenches 16`).

use trigrasp::sim::SimConfig;
use trigrasp::{
    campaign::agree::AgreeConfig, campaign::validate::plan_wrenches,
    campaign::validate::WrenchPlan, evaluate::Evaluation, grasps::Family, input::ExplicitGrasp,
    input::Scenario,
};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let grasps: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(200_000);
    let out = args.get(2).map(std::path::PathBuf::from);
    let a = AgreeConfig::default();
    let (lo, hi) = (a.min_half_angle_deg, a.max_half_angle_deg);
    println!("index,half_angle_deg,paper,wrench,margin,load_ratio,settled,held_trials,trials,escape_outcome");
    for i in 0..grasps {
        let g = Family::Star.grasp(a.seed, i, lo, hi);
        let e = Evaluation::of(&g);
        if e.agrees() {
            continue;
        }
        let Some(polygon) = Family::Star.polygon_of(a.seed, i, lo, hi) else {
            continue;
        };
        let id = format!("star-{i}");
        let w = plan_wrenches(
            &g,
            &id,
            e.wrench.is_force_closure(),
            &WrenchPlan::new(a.seed, 16, &polygon, &SimConfig::default(), 0.0),
        );
        let dirs: Vec<_> = w.iter().map(|w| w.dir).collect();
        for load_ratio in [0.02, 0.1] {
            let config = SimConfig {
                load_ratio,
                ..SimConfig::default()
            };
            let s = trigrasp::sim::simulate(&polygon, &g, &config, &dirs);
            let held = s.trials.iter().filter(|(o, _)| o.held()).count();
            let escape = w
                .iter()
                .zip(&s.trials)
                .find(|(w, _)| w.kind == trigrasp::campaign::validate::WrenchKind::Escape)
                .map_or("none", |(_, (o, _))| o.as_str());
            println!(
                "{i},{},{},{},{},{load_ratio},{},{held},{},{escape}",
                g.friction.half_angle_deg(),
                e.paper,
                e.wrench,
                e.wrench_margin,
                s.settled,
                s.trials.len()
            );
        }
        if let Some(dir) = &out {
            std::fs::create_dir_all(dir).expect("create OUT_DIR");
            let sc = Scenario {
                name: id.clone(),
                description: None,
                polygon: polygon.clone(),
                friction: g.friction,
                sampling: trigrasp::input::Sampling {
                    grasps: 1,
                    seed: a.seed,
                },
                grasps: vec![ExplicitGrasp {
                    id: id.clone(),
                    contacts: g.contacts,
                    expect: None,
                }],
                expect: Default::default(),
                simulation: SimConfig::default(),
                torque: trigrasp_core::TorqueFrame::new(polygon.centroid(), 1.0)
                    .expect("the centroid is finite"),
            };
            let text = star_scenario(&sc, &e);
            std::fs::write(dir.join(format!("{id}.toml")), text).expect("write scenario");
        }
    }
}

fn star_scenario(sc: &Scenario, e: &Evaluation) -> String {
    let v: Vec<String> = sc
        .polygon
        .vertices()
        .iter()
        .map(|p| format!("[{:?}, {:?}]", p.x, p.y))
        .collect();
    let c: Vec<String> = sc.grasps[0]
        .contacts
        .iter()
        .map(|c| format!("[{:?}, {:?}]", c.point.x, c.point.y))
        .collect();
    format!(
        "# Star-family grasp of `trigrasp agree` (seed 1) where paper = {} and wrench = {}.\n\
         # Replay: trigrasp validate THIS_FILE --wrenches 16\n\
         name = {:?}\n\n[object]\nvertices = [{}]\n\n[friction]\nhalf_angle_deg = {:?}\n\n\
         [sampling]\nseed = {}\n\n[[grasps]]\nid = {:?}\ncontacts = [{}]\n",
        e.paper,
        e.wrench,
        sc.name,
        v.join(", "),
        sc.friction.half_angle_deg(),
        sc.sampling.seed,
        sc.grasps[0].id,
        c.join(", ")
    )
}
