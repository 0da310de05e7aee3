//! Reliability end to end: kill-and-resume gives the bytes of an uninterrupted run,
//! `--resume` refuses another run's directory, Ctrl-C stops cleanly, simulation faults
//! are recorded as `sim_error`, file names never escape the output directory, and
//! oversized or malformed inputs fail fast with exit code 2.

mod common;

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use common::{bin, run, scenario, strace_works, traced, tree, units_done};
use tempfile::TempDir;

/// The run that is interrupted: long enough (8 batches) to be killed part-way.
fn long_args(out: &Path) -> Vec<String> {
    let s = scenario("paper-trapezoid");
    [
        "validate",
        s.to_str().unwrap(),
        "--grasps",
        "2048",
        "--wrenches",
        "4",
        "--load-ratio",
        "0.05",
        "--output",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec()
}

fn start_and_wait(out: &Path, seed: u64) -> std::process::Child {
    common::start_and_wait(&long_args(out), out, seed)
}

#[test]
fn sigkill_then_resume_gives_the_bytes_of_an_uninterrupted_run() {
    let t = TempDir::new().unwrap();
    let (whole, killed) = (t.path().join("whole"), t.path().join("killed"));
    let args = long_args(&whole);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    assert!(run(&args).status.success());

    // Killed once its journal has committed a first batch: how far it got by then is up
    // to the machine (a fast one may even have finished), so nothing below depends on
    // it. Every kill point leaves a directory that --resume turns into the uninterrupted
    // run's bytes; the kills at chosen points are kill_at_every_early_write's.
    let mut child = start_and_wait(&killed, 42);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let done = units_done(&killed);
    assert!((1..=2048).contains(&done), "killed after {done} grasps");

    // Without --resume the unfinished directory is refused, and left alone.
    let before = tree(&killed);
    let mut fresh = long_args(&killed);
    let fresh_args: Vec<&str> = fresh.iter().map(String::as_str).collect();
    let o = run(&fresh_args);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
    assert_eq!(tree(&killed), before);

    fresh.push("--resume".into());
    let resume_args: Vec<&str> = fresh.iter().map(String::as_str).collect();
    let o = run(&resume_args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(tree(&killed), tree(&whole));
}

#[test]
fn ctrl_c_commits_the_batch_says_how_to_resume_and_resumes_to_the_same_bytes() {
    let t = TempDir::new().unwrap();
    let (whole, stopped) = (t.path().join("whole"), t.path().join("stopped"));
    let args = long_args(&whole);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let uninterrupted = run(&args);
    assert!(uninterrupted.status.success());

    let child = start_and_wait(&stopped, 7);
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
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
        // Everything before the grasps under way is committed: not necessarily a
        // whole batch, since the stop takes effect inside one.
        assert!(done > 0, "{done}");
        let mut again = long_args(&stopped);
        again.push("--resume".into());
        let again: Vec<&str> = again.iter().map(String::as_str).collect();
        let r = run(&again);
        assert!(r.status.success());
        // The summary covers the whole run, as the uninterrupted one did.
        let strip = |s: &[u8]| {
            String::from_utf8_lossy(s)
                .lines()
                .filter(|l| !l.contains("trials/s"))
                .map(String::from)
                .collect::<Vec<_>>()
        };
        assert_eq!(strip(&r.stdout), strip(&uninterrupted.stdout));
    } else {
        // The signal came after the last batch: the run simply finished.
        assert!(o.status.success(), "{err}");
    }
    assert_eq!(tree(&stopped), tree(&whole));
}

#[test]
fn resume_refuses_a_directory_of_another_run() {
    let t = TempDir::new().unwrap();
    let out = t.path().join("out");
    let s = scenario("paper-trapezoid");
    let base = |extra: &[&str]| {
        let mut a = vec!["validate", s.to_str().unwrap(), "--grasps", "8"];
        a.extend(["--wrenches", "2", "--output", out.to_str().unwrap()]);
        a.extend(extra);
        run(&a)
    };
    // No run there yet.
    let o = base(&["--resume"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no run to resume"));
    assert!(base(&["--seed", "1"]).status.success());
    let made = tree(&out);
    for (extra, why) in [
        (&["--seed", "2", "--resume"][..], "seed"),
        (&["--load-ratio", "0.3", "--resume"], "simulation"),
    ] {
        let o = base(extra);
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("different run") && err.contains(why), "{err}");
        assert_eq!(tree(&out), made);
    }
    // Another scenario file.
    let hex = scenario("hexagon");
    let o = run(&[
        "validate",
        hex.to_str().unwrap(),
        "--grasps",
        "8",
        "--wrenches",
        "2",
        "--output",
        out.to_str().unwrap(),
        "--resume",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("scenario"));
    // Another version of trigrasp.
    let m = out.join(".trigrasp-run/manifest.json");
    let text = fs::read_to_string(&m).unwrap();
    fs::write(
        &m,
        text.replace("\"version\": \"0.1.0\"", "\"version\": \"0.0.9\""),
    )
    .unwrap();
    let o = base(&["--resume"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("version"));
}

fn fault_scenario(dir: &Path, simulation: &str) -> PathBuf {
    let text = fs::read_to_string(scenario("paper-fig8a")).unwrap();
    let p = dir.join("faulty.toml");
    fs::write(&p, format!("{text}\n[simulation]\n{simulation}\n")).unwrap();
    p
}

/// Runs `validate` on the four Fig. 8 grasps with 2 wrenches; returns (grasps.csv,
/// trials.csv, stderr).
fn faulty_run(simulation: &str) -> (String, String, String) {
    let t = TempDir::new().unwrap();
    let sc = fault_scenario(t.path(), simulation);
    let out = t.path().join("out");
    let o = run(&[
        "validate",
        sc.to_str().unwrap(),
        "--wrenches",
        "2",
        "--output",
        out.to_str().unwrap(),
        "--json",
    ]);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(summary["grasps"], 4);
    (
        fs::read_to_string(out.join("grasps.csv")).unwrap(),
        fs::read_to_string(out.join("trials.csv")).unwrap(),
        err,
    )
}

#[test]
fn a_panic_inside_a_trial_is_recorded_as_sim_error_and_the_run_goes_on() {
    let (grasps, trials, err) = faulty_run("inject_fault = { kind = \"panic\", trial = 1 }");
    assert!(!err.contains("panicked at"), "the hook stays quiet: {err}");
    let rows: Vec<&str> = trials.lines().skip(1).collect();
    assert_eq!(rows.len(), 8);
    for r in &rows {
        let f: Vec<&str> = r.split(',').collect();
        if f[1] == "1" {
            assert_eq!(f[10], "sim_error", "{r}");
            assert!(f[26].contains("panicked: fault injected"), "{r}");
        } else {
            assert_ne!(f[10], "sim_error", "{r}");
        }
    }
    assert_eq!(grasps.matches(",sim_error,").count(), 4);
}

#[test]
fn a_non_finite_state_is_recorded_as_sim_error_never_as_held_or_slipped() {
    let (grasps, trials, _) = faulty_run("inject_fault = { kind = \"non_finite\", trial = 0 }");
    for r in trials
        .lines()
        .skip(1)
        .filter(|r| r.split(',').nth(1) == Some("0"))
    {
        assert!(r.contains(",sim_error,"), "{r}");
        assert!(r.contains("is not finite"), "{r}");
    }
    assert_eq!(grasps.matches(",sim_error,").count(), 4);
}

#[test]
fn a_trial_over_the_step_budget_is_recorded_as_sim_error() {
    let (grasps, trials, _) = faulty_run("step_budget = 5");
    assert!(trials
        .lines()
        .skip(1)
        .all(|r| r.contains("step budget of 5")));
    assert_eq!(grasps.matches(",sim_error,").count(), 4);
}

#[test]
fn hostile_grasp_ids_and_names_never_escape_the_output_directory() {
    let t = TempDir::new().unwrap();
    let ids = [
        "../../x",
        "/etc/passwd",
        "..",
        ".",
        // (a control character such as "a\\u0000b" is refused at the door: tests/door.rs)
        "a<b>:c|d?*",
        "CON",
        "nul.txt",
        "C:\\\\Windows\\\\x",
        &"y".repeat(300),
    ];
    let mut text = String::from(
        "name = \"../../escape\"\n[object]\nvertices = [[0.0, 0.0], [6.0, 0.0], [4.5, 2.598076211353316], [1.5, 2.598076211353316]]\n[friction]\nhalf_angle_deg = 10.0\n[simulation]\nload_ratio = 0.01\ninject_fault = { kind = \"slip\", trial = 0 }\n",
    );
    for id in ids {
        text += &format!(
            "[[grasps]]\nid = \"{id}\"\ncontacts = [[1.5, 0.0], [4.5, 0.0], [3.0, 2.598076211353316]]\n"
        );
    }
    let sc = t.path().join("hostile.toml");
    fs::write(&sc, text).unwrap();
    let out = t.path().join("out");
    let o = run(&[
        "validate",
        sc.to_str().unwrap(),
        "--wrenches",
        "2",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Only the scenario and the output directory exist beside each other.
    let mut top: Vec<String> = fs::read_dir(t.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    top.sort();
    assert_eq!(top, ["hostile.toml", "out"]);
    let names: Vec<String> = fs::read_dir(out.join("disagreements"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    // Every grasp's first trial, far below its capacity, is made to slip: each grasp is a
    // disagreement scenario and its picture.
    assert_eq!(names.len(), 2 * ids.len(), "{names:?}");
    for n in &names {
        let stem = n
            .strip_suffix(".toml")
            .or_else(|| n.strip_suffix(".svg"))
            .unwrap();
        let (num, rest) = stem.split_at(6);
        assert!(
            num.bytes().all(|b| b.is_ascii_digit()) && rest.starts_with('-'),
            "{n}"
        );
        assert!(rest.len() <= 65, "{n}");
        assert!(
            rest[1..]
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-'),
            "{n}"
        );
    }
}

#[test]
fn a_gigabyte_csv_line_from_a_stream_fails_fast_with_bounded_reading() {
    let mut child = bin()
        .args(["analyze"])
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || {
        let header = b"id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\nlong,";
        let mut sent = header.len() as u64;
        if stdin.write_all(header).is_err() {
            return sent;
        }
        let chunk = vec![b'1'; 1 << 20];
        for _ in 0..1024 {
            if stdin.write_all(&chunk).is_err() {
                break; // the reader gave up: broken pipe
            }
            sent += chunk.len() as u64;
        }
        sent
    });
    let o = child.wait_with_output().unwrap();
    let sent = writer.join().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("<stdin>:2: a record longer than 1048576 bytes"),
        "{err}"
    );
    // It stopped reading after about the bound, not after the whole gigabyte.
    assert!(sent < 64 << 20, "{sent} bytes were accepted");
}

#[test]
fn invalid_utf8_in_csv_and_toml_is_a_clear_error() {
    let t = TempDir::new().unwrap();
    let csv = t.path().join("bad.csv");
    let mut bytes = b"id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\n".to_vec();
    bytes.extend(b"\xff\xfe,1.5,0,0,1,4.5,0,0,1,3,2.598076211353316,0,-1,10\n");
    fs::write(&csv, &bytes).unwrap();
    let o = run(&["analyze", "--input", csv.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("invalid UTF-8"));
    let toml = t.path().join("bad.toml");
    fs::write(&toml, b"name = \"\xff\"\n").unwrap();
    let o = run(&["check", toml.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not UTF-8"));
}

#[test]
fn a_million_vertex_polygon_is_refused_with_the_limit() {
    let t = TempDir::new().unwrap();
    let p = t.path().join("huge.toml");
    let mut s = String::from("name = \"huge\"\n[object]\nvertices = [");
    for i in 0..1_000_000u32 {
        s += &format!("[{},{}],", i % 1000, i / 1000);
    }
    s += "]\n[friction]\nhalf_angle_deg = 10\n";
    fs::write(&p, s).unwrap();
    let o = run(&["check", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("larger than") || err.contains("at most 10000 vertices"),
        "{err}"
    );
}

#[test]
fn coordinates_beyond_the_exact_range_are_refused() {
    let t = TempDir::new().unwrap();
    let p = t.path().join("far.toml");
    fs::write(
        &p,
        "name = \"far\"\n[object]\nvertices = [[0, 0], [1e150, 0], [0, 1e150]]\n[friction]\nhalf_angle_deg = 10\n",
    )
    .unwrap();
    let o = run(&["check", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("outside the exact range"));
    let csv = t.path().join("far.csv");
    fs::write(
        &csv,
        "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\na,0,0,0,1,1e-150,0,0,1,0,2e-150,1,0,10\n",
    )
    .unwrap();
    let o = run(&["analyze", "--input", csv.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("outside the exact range"));
}

#[test]
fn friction_deserialises_only_through_its_validation_and_serialises_no_cached_fields() {
    use trigrasp_core::Friction;
    // The issue's value: accepted before, with mu() = inf.
    let hostile = r#"{"degrees":120,"half_angle":-1,"sin":1,"cos":0}"#;
    assert!(
        serde_json::from_str::<Friction>(hostile).is_err(),
        "{hostile}"
    );
    for bad in [
        r#"{"half_angle_deg":0}"#,
        r#"{"half_angle_deg":90}"#,
        r#"{"half_angle_deg":-5}"#,
        r#"{"half_angle_deg":1e400}"#,
        r#"{"mu":0}"#,
        r#"{"mu":-1}"#,
        r#"{"half_angle_deg":10,"mu":0.2}"#,
        r#"{}"#,
        r#"{"half_angle_deg":10,"sin":0.5}"#,
    ] {
        let e = serde_json::from_str::<Friction>(bad);
        assert!(e.is_err(), "{bad} accepted as {e:?}");
    }
    let f = Friction::from_half_angle_deg(10.0).unwrap();
    let text = serde_json::to_string(&f).unwrap();
    assert_eq!(text, r#"{"half_angle_deg":10.0}"#);
    assert_eq!(serde_json::from_str::<Friction>(&text).unwrap(), f);
    let m: Friction = serde_json::from_str(r#"{"mu":0.5}"#).unwrap();
    assert_eq!(m, Friction::from_mu(0.5).unwrap());
    // Every value reads back to the same Friction, bit for bit (mu-made ones included).
    for k in 1..2000 {
        let d = f64::from(k) * 0.0449;
        for f in [
            Friction::from_half_angle_deg(d).unwrap(),
            Friction::from_mu(d / 7.0).unwrap(),
        ] {
            let back: Friction = serde_json::from_str(&serde_json::to_string(&f).unwrap()).unwrap();
            assert_eq!(back, f);
            assert_eq!(back.half_angle().to_bits(), f.half_angle().to_bits());
        }
    }
}

/// Runs `args` (with `out` as --output DIR appended); (exit code, stderr).
fn run_into(args: &[&str], out: &Path, extra: &[&str]) -> (Option<i32>, String) {
    let mut a = args.to_vec();
    a.extend(["--output", out.to_str().unwrap()]);
    a.extend(extra);
    let o = run(&a);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_finished_run_directory_is_refused_unless_resumed_or_forced() {
    let t = TempDir::new().unwrap();
    let s = scenario("paper-trapezoid");
    let s = s.to_str().unwrap();
    let validate = ["validate", s, "--grasps", "8", "--wrenches", "2"];
    let sweep = ["sweep", s, "--half-angles", "5:15:5", "--grasps", "300"];
    let sample = ["sample", s, "--grasps", "300", "--shard", "1/2"];
    for (cmd, resumable) in [
        (&validate[..], true),
        (&sweep[..], true),
        (&sample[..], false),
    ] {
        let out = t.path().join(cmd[0]);
        let again = t.path().join(format!("{}-seed-2", cmd[0]));
        assert_eq!(run_into(cmd, &out, &[]).0, Some(0));
        let made = tree(&out);
        // The same command, or other parameters: refused, untouched.
        for extra in [&[][..], &["--seed", "2"]] {
            let (code, err) = run_into(cmd, &out, extra);
            assert_eq!(code, Some(2), "{cmd:?} {extra:?}: {err}");
            assert!(
                err.starts_with("error: --output: ")
                    && err.contains(&format!("holds a finished {} run", cmd[0]))
                    && err.contains("--force"),
                "{err}"
            );
            assert_eq!(err.trim_end().lines().count(), 1, "{err}");
            assert_eq!(tree(&out), made, "{cmd:?} {extra:?} changed the directory");
        }
        if resumable {
            // --resume with the same parameters keeps it, byte for byte; with others it
            // is refused.
            assert_eq!(run_into(cmd, &out, &["--resume"]).0, Some(0));
            assert_eq!(tree(&out), made);
            let (code, err) = run_into(cmd, &out, &["--resume", "--seed", "2"]);
            assert_eq!(code, Some(2), "{err}");
            assert!(err.contains("different run"), "{err}");
        }
        // --force replaces it with exactly the new run.
        let (code, err) = run_into(cmd, &out, &["--force", "--seed", "2"]);
        assert_eq!(code, Some(0), "{err}");
        assert_eq!(run_into(cmd, &again, &["--seed", "2"]).0, Some(0));
        let mut forced = tree(&out);
        let mut fresh = tree(&again);
        forced.remove(".trigrasp-run/command.json");
        fresh.remove(".trigrasp-run/command.json");
        assert!(
            forced == fresh,
            "{cmd:?}: --force left other bytes than a fresh run"
        );
    }
    // merge: a finished merged run is refused too, and replaced with --force.
    let shards: Vec<PathBuf> = (0..2)
        .map(|k| {
            let d = t.path().join(format!("shard{k}"));
            let mut a = validate.to_vec();
            let spec = format!("{k}/2");
            a.extend(["--shard", &spec]);
            assert_eq!(run_into(&a, &d, &[]).0, Some(0));
            d
        })
        .collect();
    let merged = t.path().join("merged");
    let merge = |extra: &[&str]| {
        let mut a = vec!["merge"];
        a.extend(shards.iter().map(|d| d.to_str().unwrap()));
        run_into(&a, &merged, extra)
    };
    assert_eq!(merge(&[]).0, Some(0));
    let made = tree(&merged);
    let (code, err) = merge(&[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("holds a finished validate run"), "{err}");
    assert_eq!(merge(&["--force"]).0, Some(0));
    assert_eq!(tree(&merged), made);
}

#[test]
fn a_run_directory_of_another_command_is_refused_even_with_force() {
    let t = TempDir::new().unwrap();
    let s = scenario("paper-trapezoid");
    let s = s.to_str().unwrap();
    let validate = ["validate", s, "--grasps", "8", "--wrenches", "2"];
    let sweep = ["sweep", s, "--half-angles", "5:15:5", "--grasps", "300"];
    let sample = ["sample", s, "--grasps", "300", "--shard", "0/2"];
    let (v, w) = (t.path().join("v"), t.path().join("w"));
    assert_eq!(run_into(&validate, &v, &[]).0, Some(0));
    assert_eq!(run_into(&sweep, &w, &[]).0, Some(0));
    for unfinished in [false, true] {
        if unfinished {
            for d in [&v, &w] {
                let m = d.join(".trigrasp-run/manifest.json");
                let text = fs::read_to_string(&m).unwrap();
                fs::write(
                    &m,
                    text.replace("\"complete\": true", "\"complete\": false"),
                )
                .unwrap();
            }
        }
        let state = if unfinished {
            "an unfinished"
        } else {
            "a finished"
        };
        let (vt, wt) = (tree(&v), tree(&w));
        for (cmd, dir, other) in [
            (&sweep[..], &v, "validate"),
            (&sample[..], &v, "validate"),
            (&validate[..], &w, "sweep"),
            (&sample[..], &w, "sweep"),
        ] {
            for extra in [&[][..], &["--force"], &["--resume"]] {
                if cmd[0] == "sample" && extra == ["--resume"] {
                    continue;
                }
                let (code, err) = run_into(cmd, dir, extra);
                assert_eq!(code, Some(2), "{} into {other} {extra:?}: {err}", cmd[0]);
                assert!(
                    err.contains(&format!("holds {state} {other} run"))
                        && err.contains("another command's run directory"),
                    "{err}"
                );
            }
        }
        assert_eq!(tree(&v), vt, "the validate run was changed");
        assert_eq!(tree(&w), wt, "the sweep run was changed");
    }
}

#[test]
fn an_output_that_is_one_of_the_inputs_is_refused_and_left_intact() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let f = t.path().join("f.csv");
    let o = run(&[
        "sample",
        sc.to_str().unwrap(),
        "--grasps",
        "50",
        "--output",
        f.to_str().unwrap(),
    ]);
    assert_ne!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let before = fs::read(&f).unwrap();
    let link = t.path().join("link.csv");
    std::os::unix::fs::symlink(&f, &link).unwrap();
    let hard = t.path().join("hard.csv");
    fs::hard_link(&f, &hard).unwrap();
    let copy = t.path().join("scenario.toml");
    fs::copy(&sc, &copy).unwrap();
    let fs_ = f.to_str().unwrap();
    for (args, needle) in [
        (vec!["analyze", "-i", fs_, "-o", fs_], "is the --input file"),
        (
            vec!["analyze", "-i", fs_, "-o", link.to_str().unwrap()],
            "is the --input file",
        ),
        (
            vec!["analyze", "-i", fs_, "-o", hard.to_str().unwrap()],
            "is the --input file",
        ),
        (
            vec!["render", "--input", fs_, "--id", "0", "--output", fs_],
            "is the --input file",
        ),
        (
            vec![
                "sample",
                copy.to_str().unwrap(),
                "--output",
                copy.to_str().unwrap(),
            ],
            "is the SCENARIO file",
        ),
    ] {
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.starts_with("error: --output: ") && err.contains(needle),
            "{err}"
        );
    }
    assert_eq!(fs::read(&f).unwrap(), before);
    assert_eq!(fs::read(&copy).unwrap(), fs::read(&sc).unwrap());
    // Another file is fine.
    let o = run(&[
        "analyze",
        "-i",
        fs_,
        "-o",
        t.path().join("g.csv").to_str().unwrap(),
    ]);
    assert!(o.status.success());
}

/// The system calls that write or sync, where the kill test stops a run.
const WRITE_CALLS: &str =
    "write,pwrite64,writev,fdatasync,fsync,rename,renameat,renameat2,mkdir,mkdirat,ftruncate,unlink,unlinkat";

/// The first `n` write or sync calls of `args` run in a scratch directory, then `random`
/// more drawn (seeded) from the rest, each as (the call's name, how many calls of that
/// name it is): what `inject=NAME:when=K` stops at.
fn write_calls(t: &Path, args: &[&str], n: usize, random: usize) -> Vec<(String, u32)> {
    let cwd = t.join("trace");
    fs::create_dir_all(&cwd).unwrap();
    let log = t.join("trace.log");
    let o = traced(
        &cwd,
        &[
            "-o",
            log.to_str().unwrap(),
            "-e",
            &format!("trace={WRITE_CALLS}"),
        ],
        args,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let calls = common::traced_calls(&log, WRITE_CALLS);
    fs::remove_dir_all(&cwd).unwrap();
    let mut chosen: Vec<(String, u32)> = calls.iter().take(n).cloned().collect();
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15 ^ calls.len() as u64;
    for _ in 0..random.min(calls.len().saturating_sub(n)) {
        x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        chosen.push(calls[n + (x >> 33) as usize % (calls.len() - n)].clone());
    }
    chosen
}

/// Kills `args` (which write `out` in their working directory) at each of its first `n`
/// write or sync calls and at `random` later ones (seeded), recovers as a user would (`--resume` when `resumable` and the
/// directory holds a run, else the same command again when no output appeared) and
/// checks that every file of `out` is byte for byte that of an uninterrupted run.
fn kill_at_every_early_write(args: &[&str], resumable: bool, n: usize, random: usize) {
    let t = TempDir::new().unwrap();
    let reference = t.path().join("reference");
    fs::create_dir_all(&reference).unwrap();
    let o = bin()
        .args(args)
        .current_dir(&reference)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let whole = tree(&reference.join("out"));
    let calls = write_calls(t.path(), args, n, random);
    assert_eq!(
        calls.len(),
        n + random,
        "the run makes fewer write calls than the test kills at"
    );
    let mut killed = 0;
    for (i, (call, k)) in calls.iter().enumerate() {
        let cwd = t.path().join(format!("kill{i}"));
        fs::create_dir_all(&cwd).unwrap();
        let inject = format!("inject={call}:signal=SIGKILL:when={k}");
        let o = traced(
            &cwd,
            &[
                "-o",
                "/dev/null",
                "-e",
                &format!("trace={call}"),
                "-e",
                &inject,
            ],
            args,
        );
        let what = format!("{} killed at {call} #{k} (write call {})", args[0], i + 1);
        killed += usize::from(!o.status.success());
        let out = cwd.join("out");
        let finished = common::finished(&out);
        let again: Vec<&str> = if resumable && out.join(".trigrasp-run/manifest.json").is_file() {
            [args, &["--resume"]].concat()
        } else if resumable || !finished {
            args.to_vec()
        } else {
            vec![] // the run had finished
        };
        if !again.is_empty() {
            let o = bin()
                .args(&again)
                .current_dir(&cwd)
                .stdin(Stdio::null())
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&o.stderr);
            // A run killed past its commit point (switch.json written) is finished by
            // the next start, which then refuses to redo it.
            let past_commit = !resumable && err.contains("holds a finished");
            assert!(
                o.status.success() || past_commit,
                "{what}, then {again:?}: {err}"
            );
        }
        let got = tree(&out);
        let differ: Vec<&String> = whole
            .keys()
            .chain(got.keys())
            .filter(|f| whole.get(*f) != got.get(*f))
            .collect();
        assert!(
            differ.is_empty(),
            "{what}: these files differ after recovery: {differ:?}"
        );
        fs::remove_dir_all(&cwd).unwrap();
    }
    assert!(
        killed > calls.len() / 2,
        "strace killed only {killed} of {} runs",
        calls.len()
    );
}

#[test]
fn killed_at_any_early_write_then_resumed_every_file_is_the_uninterrupted_bytes() {
    if !strace_works() {
        println!("skipped: strace is not installed (apt-get install strace; .ci/run does)");
        return;
    }
    let sc = scenario("paper-trapezoid");
    let sc = sc.to_str().unwrap();
    let validate = [
        "validate",
        sc,
        "--grasps",
        "600",
        "--wrenches",
        "1",
        "--shard",
        "1/2",
        "--output",
        "out",
    ];
    kill_at_every_early_write(&validate, true, 40, 10);
    let sweep = [
        "sweep",
        sc,
        "--half-angles",
        "5:15:5",
        "--grasps",
        "5000",
        "--output",
        "out",
    ];
    kill_at_every_early_write(&sweep, true, 30, 10);
    let sample = [
        "sample", sc, "--grasps", "3000", "--shard", "1/2", "--output", "out",
    ];
    kill_at_every_early_write(&sample, false, 20, 15);
}

/// Sends `signal` (a name for kill(1)) to the child.
fn signal(child: &std::process::Child, signal: &str) {
    let s = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(s.success());
}

#[test]
fn a_second_writer_of_a_run_directory_is_refused_while_the_first_runs() {
    let t = TempDir::new().unwrap();
    let whole = t.path().join("whole");
    let o = common::run_owned(&long_args(&whole));
    assert!(o.status.success());
    let out = t.path().join("out");
    /// Kills a stopped child if the test fails, so that none is left behind.
    struct Reap(Option<std::process::Child>);
    impl Drop for Reap {
        fn drop(&mut self) {
            if let Some(c) = self.0.as_mut() {
                let _ = c.kill();
                let _ = c.wait();
            }
        }
    }
    let mut reap = Reap(Some(start_and_wait(&out, 0)));
    // Held still (SIGSTOP) while it holds the directory, so that it cannot finish first.
    signal(reap.0.as_ref().unwrap(), "STOP");
    let held = tree(&out);
    let sc = scenario("paper-trapezoid");
    let sweep = [
        "sweep",
        sc.to_str().unwrap(),
        "--half-angles",
        "5:15:5",
        "--grasps",
        "300",
        "--output",
        out.to_str().unwrap(),
    ]
    .map(String::from);
    let resume = [long_args(&out), vec!["--resume".into()]].concat();
    let force = [long_args(&out), vec!["--force".into()]].concat();
    // sample --shard (and merge) take the same lock now: they wrote a temporary
    // directory and renamed it over the one in use.
    let sample = [
        "sample",
        sc.to_str().unwrap(),
        "--grasps",
        "300",
        "--shard",
        "0/2",
        "--force",
        "--output",
        out.to_str().unwrap(),
    ]
    .map(String::from);
    for second in [&resume[..], &force[..], &sweep[..], &sample[..]] {
        let o = common::run_owned(second);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{second:?}: {err}");
        assert!(
            err.starts_with("error: --output: ")
                && err.contains("is in use by another trigrasp run"),
            "{err}"
        );
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert_eq!(tree(&out), held, "{second:?} changed the directory");
    }
    let mut first = reap.0.take().unwrap();
    signal(&first, "CONT");
    let status = first.wait().unwrap();
    assert!(status.success());
    assert!(
        tree(&out) == tree(&whole),
        "the first run's result was changed"
    );
    // The lock goes with the run: a SIGKILLed run's directory is resumable at once.
    let mut again = start_and_wait(&t.path().join("killed"), 3);
    again.kill().unwrap();
    again.wait().unwrap();
    let killed = t.path().join("killed");
    let o = common::run_owned(&[long_args(&killed), vec!["--resume".into()]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(tree(&killed) == tree(&whole));
}
