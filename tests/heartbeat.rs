//! Progress in logs (issue 14.11): when standard error is not a terminal, a long run
//! prints heartbeat lines (done/total, rate, ETA) at a bounded rate, and a short one
//! prints none.

mod common;

use common::*;

#[test]
fn a_run_logged_to_a_file_prints_heartbeat_lines() {
    let t = scenario("paper-trapezoid");
    // Interval 0: a line at every batch after the first (the rate bound is the interval).
    let out = run_env(
        &[
            "sample",
            s(&t),
            "--grasps",
            "200000",
            "--verdicts-only",
            "--no-expect",
        ],
        &[("TRIGRASP_HEARTBEAT_SECS", "0")],
    );
    assert_eq!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    let beats: Vec<&str> = err.lines().filter(|l| l.starts_with("sample: ")).collect();
    assert!(beats.len() >= 2, "{err}");
    for b in &beats {
        assert!(b.contains("/200000 (") && b.contains(" /s, eta "), "{b}");
    }
    // Batches of 65,536 grasps: the first line is after the first batch.
    assert!(
        beats[0].starts_with("sample: 65536/200000 (32.8%)"),
        "{}",
        beats[0]
    );
}

#[test]
fn a_short_run_prints_no_heartbeat() {
    let t = scenario("paper-trapezoid");
    let out = run(&["sample", s(&t), "--grasps", "2000", "--no-expect"]);
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
}
