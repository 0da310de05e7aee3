//! `trigrasp render` end to end: the Fig. 8(a) picture has the polygon, three cones, S
//! and the caption; a CSV row draws without a polygon; bad selections exit 2.

mod common;

use std::fs;

use common::*;
use tempfile::TempDir;

const H: &str = "2.598076211353316";

#[test]
fn fig8a_has_the_polygon_three_cones_s_and_the_caption() {
    let t = TempDir::new().unwrap();
    let out = t.path().join("g.svg");
    let sc = scenario("paper-fig8a");
    ok(&["render", s(&sc), "--output", s(&out)]);
    let svg = svg_text(&out);
    let count = |rgb| shapes(&svg, "polygon", "fill", &hex(rgb), None);
    assert_eq!(
        count(trigrasp::picture::POLYGON_RGB).len(),
        1,
        "the trapezoid"
    );
    assert_eq!(
        count(trigrasp::picture::CONE_RGB).len(),
        3,
        "three friction cones"
    );
    assert_eq!(
        count(trigrasp::picture::TRIMMED_RGB).len(),
        3,
        "three trimmed cones"
    );
    let region = count(trigrasp::picture::REGION_RGB);
    assert!(!region.is_empty(), "S is drawn");
    let texts = texts(&svg);
    assert!(texts.iter().any(|t| t.contains("α = 20.00°")), "{texts:?}");
    assert!(texts.iter().any(|t| t.contains("ε = 0.1736")));
    assert!(texts
        .iter()
        .any(|t| t.contains("paper: force_closure · wrench: force_closure")));
    assert!(texts.iter().any(|t| t.contains("critical half-angle 0°")));
    for c in ["C1", "C2", "C3", "B"] {
        assert!(texts.iter().any(|t| t == c), "label {c}");
    }
    // The same picture through the library: its scene has as many pieces of S as drawn.
    let scenario = trigrasp::input::Scenario::load(&sc).unwrap();
    let (_, g) =
        trigrasp::picture::grasp_from_scenario(&scenario, None, 1, scenario.friction).unwrap();
    let p =
        trigrasp::picture::GraspPicture::new("x", &g, Some(&scenario.polygon), &scenario.torque);
    let config = trigrasp::picture::RenderConfig::default();
    let view = p.view_box(
        f64::from(config.width - 2 * config.margin),
        f64::from(config.height - config.caption_height - 2 * config.margin),
    );
    let scene = p.scene(view);
    assert_eq!(scene.region.len(), region.len());
    // Fig. 8(a): the certifying point is where the 80° and 100° edge lines from the two
    // bottom contacts meet, (3, 8.5) (the paper's point A).
    let b = scene.certificate.expect("B is in view");
    let a_y = 1.5 * 80f64.to_radians().tan();
    assert!(
        (b.x - 3.0).abs() < 1e-9 && (b.y - a_y).abs() < 1e-9,
        "{b:?}"
    );
}

#[test]
fn a_csv_row_draws_without_a_polygon() {
    let t = TempDir::new().unwrap();
    let csv = t.path().join("g.csv");
    fs::write(
        &csv,
        format!(
            "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\n\
             other,1,0,0,1,2,0,0,1,3,0,0,1,10\nfig8a,1.5,0,0,1,4.5,0,0,1,3,{H},0,-1,10\n"
        ),
    )
    .unwrap();
    let out = t.path().join("row.svg");
    ok(&[
        "render",
        "--input",
        s(&csv),
        "--id",
        "fig8a",
        "--output",
        s(&out),
    ]);
    let svg = svg_text(&out);
    assert!(shapes(
        &svg,
        "polygon",
        "fill",
        &hex(trigrasp::picture::POLYGON_RGB),
        None
    )
    .is_empty());
    assert_eq!(
        shapes(
            &svg,
            "polygon",
            "fill",
            &hex(trigrasp::picture::CONE_RGB),
            None
        )
        .len(),
        3
    );
    assert!(texts(&svg).iter().any(|t| t.contains("α = 20.00°")));
    // --half-angle overrides the row's friction.
    let out = t.path().join("row5.svg");
    ok(&[
        "render",
        "--input",
        s(&csv),
        "--id",
        "fig8a",
        "--half-angle",
        "5",
        "--output",
        s(&out),
    ]);
    assert!(texts(&svg_text(&out))
        .iter()
        .any(|t| t.contains("α = 10.00°")));
}

#[test]
fn a_sample_index_draws_samples_grasp() {
    let t = TempDir::new().unwrap();
    let trapezoid = scenario("paper-trapezoid");
    let csv = t.path().join("s.csv");
    ok(&[
        "sample",
        s(&trapezoid),
        "--grasps",
        "40",
        "--output",
        s(&csv),
    ]);
    let (header, rows) = read_csv(&csv);
    let paper = header.iter().position(|h| h == "paper").unwrap();
    let fc = rows
        .iter()
        .find(|r| r[paper] == "force_closure")
        .expect("a closing grasp");
    let id = fc[0].as_str();
    let a = t.path().join("a.svg");
    ok(&["render", s(&trapezoid), "--grasp", id, "--output", s(&a)]);
    let b = t.path().join("b.svg");
    ok(&["render", "--input", s(&csv), "--id", id, "--output", s(&b)]);
    let verdicts = |p: &std::path::Path| {
        texts(&svg_text(p))
            .into_iter()
            .find(|t| t.starts_with("paper: "))
            .expect("the verdict line")
    };
    assert_eq!(verdicts(&a), verdicts(&b));
    assert!(verdicts(&a).starts_with("paper: force_closure"));
    assert!(texts(&svg_text(&a))
        .iter()
        .any(|t| t == &format!("paper-trapezoid, grasp {id}")));
}

#[test]
fn bad_selections_exit_2_and_write_nothing() {
    let t = TempDir::new().unwrap();
    let out = t.path().join("x.svg");
    let sc = scenario("paper-fig8a");
    fails_with(
        &["render", s(&sc), "--grasp", "nope", "--output", s(&out)],
        "--grasp",
    );
    fails_with(
        &["render", s(&sc), "--half-angle", "90", "--output", s(&out)],
        "--half-angle",
    );
    let csv = t.path().join("g.csv");
    fs::write(&csv, format!("id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\na,1.5,0,0,1,4.5,0,0,1,3,{H},0,-1,10\n")).unwrap();
    fails_with(
        &[
            "render",
            "--input",
            s(&csv),
            "--id",
            "zz",
            "--output",
            s(&out),
        ],
        "no row with id",
    );
    fails_with(&["render", "--input", s(&csv), "--output", s(&out)], "--id");
    fails_with(&["render", "--output", s(&out)], "");
    assert_eq!(entries(t.path()).into_iter().collect::<Vec<_>>(), ["g.csv"]);
}
