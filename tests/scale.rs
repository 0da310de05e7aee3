//! Scale-out end to end: shards merged are byte for byte the unsharded run (`validate`,
//! `sweep`), shard sets that are not one whole run are refused with nothing written, and
//! the cluster job files in `examples/cluster/` work (the Slurm script under a fake
//! `SLURM_ARRAY_TASK_ID` loop; the Kubernetes manifest's structure).

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::*;
use tempfile::TempDir;

fn owned(args: &[&str]) -> Vec<String> {
    args.iter().map(|a| a.to_string()).collect()
}

/// The sweep of these tests: 3 half-angles, 2,000 grasps, the first 10 simulated.
fn sweep_args(out: &Path) -> Vec<String> {
    let sc = scenario("paper-trapezoid");
    let mut a = owned(&[
        "sweep",
        s(&sc),
        "--half-angles",
        "5:25:10",
        "--grasps",
        "2000",
    ]);
    a.extend(owned(&["--sim", "--sim-grasps", "10", "--wrenches", "2"]));
    a.extend(owned(&["--output", s(out)]));
    a
}

/// The paper's trapezoid with every grasp's trial 1 forced to slip (a test-only fault),
/// written beside `out`: its runs always have disagreements to merge and renumber.
fn faulty_trapezoid(out: &Path) -> PathBuf {
    let dir = out.parent().unwrap();
    fs::create_dir_all(dir).unwrap();
    let path = dir.join("trapezoid-slip.toml");
    let mut text = fs::read_to_string(scenario("paper-trapezoid")).unwrap();
    text += "\n[simulation]\ninject_fault = { kind = \"slip\", trial = 1 }\n";
    fs::write(&path, text).unwrap();
    path
}

fn validate_args(out: &Path, seed: &str) -> Vec<String> {
    let sc = faulty_trapezoid(out);
    let mut a = owned(&["validate", s(&sc), "--grasps", "40", "--wrenches", "3"]);
    a.extend(owned(&[
        "--load-ratio",
        "0.3",
        "--seed",
        seed,
        "--output",
        s(out),
    ]));
    a
}

fn run_args(args: &[String], envs: &[(&str, &str)]) -> std::process::Output {
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = run_env(&a, envs);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// The results of a run directory: [`run_tree`] without the journal's records and the
/// manifest that lists them (a merge without `--keep-journal` drops the records).
fn results_tree(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut t = run_tree(dir);
    t.remove(".trigrasp-run/records.jsonl");
    t.remove(".trigrasp-run/manifest.json");
    t
}

/// A merge of `dirs` into `lean` without `--keep-journal`: the results of `single`, and
/// no second copy of the records.
fn assert_lean_merge(dirs: &[PathBuf], lean: &Path, single: &Path) {
    let (code, _, err) = merge(dirs, lean, &[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        results_tree(lean) == results_tree(single),
        "merged results differ"
    );
    assert!(!lean.join(".trigrasp-run/records.jsonl").exists());
}

/// Merges `dirs` into `out`; returns (exit code, stdout, stderr).
fn merge(dirs: &[PathBuf], out: &Path, extra: &[&str]) -> (Option<i32>, String, String) {
    let mut a = vec!["merge".to_string()];
    a.extend(dirs.iter().map(|d| s(d).to_string()));
    a.extend(owned(&["--output", s(out)]));
    a.extend(owned(extra));
    let v: Vec<&str> = a.iter().map(String::as_str).collect();
    let o = run(&v);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Drops the lines with timings from a JSON summary.
fn untimed(text: &str) -> Vec<&str> {
    text.lines()
        .filter(|l| !l.contains("elapsed_s") && !l.contains("_per_s"))
        .collect()
}

#[test]
fn four_sweep_shards_merge_to_the_bytes_of_the_single_run() {
    let t = TempDir::new().unwrap();
    let single = t.path().join("single");
    let o = run_args(&[sweep_args(&single), owned(&["--json"])].concat(), &[]);
    let mut dirs = Vec::new();
    for k in [2, 0, 3, 1] {
        let d = t.path().join(format!("shard{k}"));
        run_args(
            &[sweep_args(&d), owned(&["--shard", &format!("{k}/4")])].concat(),
            &[],
        );
        assert!(d.join(".trigrasp-run/command.json").is_file());
        dirs.push(d);
    }
    let merged = t.path().join("merged");
    let (code, stdout, err) = merge(&dirs, &merged, &["--json", "--keep-journal"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        run_tree(&merged) == run_tree(&single),
        "merged bytes differ"
    );
    assert!(!merged.join(".trigrasp-run/command.json").exists());
    assert_lean_merge(&dirs, &t.path().join("lean"), &single);
    assert_eq!(
        untimed(&stdout),
        untimed(&String::from_utf8_lossy(&o.stdout))
    );
}

#[test]
fn four_validate_shards_from_flags_slurm_and_kubernetes_merge_to_the_single_run() {
    let t = TempDir::new().unwrap();
    let single = t.path().join("single");
    let o = run_args(
        &[validate_args(&single, "1"), owned(&["--json"])].concat(),
        &[],
    );
    let mut dirs = Vec::new();
    for k in 0..4u32 {
        let d = t.path().join(format!("shard{k}"));
        let ks = k.to_string();
        let args = validate_args(&d, "1");
        match k {
            0 => run_args(&[args, owned(&["--shard", "0/4"])].concat(), &[]),
            1 => run_args(
                &[args, owned(&["--shard", "auto"])].concat(),
                &[
                    ("SLURM_ARRAY_TASK_ID", &ks),
                    ("SLURM_ARRAY_TASK_COUNT", "4"),
                ],
            ),
            2 => run_args(
                &[args, owned(&["--shards", "4"])].concat(),
                &[("JOB_COMPLETION_INDEX", &ks)],
            ),
            // Explicit flags win over the environment.
            _ => run_args(
                &[args, owned(&["--shard", "3/4"])].concat(),
                &[
                    ("SLURM_ARRAY_TASK_ID", "0"),
                    ("SLURM_ARRAY_TASK_COUNT", "2"),
                ],
            ),
        };
        dirs.push(d);
    }
    let merged = t.path().join("merged");
    let (code, stdout, err) = merge(&dirs, &merged, &["--json", "--keep-journal"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        !entries(&single.join("disagreements")).is_empty(),
        "the test needs disagreements to renumber"
    );
    assert!(
        run_tree(&merged) == run_tree(&single),
        "merged bytes differ"
    );
    assert_eq!(
        untimed(&stdout),
        untimed(&String::from_utf8_lossy(&o.stdout))
    );
    assert_lean_merge(&dirs, &t.path().join("lean"), &single);
    // A whole validate run drops its own records with --drop-journal, results unchanged.
    let dropped = t.path().join("dropped");
    let a: Vec<String> = validate_args(&dropped, "1")
        .into_iter()
        .chain(owned(&["--drop-journal"]))
        .collect();
    run_args(&a, &[]);
    assert!(
        results_tree(&dropped) == results_tree(&single),
        "dropped results differ"
    );
    assert!(!dropped.join(".trigrasp-run/records.jsonl").exists());
}

/// Four finished validate shards of seed 1 in `t`, and shard 1 of seed 2.
fn shard_set(t: &TempDir) -> (Vec<PathBuf>, PathBuf) {
    let mut dirs = Vec::new();
    for k in 0..4 {
        let d = t.path().join(format!("s{k}"));
        let mut a = validate_args(&d, "1");
        a[3] = "8".into();
        run_args(&[a, owned(&["--shard", &format!("{k}/4")])].concat(), &[]);
        dirs.push(d);
    }
    let other = t.path().join("seed2");
    let mut a = validate_args(&other, "2");
    a[3] = "8".into();
    run_args(&[a, owned(&["--shard", "1/4"])].concat(), &[]);
    (dirs, other)
}

#[test]
fn missing_duplicated_foreign_and_unfinished_shards_are_refused_and_nothing_is_written() {
    let t = TempDir::new().unwrap();
    let (dirs, other) = shard_set(&t);
    let out = t.path().join("merged");
    let before = entries(t.path());
    let d = |k: usize| dirs[k].clone();
    for (set, needle) in [
        (vec![d(0), d(1), d(3)], "shard 2/4 missing"),
        (
            vec![d(0), d(1), d(2), d(3), d(2)],
            "shard 2/4 is given twice",
        ),
        (vec![d(0), other.clone(), d(2), d(3)], "seed differs"),
        (vec![], "DIR"),
    ] {
        let (code, _, err) = merge(&set, &out, &[]);
        assert_eq!(code, Some(2), "{set:?}: {err}");
        assert!(err.contains(needle), "{err} must say {needle:?}");
        if !set.is_empty() {
            assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
        }
        assert_eq!(entries(t.path()), before, "something was written");
    }
    // An unfinished shard.
    let m = dirs[1].join(".trigrasp-run/manifest.json");
    let text = fs::read_to_string(&m).unwrap();
    fs::write(
        &m,
        text.replace("\"complete\": true", "\"complete\": false"),
    )
    .unwrap();
    let (code, _, err) = merge(&dirs, &out, &[]);
    assert_eq!(code, Some(2));
    assert!(err.contains("unfinished"), "{err}");
    assert_eq!(entries(t.path()), before);
}

#[test]
fn bad_shards_exit_2() {
    let t = TempDir::new().unwrap();
    let out = t.path().join("out");
    for (case, (extra, envs, needle)) in [
        (vec!["--shard", "4/4"], vec![], "not below"),
        (vec!["--shard", "1/0"], vec![], "at least 1"),
        (vec!["--shard", "x"], vec![], "K/N"),
        (vec!["--shards", "4"], vec![], "JOB_COMPLETION_INDEX"),
        (
            vec!["--shard", "auto"],
            vec![
                ("SLURM_ARRAY_TASK_ID", "5"),
                ("SLURM_ARRAY_TASK_COUNT", "5"),
            ],
            "not below",
        ),
        (
            vec!["--shards", "4"],
            vec![("JOB_COMPLETION_INDEX", "x")],
            "not a whole number",
        ),
        (
            vec!["--shard", "auto", "--shard", "1/2"],
            vec![],
            "cannot be used multiple times",
        ),
        (vec!["--shard", "1/2", "--shards", "2"], vec![], "not both"),
        (
            vec![],
            vec![
                ("SLURM_ARRAY_TASK_ID", "5"),
                ("SLURM_ARRAY_TASK_COUNT", "5"),
            ],
            "",
        ),
        (vec![], vec![("JOB_COMPLETION_INDEX", "x")], ""),
    ]
    .into_iter()
    .enumerate()
    {
        let out = out.join(case.to_string());
        let mut a = validate_args(&out, "1");
        a.extend(owned(&extra));
        let v: Vec<&str> = a.iter().map(String::as_str).collect();
        let o = run_env(&v, &envs);
        if needle.is_empty() {
            // The environment alone (no flag) does not shard, nor is it read.
            assert!(o.status.success());
            assert!(!String::from_utf8_lossy(&o.stderr).contains("shard"));
            continue;
        }
        assert_eq!(o.status.code(), Some(2), "{extra:?} {envs:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.starts_with("error: ") && err.contains(needle), "{err}");
    }
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/cluster")
        .join(name)
}

#[test]
fn the_slurm_array_script_runs_under_a_fake_task_loop_and_merges_to_the_single_run() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let campaign = t.path().join("campaign");
    let env = |cmd: &mut Command| {
        cmd.env("TRIGRASP", env!("CARGO_BIN_EXE_trigrasp"))
            .env("SCENARIO", &sc)
            .env("HALF_ANGLES", "5:25:10")
            .env("GRASPS", "3000")
            .env("SEED", "3")
            .env("OUT", &campaign);
    };
    for k in 0..4 {
        let mut cmd = Command::new("bash");
        cmd.arg(example("sweep.slurm"))
            .env("SLURM_ARRAY_TASK_ID", k.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "4");
        env(&mut cmd);
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    // A requeued task that already finished keeps its bytes (exit 0); one whose
    // directory holds a campaign of other settings is refused (exit 2), not passed off
    // as this one.
    let shard2 = campaign.join("shards/2");
    let before = tree(&shard2);
    for (seed, code) in [("3", 0), ("4", 2)] {
        let mut cmd = Command::new("bash");
        cmd.arg(example("sweep.slurm"))
            .env("SLURM_ARRAY_TASK_ID", "2")
            .env("SLURM_ARRAY_TASK_COUNT", "4");
        env(&mut cmd);
        cmd.env("SEED", seed);
        let o = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "SEED={seed}: {err}");
        if code == 2 {
            assert!(err.contains("different run (seed differs)"), "{err}");
        }
        assert!(tree(&shard2) == before, "SEED={seed} changed the shard");
    }
    // Resubmitting one index (`sbatch --array=3`: SLURM_ARRAY_TASK_COUNT=1) runs shard 3
    // of the campaign's 4, taken from the campaign, not from the array's size.
    let shard3 = campaign.join("shards/3");
    let before = tree(&shard3);
    let mut cmd = Command::new("bash");
    cmd.arg(example("sweep.slurm"))
        .env("SLURM_ARRAY_TASK_ID", "3")
        .env("SLURM_ARRAY_TASK_COUNT", "1");
    env(&mut cmd);
    let o = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("shard 3 of the campaign's 4"), "{err}");
    assert!(
        tree(&shard3) == before,
        "the resubmitted index changed its shard"
    );
    let mut cmd = Command::new("bash");
    cmd.arg(example("merge.slurm"));
    env(&mut cmd);
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let single = t.path().join("single");
    let a = owned(&[
        "sweep",
        s(&sc),
        "--half-angles",
        "5:25:10",
        "--grasps",
        "3000",
        "--seed",
        "3",
        "--output",
        s(&single),
    ]);
    run_args(&a, &[]);
    assert!(
        results_tree(&campaign.join("merged")) == results_tree(&single),
        "merged bytes differ"
    );
}

#[test]
fn the_kubernetes_manifest_is_an_indexed_job_and_a_merge_job_on_a_shared_volume() {
    let text = fs::read_to_string(example("sweep-indexed-job.yaml")).unwrap();
    assert!(!text.contains('\t'), "YAML must not hold tabs");
    let docs: Vec<&str> = text.split("\n---\n").collect();
    assert_eq!(docs.len(), 3, "a claim, the sweep Job and the merge Job");
    let value = |doc: &str, key: &str| -> Vec<String> {
        doc.lines()
            .filter_map(|l| l.trim().strip_prefix(&format!("{key}:")))
            .map(|v| v.trim().trim_matches('"').to_string())
            .collect()
    };
    assert_eq!(value(docs[0], "kind"), ["PersistentVolumeClaim"]);
    assert_eq!(value(docs[1], "kind"), ["Job"]);
    assert_eq!(value(docs[2], "kind"), ["Job"]);
    assert_eq!(value(docs[1], "completionMode"), ["Indexed"]);
    let n = value(docs[1], "completions");
    assert_eq!(n, value(docs[1], "parallelism"));
    assert!(docs[1].contains(&format!("--shards {}", n[0])));
    assert!(docs[1].contains("$JOB_COMPLETION_INDEX"));
    assert!(
        docs[2].contains(&format!("value: \"{}\"", n[0])),
        "SHARDS = completions"
    );
    assert!(docs[2].contains("trigrasp merge /data/shards/* --output /data/merged"));
    let claim = value(docs[0], "name")[0].clone();
    for d in &docs[1..] {
        assert_eq!(value(d, "claimName"), std::slice::from_ref(&claim));
        assert!(value(d, "mountPath").iter().all(|p| p == "/data"));
    }
    // Indentation is consistent (two spaces a level), as YAML requires.
    for l in text.lines().filter(|l| !l.trim_start().starts_with('#')) {
        let indent = l.len() - l.trim_start().len();
        assert!(indent % 2 == 0, "odd indentation: {l:?}");
    }
}

#[test]
fn four_sample_shards_merge_to_the_single_run_directory_and_its_csv() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let base = owned(&["sample", s(&sc), "--grasps", "3000", "--seed", "5"]);
    let file = t.path().join("single.csv");
    let o = run_args(
        &[base.clone(), owned(&["--output", s(&file), "--json"])].concat(),
        &[],
    );
    let whole = t.path().join("whole");
    run_args(
        &[
            base.clone(),
            owned(&["--shard", "0/1", "--output", s(&whole)]),
        ]
        .concat(),
        &[],
    );
    let mut dirs = Vec::new();
    for k in 0..4 {
        let d = t.path().join(format!("s{k}"));
        let shard = format!("{k}/4");
        run_args(
            &[base.clone(), owned(&["--shard", &shard, "--output", s(&d)])].concat(),
            &[],
        );
        dirs.push(d);
    }
    let merged = t.path().join("merged");
    let (code, stdout, err) = merge(&dirs, &merged, &["--json"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(run_tree(&merged) == run_tree(&whole), "merged bytes differ");
    assert_eq!(
        fs::read(&file).unwrap(),
        fs::read(merged.join("grasps.csv")).unwrap()
    );
    assert_eq!(stdout, String::from_utf8_lossy(&o.stdout));
}

/// A run of `args` under `envs`: (exit code, stdout without timings, stderr).
fn outcome(args: &[&str], envs: &[(&str, &str)]) -> (Option<i32>, String, String) {
    let o = run_env(args, envs);
    let out = String::from_utf8_lossy(&o.stdout);
    (
        o.status.code(),
        untimed(&out).join("\n"),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

const SLURM_1_OF_4: [(&str, &str); 2] = [
    ("SLURM_ARRAY_TASK_ID", "1"),
    ("SLURM_ARRAY_TASK_COUNT", "4"),
];

#[test]
fn the_scheduler_environment_alone_never_shards_a_run() {
    // The case: one array task per load ratio, each a whole run with its gate
    // (here made to fail: every grasp's first trial is forced to slip).
    let t = TempDir::new().unwrap();
    let sc = t.path().join("gate.toml");
    let text = fs::read_to_string(scenario("trapezoid-validate"))
        .unwrap()
        .replace(
            "load_ratio = 0.02",
            "load_ratio = 0.02\ninject_fault = { kind = \"slip\", trial = 0 }",
        );
    fs::write(&sc, text).unwrap();
    let a = [
        "validate",
        s(&sc),
        "--grasps",
        "400",
        "--load-ratio",
        "0.2",
        "--json",
    ];
    let (code, plain, _) = outcome(&a, &[]);
    assert_eq!(code, Some(1), "the gate fails on the whole run");
    assert!(plain.contains("\"grasps\": 400"), "{plain}");
    for envs in [&SLURM_1_OF_4[..], &[("JOB_COMPLETION_INDEX", "1")][..]] {
        let (code, out, err) = outcome(&a, envs);
        assert_eq!(code, Some(1), "{envs:?}: {err}");
        assert_eq!(out, plain, "{envs:?} changed the run");
        assert!(!err.contains("shard"), "{envs:?}: {err}");
    }
    // `sample --output FILE` stays a file under Slurm (a shard would need a directory).
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let (plain_csv, env_csv) = (t.path().join("plain.csv"), t.path().join("env.csv"));
    let (code, plain, _) = outcome(
        &[
            "sample",
            s(&sc),
            "--grasps",
            "3000",
            "--output",
            s(&plain_csv),
        ],
        &[],
    );
    assert_eq!(code, Some(0));
    let (code, out, err) = outcome(
        &[
            "sample",
            s(&sc),
            "--grasps",
            "3000",
            "--output",
            s(&env_csv),
        ],
        &SLURM_1_OF_4,
    );
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(out, plain);
    assert_eq!(fs::read(&plain_csv).unwrap(), fs::read(&env_csv).unwrap());
}

#[test]
fn shard_auto_reads_slurm_or_kubernetes_says_so_on_stderr_and_needs_them() {
    let t = TempDir::new().unwrap();
    let rows = |d: &Path| fs::read_to_string(d.join("grasps.csv")).unwrap();
    let run_dir = |name: &str, extra: &[&str], envs: &[(&str, &str)]| {
        let d = t.path().join(name);
        let mut a = validate_args(&d, "1");
        a.extend(owned(extra));
        let v: Vec<&str> = a.iter().map(String::as_str).collect();
        let (code, _, err) = outcome(&v, envs);
        (code, d, err)
    };
    let (code, explicit, err) = run_dir("explicit", &["--shard", "1/4"], &[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("shard 1/4 (--shard 1/4)"), "{err}");
    assert!(err.contains("trigrasp merge"), "{err}");
    let (code, slurm, err) = run_dir("slurm", &["--shard", "auto"], &SLURM_1_OF_4);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("shard 1/4 (--shard auto: SLURM_ARRAY_TASK_ID=1, SLURM_ARRAY_TASK_COUNT=4)"),
        "{err}"
    );
    assert_eq!(rows(&slurm), rows(&explicit));
    let (code, k8s, err) = run_dir(
        "k8s",
        &["--shard", "auto", "--shards", "4"],
        &[("JOB_COMPLETION_INDEX", "1")],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("shard 1/4 (--shards 4, JOB_COMPLETION_INDEX=1)"),
        "{err}"
    );
    assert_eq!(rows(&k8s), rows(&explicit));
    for (envs, needle) in [
        (&[][..], "SLURM_ARRAY_TASK_ID"),
        (&[("JOB_COMPLETION_INDEX", "1")][..], "--shards N"),
        (
            &[("SLURM_ARRAY_TASK_ID", "1")][..],
            "SLURM_ARRAY_TASK_COUNT",
        ),
    ] {
        let (code, d, err) = run_dir("refused", &["--shard", "auto"], envs);
        assert_eq!(code, Some(2), "{envs:?}: {err}");
        assert!(
            err.starts_with("error: --shard") && err.contains(needle),
            "{err}"
        );
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(!d.exists(), "nothing is written");
    }
}

/// The Slurm scripts keep a requeued task's log (`--open-mode=append`), and the README's
/// submit commands give the merge job the binary too (it failed with exit 127,
/// `trigrasp: not found`, when TRIGRASP was exported to the sweep job only).
#[test]
fn the_slurm_scripts_append_their_logs_and_the_readme_exports_trigrasp_to_both_jobs() {
    for name in ["sweep.slurm", "merge.slurm"] {
        let text = std::fs::read_to_string(example(name)).unwrap();
        assert!(text.contains("#SBATCH --open-mode=append"), "{name}");
    }
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    assert!(
        !readme.contains("--export=ALL,TRIGRASP="),
        "the README exports TRIGRASP to the sweep job only"
    );
    let export = readme
        .lines()
        .position(|l| l.trim_start().starts_with("export TRIGRASP="))
        .expect("an export line");
    let merge = readme
        .lines()
        .position(|l| l.contains("sbatch --dependency=afterok:$jid examples/cluster/merge.slurm"))
        .expect("the merge submit");
    assert!(export < merge);
    assert!(readme.contains("DependencyNeverSatisfied"));
}
