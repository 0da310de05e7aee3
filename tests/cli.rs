//! End-to-end tests of the `trigrasp` binary: exit codes, one-line error messages that
//! name the file, line and field (or key), atomic outputs that never leave partial files,
//! determinism of `sample`, the `[expect]` gate, and known grasps through `analyze`.

use std::collections::BTreeSet;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use tempfile::TempDir;

/// The header of an `analyze` input file (the required columns, in `sample`'s order).
const HEADER: &str = "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg";

/// The height of the paper's trapezoid, 3·sqrt(3)/2, exactly as the scenario writes it.
const H: &str = "2.598076211353316";

/// The paper's Fig. 8(a) grasp on the trapezoid, as the 13 numbers of an input row.
fn fig8a_fields() -> String {
    format!("1.5,0,0,1,4.5,0,0,1,3,{H},0,-1,10")
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trigrasp"))
}

fn paper_trapezoid() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-trapezoid.toml")
}

/// Runs the binary with `args`, extra environment variables and optional standard input.
fn run_with(args: &[&str], envs: &[(&str, &str)], stdin: Option<&[u8]>) -> Output {
    let mut cmd = bin();
    cmd.args(args)
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in envs {
        cmd.env(k, v);
    }
    let mut child = cmd.spawn().expect("spawn trigrasp");
    if let Some(bytes) = stdin {
        // Write on another thread so a large input cannot deadlock against full pipes.
        let mut pipe = child.stdin.take().expect("stdin pipe");
        let bytes = bytes.to_vec();
        let writer = std::thread::spawn(move || {
            pipe.write_all(&bytes).expect("write stdin");
        });
        let out = child.wait_with_output().expect("wait for trigrasp");
        writer.join().expect("stdin writer thread");
        out
    } else {
        child.wait_with_output().expect("wait for trigrasp")
    }
}

fn run(args: &[&str]) -> Output {
    run_with(args, &[], None)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 temp path")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("UTF-8 output")
}

fn code(out: &Output) -> i32 {
    out.status.code().expect("exited normally, not by a signal")
}

/// Asserts that stderr is exactly one line, starting with `error: ` and containing every
/// one of `needles`; returns that line.
fn assert_one_line_error(out: &Output, needles: &[&str]) -> String {
    let err = text(&out.stderr);
    assert!(
        err.ends_with('\n') && err.lines().count() == 1,
        "stderr must be exactly one line, got {err:?}"
    );
    let line = err.trim_end_matches('\n').to_string();
    assert!(
        line.starts_with("error: "),
        "stderr must start with `error: `, got {line:?}"
    );
    for n in needles {
        assert!(line.contains(n), "stderr {line:?} does not mention {n:?}");
    }
    line
}

/// The names of the entries of `dir`.
fn entries(dir: &Path) -> BTreeSet<String> {
    fs::read_dir(dir)
        .expect("read temp dir")
        .map(|e| {
            e.expect("dir entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect()
}

/// Asserts that `dir` holds exactly `expected` (so no output and no stray temp file).
fn assert_only(dir: &Path, expected: &[&str]) {
    let got = entries(dir);
    for name in &got {
        assert!(
            !(name.starts_with(".trigrasp-") || name.ends_with(".tmp")),
            "stray temporary file {name:?} left in {}",
            dir.display()
        );
    }
    let want: BTreeSet<String> = expected.iter().map(|s| s.to_string()).collect();
    assert_eq!(got, want, "unexpected directory contents");
}

// ---------------------------------------------------------------------------------------
// 1. `analyze` on bad input: exit 2, one line naming file:line and field, no output file.
// ---------------------------------------------------------------------------------------

/// Writes `csv` to DIR/in.csv, runs `analyze --input DIR/in.csv --output DIR/out.csv`,
/// and checks exit code 2, a single error line mentioning `in.csv:LINE` and `needles`,
/// empty stdout, and that only in.csv remains in DIR. Returns the error line.
fn analyze_fails(csv: &str, line: u64, needles: &[&str]) -> String {
    let dir = TempDir::new().expect("temp dir");
    let input = dir.path().join("in.csv");
    let output = dir.path().join("out.csv");
    fs::write(&input, csv).expect("write input");
    let out = run(&["analyze", "--input", s(&input), "--output", s(&output)]);
    assert_eq!(code(&out), 2, "stderr: {}", text(&out.stderr));
    let location = format!("{}:{line}", input.display());
    let mut all = vec![location.as_str()];
    all.extend_from_slice(needles);
    let msg = assert_one_line_error(&out, &all);
    assert!(out.stdout.is_empty(), "stdout: {}", text(&out.stdout));
    assert!(!output.exists(), "out.csv must not exist after an error");
    assert_only(dir.path(), &["in.csv"]);
    msg
}

/// A good row (line 2) followed by `bad` (line 3).
fn good_then(bad: &str) -> String {
    format!("{HEADER}\ngood,{}\n{bad}\n", fig8a_fields())
}

#[test]
fn analyze_malformed_row_wrong_field_count_fails_with_line() {
    let msg = analyze_fails(&good_then("bad,1.5,0,0"), 3, &["fields"]);
    assert!(msg.contains("4 fields"), "{msg}");
    assert!(msg.contains("14"), "{msg}");
}

#[test]
fn analyze_row_with_too_many_fields_fails_with_line() {
    analyze_fails(
        &good_then(&format!("bad,{},extra", fig8a_fields())),
        3,
        &["fields"],
    );
}

#[test]
fn analyze_header_missing_column_names_it() {
    let header = HEADER.replace(",ny3", "");
    let csv = format!("{header}\na,1.5,0,0,1,4.5,0,0,1,3,{H},0,10\n");
    analyze_fails(&csv, 1, &["ny3", "header"]);
}

#[test]
fn analyze_nan_coordinate_names_field() {
    let bad = format!("bad,1.5,0,0,1,4.5,NaN,0,1,3,{H},0,-1,10");
    analyze_fails(&good_then(&bad), 3, &["field y2", "finite"]);
}

#[test]
fn analyze_infinite_coordinate_names_field() {
    let bad = format!("bad,inf,0,0,1,4.5,0,0,1,3,{H},0,-1,10");
    analyze_fails(&good_then(&bad), 3, &["field x1", "finite"]);
}

#[test]
fn analyze_zero_normal_names_fields() {
    let bad = format!("bad,1.5,0,0,1,4.5,0,0,0,3,{H},0,-1,10");
    analyze_fails(&good_then(&bad), 3, &["nx2,ny2", "normal is zero"]);
}

#[test]
fn analyze_half_angle_zero_is_rejected() {
    let bad = format!("bad,1.5,0,0,1,4.5,0,0,1,3,{H},0,-1,0");
    analyze_fails(&good_then(&bad), 3, &["field half_angle_deg", "got 0"]);
}

#[test]
fn analyze_half_angle_ninety_is_rejected() {
    let bad = format!("bad,1.5,0,0,1,4.5,0,0,1,3,{H},0,-1,90");
    analyze_fails(&good_then(&bad), 3, &["field half_angle_deg", "got 90"]);
}

#[test]
fn analyze_non_numeric_field_is_named() {
    let bad = format!("bad,1.5,0,0,1,4.5,zero,0,1,3,{H},0,-1,10");
    analyze_fails(
        &good_then(&bad),
        3,
        &["field y2", "\"zero\" is not a number"],
    );
}

#[test]
fn analyze_empty_numeric_field_is_named() {
    let bad = format!("bad,1.5,0,0,1,4.5,0,0,1,3,{H},0,-1,");
    analyze_fails(
        &good_then(&bad),
        3,
        &["field half_angle_deg", "not a number"],
    );
}

#[test]
fn analyze_torque_scale_zero_is_rejected() {
    let f = fig8a_fields();
    let csv = format!("{HEADER},torque_scale\ngood,{f},1\nbad,{f},0\n");
    analyze_fails(&csv, 3, &["field torque_scale", "positive"]);
}

#[test]
fn analyze_torque_scale_negative_is_rejected() {
    let f = fig8a_fields();
    let csv = format!("{HEADER},torque_scale\ngood,{f},1\nbad,{f},-2.5\n");
    analyze_fails(&csv, 3, &["field torque_scale", "positive", "-2.5"]);
}

#[test]
fn analyze_bad_row_after_first_batch_reports_its_line_and_leaves_no_output() {
    // 19,998 good rows (lines 2..=19999), then a bad one on line 20000: past the first
    // parallel batch of 16,384 rows.
    let good = "1,0,0,1,2,0,0,1,3,0,0,1,10\n";
    let mut csv = String::with_capacity(20_000 * good.len() + 100);
    csv.push_str(HEADER);
    csv.push('\n');
    for i in 0..19_998 {
        csv.push_str(&format!("r{i},{good}"));
    }
    csv.push_str("bad,1,0,0,1,2,0,0,1,3,0,0,1,NaN\n");
    analyze_fails(&csv, 20_000, &["field half_angle_deg"]);
}

#[test]
fn analyze_error_keeps_existing_output_file_untouched() {
    let dir = TempDir::new().expect("temp dir");
    let input = dir.path().join("in.csv");
    let output = dir.path().join("out.csv");
    fs::write(&input, good_then("bad,1,2")).expect("write input");
    fs::write(&output, "previous contents\n").expect("write old output");
    let out = run(&["analyze", "--input", s(&input), "--output", s(&output)]);
    assert_eq!(code(&out), 2);
    assert_one_line_error(&out, &[&format!("{}:3", input.display())]);
    assert_eq!(
        fs::read_to_string(&output).expect("old output"),
        "previous contents\n"
    );
    assert_only(dir.path(), &["in.csv", "out.csv"]);
}

#[test]
fn analyze_stdin_error_names_stdin() {
    let csv = good_then("bad,1,2");
    let out = run_with(&["analyze"], &[], Some(csv.as_bytes()));
    assert_eq!(code(&out), 2);
    assert_one_line_error(&out, &["<stdin>:3", "fields"]);
}

// ---------------------------------------------------------------------------------------
// 2. `sample` with bad scenario files: exit 2, one line naming file and key, no output.
// ---------------------------------------------------------------------------------------

const TRAPEZOID: &str =
    "[[0.0, 0.0], [6.0, 0.0], [4.5, 2.598076211353316], [1.5, 2.598076211353316]]";

/// A scenario with the given vertices, [friction] body and extra tables.
fn scenario(vertices: &str, friction: &str, extra: &str) -> String {
    format!(
        "name = \"test\"\n\n[object]\nvertices = {vertices}\n\n[friction]\n{friction}\n\n\
         [sampling]\ngrasps = 100\nseed = 3\n{extra}"
    )
}

/// Writes the scenario to DIR/bad.toml, runs `sample DIR/bad.toml --output DIR/out.csv`,
/// and checks exit 2, one error line naming the file and `needles`, and no output file.
fn sample_fails(toml: &str, needles: &[&str]) -> String {
    let dir = TempDir::new().expect("temp dir");
    let path = dir.path().join("bad.toml");
    let output = dir.path().join("out.csv");
    fs::write(&path, toml).expect("write scenario");
    let out = run(&["sample", s(&path), "--output", s(&output)]);
    assert_eq!(code(&out), 2, "stderr: {}", text(&out.stderr));
    let file = path.display().to_string();
    let mut all = vec![file.as_str()];
    all.extend_from_slice(needles);
    let msg = assert_one_line_error(&out, &all);
    assert!(out.stdout.is_empty(), "stdout: {}", text(&out.stdout));
    assert!(!output.exists(), "out.csv must not exist after an error");
    assert_only(dir.path(), &["bad.toml"]);
    msg
}

#[test]
fn sample_rejects_self_intersecting_polygon() {
    let bow_tie = "[[0, 0], [1, 1], [1, 0], [0, 1]]";
    sample_fails(
        &scenario(bow_tie, "half_angle_deg = 10", ""),
        &["[object] vertices", "not simple"],
    );
}

#[test]
fn sample_rejects_explicit_contact_off_boundary() {
    let grasps = format!("\n[[grasps]]\ncontacts = [[1.5, 0], [3, 1], [3, {H}]]\n");
    sample_fails(
        &scenario(TRAPEZOID, "half_angle_deg = 10", &grasps),
        &["[[grasps]] #1 contact 2", "not on the polygon boundary"],
    );
}

#[test]
fn sample_rejects_explicit_contact_at_vertex() {
    let grasps = format!(
        "\n[[grasps]]\ncontacts = [[1.5, 0], [4.5, 0], [3, {H}]]\n\
         [[grasps]]\ncontacts = [[1.5, 0], [4.5, 0], [4.5, {H}]]\n"
    );
    sample_fails(
        &scenario(TRAPEZOID, "half_angle_deg = 10", &grasps),
        &["[[grasps]] #2 contact 3", "vertex"],
    );
}

#[test]
fn sample_rejects_unknown_key() {
    let msg = sample_fails(
        &scenario(TRAPEZOID, "half_angle_deg = 10\nfoo = 1", ""),
        &["foo", "unknown field"],
    );
    // TOML errors give the position of the offending key: line 8 of this scenario.
    assert!(msg.contains("line 8"), "{msg}");
}

#[test]
fn sample_rejects_a_non_positive_torque_scale() {
    sample_fails(
        &scenario(
            TRAPEZOID,
            "half_angle_deg = 10",
            "\n[measures]\ntorque_scale = 0.0\n",
        ),
        &["[measures] torque_scale", "positive"],
    );
}

#[test]
fn sample_json_summarises_each_measure_over_force_closure_grasps() {
    let out = run(&[
        "sample",
        s(&paper_trapezoid()),
        "--grasps",
        "2000",
        "--json",
    ]);
    assert_eq!(code(&out), 0);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let fc = v["force_closure"].as_u64().unwrap();
    for m in [
        "measure_deg",
        "epsilon",
        "epsilon_linf",
        "critical_half_angle_deg",
    ] {
        let d = &v["measures"][m];
        assert_eq!(d["count"].as_u64(), Some(fc), "{m}: the methods agree here");
        let (q1, med, q3) = (
            d["q1"].as_f64().unwrap(),
            d["median"].as_f64().unwrap(),
            d["q3"].as_f64().unwrap(),
        );
        assert!(q1 <= med && med <= q3, "{m}");
        assert!(d["mean"].as_f64().unwrap() >= 0.0, "{m}");
    }
    // α never exceeds the apex angle (20°); the centroid is the default reference.
    assert!(v["measures"]["measure_deg"]["q3"].as_f64().unwrap() <= 20.0 + 1e-9);
    assert!(
        (v["torque_reference"][1].as_f64().unwrap() - 4.0 * 2.598076211353316 / 9.0).abs() < 1e-12
    );
}

#[test]
fn sample_rejects_half_angle_ninety() {
    sample_fails(
        &scenario(TRAPEZOID, "half_angle_deg = 90", ""),
        &["[friction] half_angle_deg", "got 90"],
    );
}

#[test]
fn sample_rejects_both_half_angle_and_mu() {
    sample_fails(
        &scenario(TRAPEZOID, "half_angle_deg = 10\nmu = 0.2", ""),
        &["[friction]", "half_angle_deg", "mu"],
    );
}

#[test]
fn sample_error_leaves_no_output_file_nor_temp_file() {
    // An output in a separate directory, so the check is not masked by the scenario's.
    let dir = TempDir::new().expect("temp dir");
    let outdir = TempDir::new().expect("temp dir");
    let path = dir.path().join("bad.toml");
    let output = outdir.path().join("grasps.csv");
    fs::write(&path, scenario(TRAPEZOID, "mu = -1", "")).expect("write scenario");
    for json in [false, true] {
        let mut args = vec!["sample", s(&path), "--output", s(&output)];
        if json {
            args.push("--json");
        }
        let out = run(&args);
        assert_eq!(code(&out), 2);
        assert_one_line_error(&out, &[&path.display().to_string(), "[friction] mu"]);
        assert!(!output.exists());
        assert_only(outdir.path(), &[]);
    }
}

#[test]
fn sample_rejects_bad_half_angle_option_without_output() {
    let dir = TempDir::new().expect("temp dir");
    let output = dir.path().join("out.csv");
    let out = run(&[
        "sample",
        s(&paper_trapezoid()),
        "--half-angle",
        "0",
        "--output",
        s(&output),
    ]);
    assert_eq!(code(&out), 2);
    assert_one_line_error(&out, &["--half-angle"]);
    assert_only(dir.path(), &[]);
}

#[test]
fn sample_missing_scenario_file_fails() {
    let dir = TempDir::new().expect("temp dir");
    let missing = dir.path().join("nope.toml");
    let output = dir.path().join("out.csv");
    let out = run(&["sample", s(&missing), "--output", s(&output)]);
    assert_eq!(code(&out), 2);
    assert_one_line_error(&out, &[&missing.display().to_string()]);
    assert_only(dir.path(), &[]);
}

// ---------------------------------------------------------------------------------------
// 3. `sample` on the paper's trapezoid: determinism, JSON summary, round trip.
// ---------------------------------------------------------------------------------------

/// Runs `sample` on the paper's trapezoid with `--output DIR/NAME` and returns the CSV
/// bytes and stdout.
fn sample_csv(dir: &Path, name: &str, extra: &[&str], envs: &[(&str, &str)]) -> (Vec<u8>, String) {
    let output = dir.join(name);
    let scenario = paper_trapezoid();
    let mut args = vec!["sample", s(&scenario), "--output", s(&output)];
    args.extend_from_slice(extra);
    let out = run_with(&args, envs, None);
    assert_eq!(code(&out), 0, "stderr: {}", text(&out.stderr));
    assert!(out.stderr.is_empty(), "stderr: {}", text(&out.stderr));
    (fs::read(&output).expect("sample output"), text(&out.stdout))
}

#[test]
fn sample_same_seed_gives_identical_csv() {
    let dir = TempDir::new().expect("temp dir");
    let args = ["--grasps", "5000", "--seed", "42"];
    let (a, _) = sample_csv(dir.path(), "a.csv", &args, &[]);
    let (b, _) = sample_csv(dir.path(), "b.csv", &args, &[]);
    assert_eq!(text(&a).lines().count(), 5001);
    assert!(a == b, "same seed must give byte-identical CSV");
    assert_only(dir.path(), &["a.csv", "b.csv"]);
}

#[test]
fn sample_thread_count_does_not_change_csv() {
    let dir = TempDir::new().expect("temp dir");
    let args = ["--grasps", "20000", "--seed", "7"];
    let (one, s1) = sample_csv(dir.path(), "t1.csv", &args, &[("RAYON_NUM_THREADS", "1")]);
    let (two, s2) = sample_csv(dir.path(), "t2.csv", &args, &[("RAYON_NUM_THREADS", "2")]);
    assert_eq!(text(&one).lines().count(), 20_001);
    assert!(
        one == two,
        "RAYON_NUM_THREADS=1 and =2 must give identical CSV"
    );
    assert_eq!(s1, s2, "and identical summaries");
}

#[test]
fn sample_different_seed_gives_different_csv() {
    let dir = TempDir::new().expect("temp dir");
    let (a, _) = sample_csv(
        dir.path(),
        "a.csv",
        &["--grasps", "2000", "--seed", "1"],
        &[],
    );
    let (b, _) = sample_csv(
        dir.path(),
        "b.csv",
        &["--grasps", "2000", "--seed", "2"],
        &[],
    );
    assert_ne!(a, b);
    // Same header and row count, though.
    let (a, b) = (text(&a), text(&b));
    assert_eq!(a.lines().next(), b.lines().next());
    assert_eq!(a.lines().count(), b.lines().count());
}

#[test]
fn sample_json_summary_is_consistent_with_csv() {
    let dir = TempDir::new().expect("temp dir");
    let n = 10_000u64;
    let (csv, stdout) = sample_csv(
        dir.path(),
        "s.csv",
        &["--grasps", &n.to_string(), "--json"],
        &[],
    );
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("--json prints JSON");
    for key in [
        "grasps",
        "force_closure",
        "fc_fraction",
        "wrench_fc_fraction",
        "disagreements",
    ] {
        assert!(v.get(key).is_some(), "summary lacks {key}: {stdout}");
    }
    let grasps = v["grasps"].as_u64().expect("grasps");
    let fc = v["force_closure"].as_u64().expect("force_closure");
    let wfc = v["wrench_force_closure"]
        .as_u64()
        .expect("wrench_force_closure");
    let frac = v["fc_fraction"].as_f64().expect("fc_fraction");
    let wfrac = v["wrench_fc_fraction"]
        .as_f64()
        .expect("wrench_fc_fraction");
    let dis = v["disagreements"].as_u64().expect("disagreements");
    assert_eq!(grasps, n);
    assert_eq!(v["seed"].as_u64(), Some(1), "the scenario's seed");
    assert_eq!(v["half_angle_deg"].as_f64(), Some(10.0));
    assert!(fc <= grasps && wfc <= grasps && dis <= grasps);
    assert!((frac - fc as f64 / grasps as f64).abs() < 1e-15, "{stdout}");
    assert!(
        (wfrac - wfc as f64 / grasps as f64).abs() < 1e-15,
        "{stdout}"
    );
    // The paper's 0.1394 within the scenario's own gate.
    assert!((0.125..=0.154).contains(&frac), "{stdout}");
    assert_eq!(v["expect"]["passed"].as_bool(), Some(true), "{stdout}");

    // The CSV: a header and one row per grasp, whose verdicts add up to the summary.
    let csv = text(&csv);
    assert_eq!(csv.lines().count() as u64, grasps + 1);
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header = reader.headers().expect("header").clone();
    let col = |name: &str| header.iter().position(|h| h == name).expect(name);
    let (id, paper, wrench) = (col("id"), col("paper"), col("wrench"));
    let (mut n_fc, mut n_wfc, mut n_dis) = (0, 0, 0);
    for (i, r) in reader.records().enumerate() {
        let r = r.expect("record");
        assert_eq!(r[id], i.to_string(), "ids are the grasp indices, in order");
        n_fc += u64::from(&r[paper] == "force_closure");
        n_wfc += u64::from(&r[wrench] == "force_closure");
        n_dis += u64::from(r[paper] != r[wrench]);
    }
    assert_eq!((n_fc, n_wfc, n_dis), (fc, wfc, dis));
}

#[test]
fn sample_csv_verdicts_round_trip_through_analyze() {
    let dir = TempDir::new().expect("temp dir");
    let (csv, _) = sample_csv(
        dir.path(),
        "s.csv",
        &["--grasps", "20000", "--seed", "5"],
        &[],
    );
    let input = dir.path().join("s.csv");
    let output = dir.path().join("a.csv");
    let out = run(&["analyze", "--input", s(&input), "--output", s(&output)]);
    assert_eq!(code(&out), 0, "stderr: {}", text(&out.stderr));
    assert!(out.stdout.is_empty());
    let analyzed = fs::read(&output).expect("analyze output");

    let mut sampled = csv::Reader::from_reader(csv.as_slice());
    let mut again = csv::Reader::from_reader(analyzed.as_slice());
    let names = [
        "id",
        "paper",
        "wrench",
        "wrench_margin",
        "measure_deg",
        "epsilon",
        "epsilon_linf",
        "critical_half_angle_deg",
    ];
    assert_eq!(
        again.headers().expect("header").iter().collect::<Vec<_>>(),
        names
    );
    let h = sampled.headers().expect("header").clone();
    let col = |name: &str| h.iter().position(|c| c == name).expect(name);
    // The file states its torque frame (ref_x, ref_y, torque_scale), so every measure,
    // ε included, is reproduced.
    let cols = names.map(col);
    let a: Vec<csv::StringRecord> = sampled.records().map(|r| r.expect("row")).collect();
    let b: Vec<csv::StringRecord> = again.records().map(|r| r.expect("row")).collect();
    assert_eq!(a.len(), 20_000);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        // id, paper, wrench must match exactly; the numbers read back bit for bit, so
        // the margin does too.
        let xs: Vec<&str> = cols.iter().map(|&c| &x[c]).collect();
        let ys: Vec<&str> = y.iter().collect();
        assert_eq!(xs, ys, "sample and analyze disagree");
    }
}

#[test]
fn sample_to_stdout_puts_summary_on_stderr() {
    let dir = TempDir::new().expect("temp dir");
    let path = dir.path().join("plain.toml");
    fs::write(&path, scenario(TRAPEZOID, "half_angle_deg = 10", "")).expect("write");
    let out = run(&["sample", s(&path), "--output", "-", "--json"]);
    assert_eq!(code(&out), 0, "stderr: {}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert_eq!(stdout.lines().count(), 101);
    assert!(stdout.starts_with("id,x1,y1,"));
    let v: serde_json::Value = serde_json::from_slice(&out.stderr).expect("JSON on stderr");
    assert_eq!(v["grasps"].as_u64(), Some(100));
    assert_eq!(v["seed"].as_u64(), Some(3));
    assert!(v.get("expect").is_none(), "no [expect] table, no gate");
    assert_only(dir.path(), &["plain.toml"]);
}

// ---------------------------------------------------------------------------------------
// 4. The [expect] gate.
// ---------------------------------------------------------------------------------------

/// The paper's trapezoid with 2,000 grasps and the given [expect] table, in DIR.
fn gated(dir: &Path, expect: &str) -> PathBuf {
    let path = dir.join("gate.toml");
    let toml = format!(
        "name = \"gate\"\n[object]\nvertices = {TRAPEZOID}\n[friction]\nhalf_angle_deg = 10\n\
         [sampling]\ngrasps = 2000\nseed = 1\n[expect]\n{expect}\n"
    );
    fs::write(&path, toml).expect("write scenario");
    path
}

#[test]
fn expect_gate_that_cannot_hold_exits_1_and_prints_summary() {
    let dir = TempDir::new().expect("temp dir");
    let path = gated(dir.path(), "fc_fraction = [0.9, 1.0]");
    let output = dir.path().join("out.csv");
    let out = run(&["sample", s(&path), "--output", s(&output)]);
    assert_eq!(code(&out), 1, "stderr: {}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.starts_with("gate: 2000 grasps, seed 1"), "{stdout}");
    assert!(stdout.contains("force closure"), "{stdout}");
    assert!(
        stdout.contains("expect fc_fraction in [0.9, 1]") && stdout.contains("FAILED"),
        "{stdout}"
    );
    assert_one_line_error(&out, &[&path.display().to_string(), "[expect]", "failed"]);
    // The grasps were still written: a failed gate is not an input error.
    assert_eq!(
        fs::read_to_string(&output).expect("csv").lines().count(),
        2001
    );

    // The JSON summary says the same.
    let out = run(&["sample", s(&path), "--json"]);
    assert_eq!(code(&out), 1);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["expect"]["passed"].as_bool(), Some(false));
    assert_eq!(v["expect"]["checks"][0]["key"], "fc_fraction");
    assert_eq!(v["expect"]["checks"][0]["passed"].as_bool(), Some(false));
}

#[test]
fn expect_gate_that_holds_exits_0() {
    let dir = TempDir::new().expect("temp dir");
    let path = gated(
        dir.path(),
        "fc_fraction = [0.05, 0.3]\nwrench_fc_fraction = [0.05, 0.3]\nmax_disagreements = 2000",
    );
    let out = run(&["sample", s(&path)]);
    assert_eq!(code(&out), 0, "stderr: {}", text(&out.stderr));
    assert!(out.stderr.is_empty(), "stderr: {}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert_eq!(stdout.matches("(ok)").count(), 3, "{stdout}");
    assert!(!stdout.contains("FAILED"), "{stdout}");
}

#[test]
fn paper_trapezoid_scenario_passes_its_own_gate() {
    // The scenario as shipped: 10,000 grasps, seed 1.
    let out = run(&["sample", s(&paper_trapezoid())]);
    assert_eq!(code(&out), 0, "stderr: {}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.starts_with("paper-trapezoid: 10000 grasps, seed 1"));
    assert!(stdout.contains("half-angle 10° (apex 20°)"), "{stdout}");
}

// ---------------------------------------------------------------------------------------
// 5. `analyze` of known grasps, and stdin/stdout mode.
// ---------------------------------------------------------------------------------------

/// Runs `analyze` on `csv` through files; returns the output CSV.
fn analyze_ok(csv: &str) -> String {
    let dir = TempDir::new().expect("temp dir");
    let input = dir.path().join("in.csv");
    let output = dir.path().join("out.csv");
    fs::write(&input, csv).expect("write input");
    let out = run(&["analyze", "--input", s(&input), "--output", s(&output)]);
    assert_eq!(code(&out), 0, "stderr: {}", text(&out.stderr));
    assert!(out.stdout.is_empty() && out.stderr.is_empty());
    assert_only(dir.path(), &["in.csv", "out.csv"]);
    fs::read_to_string(&output).expect("output")
}

const OUTPUT_HEADER: &str =
    "id,paper,wrench,wrench_margin,measure_deg,epsilon,epsilon_linf,critical_half_angle_deg";

/// The (id, paper, wrench, wrench_margin) rows of an `analyze` output.
fn verdicts(out: &str) -> Vec<(String, String, String, f64)> {
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some(OUTPUT_HEADER));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 8, "{l}");
            let m: f64 = f[3].parse().expect("margin");
            (f[0].into(), f[1].into(), f[2].into(), m)
        })
        .collect()
}

#[test]
fn analyze_paper_fig8a_grasp_is_force_closure() {
    let out = analyze_ok(&format!("{HEADER}\nfig8a,{}\n", fig8a_fields()));
    let v = verdicts(&out);
    assert_eq!(v.len(), 1);
    let (id, paper, wrench, margin) = &v[0];
    assert_eq!(id, "fig8a");
    assert_eq!(paper, "force_closure");
    assert_eq!(wrench, "force_closure");
    assert!(
        *margin > 0.0,
        "force closure has a positive margin, got {margin}"
    );
}

#[test]
fn analyze_fig8a_with_unnormalised_normals_and_optional_columns() {
    // Normals of any non-zero length, columns in another order, an output column of
    // trigrasp's own (ignored), and the optional torque columns present.
    let csv = format!(
        "half_angle_deg,paper,id,ny1,nx1,y1,x1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,ref_x,ref_y,torque_scale\n\
         10,hello,fig8a,5,0,0,1.5,4.5,0,0,0.25,3,{H},0,-7,3,1,2\n"
    );
    let v = verdicts(&analyze_ok(&csv));
    assert_eq!(v.len(), 1);
    assert_eq!(
        (v[0].0.as_str(), v[0].1.as_str(), v[0].2.as_str()),
        ("fig8a", "force_closure", "force_closure")
    );
}

#[test]
fn analyze_three_collinear_contacts_with_same_normal_is_none() {
    let csv = format!(
        "{HEADER}\nline,1,0,0,1,2,0,0,1,3,0,0,1,10\nline-wide,0,5,0,1,1,5,0,1,9,5,0,1,45\n"
    );
    let v = verdicts(&analyze_ok(&csv));
    assert_eq!(v.len(), 2);
    for (id, paper, wrench, margin) in &v {
        assert_eq!(paper, "none", "{id}");
        assert_eq!(wrench, "none", "{id}");
        assert!(
            *margin < 0.0,
            "{id}: no force closure has a negative margin"
        );
    }
    assert_eq!(v[0].0, "line");
    assert_eq!(v[1].0, "line-wide");
}

#[test]
fn analyze_stdin_stdout_matches_files() {
    let csv = format!(
        "{HEADER}\nfig8a,{}\nline,1,0,0,1,2,0,0,1,3,0,0,1,10\n\"quoted, id\",{}\n",
        fig8a_fields(),
        fig8a_fields()
    );
    let via_files = analyze_ok(&csv);
    let piped = run_with(&["analyze"], &[], Some(csv.as_bytes()));
    assert_eq!(code(&piped), 0, "stderr: {}", text(&piped.stderr));
    assert!(piped.stderr.is_empty());
    assert_eq!(text(&piped.stdout), via_files);
    // And `-` spelled out.
    let dashes = run_with(
        &["analyze", "--input", "-", "--output", "-"],
        &[],
        Some(csv.as_bytes()),
    );
    assert_eq!(code(&dashes), 0);
    assert_eq!(dashes.stdout, piped.stdout);
    assert!(via_files.contains("\"quoted, id\",force_closure,force_closure,"));
}

#[test]
fn analyze_header_only_gives_header_only() {
    let out = analyze_ok(&format!("{HEADER}\n"));
    assert_eq!(out, format!("{OUTPUT_HEADER}\n"));
}

/// The measure columns of an `analyze` output row, by name.
fn measures(out: &str) -> Vec<[f64; 4]> {
    out.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            [4, 5, 6, 7].map(|k| f[k].parse().expect("a number"))
        })
        .collect()
}

#[test]
fn analyze_fig8a_measures_match_the_paper() {
    // Torque about the trapezoid's centroid (3, 4h/9), 1:1 as in the paper's Fig. 9.
    let centroid_y = 4.0 * H.parse::<f64>().unwrap() / 9.0;
    let csv = format!(
        "{HEADER},ref_x,ref_y,torque_scale\nfig8a,{},3,{centroid_y},1\n",
        fig8a_fields()
    );
    let m = measures(&analyze_ok(&csv));
    let [alpha, eps, eps_inf, critical] = m[0];
    assert!((alpha - 20.0).abs() < 1e-9, "{alpha}");
    assert!((eps - 10f64.to_radians().sin()).abs() < 1e-12, "{eps}");
    assert!((eps - 0.1736).abs() < 5e-5);
    assert!(eps_inf >= eps);
    assert_eq!(critical, 0.0);
}

#[test]
fn analyze_no_force_closure_has_zero_measures_and_infinite_critical_angle() {
    // Three parallel normals on a line: no friction below 90° closes it.
    let csv = format!("{HEADER}\nline,1,0,0,1,2,0,0,1,3,0,0,1,10\n");
    let out = analyze_ok(&csv);
    assert!(out.lines().nth(1).unwrap().ends_with(",0,0,0,inf"), "{out}");
}

#[test]
fn analyze_torque_scale_changes_epsilon_but_no_verdict() {
    let base = format!("{HEADER},ref_x,ref_y,torque_scale\n");
    let one = analyze_ok(&format!("{base}g,{},3,1,1\n", fig8a_fields()));
    let ten = analyze_ok(&format!("{base}g,{},3,1,10\n", fig8a_fields()));
    assert_eq!(verdicts(&one)[0].1, verdicts(&ten)[0].1);
    let (a, b) = (measures(&one)[0], measures(&ten)[0]);
    assert_eq!(a[0], b[0], "alpha is frame-free");
    assert_eq!(a[3], b[3], "the critical angle is frame-free");
    assert_ne!(a[1], b[1], "epsilon depends on the torque scale");
}

#[test]
fn check_prints_the_paper_fig8a_table() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-fig8a.toml");
    let out = run(&["check", s(&path)]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    let t = text(&out.stdout);
    let row = t
        .lines()
        .find(|l| l.starts_with("fig8a "))
        .expect("the fig8a row");
    let f: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(
        &f[..6],
        [
            "fig8a",
            "force_closure",
            "force_closure",
            "20.0000",
            "0.1736",
            "0.3420"
        ]
    );

    let out = run(&["check", s(&path), "--json"]);
    assert_eq!(code(&out), 0);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let g = &v["grasps"][0];
    assert_eq!(g["id"], "fig8a");
    assert_eq!(g["paper"], "force_closure");
    assert!((g["measure_deg"].as_f64().unwrap() - 20.0).abs() < 1e-9);
    assert!((g["epsilon"].as_f64().unwrap() - 0.173648).abs() < 1e-6);

    let out = run(&["check", s(&path), "--csv"]);
    assert_eq!(code(&out), 0);
    let t = text(&out.stdout);
    assert!(t.starts_with("id,x1,y1,"), "{t}");
    assert!(t
        .lines()
        .next()
        .unwrap()
        .ends_with(",measure_deg,epsilon,epsilon_linf,critical_half_angle_deg"));
    assert_eq!(t.lines().count(), 1 + v["grasps"].as_array().unwrap().len());
}

#[test]
fn check_without_explicit_grasps_fails_with_exit_2() {
    let out = run(&["check", s(&paper_trapezoid())]);
    assert_one_line_error(&out, &["paper-trapezoid.toml", "[[grasps]]"]);
}

#[test]
fn check_half_angle_override_moves_the_verdict_across_the_critical_angle() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-fig8a.toml");
    let out = run(&["check", s(&path), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let g = v["grasps"]
        .as_array()
        .unwrap()
        .iter()
        .find(|g| g["critical_half_angle_deg"].as_f64().unwrap() > 1.0)
        .expect("a grasp with a positive critical angle");
    let c = g["critical_half_angle_deg"].as_f64().unwrap();
    for (deg, fc) in [(c - 0.01, false), (c + 0.01, true)] {
        let out = run(&[
            "check",
            s(&path),
            "--json",
            "--half-angle",
            &deg.to_string(),
        ]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        let h = v["grasps"]
            .as_array()
            .unwrap()
            .iter()
            .find(|h| h["id"] == g["id"])
            .unwrap();
        assert_eq!(h["wrench"] == "force_closure", fc, "at {deg}°");
    }
}

#[test]
fn sample_verdicts_only_gives_the_same_verdicts_and_fewer_columns() {
    let dir = TempDir::new().expect("temp dir");
    let args = ["--grasps", "5000", "--seed", "9"];
    let (full, _) = sample_csv(dir.path(), "full.csv", &args, &[]);
    let mut fast_args = args.to_vec();
    fast_args.push("--verdicts-only");
    let (fast, summary) = sample_csv(dir.path(), "fast.csv", &fast_args, &[]);
    let (full, fast) = (text(&full), text(&fast));
    assert!(
        fast.starts_with(&format!("{HEADER},ref_x,ref_y,torque_scale,paper,wrench\n")),
        "{}",
        &fast[..200]
    );
    for (a, b) in full.lines().zip(fast.lines()).skip(1) {
        let a: Vec<&str> = a.split(',').collect();
        let b: Vec<&str> = b.split(',').collect();
        assert_eq!(&a[..19], &b[..], "same grasp and frame, same verdicts");
    }
    assert_eq!(full.lines().count(), fast.lines().count());
    assert!(
        !summary.contains("epsilon"),
        "no measures in this mode: {summary}"
    );
}

// ---------------------------------------------------------------------------------------
// 6. Usage errors.
// ---------------------------------------------------------------------------------------

#[test]
fn unknown_subcommand_exits_2() {
    let out = run(&["frobnicate"]);
    assert_eq!(code(&out), 2);
    assert!(text(&out.stderr).contains("frobnicate"));
    assert!(out.stdout.is_empty());
}

#[test]
fn unknown_flag_exits_2() {
    for args in [
        &["analyze", "--bogus"][..],
        &["sample", "x.toml", "--bogus"][..],
        &["agree", "--bogus"][..],
        &["--bogus"][..],
    ] {
        let out = run(args);
        assert_eq!(code(&out), 2, "{args:?}");
        assert!(text(&out.stderr).contains("--bogus"), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn missing_or_malformed_arguments_exit_2() {
    for args in [
        &[][..],
        &["sample"][..],
        &["sample", "x.toml", "--grasps", "many"][..],
        &["analyze", "--input"][..],
    ] {
        let out = run(args);
        assert_eq!(code(&out), 2, "{args:?}: {}", text(&out.stderr));
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

/// `bench` end to end on a small set: every key of the contract, positive timings, and
/// the checks it makes of itself (batch path = scalar test, LP = exact test).
#[test]
fn bench_json_reports_every_cost_and_checks_the_batch_path() {
    let out = run(&["bench", "--grasps", "2000", "--lp-grasps", "50", "--json"]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["grasps"], 2000);
    for key in [
        "paper",
        "paper_columns",
        "paper_scalar",
        "paper_with_trace",
        "wrench",
        "wrench_batch",
        "wrench_with_margin",
        "lp",
        "measure",
        "epsilon",
        "critical",
        "analyze_row",
        "capacity",
        "capacity_along",
    ] {
        let ns = v["ns_per_grasp"][key].as_f64().unwrap();
        assert!(ns > 0.0 && ns.is_finite(), "{key}: {ns}");
    }
    assert_eq!(v["batch_mismatches"], 0);
    assert_eq!(v["columns_mismatches"], 0);
    assert_eq!(v["wrench_batch_mismatches"], 0);
    assert_eq!(v["lp_disagreements"], 0);
    assert!(v["sim_trials_per_s"].as_f64().unwrap() > 0.0);
    // (No assertion on the ratios: speed is for benchmarks, not tests.)
    assert!(v["speedup_over_lp"].as_f64().unwrap().is_finite());
}

// ---------------------------------------------------------------------------------------
// Files round-trip: every grasp CSV trigrasp writes is `analyze` input that reproduces
// its own verdicts and measures.
// ---------------------------------------------------------------------------------------

/// `analyze` of `file`, then every column of `analyze`'s output compared with the column
/// of the same name in `file` (those it has), as text; returns how many rows.
fn assert_reanalysed_identically(file: &Path, needs_measures: bool) -> usize {
    let dir = file.parent().expect("a parent");
    let output = dir.join("reanalysed.csv");
    let out = run(&["analyze", "--input", s(file), "--output", s(&output)]);
    assert_eq!(code(&out), 0, "{}: {}", file.display(), text(&out.stderr));
    let mut orig = csv::Reader::from_path(file).expect("read");
    let mut again = csv::Reader::from_path(&output).expect("read");
    let oh = orig.headers().expect("header").clone();
    for c in ["ref_x", "ref_y", "torque_scale"] {
        assert!(oh.iter().any(|h| h == c), "{} lacks {c}", file.display());
    }
    let ah = again.headers().expect("header").clone();
    let pairs: Vec<(usize, usize, String)> = ah
        .iter()
        .enumerate()
        .filter_map(|(j, name)| {
            // (validate's `margin` is another number than `wrench_margin`: ε in the
            // simulation's metric for force closure; only same-named columns compare.)
            oh.iter()
                .position(|h| h == name)
                .map(|i| (i, j, name.to_string()))
        })
        .collect();
    let names: Vec<&str> = pairs.iter().map(|p| p.2.as_str()).collect();
    assert!(
        names.contains(&"paper") && names.contains(&"wrench"),
        "{names:?}"
    );
    if needs_measures {
        assert!(
            names.contains(&"epsilon") && names.contains(&"epsilon_linf"),
            "{names:?}"
        );
    }
    let a: Vec<csv::StringRecord> = orig.records().map(|r| r.expect("row")).collect();
    let b: Vec<csv::StringRecord> = again.records().map(|r| r.expect("row")).collect();
    assert_eq!(a.len(), b.len());
    let mut differ = 0;
    for (x, y) in a.iter().zip(&b) {
        differ += usize::from(pairs.iter().any(|&(i, j, _)| x[i] != y[j]));
    }
    assert_eq!(
        differ,
        0,
        "{}: {differ} of {} rows changed",
        file.display(),
        a.len()
    );
    a.len()
}

#[test]
fn every_grasp_csv_trigrasp_writes_reanalyses_to_its_own_measures() {
    let dir = TempDir::new().expect("temp dir");
    let sc = paper_trapezoid();
    let sample = dir.path().join("sample.csv");
    let out = run(&["sample", s(&sc), "--grasps", "1000", "--output", s(&sample)]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    assert_eq!(assert_reanalysed_identically(&sample, true), 1000);
    let fast = dir.path().join("fast.csv");
    let out = run(&[
        "sample",
        s(&sc),
        "--grasps",
        "1000",
        "--verdicts-only",
        "--output",
        s(&fast),
    ]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    assert_reanalysed_identically(&fast, false);
    let shard = dir.path().join("shard");
    let out = run(&[
        "sample",
        s(&sc),
        "--grasps",
        "1000",
        "--shard",
        "1/3",
        "--output",
        s(&shard),
    ]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    assert_reanalysed_identically(&shard.join("grasps.csv"), true);
    // check --csv, on the paper's figures (ε about the centroid, as the scenario says).
    let fig = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-fig8a.toml");
    let out = run(&["check", s(&fig), "--csv"]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    let check = dir.path().join("check.csv");
    fs::write(&check, &out.stdout).unwrap();
    assert_eq!(assert_reanalysed_identically(&check, true), 4);
    // agree --examples: the verdicts.
    let examples = dir.path().join("examples.csv");
    let out = run(&["agree", "--grasps", "300", "--examples", s(&examples)]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    assert_reanalysed_identically(&examples, false);
    // validate's grasps.csv: the measures in the scenario's frame (here the centroid).
    let v = dir.path().join("v");
    let out = run(&[
        "validate",
        s(&sc),
        "--grasps",
        "40",
        "--wrenches",
        "1",
        "--output",
        s(&v),
    ]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    assert_eq!(
        assert_reanalysed_identically(&v.join("grasps.csv"), true),
        40
    );
}

#[test]
fn analyze_refuses_an_unknown_or_repeated_column_naming_it() {
    let f = fig8a_fields();
    for (header, row, needle) in [
        (
            format!("{HEADER},ref_X"),
            format!("a,{f},3"),
            "unknown column \"ref_X\"",
        ),
        (
            format!("{HEADER},torque"),
            format!("a,{f},3"),
            "unknown column \"torque\"",
        ),
        (
            format!("{HEADER},x1"),
            format!("a,{f},3"),
            "column \"x1\" appears twice",
        ),
    ] {
        analyze_fails(&format!("{header}\n{row}\n"), 1, &[needle]);
    }
    // trigrasp's own output columns are known, and ignored.
    analyze_ok(&format!(
        "{HEADER},paper,wrench,family,sim\na,{f},none,none,x,held\n"
    ));
}

// ---------------------------------------------------------------------------------------
// Standard output that cannot be written: a closed pipe is the reader's choice (exit 0,
// quietly), a full disk an error (exit 2, one line); never a panic.
// ---------------------------------------------------------------------------------------

/// Runs `args` with standard output `stdout`; (exit code, stderr).
fn run_to(args: &[&str], stdout: Stdio) -> (i32, String) {
    let out = bin()
        .args(args)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .output()
        .expect("run trigrasp");
    (code(&out), text(&out.stderr))
}

#[test]
fn a_closed_pipe_exits_0_quietly_and_a_full_disk_exits_2_without_a_panic() {
    let dir = TempDir::new().expect("temp dir");
    let sc = paper_trapezoid();
    let fig = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-fig8a.toml");
    let csv = dir.path().join("s.csv");
    let out = run(&["sample", s(&sc), "--grasps", "20000", "--output", s(&csv)]);
    assert_eq!(code(&out), 0, "{}", text(&out.stderr));
    let commands: [Vec<&str>; 6] = [
        vec!["check", s(&fig)],
        vec!["check", s(&fig), "--json"],
        vec!["check", s(&fig), "--csv"],
        vec!["sample", s(&sc)],
        vec!["sample", s(&sc), "--json"],
        vec!["analyze", "-i", s(&csv)],
    ];
    for args in &commands {
        // A pipe whose reader is already gone: every write gets EPIPE, deterministically.
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        let (c, err) = run_to(args, Stdio::from(writer));
        assert_eq!((c, err.as_str()), (0, ""), "{args:?} into a closed pipe");
        let full = fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let (c, err) = run_to(args, Stdio::from(full));
        assert_eq!(c, 2, "{args:?} > /dev/full: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        let line = err.trim_end();
        assert!(
            line.lines().count() == 1
                && line.starts_with("error: <")
                && line.ends_with(">: No space left on device (os error 28)")
                && line.matches("No space").count() == 1,
            "{args:?}: one line, the cause said once: {err}"
        );
    }
}
