//! What `--json` and the notes on standard error say where a number or a choice would
//! otherwise be guessed (issue 14.14): no statistic over zero grasps, a labelled tally
//! matrix, and what `--grasps N` means beside a scenario's explicit `[[grasps]]`.

mod common;

use common::*;
use tempfile::TempDir;

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).expect("JSON")
}

#[test]
fn sample_json_gives_null_for_statistics_over_zero_grasps() {
    // At a half-angle of 0.5° no triangle grasp of these 40 is force closure: the mean
    // and quartiles of every measure are over no grasp.
    let v = json(&ok(&[
        "sample",
        s(&scenario("triangle")),
        "--grasps",
        "40",
        "--half-angle",
        "0.5",
        "--no-expect",
        "--json",
    ]));
    assert_eq!(v["wrench_force_closure"], 0);
    for m in [
        "measure_deg",
        "epsilon",
        "epsilon_linf",
        "critical_half_angle_deg",
    ] {
        let d = &v["measures"][m];
        assert_eq!(d["count"], 0, "{m}: {d}");
        for stat in ["mean", "q1", "median", "q3"] {
            assert!(d[stat].is_null(), "{m}.{stat} over no grasp is {}", d[stat]);
        }
    }
    // Over one or more grasps they are numbers: fraction 0 of 40 is a real 0.
    assert_eq!(v["fc_fraction"], 0.0);
}

#[test]
fn sample_json_of_a_shard_without_grasps_gives_null_fractions() {
    let t = TempDir::new().unwrap();
    let dir = t.path().join("shard");
    // One grasp in two shards: shard 1 has none.
    let v = json(&ok(&[
        "sample",
        s(&scenario("triangle")),
        "--grasps",
        "1",
        "--shard",
        "1/2",
        "--output",
        s(&dir),
        "--json",
    ]));
    assert_eq!(v["grasps"], 0);
    for k in [
        "fc_fraction",
        "fc_stderr",
        "wrench_fc_fraction",
        "wrench_fc_stderr",
    ] {
        assert!(v[k].is_null(), "{k} over no grasp is {}", v[k]);
    }
}

#[test]
fn sweep_json_rows_label_their_tally_matrix() {
    let t = TempDir::new().unwrap();
    let dir = t.path().join("out");
    let v = json(&ok(&[
        "sweep",
        s(&scenario("paper-trapezoid")),
        "--half-angles",
        "10",
        "--grasps",
        "200",
        "--output",
        s(&dir),
        "--json",
    ]));
    let tally = &v["rows"][0]["tally"];
    assert_eq!(tally["rows"], "paper", "{tally}");
    assert_eq!(tally["columns"], "wrench", "{tally}");
    assert_eq!(
        tally["order"],
        serde_json::json!(["force_closure", "marginal", "none"])
    );
    // The diagonal's force-closure cell plus its off-diagonal paper cells are the
    // paper's force-closure count the CSV's fraction states.
    let m = &tally["matrix"];
    let paper_fc: u64 = (0..3).map(|j| m[0][j].as_u64().unwrap()).sum();
    let (header, rows) = read_csv(&dir.join("sweep.csv"));
    let col = header
        .iter()
        .position(|c| c == "fc_fraction_paper")
        .unwrap();
    let fraction: f64 = rows[0][col].parse().unwrap();
    assert_eq!(paper_fc as f64 / 200.0, fraction);
}

#[test]
fn grasps_beside_explicit_grasps_is_explained_on_stderr() {
    // paper-fig8a has 4 explicit [[grasps]].
    let fig8a = scenario("paper-fig8a");
    let err = |args: &[&str]| {
        let out = run(args);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stderr).unwrap()
    };
    let sample = err(&["sample", s(&fig8a), "--grasps", "20", "--no-expect"]);
    assert!(
        sample.contains("sample draws 20 random grasps")
            && sample.contains("4 explicit [[grasps]] are not among them"),
        "{sample}"
    );
    let few = err(&[
        "validate",
        s(&fig8a),
        "--grasps",
        "2",
        "--wrenches",
        "1",
        "--no-expect",
    ]);
    assert!(
        few.contains("validate runs the first 2 of the scenario's 4 explicit [[grasps]]"),
        "{few}"
    );
    let many = err(&[
        "validate",
        s(&fig8a),
        "--grasps",
        "9",
        "--wrenches",
        "1",
        "--no-expect",
    ]);
    assert!(
        many.contains("the scenario has 4 explicit [[grasps]]; validate runs those 4"),
        "{many}"
    );
    // No --grasps, nothing to explain.
    let plain = err(&["sample", s(&fig8a), "--no-expect"]);
    assert!(!plain.contains("explicit [[grasps]]"), "{plain}");
}
