//! The journal format (3): every command's identity names the physics `simulation`, as
//! the scenario file does (format 2's `sweep` called it `sim`). A run directory of
//! format 2 is refused by name by `--resume` and by `merge` (exit 2, nothing changed);
//! a run of this format resumes to the bytes of an uninterrupted one.

mod common;

use std::fs;
use std::path::Path;

use common::*;
use tempfile::TempDir;

const MANIFEST: &str = ".trigrasp-run/manifest.json";

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(dir.join(MANIFEST)).unwrap()).unwrap()
}

/// Makes `dir`'s manifest what a format-2 build wrote: `"format": 2`, and a sweep's
/// physics under `sim`.
fn make_format_2(dir: &Path) {
    let mut m = manifest(dir);
    m["format"] = 2.into();
    let params = m["identity"]["params"].as_object_mut().unwrap();
    if let Some(sim) = params.remove("simulation") {
        if m["identity"]["command"] == "sweep" {
            m["identity"]["params"]["sim"] = sim;
        } else {
            m["identity"]["params"]["simulation"] = sim;
        }
    }
    fs::write(
        dir.join(MANIFEST),
        serde_json::to_string_pretty(&m).unwrap(),
    )
    .unwrap();
}

fn sweep_args(out: &Path, extra: &[&str]) -> Vec<String> {
    let trapezoid = scenario("paper-trapezoid");
    [
        "sweep",
        s(&trapezoid),
        "--half-angles",
        "5,10",
        "--grasps",
        "40",
    ]
    .into_iter()
    .chain(["--output", s(out)])
    .chain(extra.iter().copied())
    .map(String::from)
    .collect()
}

#[test]
fn every_identity_names_the_physics_simulation_in_format_3() {
    let d = TempDir::new().unwrap();
    let out = d.path().join("sweep");
    assert!(run_owned(&sweep_args(&out, &[])).status.success());
    let m = manifest(&out);
    assert_eq!(m["format"], 3);
    let params = &m["identity"]["params"];
    assert!(params.get("sim").is_none(), "{params}");
    assert_eq!(params["simulation"], serde_json::Value::Null); // no --sim
}

#[test]
fn a_format_2_run_directory_is_refused_by_resume_and_merge_by_name() {
    let d = TempDir::new().unwrap();
    let out = d.path().join("sweep");
    assert!(run_owned(&sweep_args(&out, &[])).status.success());
    make_format_2(&out);
    let before = tree(&out);
    let o = run_owned(&sweep_args(&out, &["--resume"]));
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!(
            "error: --resume: {} was written in journal format 2, this trigrasp writes 3\n",
            out.display()
        )
    );
    assert!(tree(&out) == before, "a refused resume changes nothing");

    let trapezoid = scenario("paper-trapezoid");
    let shard = |k: &str| {
        let dir = d.path().join(format!("shard{k}"));
        let spec = format!("{k}/2");
        let args = ["sample", s(&trapezoid), "--grasps", "30", "--shard", &spec];
        assert!(run(&[&args[..], &["--output", s(&dir)]].concat())
            .status
            .success());
        dir
    };
    let (a, b) = (shard("0"), shard("1"));
    make_format_2(&b);
    let merged = d.path().join("merged");
    let o = run(&["merge", s(&a), s(&b), "--output", s(&merged)]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!(
            "error: merge: {} was written in journal format 2, this trigrasp writes 3: merge \
             it with the trigrasp that wrote it\n",
            b.display()
        )
    );
    assert!(!merged.exists());
}

#[test]
fn a_sweep_with_the_simulation_resumes_to_the_bytes_of_an_uninterrupted_one() {
    let d = TempDir::new().unwrap();
    let sim = ["--sim", "--sim-grasps", "2", "--wrenches", "1"];
    let whole = d.path().join("whole");
    assert!(run_owned(&sweep_args(&whole, &sim)).status.success());
    assert_ne!(
        manifest(&whole)["identity"]["params"]["simulation"],
        serde_json::Value::Null
    );
    // The same run, stopped after its grasps (the manifest's state when the simulation
    // had not started: nothing simulated committed), then resumed.
    let resumed = d.path().join("resumed");
    assert!(run_owned(&sweep_args(&resumed, &sim)).status.success());
    let mut m = manifest(&resumed);
    m["complete"] = false.into();
    fs::write(
        resumed.join(MANIFEST),
        serde_json::to_string_pretty(&m).unwrap(),
    )
    .unwrap();
    let o = run_owned(&sweep_args(&resumed, &[&sim[..], &["--resume"]].concat()));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(tree(&resumed) == tree(&whole));
}
