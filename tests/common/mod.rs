//! Helpers shared by the integration tests: running the binary, reading run directories
//! and SVGs back, killing a run part-way.

#![allow(dead_code)]

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::Duration;

/// The binary under test, as a command to add arguments to.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trigrasp"))
}

/// `scenarios/<name>.toml` of the repository.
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

/// Runs `validate` with `args` and `--output <dir>/v`, which must succeed; returns that
/// output directory.
pub fn validate_into(dir: &Path, args: &[&str]) -> PathBuf {
    let out = dir.join("v");
    let mut all = vec!["validate"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--output", s(&out)]);
    ok(&all);
    out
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

/// Every file under `dir`, by relative path, with its bytes.
pub fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                out.insert(rel, fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// [`tree`] of a run directory without the shard's own `command.json` (the one file a
/// merge does not reproduce): what a merge must equal.
pub fn run_tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut t = tree(dir);
    t.remove(".trigrasp-run/command.json");
    t
}

/// The units a run directory's journal has committed (0 when it has none yet).
pub fn units_done(dir: &Path) -> u64 {
    let m = fs::read_to_string(dir.join(".trigrasp-run/manifest.json")).unwrap_or_default();
    let v: serde_json::Value = serde_json::from_str(&m).unwrap_or_default();
    v["units_done"].as_u64().unwrap_or(0)
}

/// Starts the binary with `args`, waits until the journal in `out` has committed its
/// first units (polling, no timed assertion), then a pseudo-random further delay from
/// `seed` (a seeded "random point" after some progress); returns the running child.
pub fn start_and_wait(args: &[String], out: &Path, seed: u64) -> Child {
    let child = Command::new(env!("CARGO_BIN_EXE_trigrasp"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    while units_done(out) == 0 {
        std::thread::sleep(Duration::from_millis(5));
    }
    let delay = (seed.wrapping_mul(6_364_136_223_846_793_005) >> 33) % 150;
    std::thread::sleep(Duration::from_millis(delay));
    child
}

/// Runs `args` (owned strings).
pub fn run_owned(args: &[String]) -> Output {
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    run(&a)
}

/// Whether `out` holds a finished run with no switch pending: its manifest says
/// complete.
pub fn finished(out: &Path) -> bool {
    let m = fs::read_to_string(out.join(".trigrasp-run/manifest.json")).unwrap_or_default();
    let v: serde_json::Value = serde_json::from_str(&m).unwrap_or_default();
    v["complete"] == serde_json::Value::Bool(true)
        && !out.join(".trigrasp-run/switch.json").exists()
}

/// Whether `strace` can be run here (the kill test needs it; `.ci/run` installs it).
pub fn strace_works() -> bool {
    Command::new("strace")
        .args(["-o", "/dev/null", "true"])
        .status()
        .is_ok_and(|s| s.success())
}

/// `trigrasp args` in `cwd` under strace with `strace_args` (the main thread only: no
/// -f, so that the calls counted and the calls killed are the same ones).
pub fn traced(cwd: &Path, strace_args: &[&str], args: &[&str]) -> Output {
    Command::new("strace")
        .args(strace_args)
        .arg("--")
        .arg(env!("CARGO_BIN_EXE_trigrasp"))
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

/// The calls named in `calls` (comma-separated) of a strace log, in order, each as (its
/// name, how many calls of that name it is): what `inject=NAME:when=K` stops at.
pub fn traced_calls(log: &Path, calls: &str) -> Vec<(String, u32)> {
    let mut seen: BTreeMap<String, u32> = Default::default();
    fs::read_to_string(log)
        .unwrap()
        .lines()
        .filter_map(|l| l.split_once('(').map(|(name, _)| name.trim().to_string()))
        .filter(|name| calls.split(',').any(|c| c == name))
        .map(|name| {
            let k = seen.entry(name.clone()).or_default();
            *k += 1;
            (name, *k)
        })
        .collect()
}
