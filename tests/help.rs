//! Help and docs (issue 14.12): defaults in `--help`, no summary printed twice, `check`'s
//! table headings are its CSV's column names.

mod common;

use common::*;

#[test]
fn help_states_the_sampling_defaults_and_prints_no_summary_twice() {
    for (cmd, opening) in [
        ("sample", "Random grasps on a scenario's polygon"),
        ("merge", "Combines the"),
        ("check", "Verdicts and measures of a scenario's"),
    ] {
        let help = ok(&[cmd, "--help"]);
        assert_eq!(
            help.matches(opening).count(),
            1,
            "{cmd}: the summary is said twice: {help}"
        );
    }
    let sample = ok(&["sample", "--help"]);
    assert!(
        sample.contains("10000 without one") && sample.contains("1 without one"),
        "{sample}"
    );
    assert!(sample.contains("names a directory"), "{sample}");
    assert!(ok(&["sweep", "--help"]).contains("(default 0.1)"));
}

#[test]
fn check_table_headings_are_its_csv_columns() {
    let f = scenario("paper-fig8a");
    let table = ok(&["check", s(&f)]);
    let headings: Vec<&str> = table.lines().nth(1).unwrap().split_whitespace().collect();
    let csv = ok(&["check", s(&f), "--csv"]);
    let columns: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for h in &headings {
        assert!(
            columns.contains(h),
            "heading {h} is not a CSV column: {columns:?}"
        );
    }
    assert_eq!(headings.len(), 7);
}

#[test]
fn simulating_commands_help_lists_every_simulation_key_with_its_default() {
    // Every field of SimConfig as serialised (what a [simulation] table may set), not
    // the help's own list: a field added to SimConfig and not to the help fails here.
    let defaults = serde_json::to_value(trigrasp::sim::SimConfig::default()).unwrap();
    let fields = defaults.as_object().unwrap();
    assert!(fields.len() >= 24, "{fields:?}");
    for cmd in ["validate", "calibrate"] {
        let help = ok(&[cmd, "--help"]);
        for (key, value) in fields {
            let line = help
                .lines()
                .find(|l| l.trim_start().starts_with(&format!("{key} = ")))
                .unwrap_or_else(|| panic!("{cmd} --help does not list [simulation] {key}"));
            let shown: f64 = line.split(" = ").nth(1).unwrap().trim().parse().unwrap();
            assert_eq!(shown, value.as_f64().unwrap(), "{cmd}: {line}");
        }
        // A few defaults as the README states them, worked by hand.
        for line in [
            "load_ratio = 0.1",
            "force_limit = 400.0",
            "squeeze_fraction = 0.5",
            "dt = 0.004166666666666667",
            "substeps = 4",
            "friction_passes = 16",
        ] {
            assert!(help.contains(line), "{cmd} --help lacks {line:?}");
        }
        assert!(
            help.contains("Exit codes: 0 ok"),
            "{cmd}: the footer is kept"
        );
    }
}
