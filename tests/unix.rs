//! Unix manners (issue 14.10): a closed pipe ends a command quietly with exit 0; an
//! output error names its option and says its cause once; every command creates a
//! missing parent directory of its output alike; `render` says what it wrote and writes
//! only `.svg` names.

mod common;

use std::fs;
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

use common::*;
use tempfile::TempDir;

/// Runs `args`, reads one line of its standard output and closes the pipe: the command
/// must end with exit 0 and say nothing on standard error.
fn reader_goes_away(args: &[&str]) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_trigrasp"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    assert!(!line.is_empty());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
    assert!(!err.contains("error"), "{args:?}: {err}");
}

#[test]
fn a_closed_pipe_ends_every_streaming_command_with_exit_0() {
    let t = scenario("paper-trapezoid");
    reader_goes_away(&[
        "sample",
        s(&t),
        "--grasps",
        "300000",
        "--no-expect",
        "-o",
        "-",
    ]);
    reader_goes_away(&[
        "agree",
        "--grasps",
        "20000",
        "--examples",
        "-",
        "--keep",
        "100000",
    ]);
    reader_goes_away(&["bench", "--grasps", "2000", "--lp-grasps", "10", "--json"]);
}

#[test]
fn an_output_error_names_the_option_and_its_cause_once() {
    let t = TempDir::new().unwrap();
    let file = t.path().join("plain");
    fs::write(&file, "x").unwrap();
    let bad = file.join("out.csv");
    let trapezoid = scenario("paper-trapezoid");
    for (args, option) in [
        (
            vec![
                "sample",
                s(&trapezoid),
                "--grasps",
                "5",
                "--output",
                s(&bad),
            ],
            "--output",
        ),
        (
            vec!["agree", "--grasps", "5", "--examples", s(&bad)],
            "--examples",
        ),
        (
            vec!["analyze", "--input", "-", "--output", s(&bad)],
            "--output",
        ),
    ] {
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        let line = err.lines().find(|l| l.starts_with("error")).unwrap_or("");
        assert!(
            line.starts_with(&format!("error: {option} {}", bad.display())),
            "{line}"
        );
        assert!(line.matches("os error").count() <= 1, "{line}");
        assert!(!line.contains(".trigrasp-"), "{line}");
        assert!(line.contains("is not a directory"), "{line}");
    }
}

#[test]
fn every_command_creates_the_parent_directory_of_its_output() {
    let t = TempDir::new().unwrap();
    let trapezoid = scenario("paper-trapezoid");
    let fig8a = scenario("paper-fig8a");
    let p = |name: &str| t.path().join("new").join(name).join("out");
    let (a, b, c, d, e) = (p("a"), p("b"), p("c"), p("d"), p("e"));
    let csv = |x: &std::path::Path| format!("{}.csv", x.display());
    let svg = format!("{}.svg", c.display());
    let (a_csv, b_csv, d_csv) = (csv(&a), csv(&b), csv(&d));
    ok(&[
        "sample",
        s(&trapezoid),
        "--grasps",
        "5",
        "--no-expect",
        "--output",
        &a_csv,
    ]);
    ok(&["analyze", "--input", &a_csv, "--output", &b_csv]);
    ok(&["render", s(&fig8a), "--output", &svg]);
    ok(&["agree", "--grasps", "5", "--examples", &d_csv]);
    ok(&[
        "sample",
        s(&trapezoid),
        "--grasps",
        "6",
        "--no-expect",
        "--shard",
        "0/2",
        "--output",
        s(&e),
    ]);
    for f in [a_csv, b_csv, svg, d_csv] {
        assert!(std::path::Path::new(&f).is_file(), "{f}");
    }
    assert!(e.join("grasps.csv").is_file());
}

#[test]
fn render_says_what_it_wrote_and_refuses_names_that_are_not_svg() {
    let t = TempDir::new().unwrap();
    let fig8a = scenario("paper-fig8a");
    let svg = t.path().join("g.svg");
    let out = run(&["render", s(&fig8a), "--output", s(&svg)]);
    assert_eq!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("wrote {}", svg.display())) && err.contains("fig8a"),
        "{err}"
    );
    let png = t.path().join("g.png");
    fails_with(&["render", s(&fig8a), "--output", s(&png)], ".svg");
    assert!(!png.exists());
    let upper = t.path().join("G.SVG");
    ok(&["render", s(&fig8a), "--output", s(&upper)]);
}
