//! Smaller things refused or explained at the door (issue 14.14 and issue 20's
//! "Smaller"): control characters in names and ids, duplicate grasp ids, explicit grasps
//! whose contacts nearly coincide (as `analyze` refuses them), `--grasps 0`, a negative
//! `--load-ratio` with a proper message, and the exit codes in every help footer.

mod common;

use std::fs;

use common::*;
use tempfile::TempDir;

const H: &str = "2.598076211353316";

fn scene(name: &str, grasps: &str) -> String {
    format!(
        "name = {name}\n[object]\nvertices = [[0.0, 0.0], [6.0, 0.0], [4.5, {H}], [1.5, {H}]]\n\
         [friction]\nhalf_angle_deg = 10.0\n{grasps}"
    )
}

fn check_fails(text: &str, needle: &str) {
    let t = TempDir::new().unwrap();
    let f = t.path().join("s.toml");
    fs::write(&f, text).unwrap();
    fails_with(&["check", s(&f)], needle);
}

#[test]
fn control_characters_in_names_and_ids_are_refused() {
    let g = format!(
        "[[grasps]]\nid = \"a\\u001b[31m\"\ncontacts = [[1.5, 0.0], [4.5, 0.0], [3.0, {H}]]\n"
    );
    check_fails(&scene("\"ok\"", &g), "[[grasps]] #1 id");
    let g = format!("[[grasps]]\ncontacts = [[1.5, 0.0], [4.5, 0.0], [3.0, {H}]]\n");
    check_fails(&scene("\"bell\\u0007\"", &g), "name");
}

#[test]
fn duplicate_grasp_ids_are_refused() {
    let one = format!("[[grasps]]\nid = \"a\"\ncontacts = [[1.5, 0.0], [4.5, 0.0], [3.0, {H}]]\n");
    check_fails(
        &scene("\"d\"", &format!("{one}{one}")),
        "also the id of [[grasps]] #1",
    );
}

#[test]
fn check_refuses_nearly_coincident_contacts_as_analyze_does() {
    let g = format!("[[grasps]]\ncontacts = [[1.5, 0.0], [1.500000000001, 0.0], [3.0, {H}]]\n");
    check_fails(&scene("\"c\"", &g), "nearly coincident");
    let row = format!("id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\na,1.5,0,0,1,1.500000000001,0,0,1,3,{H},0,-1,10\n");
    let t = TempDir::new().unwrap();
    let f = t.path().join("a.csv");
    fs::write(&f, row).unwrap();
    fails_with(&["analyze", "-i", s(&f)], "nearly coincident");
}

#[test]
fn zero_grasps_are_refused() {
    let t = scenario("paper-trapezoid");
    fails_with(&["sample", s(&t), "--grasps", "0"], "--grasps");
    let v = scenario("trapezoid-validate");
    fails_with(&["validate", s(&v), "--grasps", "0"], "--grasps");
}

#[test]
fn a_negative_load_ratio_gets_a_proper_message() {
    let t = TempDir::new().unwrap();
    let sc = scenario("paper-trapezoid");
    let dir = t.path().join("s");
    fails_with(
        &[
            "sweep",
            s(&sc),
            "--half-angles",
            "10",
            "--grasps",
            "2",
            "--sim",
            "--load-ratio",
            "-1",
            "--output",
            s(&dir),
        ],
        "--load-ratio",
    );
    let v = scenario("trapezoid-validate");
    fails_with(
        &["validate", s(&v), "--grasps", "2", "--load-ratio", "-1"],
        "--load-ratio",
    );
}

#[test]
fn every_help_footer_states_the_exit_codes() {
    for cmd in [
        "sample",
        "check",
        "validate",
        "sweep",
        "analyze",
        "render",
        "agree",
        "regions",
        "best",
        "calibrate",
        "merge",
        "bench",
    ] {
        let help = ok(&[cmd, "--help"]);
        assert!(help.contains("Exit codes: 0 ok; 1"), "{cmd}: {help}");
        assert!(help.contains("130"), "{cmd}");
    }
}
