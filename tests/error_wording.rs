//! The command line's words for the library's errors (`src/bin/trigrasp/message.rs`):
//! the library names a setting and carries the facts of a refusal, the binary says the
//! flag and the way past it. Each line here is pinned byte for byte, as it was when the
//! library still wrote the flags itself.

mod common;

use std::fs;
use std::path::Path;
use std::process::Stdio;

use common::*;
use tempfile::TempDir;

/// Asserts exit code 2 and exactly `line` (plus its newline) on standard error, with
/// no scheduler variable but `envs` set.
fn refused_with(args: &[&str], envs: &[(&str, &str)], line: &str) {
    let mut cmd = bin();
    cmd.args(args).stdin(Stdio::null());
    for var in trigrasp::output::SHARD_ENV {
        cmd.env_remove(var);
    }
    let o = cmd.envs(envs.iter().copied()).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "trigrasp {args:?}");
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!("error: {line}\n")
    );
}

fn sweep<'a>(trapezoid: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let args = [
        "sweep",
        trapezoid,
        "--half-angles",
        "5,10",
        "--grasps",
        "20",
    ];
    [&args[..], &["--output", out], extra].concat()
}

fn mark_unfinished(dir: &Path) {
    let path = dir.join(".trigrasp-run/manifest.json");
    let text = fs::read_to_string(&path).unwrap();
    fs::write(
        &path,
        text.replace("\"complete\": true", "\"complete\": false"),
    )
    .unwrap();
}

#[test]
fn a_held_or_mismatched_run_directory_is_refused_with_the_flag_that_gets_past_it() {
    let d = TempDir::new().unwrap();
    let trapezoid = scenario("paper-trapezoid");
    let t = s(&trapezoid);
    let sw = d.path().join("sw");
    let dir = s(&sw);
    assert!(run(&sweep(t, dir, &[])).status.success());
    refused_with(
        &sweep(t, dir, &[]),
        &[],
        &format!(
            "--output: {dir} holds a finished sweep run; add --resume to keep it (with the \
             same parameters there is nothing to redo), --force to replace it, or choose \
             another directory"
        ),
    );
    refused_with(
        &sweep(t, dir, &["--seed", "7", "--resume"]),
        &[],
        &format!(
            "--resume: {dir} was made by a different run (seed differs); rerun it without \
             --resume into another directory"
        ),
    );
    mark_unfinished(&sw);
    refused_with(
        &sweep(t, dir, &[]),
        &[],
        &format!(
            "--output: {dir} holds an unfinished sweep run (20 units done); add --resume to \
             continue it, --force to replace it, or choose another directory"
        ),
    );

    let dropped = d.path().join("dropped");
    let dropped = s(&dropped);
    assert!(run(&sweep(t, dropped, &["--drop-journal"]))
        .status
        .success());
    refused_with(
        &sweep(t, dropped, &["--resume"]),
        &[],
        &format!(
            "--resume: {dropped} holds a finished run whose journal was dropped: its results \
             are final and there is nothing to resume (--force makes it again)"
        ),
    );
}

#[test]
fn shards_and_merges_are_refused_with_the_flags_that_give_them() {
    let d = TempDir::new().unwrap();
    let trapezoid = scenario("paper-trapezoid");
    let t = s(&trapezoid);
    let sample = |extra: &[&str], envs: &[(&str, &str)], line: &str| {
        let out = d.path().join("sh");
        let args = ["sample", t, "--grasps", "30", "--output", s(&out)];
        refused_with(&[&args[..], extra].concat(), envs, line);
    };
    sample(
        &["--shard", "1/2", "--shards", "2"],
        &[],
        "--shards: give --shard K/N or --shards N, not both",
    );
    sample(
        &["--shards", "2"],
        &[],
        "--shards: needs the shard index in JOB_COMPLETION_INDEX or SLURM_ARRAY_TASK_ID (or \
         give --shard K/N)",
    );
    sample(
        &["--shard", "auto"],
        &[],
        "--shard: auto: no scheduler shard in the environment (a Slurm job array sets \
         SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT; a Kubernetes Indexed Job sets \
         JOB_COMPLETION_INDEX, used with --shards N); give --shard K/N",
    );
    sample(
        &["--shard", "auto"],
        &[("SLURM_ARRAY_TASK_ID", "1")],
        "--shard: auto: SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not; give \
         --shards N",
    );
    sample(
        &["--shard", "auto"],
        &[("JOB_COMPLETION_INDEX", "1")],
        "--shard: auto: JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) gives the shard index \
         but not the count; add --shards N",
    );
    refused_with(
        &["sample", t, "--grasps", "20000001"],
        &[],
        "--grasps: 20000001 grasps with measures is more than 20000000 in one process (the \
         quartiles keep every force-closure grasp's measures in memory); add --verdicts-only \
         (constant memory), or run it in shards (--shard K/N)",
    );

    let shard = |k: &str| {
        let dir = d.path().join(format!("s{k}"));
        let spec = format!("{k}/2");
        let args = [
            "sample",
            t,
            "--grasps",
            "30",
            "--shard",
            &spec,
            "--output",
            s(&dir),
        ];
        assert!(run_env(&args, &[]).status.success());
        let args = args.map(String::from);
        (dir, args)
    };
    let ((a, again), (b, _)) = (shard("0"), shard("1"));
    let again: Vec<&str> = again.iter().map(String::as_str).collect();
    refused_with(
        &again,
        &[],
        &format!(
            "--output: {} holds a finished sample run; add --force to replace it, or choose \
             another directory",
            a.display()
        ),
    );
    refused_with(
        &["merge", s(&a), s(&b), "--output", s(&a)],
        &[],
        &format!("merge: --output {} is one of the shards", a.display()),
    );
    mark_unfinished(&b);
    refused_with(
        &["merge", s(&a), s(&b), "--output", s(&d.path().join("m"))],
        &[],
        &format!(
            "merge: {} is an unfinished sample shard (15 units done); finish it with --resume \
             first",
            b.display()
        ),
    );
}
