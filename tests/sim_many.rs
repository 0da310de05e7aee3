//! Grasps simulated together in one world (`simulate_many`) against each simulated alone
//! (`simulate`, one world per grasp and a clone of it per trial): the same records, bit
//! for bit (compared through their `Debug` text, which prints every `f64` exactly), on
//! every bundled shape, with grasps that settle, grasps that do not, grasps whose fingers
//! touch another edge, jobs with no wrench or fewer wrenches than the others, and with the
//! failures that send a shared world's grasps to be simulated alone.
//!
//! Sizes are bounded (about 200 grasps in all, a few wrenches each): seconds in release.

use std::path::Path;

use nalgebra::Vector3;
use trigrasp::grasps::random_grasp;
use trigrasp::input::Scenario;
use trigrasp::sim::{
    simulate, simulate_many, FaultKind, InjectedFault, SimConfig, TrialOutcome, MAX_RIGS,
};
use trigrasp_core::{Friction, Grasp, Polygon};

/// A seeded unit direction `(f_x, f_y, τ/ρ)`, from a small xorshift.
fn dirs(seed: u64, n: usize) -> Vec<Vector3<f64>> {
    let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n)
        .map(|_| Vector3::new(next(), next(), next()).normalize())
        .collect()
}

fn polygon(name: &str) -> Polygon {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml"));
    Scenario::load(&path).expect("a bundled scenario").polygon
}

/// `simulate_many` of the jobs, and `simulate` of each, as text.
fn both(
    p: &Polygon,
    config: &SimConfig,
    jobs: &[(Grasp, Vec<Vector3<f64>>)],
) -> (Vec<String>, Vec<String>) {
    let refs: Vec<_> = jobs.iter().map(|(g, d)| (g, &d[..])).collect();
    let together = simulate_many(p, config, &refs)
        .iter()
        .map(|s| format!("{s:?}"))
        .collect();
    let alone = jobs
        .iter()
        .map(|(g, d)| format!("{:?}", simulate(p, g, config, d)))
        .collect();
    (together, alone)
}

/// `n` random grasps of `p` at `deg`, job `i` with `i % 5` wrenches (none for some).
fn jobs(p: &Polygon, deg: f64, seed: u64, n: u64) -> Vec<(Grasp, Vec<Vector3<f64>>)> {
    let f = Friction::from_half_angle_deg(deg).unwrap();
    (0..n)
        .map(|i| {
            (
                random_grasp(p, f, seed, i),
                dirs(seed * 1000 + i, (i % 5) as usize),
            )
        })
        .collect()
}

#[test]
fn grasps_simulated_together_are_each_simulated_alone_bit_for_bit() {
    let config = SimConfig {
        load_ratio: 0.3,
        ..SimConfig::default()
    };
    for (name, deg) in [
        ("paper-trapezoid", 20.0),
        ("hexagon", 25.0),
        ("l-shape", 30.0),
        ("triangle", 35.0),
    ] {
        let p = polygon(name);
        // 40 grasps: two full worlds of 16 and one of 8.
        let jobs = jobs(&p, deg, 7, 40);
        let (together, alone) = both(&p, &config, &jobs);
        for (i, (a, b)) in together.iter().zip(&alone).enumerate() {
            assert_eq!(a, b, "{name}, grasp {i}");
        }
        // The cases the worlds must have met for the test to mean something.
        let sims: Vec<_> = jobs
            .iter()
            .map(|(g, d)| simulate(&p, g, &config, d))
            .collect();
        let outcomes: Vec<TrialOutcome> = sims
            .iter()
            .flat_map(|s| s.trials.iter().map(|t| t.0))
            .collect();
        assert!(
            sims.iter().filter(|s| s.settled).count() >= 5,
            "{name}: settled"
        );
        assert!(sims.iter().any(|s| !s.settled), "{name}: not settled");
        assert!(outcomes.contains(&TrialOutcome::Held), "{name}: held");
        assert!(
            outcomes.iter().any(|o| !o.held()),
            "{name}: a trial that did not hold"
        );
    }
}

#[test]
fn a_failure_in_a_shared_world_is_reported_as_alone() {
    let p = polygon("paper-trapezoid");
    let config = SimConfig::default();
    let mut jobs = jobs(&p, 20.0, 11, MAX_RIGS as u64 + 3);
    // A non-finite wrench in a job that settles: its trial is a sim_error, the others
    // unchanged.
    let i = (0..jobs.len())
        .find(|&i| simulate(&p, &jobs[i].0, &config, &[]).settled)
        .expect("a grasp that settles");
    jobs[i].1 = vec![
        Vector3::new(f64::NAN, 0.0, 0.0),
        Vector3::new(1.0, 0.0, 0.0),
    ];
    let (together, alone) = both(&p, &config, &jobs);
    assert_eq!(together, alone);
    assert!(together[i].contains("not finite"), "{}", together[i]);
    // A step budget too small for anything: every grasp's settle phase fails.
    let tight = SimConfig {
        step_budget: 5,
        ..SimConfig::default()
    };
    let (together, alone) = both(&p, &tight, &jobs[..6]);
    assert_eq!(together, alone);
    assert!(together.iter().any(|s| s.contains("step budget")));
}

#[test]
fn injected_faults_are_simulated_alone() {
    let p = polygon("paper-trapezoid");
    let jobs = jobs(&p, 20.0, 3, 6);
    for kind in [FaultKind::Panic, FaultKind::NonFinite, FaultKind::Slip] {
        let config = SimConfig {
            inject_fault: Some(InjectedFault { kind, trial: 1 }),
            ..SimConfig::default()
        };
        let (together, alone) = both(&p, &config, &jobs);
        assert_eq!(together, alone, "{kind:?}");
    }
}

#[test]
fn grasps_that_settle_later_than_the_others_of_their_world_are_as_alone() {
    // A stricter rest speed: some L-shape grasps settle a step or two after the others
    // of their world, whose trials have begun by then.
    let config = SimConfig {
        load_ratio: 0.3,
        rest_speed: 0.0005,
        ..SimConfig::default()
    };
    let p = polygon("l-shape");
    let jobs = jobs(&p, 30.0, 7, 80);
    let (together, alone) = both(&p, &config, &jobs);
    for (i, (a, b)) in together.iter().zip(&alone).enumerate() {
        assert_eq!(a, b, "grasp {i}");
    }
    let steps: Vec<u64> = jobs
        .iter()
        .map(|(g, d)| simulate(&p, g, &config, d))
        .filter(|s| s.settled)
        .map(|s| s.settle.steps)
        .collect();
    assert!(
        steps.contains(&36) && steps.iter().any(|&s| s > 36),
        "{steps:?}"
    );
}
