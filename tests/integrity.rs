//! Run directories that cannot be corrupted (issue 20): a replacement killed at any
//! system call, tampered or truncated shards and journals, symlinks inside a run
//! directory, SIGTERM and SIGINT from the first instruction, stray temporary files,
//! devices as outputs.

mod common;

use std::fs;
use std::path::Path;
use std::process::{Command, Output, Stdio};

use common::{s, scenario, strace_works, traced, tree};
use tempfile::TempDir;

fn bin_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trigrasp"))
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `tree` without what a killed run may leave for the next start to clean (its staging
/// and replaced entries, temporary files) and without the (empty) lock file.
fn settled(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let leftover = |k: &str| {
        let name = k.rsplit('/').next().unwrap_or(k);
        k.starts_with(".trigrasp-run/next/")
            || k.starts_with(".trigrasp-run/old/")
            || (name.starts_with(".trigrasp-") && name.ends_with(".tmp"))
            || k == ".trigrasp-run/lock"
    };
    tree(dir)
        .into_iter()
        .filter(|(k, _)| !leftover(k))
        .collect()
}

/// Flips one digit of line `line` (1-based) of `path`, keeping its length.
fn flip_digit(path: &Path, line: usize) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = text.split('\n').map(String::from).collect();
    let l = &mut lines[line - 1];
    let k = l.find(|c: char| c.is_ascii_digit()).expect("a digit");
    let d = l.as_bytes()[k];
    let new = if d == b'9' { '8' } else { (d + 1) as char };
    l.replace_range(k..k + 1, &new.to_string());
    fs::write(path, lines.join("\n")).unwrap();
}

#[test]
fn a_replacement_killed_at_any_write_leaves_the_old_run_or_finishes_to_the_new_one() {
    if !strace_works() {
        println!("skipped: strace is not installed (apt-get install strace; .ci/run does)");
        return;
    }
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let base = ["sample", s(&sc), "--grasps", "300", "--shard", "1/2"];
    let old_args = [&base[..], &["--output", "out"]].concat();
    let new_args = [&base[..], &["--seed", "2", "--force", "--output", "out"]].concat();
    // The old run, and the new one made fresh elsewhere: the two possible outcomes.
    let (old_dir, new_dir) = (t.path().join("old"), t.path().join("new"));
    for (d, a) in [(&old_dir, &old_args), (&new_dir, &old_args)] {
        fs::create_dir_all(d).unwrap();
        assert!(bin_in(d, a).status.success());
    }
    assert!(bin_in(&new_dir, &new_args).status.success());
    let (old, new) = (settled(&old_dir.join("out")), settled(&new_dir.join("out")));
    assert_ne!(old, new);
    // Every write or sync call of the replacement.
    let log = t.path().join("trace.log");
    let trace = t.path().join("trace");
    fs::create_dir_all(&trace).unwrap();
    assert!(bin_in(&trace, &old_args).status.success());
    let calls = "write,fdatasync,fsync,rename,mkdir,ftruncate,unlink,unlinkat,rmdir";
    let o = traced(
        &trace,
        &["-o", s(&log), "-e", &format!("trace={calls}")],
        &new_args,
    );
    assert!(o.status.success(), "{}", err(&o));
    let points = common::traced_calls(&log, calls);
    assert!(points.len() > 20, "{} calls", points.len());
    let (mut kept_old, mut pending, mut got_new) = (0, 0, 0);
    for (call, k) in &points {
        let cwd = t.path().join("kill");
        let _ = fs::remove_dir_all(&cwd);
        fs::create_dir_all(&cwd).unwrap();
        assert!(bin_in(&cwd, &old_args).status.success());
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
            &new_args,
        );
        let what = format!("killed at {call} #{k}");
        let out = cwd.join("out");
        // What a reader sees at once: the old finished run, a switch to finish, or the
        // new finished run; never a finished manifest over a mix.
        if out.join(".trigrasp-run/switch.json").exists() {
            pending += 1;
        } else {
            let now = settled(&out);
            assert!(now == old || now == new, "{what}: a mix of the two runs");
            if now == old {
                kept_old += 1;
            } else {
                got_new += 1;
            }
        }
        let _ = o;
        // The next start finishes the switch, or starts the replacement again.
        let o = bin_in(&cwd, &new_args);
        assert!(o.status.success(), "{what}, then again: {}", err(&o));
        assert!(
            settled(&out) == new,
            "{what}: not the new run after recovery"
        );
        assert!(
            !out.join(".trigrasp-run/next").exists() && !out.join(".trigrasp-run/old").exists()
        );
    }
    assert!(
        kept_old > 0 && pending > 0 && got_new > 0,
        "{kept_old} {pending} {got_new}"
    );
}

#[test]
fn a_tampered_or_truncated_shard_or_journal_is_refused_by_merge_and_resume() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let shards = |cmd: &[&str], name: &str| -> Vec<String> {
        (0..2)
            .map(|k| {
                let d = t.path().join(format!("{name}{k}"));
                let spec = format!("{k}/2");
                let a = [cmd, &["--shard", &spec, "--output", s(&d)]].concat();
                let o = bin_in(t.path(), &a);
                assert!(o.status.success(), "{}", err(&o));
                s(&d).to_string()
            })
            .collect()
    };
    let merge = |dirs: &[String], out: &str| {
        let mut a = vec!["merge"];
        a.extend(dirs.iter().map(String::as_str));
        a.extend(["--output", out]);
        bin_in(t.path(), &a)
    };
    let refused = |o: &Output, needle: &str| {
        let e = err(o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(
            e.contains(needle) && e.contains("was changed since it was written"),
            "{e}"
        );
    };
    // An edited verdict or number in a validate shard's grasps.csv (same length).
    let validate = ["validate", s(&sc), "--grasps", "8", "--wrenches", "2"];
    let v = shards(&validate, "v");
    assert!(merge(&v, "vm").status.success());
    flip_digit(&Path::new(&v[0]).join("grasps.csv"), 2);
    refused(
        &merge(&v, "vm2"),
        "does not match its recorded BLAKE3 checksum",
    );
    assert!(
        !t.path().join("vm2").exists(),
        "a refused merge wrote its output"
    );
    // The same shard resumed: refused before anything changes.
    let before = tree(Path::new(&v[0]));
    let a = [
        &validate[..],
        &["--shard", "0/2", "--output", &v[0], "--resume"],
    ]
    .concat();
    refused(&bin_in(t.path(), &a), "grasps.csv does not match");
    assert!(tree(Path::new(&v[0])) == before);
    // A sample shard cut mid-number.
    let sample = ["sample", s(&sc), "--grasps", "40"];
    let p = shards(&sample, "p");
    let csv = Path::new(&p[1]).join("grasps.csv");
    let len = fs::metadata(&csv).unwrap().len();
    fs::OpenOptions::new()
        .write(true)
        .open(&csv)
        .unwrap()
        .set_len(len - 3)
        .unwrap();
    refused(
        &merge(&p, "pm"),
        &format!("has {} bytes, its manifest records {len}", len - 3),
    );
    // An edited value in a sweep journal record: merge and --resume refuse it.
    let sweep = [
        "sweep",
        s(&sc),
        "--half-angles",
        "5:15:5",
        "--grasps",
        "100",
    ];
    let w = shards(&sweep, "w");
    let records = Path::new(&w[0]).join(".trigrasp-run/records.jsonl");
    flip_digit(&records, 3);
    refused(&merge(&w, "wm"), "records.jsonl does not match");
    let a = [
        &sweep[..],
        &["--shard", "0/2", "--output", &w[0], "--resume"],
    ]
    .concat();
    refused(&bin_in(t.path(), &a), "records.jsonl does not match");
}

#[test]
fn sweep_merge_errors_name_the_shard_file_and_its_line() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let dirs: Vec<String> = (0..2)
        .map(|k| {
            let d = t.path().join(format!("w{k}"));
            let spec = format!("{k}/2");
            let a = [
                "sweep",
                s(&sc),
                "--half-angles",
                "5:15:5",
                "--grasps",
                "10",
                "--shard",
                &spec,
                "--output",
                s(&d),
            ];
            assert!(bin_in(t.path(), &a).status.success());
            s(&d).to_string()
        })
        .collect();
    // A record with the wrong number of half-angles, its checksum recorded anew (a
    // damaged shard that passes the checksums, e.g. written by another build).
    let dir = Path::new(&dirs[1]);
    let rec = dir.join(".trigrasp-run/records.jsonl");
    let text = fs::read_to_string(&rec).unwrap();
    let mut lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let v = lines[1]["grasp"]["v"]
        .as_str()
        .expect("a grasp record's verdicts");
    lines[1]["grasp"]["v"] = v[1..].into();
    let new: String = lines.iter().map(|v| format!("{v}\n")).collect();
    fs::write(&rec, &new).unwrap();
    let m = dir.join(".trigrasp-run/manifest.json");
    let mut man: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&m).unwrap()).unwrap();
    man["files"][".trigrasp-run/records.jsonl"] =
        serde_json::to_value(trigrasp::output::FileSum::of(new.as_bytes())).unwrap();
    fs::write(&m, serde_json::to_string_pretty(&man).unwrap()).unwrap();
    let o = bin_in(t.path(), &["merge", &dirs[0], &dirs[1], "--output", "m"]);
    let e = err(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(&format!("{}:2: damaged sweep record", rec.display())) && !e.contains("<merge>"),
        "{e}"
    );
}

#[test]
fn symlinks_inside_a_run_directory_are_refused_and_their_targets_untouched() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let validate = [
        "validate",
        s(&sc),
        "--grasps",
        "8",
        "--wrenches",
        "2",
        "--output",
    ];
    let victim = t.path().join("victim");
    fs::create_dir_all(&victim).unwrap();
    fs::write(victim.join("important.txt"), "keep me").unwrap();
    let refused = |o: &Output, link: &str| {
        let e = err(o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(e.contains(link) && e.contains("is a symbolic link"), "{e}");
    };
    // out/grasps.csv → ../victim/important.txt
    let out = t.path().join("a");
    fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink(victim.join("important.txt"), out.join("grasps.csv")).unwrap();
    refused(
        &bin_in(t.path(), &[&validate[..], &[s(&out)]].concat()),
        "grasps.csv",
    );
    // out/.trigrasp-run → ../victim
    let out = t.path().join("b");
    fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink(&victim, out.join(".trigrasp-run")).unwrap();
    refused(
        &bin_in(t.path(), &[&validate[..], &[s(&out)]].concat()),
        ".trigrasp-run",
    );
    // out/disagreements → ../victim, on --resume of a real run
    let out = t.path().join("c");
    let o = bin_in(t.path(), &[&validate[..], &[s(&out)]].concat());
    assert!(o.status.success(), "{}", err(&o));
    fs::remove_dir_all(out.join("disagreements")).unwrap();
    std::os::unix::fs::symlink(&victim, out.join("disagreements")).unwrap();
    let a = [&validate[..], &[s(&out), "--resume"]].concat();
    refused(&bin_in(t.path(), &a), "disagreements");
    // sample --shard and merge go through the same door.
    let out = t.path().join("d");
    fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink(&victim, out.join(".trigrasp-run")).unwrap();
    let a = [
        "sample",
        s(&sc),
        "--grasps",
        "10",
        "--shard",
        "0/2",
        "--output",
        s(&out),
    ];
    refused(&bin_in(t.path(), &a), ".trigrasp-run");
    assert_eq!(
        common::entries(&victim),
        ["important.txt".to_string()].into()
    );
    assert_eq!(
        fs::read_to_string(victim.join("important.txt")).unwrap(),
        "keep me"
    );
}

#[test]
fn sigterm_and_sigint_from_the_first_write_commit_say_how_to_resume_and_resume_to_the_same_bytes() {
    if !strace_works() {
        println!("skipped: strace is not installed (apt-get install strace; .ci/run does)");
        return;
    }
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let args = [
        "validate",
        s(&sc),
        "--grasps",
        "600",
        "--wrenches",
        "1",
        "--output",
        "out",
    ];
    let whole = t.path().join("whole");
    fs::create_dir_all(&whole).unwrap();
    assert!(bin_in(&whole, &args).status.success());
    let whole = tree(&whole.join("out"));
    // The signal arrives at the run's first mkdir (opening its output) or at a later
    // write: before the old handler existed, and while a batch is under way.
    for (signal, code) in [("SIGTERM", 143), ("SIGINT", 130)] {
        for (call, k) in [("mkdir", 1), ("fdatasync", 4)] {
            let cwd = t.path().join(format!("{signal}-{call}"));
            fs::create_dir_all(&cwd).unwrap();
            let inject = format!("inject={call}:signal={signal}:when={k}");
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
                &args,
            );
            let e = err(&o);
            assert_eq!(o.status.code(), Some(code), "{signal} at {call} #{k}: {e}");
            assert!(e.contains("interrupted:") && e.contains("--resume"), "{e}");
            let o = bin_in(&cwd, &[&args[..], &["--resume"]].concat());
            assert!(o.status.success(), "{}", err(&o));
            assert!(
                tree(&cwd.join("out")) == whole,
                "{signal} at {call}: other bytes"
            );
        }
    }
    // A command that commits nothing exits at once with the signal's code.
    let cwd = t.path().join("sample");
    fs::create_dir_all(&cwd).unwrap();
    let a = [
        "sample",
        s(&sc),
        "--grasps",
        "300",
        "--shard",
        "0/2",
        "--output",
        "out",
    ];
    let o = traced(
        &cwd,
        &[
            "-o",
            "/dev/null",
            "-e",
            "trace=mkdir",
            "-e",
            "inject=mkdir:signal=SIGTERM:when=1",
        ],
        &a,
    );
    assert_eq!(o.status.code(), Some(143), "{}", err(&o));
    assert!(bin_in(&cwd, &a).status.success());
}

#[test]
fn stray_temporary_files_of_dead_writers_are_removed_and_live_ones_kept() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let dead = t.path().join(".trigrasp-killed.tmp");
    fs::write(&dead, vec![b'x'; 1 << 20]).unwrap();
    let live = t.path().join(".trigrasp-live.tmp");
    let held = fs::File::create(&live).unwrap();
    held.lock().unwrap(); // a writer that is still running
    let out = t.path().join("g.csv");
    let o = bin_in(
        t.path(),
        &["sample", s(&sc), "--grasps", "20", "--output", s(&out)],
    );
    // 20 grasps fail the scenario's [expect] gate (exit 1); the file is written.
    assert_eq!(o.status.code(), Some(1), "{}", err(&o));
    assert!(!dead.exists(), "a dead writer's temporary file was left");
    assert!(live.exists(), "a live writer's temporary file was removed");
    drop(held);
    // `--output ''` is refused and leaves nothing behind.
    for a in [
        vec![
            "sample",
            s(&sc),
            "--grasps",
            "5",
            "--shard",
            "0/2",
            "--output",
            "",
        ],
        vec!["sample", s(&sc), "--grasps", "5", "--output", ""],
    ] {
        let cwd = t.path().join("empty");
        fs::create_dir_all(&cwd).unwrap();
        let o = bin_in(&cwd, &a);
        assert_eq!(o.status.code(), Some(2), "{}", err(&o));
        assert!(err(&o).contains("an empty path"), "{}", err(&o));
        assert!(
            common::entries(&cwd).is_empty(),
            "{:?}",
            common::entries(&cwd)
        );
    }
}

#[test]
fn an_output_that_is_a_device_is_written_in_place_never_replaced() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let csv = t.path().join("g.csv");
    let o = bin_in(
        t.path(),
        &["sample", s(&sc), "--grasps", "20", "--output", s(&csv)],
    );
    assert_eq!(o.status.code(), Some(1), "{}", err(&o)); // the [expect] gate
                                                         // /dev/stdout: the rows arrive on standard output.
    let o = bin_in(t.path(), &["analyze", "-i", s(&csv), "-o", "/dev/stdout"]);
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 21);
    // /dev/null stays a character device (as root, a rename would have replaced it).
    let o = bin_in(t.path(), &["analyze", "-i", s(&csv), "-o", "/dev/null"]);
    assert!(o.status.success(), "{}", err(&o));
    use std::os::unix::fs::FileTypeExt;
    assert!(fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    // A FIFO is written, not replaced.
    let fifo = t.path().join("fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = {
        let f = fifo.clone();
        std::thread::spawn(move || fs::read(&f).unwrap())
    };
    let o = bin_in(t.path(), &["analyze", "-i", s(&csv), "-o", s(&fifo)]);
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(
        String::from_utf8_lossy(&reader.join().unwrap())
            .lines()
            .count(),
        21
    );
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
fn the_record_bound_follows_the_parser_cr_only_files_are_read_and_errors_are_cut() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let csv = t.path().join("g.csv");
    let o = bin_in(
        t.path(),
        &["sample", s(&sc), "--grasps", "6000", "--output", s(&csv)],
    );
    assert_ne!(o.status.code(), Some(2), "{}", err(&o));
    let text = fs::read_to_string(&csv).unwrap();
    assert!(
        text.len() > 1 << 20,
        "the file must exceed the record bound"
    );
    // The same file with lone CR terminators: 6000 records, none over the bound.
    let cr = t.path().join("cr.csv");
    fs::write(&cr, text.replace('\n', "\r")).unwrap();
    let out = t.path().join("out.csv");
    let o = bin_in(t.path(), &["analyze", "-i", s(&cr), "-o", s(&out)]);
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(fs::read_to_string(&out).unwrap().lines().count(), 6001);
    // A stray quote, then a quoted field of 2 MB over many short lines: refused by the
    // bound (the parser would have buffered the whole field).
    let header = text.lines().next().unwrap();
    let mut bad = format!("{header}\nx\",1\n\"");
    for _ in 0..50_000 {
        bad.push_str("0123456789012345678901234567890123456789\n");
    }
    let f = t.path().join("quote.csv");
    fs::write(&f, &bad).unwrap();
    let o = bin_in(t.path(), &["analyze", "-i", s(&f), "-o", s(&out)]);
    let e = err(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("a record longer than 1048576 bytes"), "{e}");
    // render --input reads through the same bound (it had none).
    let svg = t.path().join("r.svg");
    let o = bin_in(
        t.path(),
        &["render", "--input", s(&f), "--id", "9", "--output", s(&svg)],
    );
    let e = err(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("a record longer than 1048576 bytes"), "{e}");
    // A field of 100 kB that is not a number: the message is cut to a few hundred bytes.
    let mut row: Vec<String> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(String::from)
        .collect();
    row[1] = "y".repeat(100_000);
    let f = t.path().join("long.csv");
    fs::write(&f, format!("{header}\n{}\n", row.join(","))).unwrap();
    let o = bin_in(t.path(), &["analyze", "-i", s(&f), "-o", s(&out)]);
    let e = err(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.len() < 600 && e.contains("more bytes)"),
        "{} bytes: {}",
        e.len(),
        &e[..200.min(e.len())]
    );
}

#[test]
fn a_non_convex_object_over_the_simulated_vertex_limit_is_refused_before_any_output() {
    let t = TempDir::new().unwrap();
    let star = |n: usize| {
        let v: Vec<String> = (0..n)
            .map(|i| {
                let r = if i % 2 == 0 { 1.0 } else { 0.5 };
                let a = i as f64 * std::f64::consts::TAU / n as f64;
                format!("[{}, {}]", r * a.cos(), r * a.sin())
            })
            .collect();
        let p = t.path().join(format!("star{n}.toml"));
        let text = format!(
            "name = \"star\"\n[object]\nvertices = [{}]\n[friction]\nhalf_angle_deg = 10.0\n\
             [sampling]\ngrasps = 2\nseed = 1\n",
            v.join(", ")
        );
        fs::write(&p, text).unwrap();
        p
    };
    let big = star(1002);
    for a in [
        vec!["validate", s(&big), "--wrenches", "1", "--output", "v"],
        vec![
            "sweep",
            s(&big),
            "--half-angles",
            "10:20:10",
            "--grasps",
            "2",
            "--sim",
            "--output",
            "w",
        ],
        vec!["calibrate", s(&big), "--grasps", "1", "--output", "c"],
    ] {
        let o = bin_in(t.path(), &a);
        let e = err(&o);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {e}");
        assert!(
            e.contains("1002 vertices") && e.contains("at most 1000"),
            "{e}"
        );
        assert!(
            !t.path().join(a[a.len() - 1]).exists(),
            "{a:?} created its output"
        );
    }
    // The analytic commands have only the polygon limit.
    let o = bin_in(t.path(), &["sample", s(&big), "--grasps", "5"]);
    assert_ne!(o.status.code(), Some(2), "{}", err(&o));
    let ok = star(1000);
    let o = bin_in(t.path(), &["validate", s(&ok), "--wrenches", "1"]);
    assert_ne!(o.status.code(), Some(2), "{}", err(&o));
}

#[test]
fn a_measured_sample_over_the_memory_cap_is_refused_before_any_output() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    for a in [
        vec![
            "sample",
            s(&sc),
            "--grasps",
            "20000001",
            "--output",
            "f.csv",
        ],
        vec![
            "sample",
            s(&sc),
            "--grasps",
            "40000004",
            "--shard",
            "0/2",
            "--output",
            "d",
        ],
    ] {
        let o = bin_in(t.path(), &a);
        let e = err(&o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(
            e.starts_with("error: --grasps: ") && e.contains("--verdicts-only"),
            "{e}"
        );
        assert!(
            common::entries(t.path()).is_empty(),
            "{a:?} wrote something"
        );
    }
}

#[test]
fn merge_never_writes_into_another_commands_run_directory_finished_or_not() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let shards: Vec<String> = (0..2)
        .map(|k| {
            let d = t.path().join(format!("v{k}"));
            let spec = format!("{k}/2");
            let a = [
                "validate",
                s(&sc),
                "--grasps",
                "4",
                "--wrenches",
                "1",
                "--shard",
                &spec,
                "--output",
                s(&d),
            ];
            assert!(bin_in(t.path(), &a).status.success());
            s(&d).to_string()
        })
        .collect();
    let w = t.path().join("w");
    let a = [
        "sweep",
        s(&sc),
        "--half-angles",
        "5:15:5",
        "--grasps",
        "50",
        "--output",
        s(&w),
    ];
    assert!(bin_in(t.path(), &a).status.success());
    let m = w.join(".trigrasp-run/manifest.json");
    for unfinished in [false, true] {
        if unfinished {
            let text = fs::read_to_string(&m).unwrap();
            fs::write(
                &m,
                text.replace("\"complete\": true", "\"complete\": false"),
            )
            .unwrap();
        }
        let before = tree(&w);
        for extra in [&[][..], &["--force"]] {
            let mut a = vec!["merge", &shards[0], &shards[1], "--output", s(&w)];
            a.extend(extra);
            let o = bin_in(t.path(), &a);
            let e = err(&o);
            assert_eq!(o.status.code(), Some(2), "{e}");
            assert!(e.contains("another command's run directory"), "{e}");
            assert!(
                tree(&w) == before,
                "merge {extra:?} changed the sweep directory"
            );
        }
    }
}
