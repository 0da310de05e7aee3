//! `trigrasp sweep` end to end: the row at 10° is `sample`'s, critical.csv implies the
//! exact fraction at every half-angle, the charts plot the CSV's numbers, the output is
//! the same on 1 and 2 threads, bad ranges leave nothing behind, and a killed sweep
//! resumes to the bytes of an uninterrupted one.

mod common;

use std::fs;
use std::path::Path;

use common::*;
use tempfile::TempDir;

/// Runs a sweep of the paper trapezoid into DIR/out; returns the directory.
fn sweep_into(t: &TempDir, spec: &str, grasps: &str, extra: &[&str]) -> std::path::PathBuf {
    let dir = t.path().join("out");
    let trapezoid = scenario("paper-trapezoid");
    let mut args = vec![
        "sweep",
        s(&trapezoid),
        "--half-angles",
        spec,
        "--grasps",
        grasps,
        "--output",
        s(&dir),
    ];
    args.extend(extra);
    ok(&args);
    dir
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).expect("JSON")
}

#[test]
fn the_row_at_10_degrees_is_what_sample_says_at_10_degrees() {
    let t = TempDir::new().unwrap();
    let dir = sweep_into(&t, "5:15:5", "3000", &["--seed", "7"]);
    let (header, rows) = read_csv(&dir.join("sweep.csv"));
    assert_eq!(
        header,
        [
            "half_angle_deg",
            "grasps",
            "fc_fraction_paper",
            "fc_fraction_wrench",
            "disagreements",
            "mean_measure_deg",
            "median_measure_deg",
            "mean_epsilon",
            "median_epsilon"
        ]
    );
    let row = rows.iter().find(|r| r[0] == "10").expect("a row at 10°");
    let trapezoid = scenario("paper-trapezoid");
    let sample = json(&ok(&[
        "sample",
        s(&trapezoid),
        "--grasps",
        "3000",
        "--seed",
        "7",
        "--half-angle",
        "10",
        "--json",
    ]));
    let num = |k: usize| row[k].parse::<f64>().unwrap();
    assert_eq!(row[1], "3000");
    assert_eq!(num(2), sample["fc_fraction"].as_f64().unwrap());
    assert_eq!(num(3), sample["wrench_fc_fraction"].as_f64().unwrap());
    assert_eq!(row[4], sample["disagreements"].to_string());
    let m = &sample["measures"];
    assert_eq!(num(5), m["measure_deg"]["mean"].as_f64().unwrap());
    assert_eq!(num(6), m["measure_deg"]["median"].as_f64().unwrap());
    assert_eq!(num(7), m["epsilon"]["mean"].as_f64().unwrap());
    assert_eq!(num(8), m["epsilon"]["median"].as_f64().unwrap());
}

/// critical.csv's implied count at every swept half-angle equals sweep.csv's, exactly:
/// also at the ties where many grasps are exactly marginal (30° on the trapezoid, 18° and
/// 54° on a regular pentagon), which a critical angle rounded a unit below the tie used to
/// count as closing (0.32913 against 0.30516 at 30° on the README's sweep).
fn assert_critical_matches_sweep(dir: &Path, grasps: u64, tie: f64) {
    let file = dir.join("critical.csv");
    let table = trigrasp::campaign::sweep::CriticalTable::read(
        fs::File::open(&file).unwrap(),
        "critical.csv",
    )
    .expect("critical.csv reads back");
    assert_eq!(table.grasps(), grasps);
    let angles = column(&dir.join("sweep.csv"), "half_angle_deg");
    let wrench = column(&dir.join("sweep.csv"), "fc_fraction_wrench");
    for (a, f) in angles.iter().zip(&wrench) {
        let from_sweep = (f * grasps as f64).round() as u64;
        let implied = table.fc_count_at(*a);
        assert_eq!(
            implied, from_sweep,
            "at {a}°: critical.csv implies {implied} force-closure grasps, sweep.csv {from_sweep}"
        );
    }
    // The tie is a real one: many grasps have their critical angle there.
    let at_tie: u64 = table
        .rows()
        .iter()
        .filter(|r| (r.critical_half_angle_deg - tie).abs() < 1e-9)
        .map(|r| r.grasps)
        .sum();
    assert!(
        at_tie * 50 > grasps,
        "{at_tie} of {grasps} grasps at {tie}°"
    );
    // The fraction column is the cumulative count over the grasps.
    let (_, rows) = read_csv(&file);
    for (r, row) in table.rows().iter().zip(&rows) {
        let above: f64 = row[3].parse().unwrap();
        assert_eq!(above, r.cumulative_grasps as f64 / grasps as f64);
    }
}

#[test]
fn critical_csv_gives_the_exact_fraction_at_every_swept_half_angle() {
    let t = TempDir::new().unwrap();
    let dir = sweep_into(&t, "1:45:1", "2000", &[]);
    assert_eq!(column(&dir.join("sweep.csv"), "half_angle_deg").len(), 45);
    assert_critical_matches_sweep(&dir, 2000, 30.0);
}

#[test]
fn critical_csv_gives_the_exact_fraction_at_the_ties_of_a_regular_pentagon() {
    let t = TempDir::new().unwrap();
    let vertices: Vec<String> = (0..5)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 5.0;
            format!("[{:?}, {:?}]", a.cos(), a.sin())
        })
        .collect();
    let file = t.path().join("pentagon.toml");
    fs::write(
        &file,
        format!(
            "name = \"pentagon\"\n[object]\nvertices = [{}]\n[friction]\nhalf_angle_deg = 10.0\n",
            vertices.join(", ")
        ),
    )
    .unwrap();
    let dir = t.path().join("out");
    ok(&[
        "sweep",
        s(&file),
        "--half-angles",
        "2:88:2",
        "--grasps",
        "2000",
        "--output",
        s(&dir),
    ]);
    assert_critical_matches_sweep(&dir, 2000, 18.0);
}

#[test]
fn the_charts_are_svg_and_plot_the_csv_numbers() {
    let t = TempDir::new().unwrap();
    let dir = sweep_into(&t, "2:40:2", "1500", &[]);
    let csv = dir.join("sweep.csv");
    let angles = column(&csv, "half_angle_deg");
    let pairs = |name: &str| -> Vec<(f64, f64)> {
        angles.iter().copied().zip(column(&csv, name)).collect()
    };
    let longest = |mut v: Vec<Vec<(f64, f64)>>| {
        v.sort_by_key(|p| std::cmp::Reverse(p.len()));
        v.into_iter().next().expect("a plotted line")
    };
    let fc = svg_text(&dir.join("fc_fraction.svg"));
    for (colour, name) in [
        (trigrasp::picture::PAPER_RGB, "fc_fraction_paper"),
        (trigrasp::picture::WRENCH_RGB, "fc_fraction_wrench"),
    ] {
        let line = longest(shapes(&fc, "polyline", "stroke", &hex(colour), None));
        assert_affine(&line, &pairs(name));
    }
    // The series through the library give the same numbers as the CSV.
    let texts_fc = texts(&fc);
    assert!(texts_fc
        .iter()
        .any(|t| t == "friction half-angle (degrees)"));
    assert!(texts_fc
        .iter()
        .any(|t| t.contains("force-closure fraction")));
    assert!(texts_fc
        .iter()
        .any(|t| t.starts_with("paper: 1,394 / 10,000 at 10°")));
    assert!(texts_fc.iter().any(|t| t == "exact wrench test"));
    let m = svg_text(&dir.join("measures.svg"));
    let alpha = longest(shapes(
        &m,
        "polyline",
        "stroke",
        &hex(trigrasp::picture::ALPHA_RGB),
        Some("3"),
    ));
    assert_affine(&alpha, &pairs("mean_measure_deg"));
    let eps = longest(shapes(
        &m,
        "polyline",
        "stroke",
        &hex(trigrasp::picture::EPSILON_RGB),
        Some("1"),
    ));
    assert_affine(&eps, &pairs("median_epsilon"));
    assert!(texts(&m).iter().any(|t| t.starts_with("α (degrees")));
    assert!(
        !dir.join("disagreement.svg").exists(),
        "no simulation, no chart"
    );
}

#[test]
fn the_series_are_the_rows() {
    let sc = trigrasp::input::Scenario::load(&scenario("paper-trapezoid")).unwrap();
    let config = trigrasp::campaign::sweep::SweepConfig {
        half_angles: vec![3.0, 9.0, 27.0],
        grasps: 800,
        ..Default::default()
    };
    let r = trigrasp::campaign::sweep::sweep(&sc, &config, &trigrasp::output::Progress::hidden())
        .unwrap();
    let [paper, wrench] = trigrasp::picture::fc_fraction_series(&r.rows);
    let [mean_a, _, _, median_e] = trigrasp::picture::measure_series(&r.rows);
    for (k, row) in r.rows.iter().enumerate() {
        let f = row.fields();
        let at = |i: usize| f[i].parse::<f64>().unwrap();
        assert_eq!(paper.points[k], (at(0), at(2)));
        assert_eq!(wrench.points[k], (at(0), at(3)));
        assert_eq!(mean_a.points[k], (at(0), at(5)));
        assert_eq!(median_e.points[k], (at(0), at(8)));
    }
    assert!(r.paper_trapezoid);
}

#[test]
fn the_output_is_the_same_on_one_and_two_threads() {
    let t = TempDir::new().unwrap();
    let trapezoid = scenario("paper-trapezoid");
    let mut files = Vec::new();
    for threads in ["1", "2"] {
        let dir = t.path().join(format!("t{threads}"));
        let out = run_env(
            &[
                "sweep",
                s(&trapezoid),
                "--half-angles",
                "2:20:6",
                "--grasps",
                "5000",
                "--output",
                s(&dir),
            ],
            &[("RAYON_NUM_THREADS", threads)],
        );
        assert!(out.status.success());
        let mut names = entries(&dir);
        assert!(names.remove(".trigrasp-run"), "the journal is kept");
        let expected = [
            "critical.csv",
            "fc_fraction.svg",
            "measures.svg",
            "sweep.csv",
        ];
        assert_eq!(
            names.iter().map(String::as_str).collect::<Vec<_>>(),
            expected
        );
        files.push(expected.map(|n| fs::read(dir.join(n)).unwrap()));
    }
    assert!(
        files[0] == files[1],
        "1 and 2 threads wrote different bytes"
    );
}

#[test]
fn bad_half_angles_exit_2_and_leave_nothing() {
    let t = TempDir::new().unwrap();
    let dir = t.path().join("out");
    let trapezoid = scenario("paper-trapezoid");
    for spec in [
        "0:10:1",
        "10:5:1",
        "1:90:1",
        "1:45:0",
        "1:45:-1",
        "a:b:c",
        "1:45",
        "1:45:1:2",
        "nan:10:1",
        "1:89:0.01",
        "-5:10:1",
    ] {
        fails_with(
            &[
                "sweep",
                s(&trapezoid),
                "--half-angles",
                spec,
                "--output",
                s(&dir),
            ],
            "--half-angles",
        );
        assert!(
            entries(t.path()).is_empty(),
            "{spec}: something was left behind"
        );
    }
}

#[test]
fn an_existing_output_that_is_a_file_is_refused() {
    let t = TempDir::new().unwrap();
    let file = t.path().join("taken");
    fs::write(&file, "x").unwrap();
    let trapezoid = scenario("paper-trapezoid");
    fails_with(
        &[
            "sweep",
            s(&trapezoid),
            "--half-angles",
            "5:10:5",
            "--grasps",
            "10",
            "--output",
            s(&file),
        ],
        "not a directory",
    );
    assert_eq!(fs::read_to_string(&file).unwrap(), "x");
    assert_eq!(entries(t.path()).len(), 1);
}

#[test]
fn with_sim_the_rates_come_with_a_wilson_band() {
    let t = TempDir::new().unwrap();
    let dir = sweep_into(
        &t,
        "10:30:10",
        "200",
        &["--sim", "--sim-grasps", "12", "--wrenches", "2", "--json"],
    );
    let csv = dir.join("sweep.csv");
    let (header, rows) = read_csv(&csv);
    assert_eq!(header.len(), 15);
    for c in [
        "sim_held_fraction",
        "disagreement_rate",
        "disagreement_rate_lo",
        "disagreement_rate_hi",
    ] {
        assert!(header.iter().any(|h| h == c), "no column {c}");
    }
    for r in &rows {
        let v = |name: &str| {
            r[header.iter().position(|h| h == name).unwrap()]
                .parse::<f64>()
                .unwrap()
        };
        assert_eq!(v("sim_grasps"), 12.0);
        let (lo, hi) = trigrasp::campaign::wilson_interval(v("sim_disagreements") as u64, 12);
        assert_eq!(
            (v("disagreement_rate_lo"), v("disagreement_rate_hi")),
            (lo, hi)
        );
        assert!(lo <= v("disagreement_rate") && v("disagreement_rate") <= hi);
    }
    let svg = svg_text(&dir.join("disagreement.svg"));
    let band = shapes(
        &svg,
        "polygon",
        "fill",
        &hex(trigrasp::picture::SIM_RGB),
        None,
    );
    assert!(
        band.iter().any(|b| b.len() == 2 * rows.len()),
        "a band with both edges"
    );
    let angles = column(&csv, "half_angle_deg");
    let rate = shapes(
        &svg,
        "polyline",
        "stroke",
        &hex(trigrasp::picture::SIM_RGB),
        Some("3"),
    );
    let rate = rate.into_iter().max_by_key(Vec::len).unwrap();
    assert_affine(
        &rate,
        &angles
            .iter()
            .copied()
            .zip(column(&csv, "disagreement_rate"))
            .collect::<Vec<_>>(),
    );
}

#[test]
fn json_summary_has_a_row_per_half_angle() {
    let t = TempDir::new().unwrap();
    let dir = t.path().join("out");
    let trapezoid = scenario("paper-trapezoid");
    let v = json(&ok(&[
        "sweep",
        s(&trapezoid),
        "--half-angles",
        "4:12:4",
        "--grasps",
        "300",
        "--output",
        s(&dir),
        "--json",
    ]));
    assert_eq!(v["rows"].as_array().unwrap().len(), 3);
    assert_eq!(v["grasps"], 300);
    assert!(v["rows"][1]["tally"]["matrix"].is_array());
    assert!(Path::new(&dir.join("sweep.csv")).is_file());
}

/// The sweep that is killed: 5 batches of grasps at 45 half-angles.
fn long_sweep(out: &Path) -> Vec<String> {
    let trapezoid = scenario("paper-trapezoid");
    [
        "sweep",
        s(&trapezoid),
        "--half-angles",
        "1:45:1",
        "--grasps",
        "20480",
        "--output",
        s(out),
    ]
    .map(String::from)
    .to_vec()
}

#[test]
fn sweep_sigkill_then_resume_gives_the_bytes_of_an_uninterrupted_run() {
    let t = TempDir::new().unwrap();
    let (whole, killed) = (t.path().join("whole"), t.path().join("killed"));
    let o = run_owned(&long_sweep(&whole));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let mut child = common::start_and_wait(&long_sweep(&killed), &killed, 11);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let done = units_done(&killed);
    assert!(done > 0, "killed after {done} grasps");

    if done < 20480 {
        // Without --resume the unfinished directory is refused, and left alone.
        let before = tree(&killed);
        let o = run_owned(&long_sweep(&killed));
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
        assert_eq!(tree(&killed), before);
    }
    let mut again = long_sweep(&killed);
    again.push("--resume".into());
    let o = run_owned(&again);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(tree(&killed) == tree(&whole), "resumed bytes differ");
}

#[test]
fn sweep_with_sim_resumes_by_half_angle_to_the_same_bytes() {
    let t = TempDir::new().unwrap();
    let (whole, part) = (t.path().join("whole"), t.path().join("part"));
    let trapezoid = scenario("paper-trapezoid");
    let args = |out: &Path, extra: &[&str]| {
        let mut a = vec![
            "sweep",
            s(&trapezoid),
            "--half-angles",
            "10:30:10",
            "--grasps",
            "300",
            "--sim",
            "--sim-grasps",
            "6",
            "--wrenches",
            "2",
            "--output",
        ];
        a.push(s(out));
        a.extend(extra);
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    assert!(run_owned(&args(&whole, &[])).status.success());
    // A run stopped after the grasps and one half-angle: rebuilt from the finished
    // directory by cutting its journal back to that point, as a kill would leave it.
    assert!(run_owned(&args(&part, &[])).status.success());
    let m = part.join(".trigrasp-run/manifest.json");
    let mut v: serde_json::Value = serde_json::from_str(&fs::read_to_string(&m).unwrap()).unwrap();
    let records = fs::read_to_string(part.join(".trigrasp-run/records.jsonl")).unwrap();
    let keep: usize = records.lines().take(301).map(|l| l.len() + 1).sum();
    v["units_done"] = 301.into();
    v["complete"] = false.into();
    // The committed prefix's length and checksum; the files written at the finish are
    // not listed yet.
    let sum = trigrasp::output::FileSum::of(&records.as_bytes()[..keep]);
    v["files"][".trigrasp-run/records.jsonl"] = serde_json::to_value(sum).unwrap();
    let files = v["files"].as_object_mut().unwrap();
    files.retain(|k, _| k.starts_with(".trigrasp-run/"));
    fs::write(&m, serde_json::to_string_pretty(&v).unwrap() + "\n").unwrap();
    fs::remove_file(part.join("sweep.csv")).unwrap();
    let o = run_owned(&args(&part, &["--resume"]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(tree(&part) == tree(&whole), "resumed bytes differ");
}

/// The paper trapezoid's scenario with `sample`'s first `n` grasps written out as its
/// explicit `[[grasps]]`, each with its index as id (the id seeds a grasp's wrenches, as
/// the index does for a random grasp).
fn trapezoid_with_sampled_grasps(t: &TempDir, n: usize) -> std::path::PathBuf {
    let trapezoid = scenario("paper-trapezoid");
    let csv = t.path().join("sampled.csv");
    ok(&[
        "sample",
        s(&trapezoid),
        "--grasps",
        &n.to_string(),
        "--output",
        s(&csv),
    ]);
    let text = fs::read_to_string(&trapezoid).unwrap();
    let mut text = text[..text.find("[expect]").unwrap()].to_string();
    let (header, rows) = read_csv(&csv);
    let col =
        |r: &Vec<String>, name: &str| r[header.iter().position(|h| h == name).unwrap()].clone();
    for r in &rows {
        text += &format!(
            "\n[[grasps]]\nid = \"{}\"\ncontacts = [[{}, {}], [{}, {}], [{}, {}]]\n",
            col(r, "id"),
            col(r, "x1"),
            col(r, "y1"),
            col(r, "x2"),
            col(r, "y2"),
            col(r, "x3"),
            col(r, "y3")
        );
    }
    let path = t.path().join("explicit.toml");
    fs::write(&path, text).unwrap();
    path
}

#[test]
fn explicit_grasps_sweep_like_the_random_grasps_they_copy() {
    let t = TempDir::new().unwrap();
    let sc = trapezoid_with_sampled_grasps(&t, 40);
    let sweep = |dir: &str, extra: &[&str]| {
        let out = t.path().join(dir);
        let mut args = vec![
            "sweep",
            s(&sc),
            "--half-angles",
            "10,30",
            "--sim",
            "--wrenches",
            "2",
            "--output",
            s(&out),
        ];
        args.extend(extra);
        (ok(&args), out)
    };
    let (text, explicit) = sweep("explicit", &["--explicit"]);
    assert!(text.contains("40 explicit grasps per half-angle"), "{text}");
    let (_, random) = sweep("random", &["--grasps", "40"]);
    for f in ["sweep.csv", "critical.csv"] {
        assert_eq!(
            fs::read(explicit.join(f)).unwrap(),
            fs::read(random.join(f)).unwrap(),
            "{f}"
        );
    }
    // With --sim, the explicit grasps are validate's: its held grasps at each half-angle.
    let held = column(&explicit.join("sweep.csv"), "sim_held_fraction");
    for (k, a) in ["10", "30"].iter().enumerate() {
        let v = json(&ok(&[
            "validate",
            s(&sc),
            "--half-angle",
            a,
            "--wrenches",
            "2",
            "--output",
            s(&t.path().join(format!("v{a}"))),
            "--json",
        ]));
        let m = &v["methods"]["wrench"]["per_grasp"];
        let n = m["fc_held"].as_u64().unwrap() + m["nonfc_held"].as_u64().unwrap();
        assert_eq!(held[k] * 40.0, n as f64, "{a}°");
    }
}

#[test]
fn explicit_sweep_without_explicit_grasps_exits_2_and_leaves_nothing() {
    let t = TempDir::new().unwrap();
    let dir = t.path().join("out");
    fails_with(
        &[
            "sweep",
            s(&scenario("paper-trapezoid")),
            "--explicit",
            "--half-angles",
            "10",
            "--output",
            s(&dir),
        ],
        "--explicit",
    );
    assert!(entries(t.path()).is_empty());
}
