//! The simulation's grip and the capacity tally: the squeeze balances exactly the
//! force-closure grasps (none at its critical half-angle), the simulated breaking load is
//! the bounded-force capacity (with soft contacts too, through the force tracking), a
//! finger that would touch a second edge is not simulated and one that slides onto it is
//! an extra contact, the `--json` tally adds up, the refined time step changes no escape
//! wrench and no preload, and bad flags are refused naming the flag.
//!
//! Sizes are bounded: the whole file runs in a few seconds in release.

mod common;

use std::path::Path;

use common::{ok, read_csv, run, validate_into};
use nalgebra::{Point2, Vector2, Vector3};
use rapier2d_f64::prelude::PhysicsPipeline;
use tempfile::TempDir;
use trigrasp::sim::{
    characteristic_length, hold_load, settled, simulate, ForceDistribution, SimConfig,
};
use trigrasp::{
    campaign::validate::plan_wrenches, campaign::validate::WrenchPlan, grasps::random_grasp,
};
use trigrasp_core::{
    critical_half_angle_deg, paper_trapezoid, wrench_verdict, Friction, Grasp, Polygon, Verdict,
    WrenchCapacity,
};

fn scenario(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("scenarios/{name}.toml"))
        .to_string_lossy()
        .into_owned()
}

/// Runs the binary with `args`, which must succeed, and parses its standard output.
fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&ok(args)).expect("JSON on stdout")
}

/// The rows of a CSV file ([`read_csv`]), and the index of a column by its name.
fn csv_rows(path: &Path) -> (Vec<Vec<String>>, impl Fn(&str) -> usize) {
    let (header, rows) = read_csv(path);
    (rows, move |name: &str| {
        header.iter().position(|h| h == name).unwrap()
    })
}

/// The contact forces of a distribution, summed as a wrench `(f, τ/ρ)` about `o`.
fn net_wrench(g: &Grasp, d: &ForceDistribution, o: Point2<f64>, rho: f64) -> Vector3<f64> {
    let mut w = Vector3::zeros();
    for (k, c) in g.contacts.iter().enumerate() {
        let t = Vector2::new(-c.normal.y, c.normal.x);
        let f = c.normal * d.normal[k] + t * d.tangent[k];
        w += Vector3::new(f.x, f.y, (c.point - o).perp(&f) / rho);
    }
    w
}

#[test]
fn the_squeeze_balances_strictly_inside_the_cones_exactly_for_force_closure() {
    let p = paper_trapezoid();
    let (o, rho) = (p.centroid(), characteristic_length(&p));
    let (mut fc, mut unresolved) = (0, 0);
    for deg in [5.0, 10.0, 30.0] {
        let f = Friction::from_half_angle_deg(deg).unwrap();
        for i in 0..400 {
            let g = random_grasp(&p, f, 7, i);
            let s = ForceDistribution::squeeze(&g, o, rho);
            // The oracle is the exact test, not the LP.
            let is_fc = wrench_verdict(&g) == Verdict::ForceClosure;
            if !is_fc {
                assert!(!s.balanced(), "grasp {i} at {deg}°: {s:?}");
                continue;
            }
            fc += 1;
            // Some force-closure grasps have margins below the LP's resolution; those
            // fall back to equal forces, which the simulation never settles.
            if !s.balanced() {
                unresolved += 1;
                continue;
            }
            assert!(net_wrench(&g, &s, o, rho).norm() < 1e-7, "grasp {i}: {s:?}");
            let mu = f.mu();
            for k in 0..3 {
                assert!(mu * s.normal[k] - s.tangent[k].abs() >= s.margin - 1e-9);
                assert!(s.normal[k] > 0.0 && s.normal[k] <= 1.0 + 1e-9);
            }
            assert!((s.normal.iter().copied().fold(0.0, f64::max) - 1.0).abs() < 1e-9);
        }
    }
    assert!(fc > 150, "{fc}");
    assert!(unresolved * 50 <= fc, "{unresolved} of {fc} unresolved");
}

#[test]
fn grasps_at_their_critical_half_angle_get_no_balanced_squeeze() {
    // At its critical half-angle a grasp is at most marginal (the exact test says it
    // does not close there): the squeeze's true margin is 0, and what the LP's
    // tolerances make of it must not count as a balanced squeeze (MIN_SQUEEZE_MARGIN).
    let p = paper_trapezoid();
    let (o, rho) = (p.centroid(), characteristic_length(&p));
    let f = Friction::from_half_angle_deg(10.0).unwrap();
    let mut checked = 0;
    for i in 0..300 {
        let g = random_grasp(&p, f, 11, i);
        let c = critical_half_angle_deg(&g);
        if !(c.is_finite() && c > 0.0) {
            continue;
        }
        let at = g.with_friction(Friction::from_half_angle_deg(c).unwrap());
        assert_ne!(
            wrench_verdict(&at),
            Verdict::ForceClosure,
            "grasp {i} at {c}°"
        );
        let s = ForceDistribution::squeeze(&at, o, rho);
        assert!(!s.balanced(), "grasp {i} at {c}°: {s:?}");
        checked += 1;
    }
    assert!(checked > 100, "{checked}");
}

#[test]
fn the_balancing_forces_exist_exactly_below_the_per_finger_capacity() {
    // The grip's controller (an LP) and the capacity (ray–polytope, in the core) are
    // independent: at 0.95 of the capacity the LP balances the load inside the cones
    // with N ≤ F, at 1.05 it cannot.
    let p = paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).unwrap();
    let config = SimConfig::default();
    let (o, rho) = (p.centroid(), characteristic_length(&p));
    let limit = config.force_limit(rho);
    let mut checked = 0;
    for (i, g) in force_closure_grasps(&p, f, 3, 300) {
        let plan = WrenchPlan::new(3, 4, &p, &config, 0.0);
        for w in plan_wrenches(&g, &i.to_string(), true, &plan) {
            let cap = w.capacity;
            assert!(cap > 0.0);
            let inside = ForceDistribution::balancing(&g, o, rho, w.dir * 0.95 * cap, limit);
            let outside = ForceDistribution::balancing(&g, o, rho, w.dir * 1.05 * cap, limit);
            assert!(inside.margin > -1e-6 * limit, "grasp {i}: {inside:?}");
            assert!(outside.margin < 0.0, "grasp {i}: {outside:?}");
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked}");
}

/// The force-closure grasps (exact test) among the first `n` random grasps of `p` at
/// friction `f` from stream `seed`, with their indices.
fn force_closure_grasps(p: &Polygon, f: Friction, seed: u64, n: u64) -> Vec<(u64, Grasp)> {
    (0..n)
        .map(|i| (i, random_grasp(p, f, seed, i)))
        .filter(|(_, g)| wrench_verdict(g) == Verdict::ForceClosure)
        .collect()
}

/// The simulated breaking load by bisection on the load's size, in units of the capacity.
fn breaking_ratio(p: &Polygon, g: &Grasp, dir: Vector3<f64>, cap: f64, config: &SimConfig) -> f64 {
    let (s, sim) = settled(p, g, config, 0);
    let s = s.expect("built and settled");
    assert!(sim.settled, "{sim:?}");
    let mut pipeline = PhysicsPipeline::new();
    let (mut lo, mut hi) = (0.0, 2.0);
    for _ in 0..7 {
        let mid = 0.5 * (lo + hi);
        let (o, _, e) = hold_load(&s, dir * mid * cap, config, &mut pipeline);
        assert!(e.is_none(), "{e:?}");
        if o.held() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_simulated_breaking_load_is_the_per_finger_capacity() {
    let config = SimConfig::default();
    let ratios = breaking_ratios(&config);
    for &(i, r) in &ratios {
        assert!(
            (0.9..=1.1).contains(&r),
            "grasp {i}: breaking load {r} x capacity"
        );
    }
}

/// At 30 Hz the contacts are soft, and the fingers' feed-forward alone (its contact
/// compliance an estimate) presses less than planned: the integral trim of
/// `FORCE_TRACKING_GAIN` corrects it. Measured on these 27 pairs: the median breaking load
/// 0.95 of the capacity with the trim (0.93 before the settle tracked its preload), 0.76
/// without it (at the default 240 Hz, 1.01 either way).
#[test]
fn soft_contacts_break_near_the_capacity_through_the_force_tracking() {
    let config = SimConfig {
        contact_frequency_hz: 30.0,
        ..SimConfig::default()
    };
    let mut ratios: Vec<f64> = breaking_ratios(&config).iter().map(|p| p.1).collect();
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    assert!(median >= 0.85, "median {median}: {ratios:?}");
}

/// Soft contacts take their force slowly: pressing, a finger reads back its command while
/// it still sinks in, and held in place it kept only what that depth carries (65–78% of
/// the commanded mean force at 30 Hz, before the settle tracked its preload). Every
/// settled grasp now ends its settle with each finger's read-back force off its command
/// by at most 1% of the largest command (`PRELOAD_TOLERANCE`, written out here so that a
/// looser constant fails), the commands being the squeeze LP's (not read back), at 30 Hz
/// and at the default 240 Hz.
#[test]
fn a_settled_grasp_has_its_commanded_preload_also_on_soft_contacts() {
    let p = paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).unwrap();
    for hz in [30.0, 240.0] {
        let config = SimConfig {
            contact_frequency_hz: hz,
            ..SimConfig::default()
        };
        let mut settled = 0;
        for (i, g) in force_closure_grasps(&p, f, 1, 60) {
            let sim = simulate(&p, &g, &config, &[]);
            if !sim.settled {
                continue;
            }
            let largest = sim.commanded.iter().fold(0.0, |a: f64, &c| a.max(c));
            for k in 0..3 {
                let (read, asked) = (sim.settle.forces[k].normal, sim.commanded[k]);
                assert!(
                    (read - asked).abs() <= 0.01 * largest,
                    "{hz} Hz, grasp {i}, finger {k}: {read} for {asked} (largest {largest})"
                );
            }
            settled += 1;
        }
        assert!(settled >= 8, "{hz} Hz: {settled}");
    }
}

/// Breaking loads over capacities of the trapezoid's first force-closure grasps at 10°,
/// along three directions, where the capacity is at least 5% of the force limit.
fn breaking_ratios(config: &SimConfig) -> Vec<(u64, f64)> {
    let p = paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).unwrap();
    let frame = trigrasp_core::TorqueFrame {
        reference: p.centroid(),
        scale: characteristic_length(&p),
    };
    let limit = trigrasp_core::ForceLimit::PerFinger {
        limit: config.force_limit(frame.scale),
    };
    let dirs = [
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(0.0, -1.0, 0.0),
        Vector3::new(0.0, 0.0, 1.0),
    ];
    let mut ratios = Vec::new();
    for (i, g) in force_closure_grasps(&p, f, 1, 60) {
        let c = WrenchCapacity::new(&g, &frame, limit).unwrap();
        for d in dirs {
            let cap = c.along(d);
            // Directions of tiny capacity are decided by second-order effects (see
            // DEFAULT_SLIDE); this test asks for the plain agreement.
            if cap < 0.05 * config.force_limit(frame.scale) {
                continue;
            }
            ratios.push((i, breaking_ratio(&p, &g, d, cap, config)));
        }
    }
    assert!(ratios.len() >= 12, "{ratios:?}");
    ratios
}

#[test]
fn a_finger_that_would_touch_a_second_edge_is_not_simulated() {
    // The shipped L; the third contact is 0.0117 above the reflex vertex (1, 1), closer
    // than a finger ball's radius: the ball would touch the notch's floor too.
    let path = scenario("l-shape");
    let text = std::fs::read_to_string(&path).unwrap();
    let l = trigrasp::input::Scenario::parse(&text, &path)
        .unwrap()
        .polygon;
    let at = |x, y| l.contact_at_point(Point2::new(x, y)).unwrap();
    let g = Grasp::new(
        [at(0.0, 0.838), at(3.628, 1.0), at(1.0, 1.0117)],
        Friction::from_half_angle_deg(15.0).unwrap(),
    );
    let sim = simulate(&l, &g, &SimConfig::default(), &[Vector3::x()]);
    assert!(!sim.settled);
    assert!(sim.fingers[2].touches_another_edge, "{:?}", sim.fingers);
    let e = sim.error().expect("a sim_error with its reason");
    assert!(e.contains("finger 3 touches another edge"), "{e}");
}

#[test]
fn the_json_tally_adds_up_and_disagreements_are_only_true_ones() {
    let t = TempDir::new().unwrap();
    let out = t.path().join("v");
    let v = json(&[
        "validate",
        &scenario("paper-trapezoid"),
        "--grasps",
        "120",
        "--wrenches",
        "6",
        "--load-ratio",
        "0.1",
        "--output",
        out.to_str().unwrap(),
        "--json",
    ]);
    let c = &v["methods"]["capacity"];
    let t_ = &c["per_trial"];
    let n = |k: &str| t_[k].as_u64().unwrap();
    let decided = n("hold_held") + n("hold_slipped") + n("slip_held") + n("slip_slipped");
    assert_eq!(
        decided + n("borderline"),
        v["per_wrench"]["resistible_held"].as_u64().unwrap()
            + v["per_wrench"]["resistible_slipped"].as_u64().unwrap()
            + v["per_wrench"]["unresistible_held"].as_u64().unwrap()
            + v["per_wrench"]["unresistible_slipped"].as_u64().unwrap(),
        "every simulated trial is predicted once"
    );
    let rate = c["disagreement_rate"].as_f64().unwrap();
    let want = (n("hold_slipped") + n("slip_held")) as f64 / decided as f64;
    assert!((rate - want).abs() < 1e-15, "{rate} {want}");
    assert_eq!(c["band"].as_f64(), Some(0.1));
    assert!(c["shifted"].as_u64().is_some());
    for k in ["fc_held", "fc_slipped", "nonfc_held", "nonfc_slipped"] {
        assert!(c["per_grasp"][k].as_u64().is_some(), "{k}");
    }
    // The trials' CSV says the same, trial by trial.
    let (rows, col) = csv_rows(&out.join("trials.csv"));
    let (agrees, pred) = (col("capacity_agrees"), col("capacity_prediction"));
    let (old_agrees, outcome) = (col("agrees"), col("outcome"));
    let mut wrong = 0;
    for row in &rows {
        wrong += u64::from(&row[agrees] == "false");
        assert!(["hold", "slip", "borderline"].contains(&row[pred].as_str()));
        // A trial that was never simulated agrees or disagrees with nothing.
        if ["slipped_settling", "sim_error"].contains(&row[outcome].as_str()) {
            assert_eq!(
                (row[agrees].as_str(), row[old_agrees].as_str()),
                ("", ""),
                "{row:?}"
            );
        }
    }
    assert_eq!(wrong, n("hold_slipped") + n("slip_held"));
    // The force-closure grasps in deciles of margin: ten bins once there are ten such
    // grasps, a grasp apart in size, lowest margins first; the others in one bin.
    let bins = v["by_margin"].as_array().unwrap();
    let g = |b: &serde_json::Value, k: &str| b[k].as_u64().unwrap();
    let sizes: Vec<u64> = bins.iter().map(|b| g(b, "grasps")).collect();
    let fc: u64 = sizes.iter().sum();
    assert!(fc >= 10 && bins.len() == 10, "{sizes:?}");
    assert_eq!(fc + g(&v["nonfc"], "grasps"), 120);
    assert_eq!(g(&v["nonfc"], "force_closure"), 0);
    assert!(
        sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1,
        "{sizes:?}"
    );
    let m = |b: &serde_json::Value, k: &str| b[k].as_f64().unwrap();
    for (k, b) in bins.iter().enumerate() {
        assert_eq!(g(b, "force_closure"), g(b, "grasps"));
        assert!(m(b, "lo") <= m(b, "hi"));
        assert!(k == 0 || m(&bins[k - 1], "hi") <= m(b, "lo"));
    }
    // One disagreement file (and its picture) per grasp with a true disagreement.
    let files = std::fs::read_dir(out.join("disagreements"))
        .map(|d| d.count())
        .unwrap_or(0);
    assert_eq!(files as u64, 2 * v["disagreement_files"].as_u64().unwrap());
    assert!(v["disagreement_files"].as_u64().unwrap() <= wrong);
}

#[test]
fn at_dt_1_960_with_16_substeps_no_escape_wrench_holds_and_no_preload_collapses() {
    // The false agreement: at this step the old grip's preload collapsed while
    // settling and grasps that are not force closure "held" their escape wrench.
    let t = TempDir::new().unwrap();
    let s = t.path().join("fine.toml");
    let mut text = std::fs::read_to_string(scenario("paper-trapezoid")).unwrap();
    text = text.replace(
        "[sampling]",
        "[simulation]\ndt = 0.0010416666666666667\nsubsteps = 16\n\n[sampling]",
    );
    std::fs::write(&s, text).unwrap();
    let out = t.path().join("v");
    let v = json(&[
        "validate",
        s.to_str().unwrap(),
        "--grasps",
        "150",
        "--wrenches",
        "4",
        "--output",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["sim_error_grasps"].as_u64(), Some(0));
    let (rows, col) = csv_rows(&out.join("trials.csv"));
    let (kind, outcome) = (col("kind"), col("outcome"));
    let mut escapes = 0;
    for row in &rows {
        if &row[kind] == "escape" {
            escapes += 1;
            assert!(
                !["held", "shifted"].contains(&row[outcome].as_str()),
                "{row:?}"
            );
        }
    }
    assert!(escapes > 50, "{escapes}");
    // Every grasp that settled presses with at least half its commanded squeeze: the
    // largest commanded force is half of F, so the mean is at least F/12.
    let f = SimConfig::default().force_limit(characteristic_length(&paper_trapezoid()));
    let (rows, col) = csv_rows(&out.join("grasps.csv"));
    let (sim, mean) = (col("sim"), col("mean_normal_force"));
    for row in &rows {
        if ["held", "slipped"].contains(&row[sim].as_str()) {
            let m: f64 = row[mean].parse().unwrap();
            assert!(m >= f / 12.0, "{row:?}");
        }
    }
}

/// Outcome (held or not) and capacity prediction of every simulated trial of the
/// trapezoid at the given `[simulation]` keys, by (grasp, trial).
fn trial_outcomes(
    dir: &Path,
    keys: &str,
) -> std::collections::HashMap<(String, String), (bool, String)> {
    let s = dir.join(format!("s{}.toml", keys.len()));
    let text = std::fs::read_to_string(scenario("paper-trapezoid")).unwrap();
    std::fs::write(
        &s,
        text.replace("[sampling]", &format!("[simulation]\n{keys}\n\n[sampling]")),
    )
    .unwrap();
    let out = dir.join(format!("v{}", keys.len()));
    let args = [
        "validate",
        s.to_str().unwrap(),
        "--grasps",
        "1000",
        "--wrenches",
        "16",
    ];
    ok(&[
        &args[..],
        &["--load-ratio", "0.1", "--output", out.to_str().unwrap()],
    ]
    .concat());
    let (rows, col) = csv_rows(&out.join("trials.csv"));
    let (g, t, o, p) = (
        col("grasp_id"),
        col("trial"),
        col("outcome"),
        col("capacity_prediction"),
    );
    rows.into_iter()
        .filter(|row| !["slipped_settling", "sim_error"].contains(&row[o].as_str()))
        .map(|row| {
            let held = ["held", "shifted"].contains(&row[o].as_str());
            (
                (row[g].to_string(), row[t].to_string()),
                (held, row[p].to_string()),
            )
        })
        .collect()
}

#[test]
fn one_substep_changes_few_outcomes_against_four() {
    // Friction is solved in the stabilization passes, and the outcomes follow the passes
    // per step: one substep at 4 iterations (4 passes) held 0.87% of these 2,176 trials
    // that four substeps × 4 let slip (0.09% outside the borderline band); at the
    // default of 16 passes (one substep × 16 iterations), 0.41% and 0.05%.
    let t = TempDir::new().unwrap();
    let four = trial_outcomes(t.path(), "");
    let one = trial_outcomes(t.path(), "substeps = 1");
    let (mut trials, mut flips, mut decided, mut decided_flips) = (0, 0, 0, 0);
    for (key, (held, prediction)) in &four {
        let Some((held_one, _)) = one.get(key) else {
            continue;
        };
        trials += 1;
        let flip = held != held_one;
        flips += usize::from(flip);
        if prediction != "borderline" {
            decided += 1;
            decided_flips += usize::from(flip);
        }
    }
    assert!(trials > 2000, "{trials}");
    assert!(
        (flips as f64) < 0.006 * trials as f64,
        "{flips} of {trials}"
    );
    assert!(
        (decided_flips as f64) < 0.002 * decided as f64,
        "{decided_flips} of {decided}"
    );
}

#[test]
fn convergence_reports_the_flips_of_a_refined_step() {
    let v = json(&[
        "validate",
        &scenario("paper-trapezoid"),
        "--grasps",
        "40",
        "--wrenches",
        "4",
        "--convergence",
        "--json",
    ]);
    let c = &v["convergence"];
    assert_eq!(c["grasps"].as_u64(), Some(40));
    assert_eq!(c["substeps"].as_u64(), Some(8));
    let (trials, flips) = (c["trials"].as_u64().unwrap(), c["flips"].as_u64().unwrap());
    assert!(trials > 20 && flips <= trials, "{c}");
    assert!(c["decided_flips"].as_u64().unwrap() <= flips);
    // Without the flag the summary has no such key.
    let v = json(&[
        "validate",
        &scenario("paper-trapezoid"),
        "--grasps",
        "4",
        "--json",
    ]);
    assert!(v.get("convergence").is_none());
}

#[test]
fn bad_band_slide_and_load_ratio_are_refused_naming_the_flag() {
    let t = TempDir::new().unwrap();
    for (flag, value) in [
        ("--band", "1"),
        ("--band", "-0.1"),
        ("--slide", "0.5"),
        ("--load-ratio", "0"),
        ("--load-ratio", "-1"),
    ] {
        let out = t.path().join("out");
        let o = run(&[
            "validate",
            &scenario("paper-trapezoid"),
            "--grasps",
            "2",
            flag,
            value,
            "--output",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {err}");
        assert!(err.contains(flag), "{flag} {value}: {err}");
        assert!(!out.exists(), "{flag} {value}: output written");
    }
}

#[test]
fn a_scene_outside_the_simulated_size_range_is_refused_before_any_output() {
    // At scale 1e-12 the trapezoid held none of its force-closure grasps, with no
    // warning: rapier's absolute tolerances. Scale 1e-9 (ρ ≈ 3e-9) is refused, 1e6 runs.
    let t = TempDir::new().unwrap();
    let h = 3.0 * 3f64.sqrt() / 2.0;
    for (scale, ok) in [(1e-9, false), (1e6, true)] {
        let v = [[0.0, 0.0], [6.0, 0.0], [4.5, h], [1.5, h]].map(|[x, y]| [x * scale, y * scale]);
        let s = t.path().join(format!("trap-{scale}.toml"));
        std::fs::write(
            &s,
            format!(
                "name = \"t\"\n[object]\nvertices = {v:?}\n[friction]\nhalf_angle_deg = 10.0\n"
            ),
        )
        .unwrap();
        let out = t.path().join(format!("out-{scale}"));
        let o = run(&[
            "validate",
            s.to_str().unwrap(),
            "--grasps",
            "20",
            "--wrenches",
            "2",
            "--output",
            out.to_str().unwrap(),
        ]);
        if ok {
            assert_eq!(
                o.status.code(),
                Some(0),
                "{}",
                String::from_utf8_lossy(&o.stderr)
            );
        } else {
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{err}");
            assert!(
                err.contains("outside the range") && err.contains("1e-6"),
                "{err}"
            );
            assert!(!out.exists());
        }
    }
}

#[test]
fn a_finger_that_slides_onto_another_edge_is_an_extra_contact_and_no_held_trial_has_one() {
    // Grasp 131 of the triangle's stream slips while settling, and a finger ends pushing
    // on a second feature of the object (a normal impulse, its solver normal far from
    // its own edge's); its rows carry the settle phase's count. Grasp 10 also slips, and
    // its last step has a manifold with another feature 0.0008 away that pushes nothing:
    // a speculative contact, not an extra one. No trial that held on the triangle has
    // one (none of the 391 held trials of its first 300 grasps).
    let dir = TempDir::new().unwrap();
    let out = validate_into(dir.path(), &[&scenario("triangle"), "--grasps", "132"]);
    let (rows, col) = csv_rows(&out.join("trials.csv"));
    let (id, outcome, extra) = (col("grasp_id"), col("outcome"), col("extra_contacts"));
    let (mut slid, mut gap, mut held) = (0, 0, 0);
    for rec in &rows {
        let n: u32 = rec[extra].parse().unwrap();
        match rec[id].as_str() {
            "131" => {
                assert_eq!(&rec[outcome], "slipped_settling", "{rec:?}");
                assert!(n >= 1, "{rec:?}");
                slid += 1;
            }
            "10" => {
                assert_eq!(&rec[outcome], "slipped_settling", "{rec:?}");
                assert_eq!(n, 0, "{rec:?}");
                gap += 1;
            }
            _ => {}
        }
        if &rec[outcome] == "held" {
            assert_eq!(n, 0, "{rec:?}");
            held += 1;
        }
    }
    assert!(slid > 0 && gap > 0 && held > 50, "{slid} {gap} {held}");
}

#[test]
fn a_speculative_contact_across_a_gap_is_not_an_extra_contact() {
    // Regression: every solver manifold far from a finger's normal was counted, also
    // rapier's speculative ones across a gap, which push nothing. On the L all 16 trials
    // of grasps 62, 82, 141 and 224 held with one "extra contact" each: a manifold
    // 0.004–0.058 from the ball (the L's other edge at its reflex vertex, or a second
    // convex piece's corner at (0, 0)) with no impulse. Their grasps.csv rows, which
    // take the most over the settle and the trials, said 1 too.
    let dir = TempDir::new().unwrap();
    let args = [&scenario("l-shape"), "--grasps", "225", "--no-expect"];
    let out = validate_into(dir.path(), &args);
    let (rows, col) = csv_rows(&out.join("trials.csv"));
    let (id, outcome, extra) = (col("grasp_id"), col("outcome"), col("extra_contacts"));
    let mut named = 0;
    for rec in &rows {
        if matches!(rec[id].as_str(), "62" | "82" | "141" | "224") {
            assert_eq!(&rec[outcome], "held", "{rec:?}");
            named += 1;
        }
        if &rec[outcome] == "held" {
            assert_eq!(&rec[extra], "0", "{rec:?}");
        }
    }
    assert_eq!(named, 64);
    let (grasps, col) = csv_rows(&out.join("grasps.csv"));
    let (id, extra) = (col("id"), col("extra_contacts"));
    let named: Vec<_> = grasps
        .iter()
        .filter(|g| matches!(g[id].as_str(), "62" | "82" | "141" | "224"))
        .collect();
    assert_eq!(named.len(), 4);
    assert!(named.iter().all(|g| g[extra] == "0"), "{named:?}");
}
