//! `calibrate`'s grasps calibrated together (`calibrate_grasps`: up to 16 settled in one
//! world, each round of their bisections one world per direction) against each calibrated
//! alone (`calibrate_grasp`: its own settled world, a clone of it per trial): the same
//! records, bit for bit (compared through their `Debug` text, which prints every `f64`
//! exactly). With grasps that settle late, grasps that do not settle, directions without
//! capacity, one to several directions, several thread counts, and the failures that send
//! a bundle's grasps to be calibrated alone.
//!
//! Sizes are bounded (a few dozen grasps, a few directions each): seconds in release.

use std::path::Path;

use trigrasp::campaign::calibrate::{
    calibrate_grasp, calibrate_grasps, calibration_grasps, CalibrateConfig, GraspCalibration,
    PairFlag, SettleStatus,
};
use trigrasp::input::Scenario;
use trigrasp::sim::{FaultKind, InjectedFault, SimConfig};
use trigrasp_core::Grasp;

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml"));
    Scenario::load(&path).expect("a bundled scenario")
}

/// The first `n` force-closure grasps of the scenario at `deg`, as `calibrate` finds them.
fn grasps(s: &mut Scenario, deg: f64, n: u64, seed: u64) -> Vec<(String, Grasp)> {
    s.friction = trigrasp_core::Friction::from_half_angle_deg(deg).unwrap();
    let config = CalibrateConfig {
        grasps: n,
        directions: 1,
        seed,
        sim: SimConfig::default(),
    };
    calibration_grasps(s, &config).unwrap().0
}

/// `calibrate_grasps` of the grasps on `threads` threads, and `calibrate_grasp` of each,
/// as text; and the records.
fn both(
    s: &Scenario,
    grasps: &[(String, Grasp)],
    directions: usize,
    sim: &SimConfig,
    threads: usize,
) -> (Vec<String>, Vec<String>, Vec<GraspCalibration>) {
    let config = CalibrateConfig {
        grasps: grasps.len() as u64,
        directions,
        seed: 3,
        sim: sim.clone(),
    };
    let plan = config.wrench_plan(&s.polygon);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let stop = std::sync::atomic::AtomicBool::new(false);
    let together = pool.install(|| calibrate_grasps(&s.polygon, grasps, &plan, sim, &stop));
    let alone: Vec<String> = grasps
        .iter()
        .map(|(id, g)| format!("{:?}", calibrate_grasp(&s.polygon, id, g, &plan, sim)))
        .collect();
    let text = together.iter().map(|c| format!("{c:?}")).collect();
    (text, alone, together)
}

fn assert_same(name: &str, together: &[String], alone: &[String]) {
    assert_eq!(together.len(), alone.len(), "{name}");
    for (i, (a, b)) in together.iter().zip(alone).enumerate() {
        assert_eq!(a, b, "{name}, grasp {i}");
    }
}

#[test]
fn grasps_calibrated_together_are_each_calibrated_alone_bit_for_bit() {
    for (name, deg, n, directions, threads) in [
        // 20 grasps: a bundle of 16 and one of 4 (2 threads, 3 directions).
        ("paper-trapezoid", 20.0, 20, 3, 2),
        // One direction on 2 threads: bundles of 8.
        ("paper-trapezoid", 10.0, 17, 1, 2),
        ("hexagon", 25.0, 18, 2, 1),
        ("l-shape", 30.0, 18, 2, 4),
        ("triangle", 35.0, 12, 4, 2),
    ] {
        let mut s = scenario(name);
        let g = grasps(&mut s, deg, n, 5);
        let sim = SimConfig {
            load_ratio: 0.3,
            ..s.simulation.clone()
        };
        let (together, alone, records) = both(&s, &g, directions, &sim, threads);
        assert_same(name, &together, &alone);
        // What the bundles must have met for the test to mean something.
        let pairs: Vec<_> = records.iter().flat_map(|c| &c.pairs).collect();
        assert!(
            pairs.iter().filter(|p| p.flag == PairFlag::Ok).count() >= 5,
            "{name}: bisected pairs"
        );
        assert!(
            records.iter().all(|c| c.pairs.len() == directions),
            "{name}: every direction"
        );
    }
}

/// Grasps that settle after the first of their bundle (a low rest speed on the L, where
/// settling takes longer), and grasps that do not settle.
#[test]
fn late_and_failed_settles_are_calibrated_as_alone() {
    let mut s = scenario("l-shape");
    let g = grasps(&mut s, 30.0, 20, 9);
    let sim = SimConfig {
        rest_speed: 0.0005,
        ..s.simulation.clone()
    };
    let (together, alone, records) = both(&s, &g, 2, &sim, 2);
    assert_same("l-shape, slow rest", &together, &alone);
    assert!(records.iter().any(|c| c.status == SettleStatus::Settled));
    // Settled at different steps: the premise of the late settlers' path.
    let steps: std::collections::BTreeSet<u64> = g
        .iter()
        .map(|(_, grasp)| {
            trigrasp::sim::settled(&s.polygon, grasp, &sim, 0)
                .1
                .settle
                .steps
        })
        .collect();
    assert!(steps.len() >= 2, "the settles all took {steps:?} steps");
    // A squeeze that cannot hold: nothing settles, nothing is simulated.
    let weak = SimConfig {
        settle_tolerance: 1e-9,
        ..s.simulation.clone()
    };
    let (together, alone, records) = both(&s, &g[..5], 2, &weak, 2);
    assert_same("l-shape, no settle", &together, &alone);
    assert!(records.iter().all(|c| c.status == SettleStatus::Unsettled));
}

/// A step budget too small for anything, and injected faults: the bundle's grasps are
/// calibrated alone, and recorded as alone.
#[test]
fn failures_in_a_bundle_are_recorded_as_alone() {
    let mut s = scenario("paper-trapezoid");
    let g = grasps(&mut s, 20.0, 18, 4);
    let tight = SimConfig {
        step_budget: 60,
        ..s.simulation.clone()
    };
    let (together, alone, records) = both(&s, &g, 2, &tight, 2);
    assert_same("step budget", &together, &alone);
    assert!(records
        .iter()
        .flat_map(|c| &c.pairs)
        .any(|p| p.flag == PairFlag::SimError && p.error.contains("step budget")));
    for kind in [FaultKind::Panic, FaultKind::NonFinite, FaultKind::Slip] {
        let sim = SimConfig {
            inject_fault: Some(InjectedFault { trial: 1, kind }),
            ..s.simulation.clone()
        };
        let (together, alone, _) = both(&s, &g[..4], 2, &sim, 2);
        assert_same(&format!("{kind:?}"), &together, &alone);
    }
}

/// A stop keeps the grasps before the first one not finished, each as alone; a stop
/// already set keeps none.
#[test]
fn a_stop_keeps_a_prefix_of_the_records() {
    use std::sync::atomic::{AtomicBool, Ordering};
    let mut s = scenario("paper-trapezoid");
    let g = grasps(&mut s, 20.0, 40, 6);
    let sim = s.simulation.clone();
    let config = CalibrateConfig {
        grasps: g.len() as u64,
        directions: 3,
        seed: 3,
        sim: sim.clone(),
    };
    let plan = config.wrench_plan(&s.polygon);
    let set = AtomicBool::new(true);
    assert!(calibrate_grasps(&s.polygon, &g, &plan, &sim, &set).is_empty());
    let (_, alone, _) = both(&s, &g, 3, &sim, 2);
    for delay_ms in [1, 30, 120] {
        let stop = AtomicBool::new(false);
        let got = std::thread::scope(|scope| {
            scope.spawn(|| {
                std::thread::sleep(std::time::Duration::from_millis(delay_ms));
                stop.store(true, Ordering::SeqCst);
            });
            calibrate_grasps(&s.polygon, &g, &plan, &sim, &stop)
        });
        let got: Vec<String> = got.iter().map(|c| format!("{c:?}")).collect();
        assert_same("stopped", &got, &alone[..got.len()]);
    }
}
