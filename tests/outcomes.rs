//! The lines between a simulated trial's outcomes, and the settle's preload check, at
//! their documented defaults (`SimConfig`: `hold_tolerance` 0.01·ρ, `slip_tolerance`
//! 0.02·ρ, `min_finger_force_fraction` 0.5), read back from `validate`'s CSVs.
//!
//! The bundled scenarios never reach these lines at their stiff default contacts (no
//! trial of their first 300 grasps ends `shifted`, no settled finger presses with less
//! than half its command), so a wrong default went unnoticed. Softer contacts (30 Hz and
//! 15 Hz instead of 240) move the objects and the fingers far enough to cross them.

mod common;

use std::fs;
use std::path::Path;

use common::{read_csv, scenario, validate_into};
use tempfile::TempDir;

/// The trapezoid's validate scenario (load 2% of the grip) with softer contacts, written
/// into `dir`.
fn soft_trapezoid(dir: &Path, hz: f64) -> String {
    let text = fs::read_to_string(scenario("trapezoid-validate")).unwrap();
    let (head, tail) = text.split_once("\n[simulation]\n").unwrap();
    let path = dir.join(format!("soft-{hz}.toml"));
    fs::write(
        &path,
        format!("{head}\n[simulation]\ncontact_frequency_hz = {hz}\n{tail}"),
    )
    .unwrap();
    path.to_string_lossy().into_owned()
}

/// ρ of the paper's trapezoid, computed here: the largest distance from its centroid
/// (3, 4h/9), h = 3·√3/2, to a vertex.
fn trapezoid_rho() -> f64 {
    let h = 3.0 * 3f64.sqrt() / 2.0;
    let c = (3.0, 4.0 * h / 9.0);
    [(0.0, 0.0), (6.0, 0.0), (4.5, h), (1.5, h)]
        .iter()
        .map(|&(x, y): &(f64, f64)| (x - c.0).hypot(y - c.1))
        .fold(0.0, f64::max)
}

#[test]
fn held_and_shifted_trials_are_split_at_the_default_hold_tolerance() {
    // At 30 Hz and 30% of the grip, 8 of the first 100 grasps' trials came to rest
    // between 0.0101·ρ and 0.0118·ρ from the settled pose, and 39 held trials moved
    // between 0.005·ρ and 0.01·ρ: a hold tolerance off by half either way reclassifies
    // some.
    let dir = TempDir::new().unwrap();
    let soft = soft_trapezoid(dir.path(), 30.0);
    let args = [
        &soft,
        "--grasps",
        "100",
        "--load-ratio",
        "0.3",
        "--no-expect",
    ];
    let out = validate_into(dir.path(), &args);
    let rho = trapezoid_rho();
    let (header, rows) = read_csv(&out.join("trials.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (outcome, disp, rot) = (col("outcome"), col("displacement"), col("rotation"));
    let (mut near_held, mut near_shifted, mut shifted) = (0, 0, 0);
    for rec in &rows {
        let value = |i: usize| rec[i].parse::<f64>().unwrap();
        match rec[outcome].as_str() {
            "held" => {
                let moved = value(disp).max(value(rot) * rho) / rho;
                assert!(moved <= 0.01, "{moved} {rec:?}");
                near_held += usize::from(moved > 0.005);
            }
            "shifted" => {
                let moved = value(disp).max(value(rot) * rho) / rho;
                assert!(moved > 0.01 && moved <= 0.02, "{moved} {rec:?}");
                near_shifted += usize::from(moved <= 0.015);
                shifted += 1;
            }
            _ => {}
        }
    }
    assert!(
        near_held >= 5 && near_shifted >= 5 && shifted >= near_shifted,
        "{near_held} {near_shifted} {shifted}"
    );
}

#[test]
fn a_preload_below_half_its_command_is_a_sim_error_naming_the_fraction() {
    // At 15 Hz the settle's force tracking brings the grip to within 1% of the largest
    // command (PRELOAD_TOLERANCE), but not every finger to half its own: grasp 91's
    // third finger, commanded 4.12 (0.6% of the largest), presses with 1.65 (40%), so
    // that grasp is the one sim_error among the first 100 grasps' 15 force-closure ones;
    // with a fraction of 0.1 (or 0.3) it would settle.
    let dir = TempDir::new().unwrap();
    let soft = soft_trapezoid(dir.path(), 15.0);
    let out = validate_into(dir.path(), &[&soft, "--grasps", "100", "--no-expect"]);
    let (header, rows) = read_csv(&out.join("grasps.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (sim, error) = (col("sim"), col("error"));
    let mut collapsed = 0;
    for rec in &rows {
        let Some(rest) = rec[error].strip_prefix("preload collapsed while settling: finger ")
        else {
            continue;
        };
        assert_eq!(rec[sim], "sim_error", "{rec:?}");
        // "k presses with X, below 0.5 of its commanded Y"
        let (_, rest) = rest.split_once(" presses with ").unwrap();
        let (x, rest) = rest.split_once(", below ").unwrap();
        let (fraction, y) = rest.split_once(" of its commanded ").unwrap();
        let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
        assert_eq!(fraction, "0.5", "{rec:?}");
        assert!(x >= 0.0 && x < 0.5 * y, "{rec:?}");
        collapsed += 1;
    }
    assert!(collapsed >= 1, "{collapsed}");
}
