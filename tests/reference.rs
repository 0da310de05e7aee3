//! The README's reference (issue 14.12): every CSV column every writer emits, and every
//! scenario key, is listed, so that a column or key added without documentation fails.

mod common;

use std::collections::BTreeSet;
use std::path::Path;

use common::*;
use tempfile::TempDir;

fn readme() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap()
}

/// The README text from the paragraph starting `start` up to the next `end`.
fn section(start: &str, end: &str) -> String {
    let r = readme();
    let from = r
        .find(start)
        .unwrap_or_else(|| panic!("README has no {start:?}"));
    let rest = &r[from..];
    rest[..rest.find(end).unwrap_or(rest.len())].to_string()
}

/// The `backticked` words of a text.
fn backticked(text: &str) -> BTreeSet<String> {
    text.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

fn header(path: &Path) -> Vec<String> {
    read_csv(path).0
}

#[test]
fn every_column_every_writer_emits_is_in_the_readme_reference() {
    let documented = backticked(&section("**Output columns.**", "Progress goes to"));
    let t = TempDir::new().unwrap();
    let p = |name: &str| t.path().join(name);
    let (trapezoid, fig8a) = (scenario("paper-trapezoid"), scenario("paper-fig8a"));
    // The files the commands write, read back: what a user actually gets.
    ok(&[
        "sample",
        s(&trapezoid),
        "--grasps",
        "20",
        "--no-expect",
        "--output",
        s(&p("sample.csv")),
    ]);
    ok(&[
        "analyze",
        "--input",
        s(&p("sample.csv")),
        "--output",
        s(&p("analyze.csv")),
    ]);
    // The p_fc columns, which only the noise flags add.
    ok(&[
        "sample",
        s(&trapezoid),
        "--grasps",
        "5",
        "--no-expect",
        "--placement-sigma",
        "0.01",
        "--output",
        s(&p("robust.csv")),
    ]);
    let check = ok(&["check", s(&fig8a), "--csv", "--no-expect"]);
    std::fs::write(p("check.csv"), check).unwrap();
    ok(&[
        "agree",
        "--grasps",
        "200",
        "--examples",
        s(&p("examples.csv")),
    ]);
    ok(&[
        "validate",
        s(&trapezoid),
        "--grasps",
        "2",
        "--wrenches",
        "1",
        "--no-expect",
        "--regions",
        "--output",
        s(&p("v")),
    ]);
    ok(&[
        "sweep",
        s(&trapezoid),
        "--half-angles",
        "10",
        "--grasps",
        "20",
        "--sim",
        "--sim-grasps",
        "1",
        "--wrenches",
        "1",
        "--regions",
        "--regions-grasps",
        "5",
        "--output",
        s(&p("w")),
    ]);
    let mut emitted: Vec<(String, Vec<String>)> = [
        "sample.csv",
        "robust.csv",
        "analyze.csv",
        "check.csv",
        "examples.csv",
        "v/grasps.csv",
        "v/trials.csv",
        "v/regions.csv",
        "w/sweep.csv",
        "w/critical.csv",
    ]
    .iter()
    .map(|f| (f.to_string(), header(&p(f))))
    .collect();
    // calibrate's columns from the constant its writer writes (a run bisects loads:
    // too slow for this test), and the library's lists beside the files.
    let names = |c: &[&str]| c.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    emitted.push((
        "calibration.csv".into(),
        names(&trigrasp::campaign::calibrate::CALIBRATION_COLUMNS),
    ));
    emitted.push((
        "sample --verdicts-only".into(),
        names(&trigrasp::output::columns::sample_columns(true)),
    ));
    emitted.push((
        "grasps.csv (lib)".into(),
        names(&trigrasp::output::columns::grasp_csv_columns()),
    ));
    emitted.push((
        "sweep.csv (lib)".into(),
        names(&trigrasp::campaign::sweep::sweep_columns(true)),
    ));
    let mut missing = Vec::new();
    for (file, columns) in &emitted {
        assert!(!columns.is_empty(), "{file}: no header");
        for c in columns {
            if !documented.contains(c) {
                missing.push(format!("{file}: {c}"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "columns not in the README's reference: {missing:?}"
    );
}

#[test]
fn every_scenario_key_in_the_readme_reference_is_one_the_parser_takes() {
    let table = section("**Scenario keys.**", "A `name` or grasp `id`");
    let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| `")).collect();
    assert!(rows.len() >= 19, "{table}");
    let base = "name = \"t\"\n[object]\nvertices = [[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]\n";
    let mut listed = BTreeSet::new();
    for row in rows {
        let cells: Vec<&str> = row.split(" | ").collect();
        // `[table]` `key`, or a top-level `key`.
        let (table, key) = match cells[0].matches('`').count() {
            2 => (
                None,
                cells[0]
                    .trim_start_matches("| ")
                    .trim_matches('`')
                    .to_string(),
            ),
            _ => {
                let mut it = cells[0]
                    .trim_start_matches("| ")
                    .split('`')
                    .filter(|w| !w.trim().is_empty());
                (
                    it.next().map(str::to_string),
                    it.next().unwrap().to_string(),
                )
            }
        };
        listed.insert((table.clone(), key.clone()));
        if key.contains(' ') {
            continue; // `[simulation]` every key: tested by the help test.
        }
        let value = match key.as_str() {
            "name" | "vertices" => continue, // in the base
            "description" | "id" => "\"d\"".to_string(),
            "half_angle_deg" => "10.0".into(),
            "mu" => "0.2".into(),
            "grasps" | "seed" | "max_disagreements" => "3".into(),
            "contacts" => "[[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]".into(),
            "expect" => "\"force_closure\"".into(),
            "torque_reference" => "[0.5, 0.5]".into(),
            "torque_scale" => "2.0".into(),
            "fc_fraction" | "wrench_fc_fraction" => "[0.0, 1.0]".into(),
            k if k.starts_with("max_") => "0.5".into(),
            k => panic!("no test value for key {k}"),
        };
        let friction = if key == "mu" || key == "half_angle_deg" {
            format!("[friction]\n{key} = {value}\n")
        } else {
            "[friction]\nhalf_angle_deg = 10.0\n".to_string()
        };
        let mut toml = format!("{base}{friction}");
        match table.as_deref() {
            None => toml = format!("{key} = {value}\n{toml}"),
            Some("[friction]") => {}
            Some("[[grasps]]") if key != "contacts" => {
                toml += &format!(
                "[[grasps]]\ncontacts = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]\n{key} = {value}\n"
            )
            }
            Some(t) => toml += &format!("{t}\n{key} = {value}\n"),
        }
        trigrasp::input::Scenario::parse(&toml, "t.toml")
            .unwrap_or_else(|e| panic!("README key {table:?} {key} refused: {e}\n{toml}"));
    }
    // And the parser refuses a key the reference does not list.
    let bad = format!("{base}[friction]\nhalf_angle_deg = 10.0\n[sampling]\ngrasp = 3\n");
    assert!(trigrasp::input::Scenario::parse(&bad, "t.toml").is_err());
    for k in [
        "name",
        "vertices",
        "half_angle_deg",
        "mu",
        "torque_scale",
        "max_disagreement_rate",
    ] {
        assert!(listed.iter().any(|(_, key)| key == k), "{k} not listed");
    }
}
