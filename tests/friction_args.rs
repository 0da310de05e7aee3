//! Friction everywhere (issue 14.8): `--mu` beside every `--half-angle`, `validate
//! --half-angle`, `sweep --half-angles A,B,C` and `sweep --mu`, an `analyze` `mu` column
//! (exactly one of the two), a warning for half-angles below 1°, and friction printed
//! with a sensible number of digits.

mod common;

use std::fs;

use common::*;
use tempfile::TempDir;

const H: &str = "2.598076211353316";

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).expect("JSON")
}

#[test]
fn mu_gives_the_same_run_as_its_half_angle_in_sample_and_check() {
    let t = scenario("paper-trapezoid");
    let mu = 20f64.to_radians().tan().to_string();
    let by_mu = json(&ok(&[
        "sample",
        s(&t),
        "--grasps",
        "500",
        "--mu",
        &mu,
        "--no-expect",
        "--json",
    ]));
    let by_deg = json(&ok(&[
        "sample",
        s(&t),
        "--grasps",
        "500",
        "--half-angle",
        "20",
        "--no-expect",
        "--json",
    ]));
    assert_eq!(by_mu["wrench_fc_fraction"], by_deg["wrench_fc_fraction"]);
    assert!((by_mu["half_angle_deg"].as_f64().unwrap() - 20.0).abs() < 1e-12);
    let f = scenario("paper-fig8a");
    let c = json(&ok(&["check", s(&f), "--mu", "1", "--json"]));
    assert!(
        (c["half_angle_deg"].as_f64().unwrap() - 45.0).abs() < 1e-12,
        "{c}"
    );
    let out = run(&["check", s(&f), "--mu", "1", "--half-angle", "45"]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&["check", s(&f), "--mu", "-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--mu"));
}

#[test]
fn validate_takes_the_friction_from_the_command_line() {
    let t = TempDir::new().unwrap();
    let sc = scenario("trapezoid-validate");
    let dir = t.path().join("v");
    let v = json(&ok(&[
        "validate",
        s(&sc),
        "--grasps",
        "3",
        "--wrenches",
        "1",
        "--half-angle",
        "20",
        "--no-expect",
        "--output",
        s(&dir),
        "--json",
    ]));
    assert_eq!(v["half_angle_deg"], 20.0);
    let (header, rows) = read_csv(&dir.join("grasps.csv"));
    let k = header.iter().position(|h| h == "half_angle_deg").unwrap();
    assert!(rows.iter().all(|r| r[k] == "20"), "{rows:?}");
    // A resume with another friction is another run: refused.
    let out = run(&[
        "validate",
        s(&sc),
        "--grasps",
        "3",
        "--wrenches",
        "1",
        "--half-angle",
        "25",
        "--no-expect",
        "--output",
        s(&dir),
        "--resume",
    ]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json(&ok(&[
        "validate",
        s(&sc),
        "--grasps",
        "2",
        "--wrenches",
        "1",
        "--mu",
        "1",
        "--no-expect",
        "--json",
    ]));
    assert!((v["half_angle_deg"].as_f64().unwrap() - 45.0).abs() < 1e-12);
}

#[test]
fn sweep_takes_a_list_of_half_angles_or_of_coefficients() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let dir = t.path().join("a");
    ok(&[
        "sweep",
        s(&sc),
        "--half-angles",
        "5,10,30",
        "--grasps",
        "300",
        "--output",
        s(&dir),
    ]);
    assert_eq!(
        column(&dir.join("sweep.csv"), "half_angle_deg"),
        [5.0, 10.0, 30.0]
    );
    let dir = t.path().join("b");
    ok(&[
        "sweep",
        s(&sc),
        "--mu",
        "0.1,1",
        "--grasps",
        "300",
        "--output",
        s(&dir),
    ]);
    let angles = column(&dir.join("sweep.csv"), "half_angle_deg");
    assert!(
        (angles[0] - 0.1f64.atan().to_degrees()).abs() < 1e-12 && (angles[1] - 45.0).abs() < 1e-12
    );
    fails_with(
        &[
            "sweep",
            s(&sc),
            "--half-angles",
            "10,5",
            "--grasps",
            "10",
            "--output",
            s(&t.path().join("c")),
        ],
        "--half-angles",
    );
}

#[test]
fn analyze_reads_a_mu_column_instead_of_half_angle_deg() {
    let mu = 10f64.to_radians().tan();
    let row = format!("a,1.5,0,0,1,4.5,0,0,1,3,{H},0,-1");
    let t = TempDir::new().unwrap();
    let by_mu = t.path().join("mu.csv");
    let by_deg = t.path().join("deg.csv");
    fs::write(
        &by_mu,
        format!("id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,mu\n{row},{mu:?}\n"),
    )
    .unwrap();
    fs::write(
        &by_deg,
        format!("id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\n{row},10\n"),
    )
    .unwrap();
    let a = ok(&["analyze", "-i", s(&by_mu)]);
    let b = ok(&["analyze", "-i", s(&by_deg)]);
    let verdicts = |t: &str| {
        t.lines()
            .nth(1)
            .unwrap()
            .split(',')
            .take(3)
            .collect::<Vec<_>>()
            .join(",")
    };
    assert_eq!(verdicts(&a), verdicts(&b));
    assert_eq!(verdicts(&a), "a,force_closure,force_closure");
    let both = t.path().join("both.csv");
    fs::write(
        &both,
        format!("id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg,mu\n{row},10,{mu}\n"),
    )
    .unwrap();
    fails_with(&["analyze", "-i", s(&both)], "exactly one");
}

#[test]
fn a_half_angle_below_one_degree_warns_that_it_looks_like_mu() {
    let t = TempDir::new().unwrap();
    let file = t.path().join("small.toml");
    let text = fs::read_to_string(scenario("paper-fig8a"))
        .unwrap()
        .replace("half_angle_deg = 10.0", "half_angle_deg = 0.3");
    fs::write(&file, text).unwrap();
    let out = run(&["check", s(&file)]);
    assert_eq!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("warning") && err.contains("mu = 0.3"), "{err}");
    let out = run(&["check", s(&scenario("paper-fig8a")), "--half-angle", "0.5"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("mu = 0.5"));
    let out = run(&["check", s(&scenario("paper-fig8a"))]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
}

#[test]
fn friction_from_mu_prints_with_sensible_digits() {
    let t = TempDir::new().unwrap();
    let file = t.path().join("mu.toml");
    let text = fs::read_to_string(scenario("paper-fig8a"))
        .unwrap()
        .replace("half_angle_deg = 10.0", "mu = 0.2679491924311227");
    fs::write(&file, text).unwrap();
    let first = ok(&["check", s(&file)]).lines().next().unwrap().to_string();
    assert!(
        first.contains("friction half-angle 15° (apex 30°)"),
        "{first}"
    );
}

#[test]
fn sweep_says_that_it_does_not_sweep_explicit_grasps() {
    let t = TempDir::new().unwrap();
    let dir = t.path().join("s");
    let out = run(&[
        "sweep",
        s(&scenario("paper-fig8a")),
        "--half-angles",
        "10",
        "--grasps",
        "20",
        "--output",
        s(&dir),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("4 explicit [[grasps]] are not swept"), "{err}");
}
