//! `trigrasp best`: against the symmetric optima of regular polygons, against the best of
//! many random grasps (the same stream as `sample`), its certificate against the core's
//! own measures, and its bad input.

mod common;

use common::*;
use nalgebra::Point2;
use rayon::prelude::*;
use trigrasp::evaluate::{best, BestConfig, BestReport, Objective};
use trigrasp::grasps::{random_grasp_keyed, StreamKey};
use trigrasp::input::Scenario;
use trigrasp::output::Progress;
use trigrasp_core::{
    critical_half_angle_deg, ferrari_canny, wrench_verdict, Contact, Grasp, Verdict,
};

/// Random grasps the trapezoid's best must beat (bounded: about a second).
const RANDOM_GRASPS: u64 = 200_000;

fn load(name: &str) -> Scenario {
    Scenario::load(&scenario(name)).unwrap()
}

fn run_best(sc: &Scenario, objective: Objective) -> BestReport {
    let config = BestConfig {
        objective,
        ..BestConfig::default()
    };
    best(sc, sc.friction, &config, &Progress::hidden()).unwrap()
}

/// The grasp with one finger at the middle of each of `edges`.
fn midpoints(sc: &Scenario, edges: [usize; 3]) -> Grasp {
    let c = edges.map(|e| {
        let (a, b) = sc.polygon.edge(e);
        Contact {
            point: Point2::from((a.coords + b.coords) / 2.0),
            normal: sc.polygon.inward_normal(e),
        }
    });
    Grasp::new(c, sc.friction)
}

/// ε of the reported grasp, recomputed by the core from its contact points.
fn epsilon_of(sc: &Scenario, r: &BestReport) -> f64 {
    let g = r.grasp.as_ref().expect("a grasp");
    let c = [0, 1, 2].map(|i| Contact {
        point: Point2::from(g.contacts[i]),
        normal: sc.polygon.inward_normal(g.edges[i]),
    });
    ferrari_canny(&Grasp::new(c, sc.friction), &sc.torque).l1
}

#[test]
fn the_triangles_best_epsilon_is_its_symmetric_grasp() {
    let sc = load("triangle");
    let r = run_best(&sc, Objective::Epsilon);
    let g = r.grasp.as_ref().unwrap();
    assert_eq!(g.edges, [0, 1, 2]);
    for u in g.parameters {
        assert!((u - 0.5).abs() < 1e-6, "{:?}", g.parameters);
    }
    let symmetric = ferrari_canny(&midpoints(&sc, [0, 1, 2]), &sc.torque).l1;
    let found = r.value.unwrap();
    assert!(found >= symmetric - 1e-9, "{found} < {symmetric}");
    assert!((found - epsilon_of(&sc, &r)).abs() < 1e-15);
}

#[test]
fn the_hexagons_best_epsilon_is_at_the_middles_of_alternate_sides() {
    let sc = load("hexagon");
    assert_eq!(sc.polygon.len(), 6);
    let r = run_best(&sc, Objective::Epsilon);
    let g = r.grasp.as_ref().unwrap();
    assert!(
        g.edges == [0, 2, 4] || g.edges == [1, 3, 5],
        "{:?}",
        g.edges
    );
    for u in g.parameters {
        assert!((u - 0.5).abs() < 1e-6, "{:?}", g.parameters);
    }
    let symmetric = ferrari_canny(&midpoints(&sc, g.edges), &sc.torque).l1;
    assert!(r.value.unwrap() >= symmetric - 1e-9);
}

#[test]
fn the_trapezoids_best_epsilon_beats_every_random_grasp_and_its_certificate_holds() {
    let sc = load("paper-trapezoid");
    let r = run_best(&sc, Objective::Epsilon);
    let key = StreamKey::new(sc.sampling.seed);
    let random_best = (0..RANDOM_GRASPS)
        .into_par_iter()
        .map(|i| {
            ferrari_canny(
                &random_grasp_keyed(&sc.polygon, sc.friction, &key, i),
                &sc.torque,
            )
            .l1
        })
        .reduce(|| 0.0, f64::max);
    let found = r.value.unwrap();
    assert!(found >= random_best, "best {found} < random {random_best}");
    assert!(
        random_best > 0.25,
        "{random_best}: the random grasps are a real yardstick"
    );
    // The certificate, recomputed.
    assert_eq!(r.wrench, Some(Verdict::ForceClosure));
    assert_eq!(r.epsilon, r.value);
    assert!((found - epsilon_of(&sc, &r)).abs() < 1e-15);
    assert_eq!(r.regions.len(), 3);
    assert!(r.min_fraction.unwrap() > 0.0);
    assert!(r.critical_half_angle_deg.unwrap() < sc.friction.half_angle_deg());
    assert_eq!(r.triples, 20, "4 edges: C(6, 3) triples with repetition");
}

#[test]
fn the_critical_objective_finds_a_grasp_that_closes_with_no_friction() {
    let sc = load("paper-trapezoid");
    let r = run_best(&sc, Objective::Critical);
    assert_eq!(r.value, Some(0.0));
    let g = r.grasp.as_ref().unwrap();
    let c = [0, 1, 2].map(|i| Contact {
        point: Point2::from(g.contacts[i]),
        normal: sc.polygon.inward_normal(g.edges[i]),
    });
    let grasp = Grasp::new(c, sc.friction);
    assert_eq!(critical_half_angle_deg(&grasp), 0.0);
    assert_eq!(wrench_verdict(&grasp), Verdict::ForceClosure);
    // Ties at 0° go to the larger ε: no worse than the ε objective's own grasp there.
    let eps = run_best(&sc, Objective::Epsilon);
    assert!(r.epsilon.unwrap() >= eps.value.unwrap() - 1e-12);
}

#[test]
fn the_region_objective_is_certified_and_no_smaller_than_the_epsilon_grasps_regions() {
    let sc = load("triangle");
    let r = run_best(&sc, Objective::Region);
    let eps = run_best(&sc, Objective::Epsilon);
    assert_eq!(r.value, r.min_fraction);
    assert!(r.value.unwrap() >= eps.min_fraction.unwrap());
    assert_eq!(r.regions.len(), 3);
}

#[test]
fn an_optimum_at_an_edges_end_stays_a_millionth_of_the_edge_inside_it() {
    // On a long thin rectangle the largest regions put two fingers on a short edge as
    // far apart as they go: the search stops at EDGE_MARGIN (1e-6 of the edge) from its
    // ends, where a contact still has its edge's normal. At the vertex itself it would
    // have none, and the grasp could not be read back.
    let sc = Scenario::parse(
        "name = \"rect\"\n[object]\nvertices = [[0.0, 0.0], [10.0, 0.0], [10.0, 1.0], [0.0, 1.0]]\n[friction]\nhalf_angle_deg = 30.0\n",
        "rect.toml",
    )
    .unwrap();
    let r = run_best(&sc, Objective::Region);
    let g = r.grasp.as_ref().expect("a grasp");
    let ends = g
        .parameters
        .iter()
        .filter(|&&u| u == 1e-6 || u == 1.0 - 1e-6);
    assert!(ends.count() >= 2, "{g:?}");
    for (i, &u) in g.parameters.iter().enumerate() {
        assert!((1e-6..=1.0 - 1e-6).contains(&u), "{g:?}");
        let c = sc.polygon.contact_at_point(Point2::from(g.contacts[i]));
        assert_eq!(
            c.unwrap().normal,
            sc.polygon.inward_normal(g.edges[i]),
            "{g:?}"
        );
    }
}

#[test]
fn the_p_fc_objective_beats_the_epsilon_grasp_on_common_noise() {
    let sc = load("paper-trapezoid");
    let noise = trigrasp::evaluate::RobustnessConfig {
        placement_sigma: 0.3,
        friction_sigma_deg: 3.0,
        ..Default::default()
    };
    let with = |objective| {
        let config = BestConfig {
            objective,
            robustness: Some(noise),
            ..BestConfig::default()
        };
        best(&sc, sc.friction, &config, &Progress::hidden()).unwrap()
    };
    let (p, e) = (with(Objective::PFc), with(Objective::Epsilon));
    // The ε grasp is one of the p_fc search's starts, scored on the same draws.
    assert!(
        p.value.unwrap() >= e.p_fc.unwrap(),
        "{:?} < {:?}",
        p.value,
        e.p_fc
    );
    assert!(p.value.unwrap() > 0.5 && p.value.unwrap() <= 1.0);
    assert_eq!(p.value, p.p_fc);
    // Without a noise the objective is refused, naming the setting.
    let none = BestConfig {
        objective: Objective::PFc,
        ..BestConfig::default()
    };
    let err = best(&sc, sc.friction, &none, &Progress::hidden()).unwrap_err();
    assert!(err.to_string().starts_with("placement_sigma:"), "{err}");
}

#[test]
fn the_answer_does_not_depend_on_the_thread_count() {
    let sc = load("paper-trapezoid");
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run_best(&sc, Objective::Epsilon))
    };
    let (a, b) = (on(1), on(2));
    assert_eq!(a.grasp, b.grasp);
    assert_eq!(a.value, b.value);
    assert_eq!(a.evaluations, b.evaluations);
}

#[test]
fn the_cli_prints_the_report_and_refuses_bad_input() {
    let trapezoid = scenario("paper-trapezoid");
    let out = ok(&["best", s(&trapezoid), "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "objective",
        "grasp",
        "value",
        "epsilon",
        "critical_half_angle_deg",
        "regions",
        "seconds",
    ] {
        assert!(v.get(key).is_some(), "{key} missing: {out}");
    }
    assert_eq!(v["objective"], "epsilon");
    assert_eq!(v["grasp"]["contacts"].as_array().unwrap().len(), 3);
    assert_eq!(v["grasp"]["edges"].as_array().unwrap().len(), 3);
    assert_eq!(v["regions"].as_array().unwrap().len(), 3);
    let text = ok(&["best", s(&trapezoid)]);
    assert!(text.contains("finger 3:"), "{text}");
    fails_with(
        &["best", s(&trapezoid), "--objective", "p_fcc"],
        "--objective",
    );
    fails_with(&["best", s(&trapezoid), "--grid", "0"], "--grid");
    fails_with(
        &["best", s(&trapezoid), "--objective", "p_fc"],
        "--placement-sigma",
    );
    fails_with(
        &[
            "best",
            s(&trapezoid),
            "--objective",
            "p_fc",
            "--placement-sigma",
            "-1",
        ],
        "--placement-sigma",
    );
    fails_with(&["best", s(&trapezoid), "--starts", "0"], "--starts");
    fails_with(&["best", s(&trapezoid), "--tolerance", "-1"], "--tolerance");
    fails_with(
        &["best", s(&trapezoid), "--half-angle", "90"],
        "--half-angle",
    );
    fails_with(&["best", "no-such-file.toml"], "no-such-file.toml");
}
