//! `best --scenario-out`: the best grasp written as a scenario that `calibrate` runs (its
//! simulated breaking loads), and a bad path refused with nothing written.

mod common;

use common::*;
use tempfile::TempDir;

#[test]
fn the_best_grasp_scenario_is_calibrated_end_to_end() {
    let t = TempDir::new().unwrap();
    let file = t.path().join("best.toml");
    let sc = scenario("paper-trapezoid");
    let json = ok(&[
        "best",
        s(&sc),
        "--grid",
        "5",
        "--starts",
        "2",
        "--json",
        "--scenario-out",
        s(&file),
    ]);
    let report: serde_json::Value = serde_json::from_str(&json).unwrap();
    let best = trigrasp::input::Scenario::load(&file).unwrap();
    assert_eq!(best.grasps.len(), 1);
    assert_eq!(best.grasps[0].id, "best-epsilon");
    let contacts = best.grasps[0].contacts.map(|c| [c.point.x, c.point.y]);
    let want: Vec<[f64; 2]> = serde_json::from_value(report["grasp"]["contacts"].clone()).unwrap();
    assert_eq!(contacts.to_vec(), want);
    // The same grasp, friction and frame: check gives the report's ε.
    let csv = ok(&["check", s(&file), "--csv", "--no-expect"]);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let field = |n: &str| row[header.iter().position(|h| *h == n).unwrap()];
    assert_eq!((row[0], field("wrench")), ("best-epsilon", "force_closure"));
    let eps: f64 = field("epsilon").parse().unwrap();
    assert!(
        (eps - report["epsilon"].as_f64().unwrap()).abs() < 1e-12,
        "{eps}"
    );
    let out = t.path().join("cal");
    ok(&[
        "calibrate",
        s(&file),
        "--grasps",
        "1",
        "--directions",
        "2",
        "--output",
        s(&out),
    ]);
    let (header, rows) = read_csv(&out.join("calibration.csv"));
    assert_eq!(rows.len(), 2);
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    for r in &rows {
        assert_eq!(r[col("grasp")], "best-epsilon");
        assert_eq!(r[col("flag")], "ok", "{r:?}");
        assert!(r[col("breaking_load")].parse::<f64>().unwrap() > 0.0);
    }
}

#[test]
fn a_scenario_out_under_a_file_exits_2_and_writes_nothing() {
    let t = TempDir::new().unwrap();
    let blocker = t.path().join("f");
    std::fs::write(&blocker, "x").unwrap();
    let sc = scenario("paper-trapezoid");
    let target = blocker.join("best.toml");
    let o = run(&["best", s(&sc), "--scenario-out", s(&target)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--scenario-out"));
    assert!(o.stdout.is_empty());
    assert_eq!(entries(t.path()).len(), 1);
}
