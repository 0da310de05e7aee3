//! Helpers shared by the sweep and render tests: running the binary, reading SVGs back.

#![allow(dead_code)]

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

pub fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml"))
}

pub fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 temp path")
}

/// Runs the binary with `args` and extra environment variables.
pub fn run_env(args: &[&str], envs: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_trigrasp"));
    cmd.args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in envs {
        cmd.env(k, v);
    }
    cmd.output().expect("run trigrasp")
}

pub fn run(args: &[&str]) -> Output {
    run_env(args, &[])
}

/// Runs and asserts success; returns standard output.
pub fn ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success(),
        "trigrasp {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 stdout")
}

/// Asserts exit code 2 and a one-line `error: ` message containing `needle`.
pub fn fails_with(args: &[&str], needle: &str) {
    let out = run(args);
    assert_eq!(out.status.code(), Some(2), "trigrasp {args:?} must exit 2");
    let err = String::from_utf8_lossy(&out.stderr);
    let first = err.lines().next().unwrap_or("");
    assert!(
        first.starts_with("error") && err.contains(needle),
        "stderr {err:?} must be an error naming {needle:?}"
    );
}

/// The names in `dir`.
pub fn entries(dir: &Path) -> BTreeSet<String> {
    fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect()
}

/// A CSV file as a header and rows of fields.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).expect("open CSV");
    let header = r
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    let rows = r
        .records()
        .map(|rec| rec.expect("record").iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// The column `name` of a CSV, as numbers.
pub fn column(path: &Path, name: &str) -> Vec<f64> {
    let (header, rows) = read_csv(path);
    let k = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {}", path.display()));
    rows.iter()
        .map(|r| r[k].parse().expect("a number"))
        .collect()
}

/// `#RRGGBB`, as plotters writes colours.
pub fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02X}{g:02X}{b:02X}")
}

/// Parses an SVG file as XML (the test fails if it is not well formed) and returns its
/// text.
pub fn svg_text(path: &Path) -> String {
    let text = fs::read_to_string(path).expect("read SVG");
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{} is not XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    text
}

/// The point lists of the elements `tag` (`polyline`, `polygon`) whose attribute `attr`
/// is `value`, and (when given) whose `stroke-width` is `width`.
pub fn shapes(
    svg: &str,
    tag: &str,
    attr: &str,
    value: &str,
    width: Option<&str>,
) -> Vec<Vec<(f64, f64)>> {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    doc.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute(attr) == Some(value))
        .filter(|n| width.is_none() || n.attribute("stroke-width") == width)
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').expect("x,y");
                    (x.parse().expect("x"), y.parse().expect("y"))
                })
                .collect()
        })
        .collect()
}

/// The `<text>` contents of an SVG.
pub fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// Asserts that the pixel points are an affine image of the data points, x and y
/// separately, to within rounding to whole pixels (y grows downwards in the picture).
pub fn assert_affine(pixels: &[(f64, f64)], data: &[(f64, f64)]) {
    assert_eq!(pixels.len(), data.len(), "one plotted point per CSV row");
    let fit = |u: &[f64], v: &[f64]| {
        let n = u.len() as f64;
        let (mu, mv) = (u.iter().sum::<f64>() / n, v.iter().sum::<f64>() / n);
        let suv: f64 = u.iter().zip(v).map(|(a, b)| (a - mu) * (b - mv)).sum();
        let suu: f64 = u.iter().map(|a| (a - mu) * (a - mu)).sum();
        let slope = if suu > 0.0 { suv / suu } else { 0.0 };
        let worst = u
            .iter()
            .zip(v)
            .map(|(a, b)| (mv + slope * (a - mu) - b).abs())
            .fold(0.0, f64::max);
        (slope, worst)
    };
    let dx: Vec<f64> = data.iter().map(|p| p.0).collect();
    let dy: Vec<f64> = data.iter().map(|p| p.1).collect();
    let px: Vec<f64> = pixels.iter().map(|p| p.0).collect();
    let py: Vec<f64> = pixels.iter().map(|p| p.1).collect();
    let (sx, wx) = fit(&dx, &px);
    let (sy, wy) = fit(&dy, &py);
    assert!(sx > 0.0, "x must grow to the right");
    assert!(
        wx <= 1.0,
        "x pixels are {wx} px off an affine image of the half-angles"
    );
    if dy.iter().any(|&v| v != dy[0]) {
        assert!(sy < 0.0, "larger values must be drawn higher");
        assert!(
            wy <= 1.0,
            "y pixels are {wy} px off an affine image of the CSV's values"
        );
    }
}
