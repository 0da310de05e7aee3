//! `sweep --regions`: the regions' size at each half-angle is what `grasp_regions` gives
//! the first grasps, a run without the flag journals and writes what it always did, a
//! cut run resumes and shards merge to the bytes of the whole run, and bad flags exit 2
//! leaving nothing.

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use common::*;
use tempfile::TempDir;
use trigrasp_core::{paper_trapezoid, wrench_verdict, Friction, Verdict};

/// A sweep of the paper trapezoid at 10°, 20° and 30° over 300 grasps into `out`.
fn args(out: &Path, extra: &[&str]) -> Vec<String> {
    let sc = scenario("paper-trapezoid");
    let mut a = vec![
        "sweep",
        s(&sc),
        "--half-angles",
        "10:30:10",
        "--grasps",
        "300",
        "--output",
        s(out),
    ];
    a.extend(extra);
    a.into_iter().map(String::from).collect()
}

fn run_ok(a: &[String]) {
    let o = run_owned(a);
    assert!(
        o.status.success(),
        "{a:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn the_columns_are_the_regions_of_the_first_force_closure_grasps() {
    let t = TempDir::new().unwrap();
    let out = t.path().join("out");
    run_ok(&args(&out, &["--regions", "--regions-grasps", "120"]));
    let (header, rows) = read_csv(&out.join("sweep.csv"));
    let mut want = trigrasp::campaign::sweep::sweep_columns(false);
    want.extend(trigrasp::campaign::sweep::SWEEP_REGIONS_COLUMNS);
    assert_eq!(header, want);
    let polygon = paper_trapezoid();
    for (row, deg) in rows.iter().zip([10.0, 20.0, 30.0]) {
        let f = Friction::from_half_angle_deg(deg).unwrap();
        let sizes: Vec<f64> = (0..120)
            .map(|i| trigrasp::grasps::random_grasp(&polygon, f, 1, i))
            .filter(|g| wrench_verdict(g) == Verdict::ForceClosure)
            .map(|g| match trigrasp::evaluate::grasp_regions(&polygon, &g) {
                Ok(Some((_, r))) => r.min_fraction(),
                _ => 0.0,
            })
            .collect();
        let d = trigrasp::evaluate::Distribution::of(sizes);
        assert!(d.count > 5, "{deg}°: {} grasps", d.count);
        assert!(d.median > 0.0);
        assert_eq!(row[9], d.count.to_string(), "{deg}°");
        assert_eq!(row[10], d.mean.to_string(), "{deg}°");
        assert_eq!(row[11], d.median.to_string(), "{deg}°");
    }
}

#[test]
fn without_the_flag_nothing_changes_and_with_it_only_the_columns_are_added() {
    let t = TempDir::new().unwrap();
    let (plain, with) = (t.path().join("plain"), t.path().join("with"));
    run_ok(&args(&plain, &[]));
    run_ok(&args(&with, &["--regions"]));
    let records = fs::read_to_string(plain.join(".trigrasp-run/records.jsonl")).unwrap();
    assert!(
        !records.contains("\"r\""),
        "a record without --regions has sizes"
    );
    let manifest = fs::read_to_string(plain.join(".trigrasp-run/manifest.json")).unwrap();
    assert!(!manifest.contains("regions"));
    let (h0, r0) = read_csv(&plain.join("sweep.csv"));
    let (h1, r1) = read_csv(&with.join("sweep.csv"));
    assert_eq!(h0, trigrasp::campaign::sweep::sweep_columns(false));
    assert_eq!(h1[..h0.len()], h0[..]);
    for (a, b) in r0.iter().zip(&r1) {
        assert_eq!(a[..], b[..a.len()]);
    }
    // The charts and critical.csv do not depend on the regions.
    for name in ["critical.csv", "fc_fraction.svg", "measures.svg"] {
        assert_eq!(
            fs::read(plain.join(name)).unwrap(),
            fs::read(with.join(name)).unwrap()
        );
    }
}

#[test]
fn a_cut_run_resumes_to_the_bytes_of_the_whole_run() {
    let t = TempDir::new().unwrap();
    let (whole, part) = (t.path().join("whole"), t.path().join("part"));
    let extra = ["--regions", "--regions-grasps", "200"];
    run_ok(&args(&whole, &extra));
    run_ok(&args(&part, &extra));
    // Cut back to 150 committed grasps, as a kill after that commit leaves it.
    let m = part.join(".trigrasp-run/manifest.json");
    let mut v: serde_json::Value = serde_json::from_str(&fs::read_to_string(&m).unwrap()).unwrap();
    let records = fs::read_to_string(part.join(".trigrasp-run/records.jsonl")).unwrap();
    let keep: usize = records.lines().take(150).map(|l| l.len() + 1).sum();
    v["units_done"] = 150.into();
    v["complete"] = false.into();
    let sum = trigrasp::output::FileSum::of(&records.as_bytes()[..keep]);
    v["files"][".trigrasp-run/records.jsonl"] = serde_json::to_value(sum).unwrap();
    v["files"]
        .as_object_mut()
        .unwrap()
        .retain(|k, _| k.starts_with(".trigrasp-run/"));
    fs::write(&m, serde_json::to_string_pretty(&v).unwrap() + "\n").unwrap();
    for name in [
        "sweep.csv",
        "critical.csv",
        "fc_fraction.svg",
        "measures.svg",
    ] {
        fs::remove_file(part.join(name)).unwrap();
    }
    // Resuming with other --regions settings is another run: refused.
    let o = run_owned(&args(&part, &["--regions", "--resume"]));
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    run_ok(&args(&part, &[&extra[..], &["--resume"]].concat()));
    assert!(tree(&part) == tree(&whole), "resumed bytes differ");
}

#[test]
fn three_shards_merge_to_the_bytes_of_the_whole_run() {
    let t = TempDir::new().unwrap();
    let whole = t.path().join("whole");
    let extra = ["--regions", "--regions-grasps", "100"];
    run_ok(&args(&whole, &extra));
    let dirs: Vec<PathBuf> = (0..3)
        .map(|k| {
            let d = t.path().join(format!("shard{k}"));
            let spec = format!("{k}/3");
            run_ok(&args(&d, &[&extra[..], &["--shard", &spec]].concat()));
            d
        })
        .collect();
    let merged = t.path().join("merged");
    let mut a = vec!["merge".to_string()];
    a.extend(dirs.iter().map(|d| s(d).to_string()));
    a.extend(["--output", s(&merged), "--keep-journal"].map(String::from));
    run_ok(&a);
    assert!(run_tree(&merged) == run_tree(&whole), "merged bytes differ");
}

#[test]
fn regions_grasps_without_regions_or_zero_exit_2_and_leave_nothing() {
    let t = TempDir::new().unwrap();
    for (extra, needle) in [
        (&["--regions-grasps", "5"][..], "--regions"),
        (
            &["--regions", "--regions-grasps", "0"][..],
            "--regions-grasps",
        ),
    ] {
        let out = t.path().join("out");
        let o = run_owned(&args(&out, extra));
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(needle),
            "{extra:?}"
        );
        assert!(!out.exists(), "{extra:?} wrote {}", out.display());
    }
}
