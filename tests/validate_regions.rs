//! `validate --regions`: 8 corners per grasp with regions, at the ends of its intervals,
//! most of whose predicted holds hold on the Fig. 8(a) scenario; nothing changes without
//! the flag; a killed run resumes and shards merge to the bytes of the whole run; the
//! flag without `--output` exits 2 leaving nothing.

mod common;

use std::path::{Path, PathBuf};

use common::*;
use tempfile::TempDir;
use trigrasp::campaign::validate::{CORNERS, CORNER_INSET};

fn owned(a: &[&str]) -> Vec<String> {
    a.iter().map(|s| s.to_string()).collect()
}

fn run_ok(a: &[String]) -> String {
    let o = run_owned(a);
    assert!(
        o.status.success(),
        "{a:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// `validate` of scenarios/paper-fig8a.toml (the Fig. 8(a) grasp and grasps of the kinds
/// of Figs. 7(b)–(d), 10°) into `out`.
fn fig8a(out: &Path, extra: &[&str]) -> Vec<String> {
    let sc = scenario("paper-fig8a");
    let mut a = owned(&["validate", s(&sc), "--no-expect", "--output", s(out)]);
    a.extend(owned(extra));
    a
}

#[test]
fn every_grasp_with_regions_has_its_8_corners_at_the_ends_of_its_intervals() {
    let t = TempDir::new().unwrap();
    let out = t.path().join("v");
    let json: serde_json::Value =
        serde_json::from_str(&run_ok(&fig8a(&out, &["--regions", "--json"]))).unwrap();
    let path = scenario("paper-fig8a");
    let sc = trigrasp::input::Scenario::load(&path).unwrap();
    let regions = trigrasp::evaluate::regions(&sc, sc.friction, "fig8a").unwrap();
    let (header, rows) = read_csv(&out.join("regions.csv"));
    assert_eq!(header, trigrasp::campaign::validate::REGION_CORNER_COLUMNS);
    let with: Vec<_> = regions
        .grasps
        .iter()
        .filter(|g| !g.regions.is_empty())
        .collect();
    assert_eq!(with.len(), 4, "all four grasps are force closure at 10°");
    assert_eq!(rows.len(), CORNERS * with.len());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for (g, block) in with.iter().zip(rows.chunks(CORNERS)) {
        for (k, row) in block.iter().enumerate() {
            assert_eq!(
                (row[0].as_str(), row[1].as_str()),
                (g.id.as_str(), &*k.to_string())
            );
            assert_eq!(row[col("wrench")], "force_closure", "{} corner {k}", g.id);
            let mut moved: f64 = 0.0;
            for (j, interval) in g.regions.iter().enumerate() {
                let end = if (k >> j) & 1 == 0 {
                    interval.from
                } else {
                    interval.to
                };
                let x: f64 = row[2 + 2 * j].parse().unwrap();
                let y: f64 = row[3 + 2 * j].parse().unwrap();
                let (a, b) = sc.polygon.edge(interval.edge);
                let d = ((x - end[0]).powi(2) + (y - end[1]).powi(2)).sqrt();
                let len = (b - a).norm();
                assert!(
                    d <= CORNER_INSET * len + 1e-9,
                    "{} corner {k} contact {j}: {d}",
                    g.id
                );
                moved = moved.max(d / len);
            }
            let inset: f64 = row[col("inset")].parse().unwrap();
            assert!(
                (inset - moved).abs() < 1e-9,
                "{} corner {k}: {inset} vs {moved}",
                g.id
            );
        }
    }
    // The Fig. 8(a) grasp's bottom intervals reach the bottom corners: moved inward.
    assert!(rows[..CORNERS].iter().any(|r| r[col("inset")] != "0"));
    let r = &json["regions"];
    assert_eq!(r["grasps"], 4);
    assert_eq!(r["corners"], 32);
    let holds = r["predicted_holds"].as_u64().unwrap();
    let held = r["predicted_holds_held"].as_u64().unwrap();
    assert!(holds >= 200, "{r}");
    assert!(held as f64 >= 0.9 * holds as f64, "{r}");
    let sum = |name: &str| -> u64 {
        rows.iter()
            .map(|r| r[col(name)].parse::<u64>().unwrap())
            .sum()
    };
    assert_eq!(sum("predicted_hold"), holds);
    assert_eq!(sum("predicted_hold_held"), held);
    assert_eq!(sum("disagreements"), r["disagreements"].as_u64().unwrap());
}

#[test]
fn without_the_flag_there_is_no_regions_file_key_or_record_and_the_rest_is_the_same() {
    let t = TempDir::new().unwrap();
    let (plain, with) = (t.path().join("plain"), t.path().join("with"));
    let p: serde_json::Value = serde_json::from_str(&run_ok(&fig8a(&plain, &["--json"]))).unwrap();
    run_ok(&fig8a(&with, &["--regions"]));
    assert!(p.get("regions").is_none());
    assert!(!plain.join("regions.csv").exists());
    let records = std::fs::read_to_string(plain.join(".trigrasp-run/records.jsonl")).unwrap();
    assert!(!records.contains("regions"));
    for name in ["grasps.csv", "trials.csv"] {
        assert_eq!(
            std::fs::read(plain.join(name)).unwrap(),
            std::fs::read(with.join(name)).unwrap(),
            "{name}"
        );
    }
    // Replacing the --regions run by one without it removes its regions.csv.
    run_ok(&fig8a(&with, &["--force"]));
    assert!(!with.join("regions.csv").exists());
}

/// 300 random grasps of the paper's trapezoid at 30°, 2 wrenches, with --regions.
fn random_args(out: &Path, extra: &[&str]) -> Vec<String> {
    let sc = scenario("paper-trapezoid");
    let mut a = owned(&[
        "validate",
        s(&sc),
        "--grasps",
        "300",
        "--wrenches",
        "2",
        "--half-angle",
        "30",
        "--no-expect",
        "--regions",
        "--output",
        s(out),
    ]);
    a.extend(owned(extra));
    a
}

#[test]
fn a_killed_run_resumes_to_the_bytes_of_the_whole_run() {
    let t = TempDir::new().unwrap();
    let (whole, killed) = (t.path().join("whole"), t.path().join("killed"));
    run_ok(&random_args(&whole, &[]));
    let mut child = start_and_wait(&random_args(&killed, &[]), &killed, 5);
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(units_done(&killed) > 0);
    run_ok(&random_args(&killed, &["--resume"]));
    assert!(tree(&killed) == tree(&whole), "resumed bytes differ");
}

#[test]
fn two_shards_merge_to_the_bytes_of_the_whole_run() {
    let t = TempDir::new().unwrap();
    let whole = t.path().join("whole");
    let sc = scenario("paper-fig8a");
    let args = |out: &Path, extra: &[&str]| {
        let mut a = owned(&[
            "validate",
            s(&sc),
            "--wrenches",
            "4",
            "--regions",
            "--output",
            s(out),
        ]);
        a.extend(owned(extra));
        a
    };
    run_ok(&args(&whole, &[]));
    let dirs: Vec<PathBuf> = (0..2)
        .map(|k| {
            let d = t.path().join(format!("shard{k}"));
            run_ok(&args(&d, &["--shard", &format!("{k}/2")]));
            d
        })
        .collect();
    let merged = t.path().join("merged");
    let mut a = owned(&["merge"]);
    a.extend(dirs.iter().map(|d| s(d).to_string()));
    a.extend(owned(&["--output", s(&merged), "--keep-journal"]));
    run_ok(&a);
    assert!(run_tree(&merged) == run_tree(&whole), "merged bytes differ");
}

#[test]
fn regions_without_an_output_exits_2_naming_the_flags() {
    let sc = scenario("paper-fig8a");
    let o = run(&["validate", s(&sc), "--regions", "--no-expect"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--regions") && e.contains("--output"), "{e}");
    assert!(o.stdout.is_empty());
}
