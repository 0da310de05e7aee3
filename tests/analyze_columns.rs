//! `analyze --columns` and `--verdicts-only`: only the columns asked for, each bit for bit
//! the full row's, on random grasps and on the degenerate lattices of `agree`.

mod common;

use common::*;

/// Every row of `path` as its fields, header first.
fn rows(path: &std::path::Path) -> Vec<Vec<String>> {
    let (header, rows) = read_csv(path);
    std::iter::once(header).chain(rows).collect()
}

/// Random trapezoid grasps (`sample`) and degenerate lattice grasps (`agree --examples`)
/// as one grasp CSV each, in `dir`.
fn inputs(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let sample = dir.join("sample.csv");
    ok(&[
        "sample",
        s(&scenario("paper-trapezoid")),
        "--grasps",
        "3000",
        "--no-expect",
        "--output",
        s(&sample),
    ]);
    let lattice = dir.join("lattice.csv");
    ok(&[
        "agree",
        "--grasps",
        "3000",
        "--keep",
        "200",
        "--examples",
        s(&lattice),
    ]);
    vec![sample, lattice]
}

#[test]
fn selected_columns_are_the_full_rows_columns_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    for input in inputs(dir.path()) {
        let full = dir.path().join("full.csv");
        ok(&["analyze", "--input", s(&input), "--output", s(&full)]);
        let full = rows(&full);
        let index = |name: &str| full[0].iter().position(|c| c == name).unwrap();
        assert!(full.len() > 100, "{}: {} rows", input.display(), full.len());
        for (flags, want) in [
            (vec!["--verdicts-only"], vec!["id", "paper", "wrench"]),
            (
                vec!["--columns", "id,wrench,epsilon"],
                vec!["id", "wrench", "epsilon"],
            ),
            (
                vec![
                    "--columns",
                    "critical_half_angle_deg,measure_deg,wrench_margin,paper",
                ],
                vec![
                    "critical_half_angle_deg",
                    "measure_deg",
                    "wrench_margin",
                    "paper",
                ],
            ),
            (vec!["--columns", "epsilon_linf"], vec!["epsilon_linf"]),
        ] {
            let out = dir.path().join("part.csv");
            let mut args = vec!["analyze", "--input", s(&input), "--output", s(&out)];
            args.extend(flags.iter());
            ok(&args);
            let part = rows(&out);
            assert_eq!(part[0], want, "{flags:?}");
            assert_eq!(part.len(), full.len());
            for (p, f) in part.iter().zip(&full).skip(1) {
                let expected: Vec<&String> = want.iter().map(|c| &f[index(c)]).collect();
                assert_eq!(p.iter().collect::<Vec<_>>(), expected, "{flags:?}");
            }
        }
    }
}

#[test]
fn a_bad_column_list_is_refused_naming_it_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let input = inputs(dir.path()).remove(0);
    let out = dir.path().join("never.csv");
    for (list, needle) in [
        ("id,Epsilon", "unknown column \"Epsilon\""),
        ("id,id", "column \"id\" is given twice"),
        ("", "unknown column \"\""),
    ] {
        fails_with(
            &[
                "analyze",
                "--input",
                s(&input),
                "--output",
                s(&out),
                "--columns",
                list,
            ],
            &format!("--columns: {needle}"),
        );
        assert!(!out.exists());
    }
    let both = run(&[
        "analyze",
        "--input",
        s(&input),
        "--output",
        s(&out),
        "--columns",
        "id",
        "--verdicts-only",
    ]);
    assert_eq!(both.status.code(), Some(2));
    assert!(!out.exists());
}
