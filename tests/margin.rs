//! One name, one quantity (issue 14.12): `validate`'s `sim_margin` is ε in the
//! simulation's wrench metric (torques about the centroid over the object's size ρ) for
//! force-closure grasps and the exact test's margin otherwise; `analyze`'s
//! `wrench_margin` is the exact test's margin for every grasp. No column is called
//! plain `margin`.

mod common;

use common::*;
use tempfile::TempDir;

/// The paper's trapezoid (0,0), (6,0), (4.5,h), (1.5,h), h = 3√3/2, worked by hand: its
/// centroid is (3, 4h/9) (bases 6 and 3: ȳ = h(6 + 2·3) / (3(6 + 3))), and ρ, its
/// largest centroid–vertex distance, is to (0,0): √(9 + (4h/9)²).
fn trapezoid_frame() -> (f64, f64, f64) {
    let h = 3.0 * 3f64.sqrt() / 2.0;
    let y = 4.0 * h / 9.0;
    (3.0, y, (9.0 + y * y).sqrt())
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

#[test]
fn validate_sim_margin_is_epsilon_in_the_simulation_metric_not_wrench_margin() {
    let t = TempDir::new().unwrap();
    let dir = t.path().join("v");
    ok(&[
        "validate",
        s(&scenario("paper-trapezoid")),
        "--grasps",
        "24",
        "--wrenches",
        "1",
        "--seed",
        "5",
        "--no-expect",
        "--output",
        s(&dir),
    ]);
    let (header, rows) = read_csv(&dir.join("grasps.csv"));
    let (trial_header, _) = read_csv(&dir.join("trials.csv"));
    for h in [&header, &trial_header] {
        assert!(
            !h.iter().any(|c| c == "margin"),
            "a plain margin column: {h:?}"
        );
        column(h, "sim_margin");
    }
    // The oracle: analyze of the same grasps with the torque frame replaced by the
    // simulation's (centroid, ρ), worked out by hand above.
    let (cx, cy, rho) = trapezoid_frame();
    let keep = column(&header, "torque_scale") + 1;
    let mut csv = header[..keep].join(",") + "\n";
    let (rx, ry, ts) = (
        column(&header, "ref_x"),
        column(&header, "ref_y"),
        column(&header, "torque_scale"),
    );
    for r in &rows {
        let mut f = r[..keep].to_vec();
        f[rx] = cx.to_string();
        f[ry] = cy.to_string();
        f[ts] = rho.to_string();
        csv += &(f.join(",") + "\n");
    }
    let input = t.path().join("sim-frame.csv");
    std::fs::write(&input, csv).unwrap();
    let analyzed = t.path().join("a.csv");
    ok(&["analyze", "--input", s(&input), "--output", s(&analyzed)]);
    let (ah, arows) = read_csv(&analyzed);
    let (sm, wr) = (column(&header, "sim_margin"), column(&header, "wrench"));
    let (eps, wm) = (column(&ah, "epsilon"), column(&ah, "wrench_margin"));
    let (mut fc, mut differ) = (0, 0);
    for (r, a) in rows.iter().zip(&arows) {
        let sim: f64 = r[sm].parse().unwrap();
        let wrench_margin: f64 = a[wm].parse().unwrap();
        if r[wr] == "force_closure" {
            fc += 1;
            let e: f64 = a[eps].parse().unwrap();
            approx::assert_relative_eq!(sim, e, max_relative = 1e-12);
            differ += usize::from((sim - wrench_margin).abs() > 1e-6);
        } else {
            assert_eq!(sim, wrench_margin.min(0.0), "row {}", r[0]);
        }
    }
    // Both kinds are exercised, and for force closure the two margins are two numbers.
    assert!(
        fc > 0 && fc < rows.len(),
        "{fc} of {} force closure",
        rows.len()
    );
    assert_eq!(differ, fc);
}
