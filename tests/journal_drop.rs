//! Dropping a finished run's journal records (`sweep --drop-journal`, `merge` without
//! `--keep-journal`): the results stay byte for byte, the run is refused by name for
//! `--resume` and `merge`, a shard cannot drop its own, and a kill at any step of the
//! drop leaves the finished results.

mod common;

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use common::*;
use tempfile::TempDir;

const RECORDS: &str = ".trigrasp-run/records.jsonl";

/// `sweep` of 300 trapezoid grasps at 5° and 10° into `out`, then `extra`.
fn sweep_args(out: &Path, extra: &[&str]) -> Vec<String> {
    let trapezoid = scenario("paper-trapezoid");
    ["sweep", s(&trapezoid), "--half-angles", "5,10"]
        .into_iter()
        .chain(["--grasps", "300", "--output", s(out)])
        .chain(extra.iter().copied())
        .map(String::from)
        .collect()
}

fn sweep(out: &Path, extra: &[&str]) -> std::process::Output {
    run_owned(&sweep_args(out, extra))
}

/// The run's results: its tree without the records, the manifest that lists them and
/// the command line.
fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut t = tree(dir);
    for f in [
        RECORDS,
        ".trigrasp-run/manifest.json",
        ".trigrasp-run/command.json",
    ] {
        t.remove(f);
    }
    t
}

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(dir.join(".trigrasp-run/manifest.json")).unwrap())
        .unwrap()
}

#[test]
fn a_dropped_journal_leaves_the_results_and_refuses_resume_and_merge() {
    let t = TempDir::new().unwrap();
    let (whole, dropped) = (t.path().join("whole"), t.path().join("dropped"));
    assert!(sweep(&whole, &[]).status.success());
    assert!(sweep(&dropped, &["--drop-journal"]).status.success());
    assert!(whole.join(RECORDS).is_file());
    assert!(!dropped.join(RECORDS).exists());
    assert_eq!(manifest(&dropped)["journal_dropped"], true);
    assert!(manifest(&whole).get("journal_dropped").is_none());
    assert!(results(&dropped) == results(&whole), "the results differ");

    let before = tree(&dropped);
    let o = sweep(&dropped, &["--resume"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("journal was dropped"), "{err}");
    let merged = t.path().join("merged");
    let o = run(&["merge", s(&dropped), "--output", s(&merged)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot be merged"), "{err}");
    assert!(!merged.exists());
    assert!(
        tree(&dropped) == before,
        "a refused command changed the run"
    );

    // --force makes it again, journal and all.
    assert!(sweep(&dropped, &["--force"]).status.success());
    assert_eq!(
        fs::read(dropped.join(RECORDS)).unwrap(),
        fs::read(whole.join(RECORDS)).unwrap()
    );
}

#[test]
fn drop_journal_with_a_shard_is_refused_and_leaves_nothing() {
    let t = TempDir::new().unwrap();
    let out = t.path().join("out");
    let o = sweep(&out, &["--drop-journal", "--shard", "0/2"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--drop-journal"), "{err}");
    assert!(entries(t.path()).is_empty());
}

/// Kills `sweep --drop-journal` at the system call `name` number `when` (the main
/// thread's); returns whether it was killed.
fn killed_at(dir: &Path, out: &Path, name: &str, when: u32) -> bool {
    let inject = format!("inject={name}:signal=SIGKILL:when={when}");
    let args = sweep_args(out, &["--drop-journal"]);
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    !traced(dir, &["-o", "/dev/null", "-e", &inject], &a)
        .status
        .success()
}

#[test]
fn a_run_killed_while_dropping_its_journal_keeps_its_finished_results() {
    if !strace_works() {
        println!("skipped: strace is not installed (apt-get install strace; .ci/run does)");
        return;
    }
    let t = TempDir::new().unwrap();
    let whole = t.path().join("whole");
    assert!(sweep(&whole, &[]).status.success());
    // The calls of an undisturbed run: the last rename (the manifest without the
    // records) and the unlink of the records after it.
    let log = t.path().join("log");
    let traced_out = t.path().join("traced");
    let args = sweep_args(&traced_out, &["--drop-journal"]);
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let calls_traced = "trace=rename,renameat,renameat2,unlink,unlinkat";
    let o = traced(t.path(), &["-o", s(&log), "-e", calls_traced], &a);
    assert!(o.status.success());
    let text = fs::read_to_string(&log).unwrap();
    let calls = traced_calls(&log, "rename,renameat,renameat2,unlink,unlinkat");
    let lines: Vec<&str> = text
        .lines()
        .filter(|l| calls.iter().any(|(n, _)| l.starts_with(&format!("{n}("))))
        .collect();
    assert_eq!(lines.len(), calls.len());
    let unlink = lines
        .iter()
        .rposition(|l| l.contains("records.jsonl") && l.starts_with("unlink"))
        .expect("the records are unlinked");
    let rename = lines[..unlink]
        .iter()
        .rposition(|l| l.starts_with("rename"))
        .expect("the manifest is renamed before");
    for (k, at) in [rename, unlink].into_iter().enumerate() {
        let out = t.path().join(format!("k{k}"));
        let (name, when) = &calls[at];
        assert!(killed_at(t.path(), &out, name, *when), "{name} {when}");
        // Killed at the manifest's rename: a finished run with its journal (which a
        // resume finishes and drops); at the unlink: the dropped run, its records left.
        assert!(finished(&out));
        // (A kill at a rename leaves its temporary file, which the next start removes.)
        let mut left = results(&out);
        left.retain(|f, _| !f.contains("/.trigrasp-") || !f.ends_with(".tmp"));
        assert!(left == results(&whole), "{name} {when}: results differ");
        if k == 0 {
            assert!(manifest(&out).get("journal_dropped").is_none());
            assert!(sweep(&out, &["--resume", "--drop-journal"])
                .status
                .success());
            assert!(!out.join(RECORDS).exists());
        } else {
            assert_eq!(manifest(&out)["journal_dropped"], true);
            assert_eq!(sweep(&out, &["--resume"]).status.code(), Some(2));
        }
        assert!(
            results(&out) == results(&whole),
            "{name} {when}: results differ"
        );
    }
}
