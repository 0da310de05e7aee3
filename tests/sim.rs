//! The rapier2d validator, end to end and through the library: a robust force-closure
//! grasp holds, grasps that are not force closure slip, read-back forces balance the
//! load, the output is deterministic (also across thread counts), and bad `[simulation]`
//! input is refused with a one-line error naming the key, leaving no output behind.
//!
//! Sizes are small (tens of grasps): the whole file runs in a few seconds in release.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use approx::assert_relative_eq;
use nalgebra::{Point2, Vector2, Vector3};
use tempfile::TempDir;
use trigrasp::sim::{simulate, SimConfig, TrialOutcome};
use trigrasp::{
    campaign::validate::plan_wrenches, campaign::validate::WrenchPlan, grasps::random_grasp,
};
use trigrasp_core::{wrench_test, Friction, Grasp, Polygon, Verdict};

const H: f64 = 2.598_076_211_353_316;

fn trapezoid() -> Polygon {
    Polygon::new(vec![
        Point2::new(0.0, 0.0),
        Point2::new(6.0, 0.0),
        Point2::new(4.5, H),
        Point2::new(1.5, H),
    ])
    .unwrap()
}

fn grasp_at(p: &Polygon, pts: [(f64, f64); 3], deg: f64) -> Grasp {
    let c = pts.map(|(x, y)| p.contact_at_point(Point2::new(x, y)).unwrap());
    Grasp::new(c, Friction::from_half_angle_deg(deg).unwrap())
}

fn fig8a(p: &Polygon) -> Grasp {
    grasp_at(p, [(1.5, 0.0), (4.5, 0.0), (3.0, H)], 10.0)
}

#[test]
fn the_fig8a_grasp_holds_under_small_loads_in_every_direction() {
    let p = trapezoid();
    let g = fig8a(&p);
    let config = SimConfig {
        load_ratio: 0.05,
        ..SimConfig::default()
    };
    let wrenches = plan_wrenches(&g, "fig8a", true, &WrenchPlan::new(1, 12, &p, &config, 0.0));
    assert!(wrenches.iter().all(|w| w.resistible));
    let dirs: Vec<Vector3<f64>> = wrenches.iter().map(|w| w.dir).collect();
    let sim = simulate(&p, &g, &config, &dirs);
    assert!(sim.settled);
    assert!(sim.mean_normal > 0.0);
    for (k, (o, m)) in sim.trials.iter().enumerate() {
        assert_eq!(*o, TrialOutcome::Held, "trial {k}: {m:?}");
        assert!(m.in_cones(g.friction.mu()), "trial {k}: {m:?}");
        assert_eq!(m.extra_contacts(), 0);
    }
}

#[test]
fn read_back_finger_forces_balance_the_load() {
    let p = trapezoid();
    let g = fig8a(&p);
    let config = SimConfig {
        load_ratio: 0.05,
        ..SimConfig::default()
    };
    let dir = Vector3::new(0.6, -0.8, 0.0);
    let sim = simulate(&p, &g, &config, &[dir]);
    let (o, m) = sim.trials[0];
    assert_eq!(o, TrialOutcome::Held);
    // The object has (almost) stopped: the fingers' net force cancels the load. The
    // object's rotation is below 1e-3 rad, so unrotated normals are good to 1e-3.
    let mut net = Vector2::zeros();
    for (f, c) in m.forces.iter().zip(&g.contacts) {
        let n = c.normal;
        net += n * f.normal + Vector2::new(-n.y, n.x) * f.tangent;
    }
    let load = Vector2::new(dir.x, dir.y) * config.load_ratio * sim.force_limit;
    let scale = sim.force_limit;
    assert_relative_eq!(net.x, -load.x, epsilon = 0.01 * scale);
    assert_relative_eq!(net.y, -load.y, epsilon = 0.01 * scale);
}

#[test]
fn grasps_that_are_not_force_closure_slip() {
    let p = trapezoid();
    // Three fingers on the base, all pushing up: pushed off while settling.
    let below = grasp_at(&p, [(1.0, 0.0), (2.0, 0.0), (4.0, 0.0)], 10.0);
    assert_eq!(wrench_test(&below).verdict, Verdict::None);
    let sim = simulate(&p, &below, &SimConfig::default(), &[Vector3::x()]);
    assert!(!sim.settled);
    assert_eq!(sim.trials[0].0, TrialOutcome::SlippedSettling);

    // Sample grasp 107 of seed 1 is not force closure yet settles; its escape wrench
    // (which it provably cannot resist) moves it.
    let g = random_grasp(&p, Friction::from_half_angle_deg(10.0).unwrap(), 1, 107);
    assert_ne!(wrench_test(&g).verdict, Verdict::ForceClosure);
    let w = plan_wrenches(
        &g,
        "107",
        false,
        &WrenchPlan::new(1, 0, &p, &SimConfig::default(), 0.0),
    );
    assert_eq!(w.len(), 1);
    assert!(!w[0].resistible);
    let sim = simulate(&p, &g, &SimConfig::default(), &[w[0].dir]);
    assert_ne!(sim.trials[0].0, TrialOutcome::Held, "{sim:?}");
}

#[test]
fn a_non_convex_object_is_simulated_as_a_compound() {
    // An L: a force-closure grasp across the foot (two fingers below, one on top).
    let l = Polygon::new(vec![
        Point2::new(0.0, 0.0),
        Point2::new(4.0, 0.0),
        Point2::new(4.0, 1.0),
        Point2::new(1.0, 1.0),
        Point2::new(1.0, 4.0),
        Point2::new(0.0, 4.0),
    ])
    .unwrap();
    let g = grasp_at(&l, [(0.5, 0.0), (3.0, 0.0), (2.0, 1.0)], 15.0);
    assert_eq!(wrench_test(&g).verdict, Verdict::ForceClosure);
    let config = SimConfig {
        load_ratio: 0.02,
        ..SimConfig::default()
    };
    let sim = simulate(&l, &g, &config, &[Vector3::x(), -Vector3::y()]);
    assert!(sim.settled, "{sim:?}");
    assert!(sim.trials.iter().all(|(o, _)| o.held()), "{sim:?}");
}

// ---- the command line ----

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trigrasp"))
}

fn scenario() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-trapezoid.toml")
}

fn run(args: &[&str], envs: &[(&str, &str)]) -> Output {
    let mut c = bin();
    c.args(args);
    for (k, v) in envs {
        c.env(k, v);
    }
    c.output().expect("run trigrasp")
}

fn validate_into(dir: &Path, threads: &str) -> (Vec<u8>, Vec<u8>) {
    let out = run(
        &[
            "validate",
            scenario().to_str().unwrap(),
            "--grasps",
            "40",
            "--wrenches",
            "4",
            "--seed",
            "3",
            "--output",
            dir.to_str().unwrap(),
            "--json",
        ],
        &[("RAYON_NUM_THREADS", threads)],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(json["grasps"], 40);
    assert_eq!(json["wrenches_per_grasp"], 4);
    for m in ["paper", "wrench"] {
        let g = &json["methods"][m]["per_grasp"];
        let sum: u64 = ["fc_held", "fc_slipped", "nonfc_held", "nonfc_slipped"]
            .iter()
            .map(|k| g[k].as_u64().unwrap())
            .sum();
        assert_eq!(sum, 40);
    }
    (
        fs::read(dir.join("grasps.csv")).unwrap(),
        fs::read(dir.join("trials.csv")).unwrap(),
    )
}

#[test]
fn validate_is_deterministic_across_runs_and_thread_counts() {
    let t = TempDir::new().unwrap();
    let a = validate_into(&t.path().join("a"), "2");
    let b = validate_into(&t.path().join("b"), "2");
    let c = validate_into(&t.path().join("c"), "1");
    assert!(a == b, "same command, different bytes");
    assert!(a == c, "1 thread and 2 threads differ");
    let grasps = String::from_utf8(a.0).unwrap();
    assert_eq!(grasps.lines().count(), 41);
    assert!(grasps.starts_with(
        "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg,ref_x,ref_y,torque_scale,paper,wrench,sim_margin,\
         measure_deg,epsilon,epsilon_linf,critical_half_angle_deg,sim,"
    ));
    // Every disagreement is a scenario that loads again, inside the directory, with its
    // picture beside it.
    for e in fs::read_dir(t.path().join("a/disagreements")).unwrap() {
        let p = e.unwrap().path();
        match p.extension().unwrap().to_str().unwrap() {
            "toml" => {
                trigrasp::input::Scenario::load(&p).expect("a replayable scenario");
                let svg = fs::read_to_string(p.with_extension("svg")).expect("its picture");
                assert!(svg.starts_with("<svg") && svg.contains("disagree with the simulation"));
            }
            "svg" => assert!(p.with_extension("toml").is_file()),
            other => panic!("unexpected file {other} in disagreements/"),
        }
    }
}

fn bad_scenario(extra: &str, contact: &str) -> String {
    format!(
        "name = \"bad\"\n[object]\nvertices = [[0, 0], [6, 0], [4.5, {H}], [1.5, {H}]]\n\
         [friction]\nhalf_angle_deg = 10\n[[grasps]]\ncontacts = [[1.5, 0], [4.5, 0], {contact}]\n{extra}"
    )
}

fn assert_refused(text: &str, needle: &str) {
    let t = TempDir::new().unwrap();
    let file = t.path().join("s.toml");
    fs::write(&file, text).unwrap();
    let dir = t.path().join("out");
    let out = run(
        &[
            "validate",
            file.to_str().unwrap(),
            "--output",
            dir.to_str().unwrap(),
        ],
        &[],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: ") && err.contains(needle), "{err}");
    assert!(!dir.exists(), "output left behind");
    let left: Vec<_> = fs::read_dir(t.path()).unwrap().collect();
    assert_eq!(left.len(), 1, "temporary files left behind");
}

#[test]
fn bad_simulation_input_is_refused_naming_the_key() {
    let top = format!("[3, {H}]");
    assert_refused(
        &bad_scenario("[simulation]\ndt = -1\n", &top),
        "simulation.dt",
    );
    assert_refused(
        &bad_scenario("[simulation]\nsqueeze_fraction = 1.5\n", &top),
        "simulation.squeeze_fraction",
    );
    assert_refused(
        &bad_scenario("[simulation]\nslip_tolerance = 0.005\n", &top),
        "simulation.slip_tolerance",
    );
    assert_refused(
        &bad_scenario("[simulation]\nfinger_radiuss = 0.01\n", &top),
        "finger_radiuss",
    );
    assert_refused(&bad_scenario("", "[3, 1]"), "contact 3");
}

#[test]
fn a_bad_load_ratio_option_is_refused() {
    let out = run(
        &[
            "validate",
            scenario().to_str().unwrap(),
            "--grasps",
            "1",
            "--load-ratio=-0.1",
        ],
        &[],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--load-ratio"));
}

#[test]
fn the_validate_gate_fails_with_exit_1() {
    let t = TempDir::new().unwrap();
    let file = t.path().join("g.toml");
    // The Fig. 8(a) grasp is force closure, but a load of five times the preload exceeds
    // what the squeeze can hold: it slips, a disagreement, and a rate of 0 fails.
    let text = bad_scenario(
        "[simulation]\nload_ratio = 5.0\n[expect]\nmax_disagreement_rate = 0.0\n",
        &format!("[3, {H}]"),
    );
    fs::write(&file, text).unwrap();
    let out = run(
        &["validate", file.to_str().unwrap(), "--wrenches", "8"],
        &[],
    );
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn every_shipped_scenario_passes_its_validate_gate_at_full_size() {
    // 2,000 grasps × 16 wrenches each, as shipped (about 2 s each on 2 cores).
    for name in ["trapezoid-validate", "triangle", "hexagon", "l-shape"] {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml"));
        let out = run(&["validate", file.to_str().unwrap(), "--json"], &[]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name}: {}",
            String::from_utf8_lossy(&out.stdout)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        // Every force-closure grasp settles (the chosen squeeze), and the gate is the
        // capacity's.
        assert_eq!(
            v["slipped_settling"]["force_closure"].as_u64(),
            Some(0),
            "{name}"
        );
        assert_eq!(
            v["expect"]["checks"][0]["key"].as_str(),
            Some("max_capacity_disagreement_rate"),
            "{name}"
        );
    }
}

/// The two trapezoid force-closure grasps that the kinematic-overlap grip of earlier
/// versions called "slipped" at load ratio 0.02 (seed 1, 2,000 grasps × 16 wrenches): an
/// artifact of its hold criterion. With the force-limited grip, a ramped load and holds
/// judged at rest, every trial agrees with the bounded-force capacity at 0.02, 0.1 and
/// 0.2, and at 0.02 (well below their capacities) they hold every wrench.
#[test]
fn the_old_grips_false_slips_852_and_1799_agree_with_the_capacity() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/regressions");
    for name in ["trapezoid-852.toml", "trapezoid-1799.toml"] {
        let path = dir.join(name);
        for load in ["0.02", "0.1", "0.2"] {
            let out = run(
                &[
                    "validate",
                    path.to_str().unwrap(),
                    "--wrenches",
                    "16",
                    "--load-ratio",
                    load,
                    "--json",
                ],
                &[],
            );
            assert_eq!(out.status.code(), Some(0), "{name} at {load}");
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            let t = &v["methods"]["capacity"]["per_trial"];
            assert_eq!(t["hold_slipped"].as_u64(), Some(0), "{name} at {load}: {t}");
            assert_eq!(t["slip_held"].as_u64(), Some(0), "{name} at {load}: {t}");
            assert!(
                t["hold_held"].as_u64().unwrap() >= 7,
                "{name} at {load}: {t}"
            );
            if load == "0.02" {
                let g = &v["methods"]["wrench"]["per_grasp"];
                assert_eq!(g["fc_held"].as_u64(), Some(1), "{name} at {load}: {g}");
            }
        }
    }
}
