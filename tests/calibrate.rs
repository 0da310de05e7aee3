//! `trigrasp calibrate` end to end: the CSV, the JSON summary and the SVG agree with
//! each other and with `validate`'s directions; the bytes are the same across runs,
//! thread counts, SIGKILL or Ctrl-C then `--resume`; failed simulations are left out and
//! counted; bad input exits 2 and writes nothing.
//!
//! Sizes are small (at most ~100 grasps × 2 directions, ~2,000 hold trials per run).

mod common;

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{fails_with, read_csv, run_env, s, scenario, start_and_wait, tree, units_done};
use tempfile::TempDir;

/// The search's constants, as documented.
const CAP: f64 = 8.0;

fn calibrate_args(sc: &Path, grasps: u64, directions: u64, out: &Path) -> Vec<String> {
    [
        "calibrate",
        s(sc),
        "--grasps",
        &grasps.to_string(),
        "--directions",
        &directions.to_string(),
        "--output",
        s(out),
        "--json",
    ]
    .map(String::from)
    .to_vec()
}

/// Runs and asserts exit 0; returns the JSON summary.
fn calibrate_ok(args: &[String], envs: &[(&str, &str)]) -> serde_json::Value {
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = run_env(&a, envs);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{args:?}: {err}");
    assert!(!err.contains("panicked at"), "{err}");
    serde_json::from_slice(&o.stdout).expect("one JSON object")
}

/// The CSV's rows as maps from column name to field.
fn rows(path: &Path) -> Vec<BTreeMap<String, String>> {
    let (header, rows) = read_csv(path);
    rows.into_iter()
        .map(|r| header.iter().cloned().zip(r).collect())
        .collect()
}

fn num(r: &BTreeMap<String, String>, k: &str) -> f64 {
    r[k].parse()
        .unwrap_or_else(|_| panic!("{k} = {:?} is not a number", r[k]))
}

/// The centres of the SVG's filled circles of colour `fill`.
fn circles(svg: &str, fill: &str) -> Vec<(f64, f64)> {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("fill") == Some(fill))
        .map(|n| {
            let at = |a| n.attribute(a).unwrap().parse::<f64>().unwrap();
            (at("cx"), at("cy"))
        })
        .collect()
}

fn type7(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let k = h.floor() as usize;
    if k + 1 >= sorted.len() {
        return sorted[k];
    }
    sorted[k] + (h - k as f64) * (sorted[k + 1] - sorted[k])
}

#[test]
fn a_small_run_writes_a_csv_a_summary_and_a_chart_that_agree() {
    let t = TempDir::new().unwrap();
    let out = t.path().join("cal");
    let sc = scenario("paper-trapezoid");
    let j = calibrate_ok(&calibrate_args(&sc, 6, 3, &out), &[]);
    for key in [
        "grasps",
        "directions",
        "pairs",
        "spearman",
        "median_ratio",
        "ratio_q1",
        "ratio_q3",
        "below_capacity",
        "below_capacity_fraction",
        "above_capacity",
        "unsettled_grasps",
        "sim_error_grasps",
        "sim_error_pairs",
        "capped",
        "timing",
    ] {
        assert!(j.get(key).is_some(), "no {key} in {j}");
    }
    assert_eq!(j["grasps"], 6);
    assert_eq!(j["directions"], 3);
    let (header, _) = read_csv(&out.join("calibration.csv"));
    assert_eq!(header, trigrasp::campaign::calibrate::CALIBRATION_COLUMNS);
    let rows = rows(&out.join("calibration.csv"));
    assert_eq!(rows.len(), 18);
    let f = j["force_limit"].as_f64().unwrap();
    let mut ratios = Vec::new();
    let mut points = Vec::new();
    for r in &rows {
        assert!(["ok", "capped"].contains(&r["flag"].as_str()), "{r:?}");
        let (c, b) = (num(r, "capacity"), num(r, "breaking_load"));
        assert!(c > 0.0 && (0.0..=CAP * c).contains(&b), "{r:?}");
        assert_eq!(num(r, "ratio"), b / c, "{r:?}");
        assert_eq!(num(r, "force_limit"), f);
        assert!(num(r, "capacity_lo") <= c && c <= num(r, "capacity_hi"));
        // The steps are the trials, and agree with the bracket: every load at most
        // bracket_lo held, every other one broke; the breaking load is its middle.
        let steps: Vec<(f64, &str)> = r["steps"]
            .split(';')
            .map(|p| {
                let (l, o) = p.split_once(':').unwrap();
                (l.parse().unwrap(), o)
            })
            .collect();
        assert_eq!(steps.len() as f64, num(r, "trials"));
        assert!((11..=13).contains(&steps.len()), "{r:?}");
        assert_eq!(steps[0].0, 2.0 * c);
        let (lo, hi) = (num(r, "bracket_lo"), num(r, "bracket_hi"));
        for &(load, o) in &steps {
            let held = o == "held" || o == "shifted";
            assert!(held || o == "slipped", "{o}");
            assert_eq!(held, load <= lo, "{r:?}");
        }
        assert_eq!(b, 0.5 * (lo + hi));
        assert!(hi - lo <= 4.0 * c / 1024.0 * (1.0 + 1e-12), "{r:?}");
        ratios.push(b / c);
        points.push((c / f, b / f));
    }
    // The summary is the CSV's.
    assert_eq!(j["pairs"], 18);
    let mut sorted = ratios.clone();
    sorted.sort_by(f64::total_cmp);
    assert_eq!(j["median_ratio"].as_f64().unwrap(), type7(&sorted, 0.5));
    assert_eq!(j["ratio_q1"].as_f64().unwrap(), type7(&sorted, 0.25));
    assert_eq!(j["ratio_q3"].as_f64().unwrap(), type7(&sorted, 0.75));
    let below = ratios.iter().filter(|&&r| r < 0.9).count();
    assert_eq!(j["below_capacity"], below);
    assert_eq!(
        j["below_capacity_fraction"].as_f64().unwrap(),
        below as f64 / 18.0
    );
    let above = ratios.iter().filter(|&&r| r > 1.1).count();
    assert_eq!(j["above_capacity"], above);
    assert_eq!(
        j["above_capacity_fraction"].as_f64().unwrap(),
        above as f64 / 18.0
    );
    let caps: Vec<f64> = rows.iter().map(|r| num(r, "capacity")).collect();
    let breaks: Vec<f64> = rows.iter().map(|r| num(r, "breaking_load")).collect();
    assert_eq!(
        j["spearman"].as_f64().unwrap(),
        trigrasp::campaign::spearman(&caps, &breaks)
    );
    // One point per pair, an affine image of (capacity/F, breaking/F), in row order.
    let svg = common::svg_text(&out.join("calibration.svg"));
    let normal = circles(&svg, &common::hex(trigrasp::picture::SIM_RGB));
    let capped = circles(&svg, &common::hex(trigrasp::picture::REFERENCE_RGB));
    assert_eq!(normal.len() + capped.len(), 18);
    assert!(capped.is_empty());
    common::assert_affine(&normal, &points);
    let texts = common::texts(&svg).join("\n");
    assert!(texts.contains("bounded-force capacity / F"), "{texts}");
    assert!(texts.contains("simulated breaking load / F"), "{texts}");
    assert!(texts.contains("y = x"), "{texts}");
}

/// Direction k of grasp i is validate's trial k of grasp i: same ids (the sample
/// indices of the force-closure grasps), directions and capacities.
#[test]
fn the_directions_and_capacities_are_validates() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let cal = t.path().join("cal");
    let j = calibrate_ok(&calibrate_args(&sc, 4, 3, &cal), &[]);
    let drawn = j["grasps_drawn"].as_u64().unwrap().to_string();
    let val = t.path().join("val");
    common::ok(&[
        "validate",
        s(&sc),
        "--grasps",
        &drawn,
        "--wrenches",
        "3",
        "--output",
        s(&val),
    ]);
    let fc: Vec<String> = rows(&val.join("grasps.csv"))
        .into_iter()
        .filter(|r| r["wrench"] == "force_closure")
        .map(|r| r["id"].clone())
        .collect();
    assert_eq!(
        fc.len(),
        4,
        "the last grasp drawn is the 4th force-closure one"
    );
    let trials: Vec<_> = rows(&val.join("trials.csv"))
        .into_iter()
        .filter(|r| fc.contains(&r["grasp_id"]))
        .collect();
    let cal_rows = rows(&cal.join("calibration.csv"));
    assert_eq!(cal_rows.len(), trials.len());
    for (c, v) in cal_rows.iter().zip(&trials) {
        assert_eq!(c["grasp"], v["grasp_id"]);
        assert_eq!(c["direction"], v["trial"]);
        for (a, b) in [
            ("dir_fx", "dir_fx"),
            ("dir_fy", "dir_fy"),
            ("dir_torque", "dir_torque"),
            ("capacity", "capacity"),
        ] {
            assert_eq!(c[a], v[b], "{c:?} vs {v:?}");
        }
    }
}

#[test]
fn the_bytes_are_the_same_across_runs_thread_counts_kills_and_ctrl_c() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let args = |name: &str| calibrate_args(&sc, 96, 2, &t.path().join(name));
    let whole = calibrate_ok(&args("whole"), &[]);
    let strip = |mut j: serde_json::Value| {
        j.as_object_mut().unwrap().remove("timing");
        j
    };
    let whole = strip(whole);
    let again = strip(calibrate_ok(&args("again"), &[]));
    let one = strip(calibrate_ok(&args("one"), &[("RAYON_NUM_THREADS", "1")]));
    assert_eq!(again, whole);
    assert_eq!(one, whole);
    let reference = tree(&t.path().join("whole"));
    assert!(tree(&t.path().join("again")) == reference);
    assert!(tree(&t.path().join("one")) == reference, "thread count");

    // SIGKILL part-way, then --resume.
    let killed = t.path().join("killed");
    let mut child = start_and_wait(&args("killed"), &killed, 11);
    child.kill().unwrap();
    child.wait().unwrap();
    let done = units_done(&killed);
    assert!(done > 0, "killed after {done} grasps");
    if done < 96 {
        // Unfinished: refused without --resume, and left alone.
        let before = tree(&killed);
        let o = common::run_owned(&args("killed"));
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
        assert!(tree(&killed) == before);
    }
    let mut resume = args("killed");
    resume.push("--resume".into());
    assert_eq!(strip(calibrate_ok(&resume, &[])), whole);
    assert!(tree(&killed) == reference, "SIGKILL then --resume");

    // Ctrl-C: what is done is committed (the grasps finished before the stop, not
    // necessarily a whole batch; a bundle under way is calibrated again on resume), exit
    // 130 with the resume hint.
    let stopped = t.path().join("stopped");
    let child = start_and_wait(&args("stopped"), &stopped, 5);
    assert!(Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap()
        .success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    if o.status.code() == Some(130) {
        assert!(
            err.contains("interrupted:") && err.contains("--resume"),
            "{err}"
        );
        let done = units_done(&stopped);
        assert!(done > 0, "{done}");
        assert!(!stopped.join("calibration.svg").exists());
        let mut resume = args("stopped");
        resume.push("--resume".into());
        assert_eq!(strip(calibrate_ok(&resume, &[])), whole);
    } else {
        assert!(o.status.success(), "{err}");
    }
    assert!(tree(&stopped) == reference, "Ctrl-C then --resume");
}

fn fig8a_with(dir: &Path, simulation: &str) -> PathBuf {
    let text = fs::read_to_string(scenario("paper-fig8a")).unwrap();
    let p = dir.join("faulty.toml");
    fs::write(&p, format!("{text}\n[simulation]\n{simulation}\n")).unwrap();
    p
}

#[test]
fn failed_trials_are_recorded_with_their_reason_and_left_out_of_the_statistics() {
    let t = TempDir::new().unwrap();
    let sc = fig8a_with(t.path(), "inject_fault = { kind = \"panic\", trial = 1 }");
    let out = t.path().join("cal");
    let j = calibrate_ok(&calibrate_args(&sc, 10, 3, &out), &[]);
    let g = j["grasps"].as_u64().unwrap();
    assert_eq!(
        g, 4,
        "the four grasps of the scenario are force closure: {j}"
    );
    assert_eq!(j["sim_error_pairs"].as_u64(), Some(g));
    assert_eq!(j["pairs"].as_u64(), Some(2 * g));
    assert_eq!(j["rows"].as_u64(), Some(3 * g));
    let svg = common::svg_text(&out.join("calibration.svg"));
    assert_eq!(
        circles(&svg, &common::hex(trigrasp::picture::SIM_RGB)).len() as u64
            + circles(&svg, &common::hex(trigrasp::picture::REFERENCE_RGB)).len() as u64,
        2 * g
    );
    for r in rows(&out.join("calibration.csv")) {
        if r["direction"] == "1" {
            assert_eq!(r["flag"], "sim_error", "{r:?}");
            assert!(r["error"].contains("panicked: fault injected"), "{r:?}");
            assert_eq!(r["breaking_load"], "");
            let first = format!("{}:sim_error", 2.0 * num(&r, "capacity"));
            assert_eq!(r["steps"], first, "the first trial failed");
        } else {
            assert!(["ok", "capped"].contains(&r["flag"].as_str()), "{r:?}");
        }
    }
    // A settle phase that fails: every pair of every grasp is left out, the statistics
    // are empty (null), the chart has no point.
    let sc = fig8a_with(t.path(), "step_budget = 5");
    let out = t.path().join("budget");
    let j = calibrate_ok(&calibrate_args(&sc, 10, 2, &out), &[]);
    assert_eq!(j["sim_error_grasps"], j["grasps"]);
    assert_eq!(j["pairs"], 0);
    assert!(
        j["median_ratio"].is_null() && j["spearman"].is_null(),
        "{j}"
    );
    for r in rows(&out.join("calibration.csv")) {
        assert_eq!(r["flag"], "sim_error");
        assert!(r["error"].contains("step budget of 5"), "{r:?}");
    }
    let svg = common::svg_text(&out.join("calibration.svg"));
    assert!(circles(&svg, &common::hex(trigrasp::picture::SIM_RGB)).is_empty());
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let out = t.path().join("never");
    let o = s(&out);
    fails_with(
        &["calibrate", s(&sc), "--directions", "0", "--output", o],
        "--directions: must be at least 1",
    );
    fails_with(
        &["calibrate", s(&sc), "--grasps", "0", "--output", o],
        "--grasps: must be at least 1",
    );
    fails_with(
        &["calibrate", s(&sc), "--grasps", "2000000", "--output", o],
        "--grasps",
    );
    // Explicit grasps none of which is force closure: three fingers under a square.
    let nofc = t.path().join("nofc.toml");
    fs::write(
        &nofc,
        "name = \"nofc\"\n[object]\nvertices = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]\n\
         [friction]\nhalf_angle_deg = 10.0\n[[grasps]]\ncontacts = [[0.2, 0.0], [0.5, 0.0], [0.8, 0.0]]\n",
    )
    .unwrap();
    fails_with(
        &["calibrate", s(&nofc), "--output", o],
        "no force-closure grasp among its 1 explicit grasps",
    );
    assert!(!out.exists(), "a refused run wrote {}", out.display());

    // A finished calibrate run is refused (as validate's are), and so is another
    // command's run directory, both untouched.
    let done = t.path().join("done");
    calibrate_ok(&calibrate_args(&sc, 1, 1, &done), &[]);
    let before = tree(&done);
    let a = calibrate_args(&sc, 1, 1, &done);
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    fails_with(&a, "holds a finished calibrate run");
    assert!(tree(&done) == before);
    let val = t.path().join("val");
    common::ok(&[
        "validate",
        s(&sc),
        "--grasps",
        "2",
        "--wrenches",
        "1",
        "--output",
        s(&val),
    ]);
    let before = tree(&val);
    let mut a = calibrate_args(&sc, 1, 1, &val);
    a.push("--force".into());
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    fails_with(&a, "holds a finished validate run");
    assert!(tree(&val) == before);
}
