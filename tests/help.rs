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
