//! `p_fc` through the command line (issue #17 item 2): σ = 0, bad input (exit 2, the flag
//! named, nothing written), reproducibility across threads, shards and `analyze`.

mod common;

use common::{fails_with, ok, run_env, s, scenario};
use tempfile::TempDir;

/// The same through the CLI: `sample --placement-sigma 0` has p_fc = [wrench = force_closure].
#[test]
fn sample_with_zero_sigma_writes_the_verdict() {
    let d = TempDir::new().unwrap();
    let out = d.path().join("s.csv");
    let trapezoid = scenario("paper-trapezoid");
    ok(&[
        "sample",
        s(&trapezoid),
        "--grasps",
        "500",
        "--placement-sigma",
        "0",
        "--no-expect",
        "--output",
        s(&out),
    ]);
    let (header, rows) = common::read_csv(&out);
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let (w, p, k) = (col("wrench"), col("p_fc"), col("p_fc_samples"));
    for r in &rows {
        let expected = if r[w] == "force_closure" { "1" } else { "0" };
        assert_eq!((r[p].as_str(), r[k].as_str()), (expected, "0"));
    }
}

/// Bad values, the last of each flag just above its documented bound: a placement σ of
/// at most 1000 ρ, a friction σ of at most 90°, at most 2^20 samples.
const BAD: [(&str, &str, &str); 8] = [
    ("--placement-sigma", "-1", "--placement-sigma"),
    ("--placement-sigma", "NaN", "--placement-sigma"),
    ("--placement-sigma", "1000.001", "--placement-sigma"),
    ("--friction-sigma", "inf", "--friction-sigma"),
    ("--friction-sigma", "90.001", "--friction-sigma"),
    ("--robust-samples", "0", "--robust-samples"),
    ("--robust-samples", "-3", "--robust-samples"),
    ("--robust-samples", "1048577", "--robust-samples"),
];

/// Each bad value: exit 2, a one-line error naming the flag, no output file, for
/// analyze, sample and check.
#[test]
fn bad_noise_flags_exit_2_naming_the_flag_and_write_nothing() {
    let d = TempDir::new().unwrap();
    let trapezoid = scenario("paper-trapezoid");
    let input = d.path().join("in.csv");
    std::fs::write(
        &input,
        "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\n\
         a,1.5,0,0,1,4.5,0,0,1,3,2.598076211353316,0,-1,10\n",
    )
    .unwrap();
    let out = d.path().join("out.csv");
    for (flag, value, named) in BAD {
        // A sampled σ next to --robust-samples, so that only the bad flag is wrong.
        let extra: &[&str] = if flag == "--robust-samples" {
            &["--placement-sigma", "0.1"]
        } else {
            &[]
        };
        let with = |mut a: Vec<&'static str>| {
            a.extend([flag, value]);
            a.extend(extra);
            a
        };
        let analyze = with(vec![
            "analyze",
            "--input",
            "IN",
            "--output",
            "OUT",
            "--scenario",
            "SC",
        ]);
        let sample = with(vec!["sample", "SC", "--grasps", "10", "--output", "OUT"]);
        let check = with(vec!["check", "SC", "--csv"]);
        for args in [analyze, sample, check] {
            let args: Vec<&str> = args
                .iter()
                .map(|a| match *a {
                    "IN" => s(&input),
                    "OUT" => s(&out),
                    "SC" => s(&trapezoid),
                    other => other,
                })
                .collect();
            fails_with(&args, named);
            assert!(!out.exists(), "{args:?} wrote {}", out.display());
        }
    }
    // What p_fc needs and is not there: the polygon for analyze, an output for sample.
    fails_with(
        &[
            "analyze",
            "--input",
            s(&input),
            "--output",
            s(&out),
            "--placement-sigma",
            "0.1",
        ],
        "--scenario",
    );
    fails_with(
        &[
            "sample",
            s(&trapezoid),
            "--grasps",
            "10",
            "--friction-sigma",
            "1",
        ],
        "--output",
    );
    fails_with(
        &["check", s(&trapezoid), "--robust-samples", "9"],
        "--robust-samples",
    );
    fails_with(&["check", s(&trapezoid), "--seed", "9"], "--seed");
    assert!(!out.exists());
    // The bounds themselves are standard deviations.
    ok(&[
        "analyze",
        "--input",
        s(&input),
        "--output",
        s(&out),
        "--scenario",
        s(&trapezoid),
        "--placement-sigma",
        "1000",
        "--friction-sigma",
        "90",
        "--robust-samples",
        "4",
    ]);
    assert!(out.exists());
}

/// Same seed, same bytes; 1 and 2 threads identical; two shards merge to the whole run;
/// `analyze` of the whole run's CSV with the same scenario, seed and noise gives the same
/// p_fc columns.
#[test]
fn p_fc_is_reproducible_across_threads_shards_and_analyze() {
    let d = TempDir::new().unwrap();
    let p = |n: &str| d.path().join(n);
    let trapezoid = scenario("paper-trapezoid");
    let noise = [
        "--placement-sigma",
        "0.03",
        "--friction-sigma",
        "1.5",
        "--robust-samples",
        "64",
    ];
    let sample = |out: &str, threads: &str, extra: &[&str]| {
        let mut a = vec!["sample", s(&trapezoid), "--grasps", "600", "--no-expect"];
        a.extend(noise);
        a.extend(extra);
        a.extend(["--output", out]);
        let r = run_env(&a, &[("RAYON_NUM_THREADS", threads)]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    };
    sample(s(&p("one.csv")), "1", &[]);
    sample(s(&p("two.csv")), "2", &[]);
    sample(s(&p("again.csv")), "2", &[]);
    let bytes = |n: &str| std::fs::read(p(n)).unwrap();
    assert_eq!(bytes("one.csv"), bytes("two.csv"));
    assert_eq!(bytes("two.csv"), bytes("again.csv"));
    sample(s(&p("s0")), "2", &["--shard", "0/2"]);
    sample(s(&p("s1")), "1", &["--shard", "1/2"]);
    ok(&[
        "merge",
        s(&p("s0")),
        s(&p("s1")),
        "--output",
        s(&p("m")),
        "--no-expect",
    ]);
    assert_eq!(bytes("m/grasps.csv"), bytes("one.csv"));
    let one = p("one.csv");
    let mut a = vec!["analyze", "--input", s(&one), "--scenario", s(&trapezoid)];
    a.extend(noise);
    let analyzed = ok(&a);
    let tail = |text: &str| -> Vec<String> {
        text.lines()
            .map(|l| l.rsplitn(4, ',').take(3).collect::<Vec<_>>().join(","))
            .collect()
    };
    let sampled = String::from_utf8(bytes("one.csv")).unwrap();
    assert_eq!(tail(&analyzed), tail(&sampled));
    // Another seed: analyze --seed reproduces sample --seed, and the draws differ.
    sample(s(&p("seed7.csv")), "2", &["--seed", "7"]);
    let seven = p("seed7.csv");
    let mut a = vec![
        "analyze",
        "--input",
        s(&seven),
        "--scenario",
        s(&trapezoid),
        "--seed",
        "7",
    ];
    a.extend(noise);
    let analyzed7 = ok(&a);
    let sampled7 = String::from_utf8(bytes("seed7.csv")).unwrap();
    assert_eq!(tail(&analyzed7), tail(&sampled7));
    let mut a = vec!["analyze", "--input", s(&seven), "--scenario", s(&trapezoid)];
    a.extend(noise);
    assert_ne!(tail(&ok(&a)), tail(&sampled7));
}

/// `analyze` with p_fc: the same bytes on 1 and 2 threads; a row whose contact is not on
/// the scenario's polygon is refused (exit 2, naming the line and the contact), nothing
/// written.
#[test]
fn analyze_p_fc_is_thread_independent_and_refuses_contacts_off_the_polygon() {
    let d = TempDir::new().unwrap();
    let p = |n: &str| d.path().join(n);
    let trapezoid = scenario("paper-trapezoid");
    ok(&[
        "sample",
        s(&trapezoid),
        "--grasps",
        "300",
        "--no-expect",
        "--output",
        s(&p("in.csv")),
    ]);
    let input = p("in.csv");
    let analyze = |threads: &str| {
        let a = [
            "analyze",
            "--input",
            s(&input),
            "--scenario",
            s(&trapezoid),
            "--placement-sigma",
            "0.04",
            "--robust-samples",
            "32",
        ];
        let r = run_env(&a, &[("RAYON_NUM_THREADS", threads)]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        r.stdout
    };
    assert_eq!(analyze("1"), analyze("2"));
    // The trapezoid's grasps on the triangle: the first row's contacts are not on it.
    let out = p("out.csv");
    fails_with(
        &[
            "analyze",
            "--input",
            s(&input),
            "--output",
            s(&out),
            "--scenario",
            s(&scenario("triangle")),
            "--placement-sigma",
            "0.04",
        ],
        "is not on the polygon's boundary",
    );
    assert!(!out.exists());
}

/// `analyze --scenario F --output F` is refused naming the option the user gave
/// (`--scenario`), not `SCENARIO`, the positional argument of the other commands.
#[test]
fn analyze_output_over_its_scenario_names_the_scenario_option() {
    let d = TempDir::new().unwrap();
    let sc = d.path().join("sc.toml");
    std::fs::copy(scenario("paper-trapezoid"), &sc).unwrap();
    let before = std::fs::read(&sc).unwrap();
    let grasps = d.path().join("g.csv");
    ok(&[
        "sample",
        s(&sc),
        "--grasps",
        "5",
        "--no-expect",
        "--output",
        s(&grasps),
    ]);
    fails_with(
        &[
            "analyze",
            "--input",
            s(&grasps),
            "--output",
            s(&sc),
            "--scenario",
            s(&sc),
            "--placement-sigma",
            "0.1",
        ],
        "is the --scenario file",
    );
    assert_eq!(
        std::fs::read(&sc).unwrap(),
        before,
        "the scenario is untouched"
    );
}
