//! Independent contact regions: every point of them is force closure by the exact test
//! (random points, an independent oracle), each end is maximal for the certificate (1%
//! further is not certified, and mostly admits a grasp that is not force closure), the
//! CLI's JSON shape, bad input, and `render --regions`.

mod common;

use std::fs;

use common::*;
use nalgebra::Point2;
use tempfile::TempDir;
use trigrasp::input::Scenario;
use trigrasp_core::{wrench_verdict, BoxVerdict, Contact, EdgeGrasp, Grasp, Verdict};

/// Random points per grasp.
const POINTS: usize = 100_000;
/// Random tries per end for a grasp that is not force closure just beyond it.
const BEYOND_TRIES: usize = 20_000;
/// How far beyond an end the maximality test looks, as a fraction of the edge.
const BEYOND: f64 = 0.01;

/// Explicit grasps added to the shipped scenarios that have none (all force closure).
const EXTRA: [(&str, &str); 3] = [
    (
        "hexagon",
        r#"
[[grasps]]
id = "alternate-midpoints"
contacts = [[1.5, 0.8660254037844386], [-1.5, 0.8660254037844386], [0.0, -1.7320508075688772]]
[[grasps]]
id = "off-centre"
contacts = [[1.4, 1.0392304845413263], [-1.45, 0.9526279441628825], [0.2, -1.7320508075688772]]
"#,
    ),
    (
        "triangle",
        r#"
[[grasps]]
id = "midpoints"
contacts = [[1.5, 0.0], [2.25, 1.299038105676658], [0.75, 1.299038105676658]]
[[grasps]]
id = "off-centre"
contacts = [[1.2, 0.0], [2.5, 0.8660254037844386], [0.6, 1.0392304845413265]]
"#,
    ),
    (
        "l-shape",
        r#"
[[grasps]]
id = "arm"
contacts = [[2.5, 0.0], [2.5, 1.0], [0.0, 0.5]]
[[grasps]]
id = "corner"
contacts = [[0.5, 0.0], [1.0, 2.0], [0.0, 2.0]]
"#,
    ),
];

/// The four shapes with explicit grasps: the trapezoid's are those of paper-fig8a.
fn scenarios() -> Vec<Scenario> {
    let mut out = vec![Scenario::load(&scenario("paper-fig8a")).unwrap()];
    for (name, grasps) in EXTRA {
        let text = fs::read_to_string(scenario(name)).unwrap();
        // [expect] is the last table of the shipped files; the grasps go before it.
        let (head, tail) = text.split_at(text.find("\n[expect]").unwrap_or(text.len()));
        let text = format!("{head}{grasps}\n{tail}");
        out.push(Scenario::parse(&text, name).unwrap());
    }
    out
}

/// A seeded stream of uniform numbers in [0, 1) (SplitMix64).
fn stream(mut state: u64) -> impl FnMut() -> f64 {
    move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The grasp with contact `i` at parameter `u[i]` of edge `edges[i]`, with its normal.
fn grasp_at(sc: &Scenario, g: &Grasp, edges: [usize; 3], u: [f64; 3]) -> Grasp {
    let mut contacts = g.contacts;
    for i in 0..3 {
        let (a, b) = sc.polygon.edge(edges[i]);
        let p: Point2<f64> = a + (b - a) * u[i];
        contacts[i] = Contact::new(p, sc.polygon.inward_normal(edges[i])).unwrap();
    }
    Grasp::new(contacts, g.friction)
}

fn fc(g: &Grasp) -> bool {
    wrench_verdict(g) == Verdict::ForceClosure
}

#[test]
fn every_point_of_the_regions_is_force_closure() {
    let mut next = stream(17);
    let mut grasps = 0;
    for sc in scenarios() {
        for e in &sc.grasps {
            let g = Grasp::new(e.contacts, sc.friction);
            let (edges, r) = trigrasp::evaluate::grasp_regions(&sc.polygon, &g)
                .unwrap()
                .unwrap_or_else(|| panic!("{} {} is force closure", sc.name, e.id));
            grasps += 1;
            assert!(r.min_fraction() > 0.01, "{} {}: {r:?}", sc.name, e.id);
            let iv = r.intervals;
            for (i, &[lo, hi]) in iv.iter().enumerate() {
                assert!(lo <= r.contacts[i] && r.contacts[i] <= hi, "{r:?}");
            }
            for k in 0..8 + POINTS {
                let u: [f64; 3] = std::array::from_fn(|i| {
                    let [lo, hi] = iv[i];
                    if k < 8 {
                        iv[i][(k >> i) & 1]
                    } else {
                        lo + (hi - lo) * next()
                    }
                });
                let p = grasp_at(&sc, &g, edges, u);
                assert!(
                    fc(&p),
                    "{} {}: {u:?} in {iv:?} is not force closure",
                    sc.name,
                    e.id
                );
            }
        }
    }
    assert_eq!(grasps, 10);
}

#[test]
fn one_percent_beyond_any_end_is_not_certified_and_mostly_not_force_closure() {
    let mut next = stream(71);
    let (mut ends, mut refuted, mut loose) = (0, 0, Vec::new());
    for sc in scenarios() {
        for e in &sc.grasps {
            let g = Grasp::new(e.contacts, sc.friction);
            let (edges, r) = trigrasp::evaluate::grasp_regions(&sc.polygon, &g)
                .unwrap()
                .unwrap();
            let eg = EdgeGrasp {
                edges: edges.map(|k| sc.polygon.edge(k)),
                grasp: g,
            };
            for i in 0..3 {
                for end in 0..2 {
                    let x = r.intervals[i][end];
                    if x == end as f64 {
                        continue; // at the edge's vertex: nothing to extend
                    }
                    let beyond = if end == 0 {
                        (x - BEYOND).max(0.0)
                    } else {
                        (x + BEYOND).min(1.0)
                    };
                    let mut iv = r.intervals;
                    iv[i][end] = beyond;
                    assert_ne!(
                        eg.certify(iv),
                        BoxVerdict::Certified,
                        "{} {}: contact {} end {end} could grow",
                        sc.name,
                        e.id,
                        i + 1
                    );
                    ends += 1;
                    // The extended box's corners, then random points of the added slab.
                    let found = (0..8 + BEYOND_TRIES).any(|k| {
                        let u: [f64; 3] = std::array::from_fn(|j| {
                            let [lo, hi] = iv[j];
                            if k < 8 {
                                iv[j][(k >> j) & 1]
                            } else if j == i {
                                x + (beyond - x) * next()
                            } else {
                                lo + (hi - lo) * next()
                            }
                        });
                        !fc(&grasp_at(&sc, &g, edges, u))
                    });
                    if found {
                        refuted += 1;
                    } else {
                        loose.push(format!("{} {} C{} end {end}", sc.name, e.id, i + 1));
                    }
                }
            }
        }
    }
    println!(
        "{ends} ends, {refuted} with a grasp that is not force closure 1% beyond; loose: {loose:?}"
    );
    assert!(ends >= 40, "{ends} ends tested");
    // Where the certificate is tight (the Fig. 8(a) grasp's every end among them), 1%
    // beyond really holds a grasp that is not force closure.
    assert!(loose.iter().all(|l| !l.contains(" fig8a ")), "{loose:?}");
    assert!(refuted * 4 >= ends * 3, "{refuted} of {ends}: {loose:?}");
}

#[test]
fn regions_json_has_the_issues_shape() {
    let sc = scenario("paper-fig8a");
    let out = ok(&["regions", s(&sc), "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let grasps = v["grasps"].as_array().unwrap();
    assert_eq!(grasps.len(), 4);
    let fig8a = &grasps[0];
    assert_eq!(fig8a["id"], "fig8a");
    let regions = fig8a["regions"].as_array().unwrap();
    assert_eq!(regions.len(), 3);
    // Fig. 8(a): two fingers on the bottom edge 0, one on the top edge 2 (0-based).
    let edges: Vec<u64> = regions
        .iter()
        .map(|r| r["edge"].as_u64().unwrap())
        .collect();
    assert_eq!(edges, [0, 0, 2]);
    for (r, x) in regions.iter().zip([1.5, 4.5, 3.0]) {
        let (from, to) = (r["from"][0].as_f64().unwrap(), r["to"][0].as_f64().unwrap());
        assert!(from.min(to) < x && x < from.max(to), "{r}");
    }
    let f = fig8a["min_fraction"].as_f64().unwrap();
    assert!(f > 0.05 && f < 1.0, "{f}");
}

#[test]
fn a_scenario_without_grasps_or_a_bad_half_angle_exits_2_and_writes_nothing() {
    let t = TempDir::new().unwrap();
    let dir = t.path().join("out");
    let hex = scenario("hexagon");
    fails_with(&["regions", s(&hex), "--output", s(&dir)], "[[grasps]]");
    assert!(!dir.exists());
    let fig = scenario("paper-fig8a");
    fails_with(
        &[
            "regions",
            s(&fig),
            "--half-angle",
            "95",
            "--output",
            s(&dir),
        ],
        "half-angle",
    );
    assert!(!dir.exists());
    fails_with(
        &["regions", s(&t.path().join("missing.toml"))],
        "missing.toml",
    );
}

#[test]
fn output_dir_has_the_json_and_a_picture_per_grasp_with_its_intervals() {
    let t = TempDir::new().unwrap();
    let dir = t.path().join("out");
    let sc = scenario("paper-fig8a");
    ok(&["regions", s(&sc), "--output", s(&dir)]);
    let names = entries(&dir);
    for n in ["regions.json", "fig8a.svg", "fig7b-kind.svg"] {
        assert!(names.contains(n), "{names:?}");
    }
    let svg = svg_text(&dir.join("fig8a.svg"));
    let lines = shapes(
        &svg,
        "polyline",
        "stroke",
        &hex(trigrasp::picture::INTERVAL_RGB),
        None,
    );
    assert_eq!(lines.len(), 3, "three intervals drawn");
}

#[test]
fn render_regions_draws_three_intervals_and_refuses_a_grasp_without_them() {
    let t = TempDir::new().unwrap();
    let out = t.path().join("g.svg");
    let sc = scenario("paper-fig8a");
    ok(&["render", s(&sc), "--regions", "--output", s(&out)]);
    let svg = svg_text(&out);
    let lines = shapes(
        &svg,
        "polyline",
        "stroke",
        &hex(trigrasp::picture::INTERVAL_RGB),
        None,
    );
    assert_eq!(lines.len(), 3);
    // Without --regions nothing of that colour is drawn.
    ok(&["render", s(&sc), "--output", s(&out)]);
    let plain = svg_text(&out);
    assert!(shapes(
        &plain,
        "polyline",
        "stroke",
        &hex(trigrasp::picture::INTERVAL_RGB),
        None
    )
    .is_empty());
    // At 1° the Fig. 8(a) grasp is still force closure; far below its critical angle a
    // sampled grasp is not: use the sample index of one that is not force closure.
    let bad = t.path().join("bad.svg");
    let tri = scenario("paper-trapezoid");
    let none = (0..50)
        .map(|n| n.to_string())
        .find(|n| {
            let sc = Scenario::load(&tri).unwrap();
            let (_, g) =
                trigrasp::picture::grasp_from_scenario(&sc, Some(n), 1, sc.friction).unwrap();
            !fc(&g)
        })
        .unwrap();
    fails_with(
        &[
            "render",
            s(&tri),
            "--grasp",
            &none,
            "--regions",
            "--output",
            s(&bad),
        ],
        "not force closure",
    );
    assert!(!bad.exists());
}
