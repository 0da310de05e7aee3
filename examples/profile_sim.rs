//! Profiling aid: the simulation part of `trigrasp bench` (64 force-closure trapezoid
//! grasps, 16 wrenches each), on one thread, `ROUNDS` times (first argument, default 5),
//! with the default physics or the `[simulation]` keys given as TOML in the second argument
//! (e.g. `'friction_passes = 8'`).
//! The grasps are simulated 16 at a time in one world (`simulate_many`, as `validate`
//! does); with `TRIGRASP_ALONE` set in the environment, one world per grasp (`simulate`).
//! Prints the trials per second of CPU time on this thread and a fingerprint of every
//! outcome, motion and force (the same fingerprint means the same simulated results).
use std::hash::{Hash, Hasher};
use std::time::Instant;

use trigrasp::campaign::validate::{plan_wrenches, WrenchPlan};
use trigrasp::grasps::random_grasp;
use trigrasp::sim::{simulate, simulate_many, SimConfig};
use trigrasp_core::{paper_trapezoid, wrench_verdict, Friction, Verdict};

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let p = paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).expect("10° is valid");
    let config: SimConfig = match std::env::args().nth(2) {
        Some(t) => toml::from_str(&t).expect("[simulation] keys as TOML"),
        None => SimConfig::default(),
    };
    let plan = WrenchPlan::new(1, 16, &p, &config, 0.0);
    let work: Vec<_> = (0..)
        .map(|i| random_grasp(&p, f, 1, i))
        .filter(|g| wrench_verdict(g) == Verdict::ForceClosure)
        .take(64)
        .enumerate()
        .map(|(i, g)| {
            let dirs: Vec<_> = plan_wrenches(&g, &i.to_string(), true, &plan)
                .iter()
                .map(|w| w.dir)
                .collect();
            (g, dirs)
        })
        .collect();
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    let (mut trials, mut steps) = (0usize, 0u64);
    let start = Instant::now();
    let alone = std::env::var_os("TRIGRASP_ALONE").is_some();
    let jobs: Vec<_> = work.iter().map(|(g, d)| (g, &d[..])).collect();
    for round in 0..rounds {
        let sims = if alone {
            work.iter()
                .map(|(g, d)| simulate(&p, g, &config, d))
                .collect()
        } else {
            simulate_many(&p, &config, &jobs)
        };
        for s in sims {
            if round == 0 {
                format!("{:?}", (s.settled, s.settle, &s.trials, &s.errors)).hash(&mut hasher);
                steps += s.settle.steps + s.trials.iter().map(|t| t.1.steps).sum::<u64>();
            }
            trials += s.trials.len();
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "{trials} trials in {secs:.3} s: {:.0} trials/s on one thread; {steps} steps a round; fingerprint {:016x}",
        trials as f64 / secs,
        hasher.finish()
    );
}
