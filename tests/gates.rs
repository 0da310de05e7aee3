//! Gates are controllable and never silently ignored (issue 14.7): `--no-expect`, the
//! per-grasp `expect` of `[[grasps]]` that makes `check` a CI gate, a note on standard
//! error for every `[expect]` key a command does not check, `--wrenches 0` refused.

mod common;

use std::fs;

use common::*;
use tempfile::TempDir;

const H: &str = "2.598076211353316";

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn no_expect_turns_off_a_gate_that_an_override_invalidates() {
    let t = scenario("paper-trapezoid");
    let args = ["sample", s(&t), "--grasps", "400", "--half-angle", "20"];
    let gated = run(&args);
    assert_eq!(gated.status.code(), Some(1), "{}", stderr(&gated));
    assert!(stderr(&gated).contains("--no-expect"), "{}", stderr(&gated));
    let mut free = args.to_vec();
    free.push("--no-expect");
    let out = run(&free);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(!String::from_utf8_lossy(&out.stdout).contains("expect"));
}

#[test]
fn no_expect_turns_off_validates_gate() {
    // 0 of 1 trials may disagree: a gate that 3 grasps of a bad grip can fail.
    let t = TempDir::new().unwrap();
    let file = t.path().join("strict.toml");
    let text = fs::read_to_string(scenario("trapezoid-validate")).unwrap();
    let text = text.replace(
        "max_capacity_disagreement_rate = 0.005",
        "max_capacity_disagreement_rate = 0.005\nmax_disagreement_rate = 0.0",
    );
    fs::write(&file, text).unwrap();
    let args = ["validate", s(&file), "--grasps", "3", "--wrenches", "1"];
    let out = run(&[&args[..], &["--no-expect", "--json"]].concat());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(json.get("expect").is_none_or(|e| e.is_null()), "{json}");
    let gated = run(&[&args[..], &["--json"]].concat());
    let json: serde_json::Value = serde_json::from_slice(&gated.stdout).unwrap();
    assert!(json["expect"]["checks"].is_array(), "{json}");
}

fn fig8a_with(expect: &str) -> (TempDir, std::path::PathBuf) {
    let t = TempDir::new().unwrap();
    let file = t.path().join("g.toml");
    fs::write(
        &file,
        format!(
            "name = \"g\"\n[object]\nvertices = [[0.0, 0.0], [6.0, 0.0], [4.5, {H}], [1.5, {H}]]\n\
             [friction]\nhalf_angle_deg = 10.0\n\
             [[grasps]]\nid = \"fig8a\"\ncontacts = [[1.5, 0.0], [4.5, 0.0], [3.0, {H}]]\n{expect}\n\
             [[grasps]]\nid = \"bottom\"\ncontacts = [[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]\n"
        ),
    )
    .unwrap();
    (t, file)
}

#[test]
fn check_gates_ci_on_the_expected_verdicts_of_grasps() {
    let (_t, good) = fig8a_with("expect = \"force_closure\"");
    let out = run(&["check", s(&good)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("expect fig8a wrench = force_closure: force_closure (ok)"),
        "{text}"
    );

    let (_t, bad) = fig8a_with("expect = \"none\"");
    let out = run(&["check", s(&bad)]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("(FAILED)"));
    let json = run(&["check", s(&bad), "--json"]);
    assert_eq!(json.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["expect"]["passed"], false);
    assert_eq!(v["grasps"][0]["expect"], "none");
    assert_eq!(
        run(&["check", s(&bad), "--no-expect"]).status.code(),
        Some(0)
    );

    let (_t, typo) = fig8a_with("expect = \"force-closure\"");
    fails_with(&["check", s(&typo)], "[[grasps]] #1 expect");
}

#[test]
fn commands_say_which_expect_keys_they_do_not_check() {
    let validate = scenario("trapezoid-validate");
    let out = run(&["sample", s(&validate), "--grasps", "50"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        stderr(&out).contains("sample does not check [expect] max_capacity_disagreement_rate"),
        "{}",
        stderr(&out)
    );
    let fig8a = scenario("paper-fig8a");
    let trapezoid = scenario("paper-trapezoid");
    // check: the scenario's [expect] is sample's gate.
    let t = TempDir::new().unwrap();
    let file = t.path().join("f.toml");
    let text = fs::read_to_string(&fig8a).unwrap() + "\n[expect]\nfc_fraction = [0.1, 0.2]\n";
    fs::write(&file, text).unwrap();
    let out = run(&["check", s(&file)]);
    assert!(
        stderr(&out).contains("check does not check [expect] fc_fraction"),
        "{}",
        stderr(&out)
    );
    // sweep checks no gate.
    let dir = t.path().join("sw");
    let out = run(&[
        "sweep",
        s(&trapezoid),
        "--half-angles",
        "10:10:1",
        "--grasps",
        "20",
        "--output",
        s(&dir),
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        stderr(&out).contains("sweep does not check [expect] fc_fraction"),
        "{}",
        stderr(&out)
    );
    let out = run(&["sample", s(&trapezoid), "--grasps", "2000", "--no-expect"]);
    assert!(!stderr(&out).contains("note"), "{}", stderr(&out));
}

#[test]
fn validate_refuses_zero_wrenches() {
    let t = scenario("trapezoid-validate");
    fails_with(
        &["validate", s(&t), "--grasps", "2", "--wrenches", "0"],
        "--wrenches",
    );
}
