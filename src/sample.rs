//! `trigrasp sample`: random grasps on a polygon, both verdicts, and a summary.

use std::collections::BTreeMap;
use std::io::Write;

use rayon::prelude::*;
use serde::Serialize;
use trigrasp_core::{paper_verdicts, Contact, Friction, Grasp, Polygon, TorqueFrame, Verdict};

use crate::csvrow::{frame_fields, framed_grasp_columns, grasp_fields};
use crate::{
    fraction, Error, Evaluation, Expect, GraspRng, MeasureCollector, MeasureSummary, Measures,
    Progress, Scenario, StreamKey, Tally, MEASURE_COLUMNS,
};

/// Grasps evaluated in parallel and written per batch.
pub const BATCH_GRASPS: u64 = 65_536;

/// The most grasps one `sample` process measures: the summary's quartiles keep the
/// measures of every force-closure grasp (up to 64 bytes each), so memory grows with the
/// run (at most about 1.3 GB here, 180 MB at the trapezoid's 14 % force closure). With
/// `--verdicts-only` memory does not depend on the number of grasps, and there is no
/// cap; a larger measured campaign is sharded (`--shard`, each shard under the cap).
pub const MAX_MEASURED_GRASPS: u64 = 20_000_000;

/// Refuses a measured sample of more than [`MAX_MEASURED_GRASPS`] grasps in one process
/// (`grasps` of them; [`Error::Usage`] naming `--grasps`, exit code 2).
///
/// ```
/// assert!(trigrasp::check_sample_grasps(20_000_000, false).is_ok());
/// assert!(trigrasp::check_sample_grasps(20_000_001, false).is_err());
/// assert!(trigrasp::check_sample_grasps(1 << 40, true).is_ok());
/// ```
pub fn check_sample_grasps(grasps: u64, verdicts_only: bool) -> Result<(), Error> {
    if verdicts_only || grasps <= MAX_MEASURED_GRASPS {
        return Ok(());
    }
    Err(Error::Usage {
        option: "--grasps".into(),
        problem: format!(
            "{grasps} grasps with measures is more than {MAX_MEASURED_GRASPS} in one process \
             (the quartiles keep every force-closure grasp's measures in memory); add \
             --verdicts-only (constant memory), or run it in shards (--shard K/N)"
        ),
    })
}

/// Grasps evaluated together by one thread (the paper's batch path runs on all of them).
pub const PIECE_GRASPS: u64 = 1024;

/// The output columns of `sample`: the `analyze` input columns with the torque frame of
/// the measures ([`framed_grasp_columns`]), then the verdicts, then (unless
/// `verdicts_only`) the exact test's margin and the measures.
pub fn sample_columns(verdicts_only: bool) -> Vec<&'static str> {
    let mut c = framed_grasp_columns();
    c.extend(["paper", "wrench"]);
    if !verdicts_only {
        c.push("wrench_margin");
        c.extend(MEASURE_COLUMNS);
    }
    c
}

/// A contact drawn uniformly by arc length on the polygon's boundary. Vertices (where
/// the normal is undefined) are never returned: a draw that lands exactly on one is
/// drawn again.
///
/// ```
/// use nalgebra::Point2;
/// use trigrasp::{random_contact, GraspRng};
/// use trigrasp_core::Polygon;
/// let sq = Polygon::new(vec![
///     Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(1.0, 1.0), Point2::new(0.0, 1.0),
/// ]).unwrap();
/// let c = random_contact(&sq, &mut GraspRng::new(1, 0));
/// assert!(sq.contact_at_point(c.point).is_ok());
/// ```
pub fn random_contact(polygon: &Polygon, rng: &mut GraspRng) -> Contact {
    loop {
        if let Ok(c) = polygon.contact_at_arc(rng.uniform() * polygon.perimeter()) {
            return c;
        }
    }
}

/// Grasp number `index` of a campaign: three independent uniform contacts, from the
/// grasp's own random stream.
pub fn random_grasp(polygon: &Polygon, friction: Friction, seed: u64, index: u64) -> Grasp {
    random_grasp_keyed(polygon, friction, &StreamKey::new(seed), index)
}

/// [`random_grasp`] with the campaign's key derived once ([`StreamKey::new`]`(seed)`):
/// the same grasp, cheaper when drawing many.
///
/// ```
/// use trigrasp::{random_grasp, random_grasp_keyed, trapezoid, StreamKey};
/// use trigrasp_core::Friction;
/// let (p, f) = (trapezoid(), Friction::from_half_angle_deg(10.0).unwrap());
/// let g = random_grasp_keyed(&p, f, &StreamKey::new(3), 9);
/// // Grasp 9 of seed 3: on the top edge, the right leg and the bottom edge.
/// let at = |i: usize| (g.contacts[i].point.x, g.contacts[i].point.y);
/// assert_eq!(at(0), (3.2964802721854145, 2.598076211353316));
/// assert_eq!(at(1), (5.159786919610552, 1.455291744418479));
/// assert_eq!(at(2), (4.092680294311879, 0.0));
/// assert_eq!(g, random_grasp(&p, f, 3, 9));
/// ```
pub fn random_grasp_keyed(
    polygon: &Polygon,
    friction: Friction,
    key: &StreamKey,
    index: u64,
) -> Grasp {
    let mut rng = GraspRng::with_key(key, index);
    let contacts = [(); 3].map(|_| random_contact(polygon, &mut rng));
    Grasp::new(contacts, friction)
}

/// What `sample` reports; `--json` prints it as one object.
#[derive(Clone, Debug, Serialize)]
pub struct SampleSummary {
    /// The scenario's name.
    pub scenario: String,
    /// Grasps drawn.
    pub grasps: u64,
    /// The campaign seed.
    pub seed: u64,
    /// The friction half-angle in degrees (the paper's "20° cone" is half-angle 10°).
    pub half_angle_deg: f64,
    /// Force-closure grasps by the paper's method.
    pub force_closure: u64,
    /// Marginal grasps by the paper's method.
    pub marginal: u64,
    /// `force_closure / grasps`. NaN (`null` in `--json`) over no grasp (a shard with none).
    pub fc_fraction: f64,
    /// Its binomial standard error. NaN (`null` in `--json`) over no grasp (a shard with none).
    pub fc_stderr: f64,
    /// Force-closure grasps by the exact wrench test.
    pub wrench_force_closure: u64,
    /// Marginal grasps by the exact wrench test.
    pub wrench_marginal: u64,
    /// `wrench_force_closure / grasps`. NaN (`null` in `--json`) over no grasp (a shard with none).
    pub wrench_fc_fraction: f64,
    /// Its binomial standard error. NaN (`null` in `--json`) over no grasp (a shard with none).
    pub wrench_fc_stderr: f64,
    /// Grasps where the two verdicts differ.
    pub disagreements: u64,
    /// The disagreements by kind, `paper=…,wrench=…`.
    pub disagreement_kinds: BTreeMap<String, u64>,
    /// The torque reference point of ε, `[x, y]`.
    pub torque_reference: [f64; 2],
    /// The torque scale of ε.
    pub torque_scale: f64,
    /// Mean and quartiles of each measure over the force-closure grasps (α over the
    /// paper's, the others over the exact test's); absent with `--verdicts-only`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measures: Option<MeasureSummary>,
    /// The gate's result, when the scenario has an `[expect]` table.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expect: Option<GateReport>,
}

impl SampleSummary {
    pub(crate) fn new(
        scenario: &str,
        seed: u64,
        friction: Friction,
        t: &Tally,
        torque: &TorqueFrame,
        measures: Option<MeasureSummary>,
    ) -> Self {
        let n = t.grasps();
        let fc = t.paper(Verdict::ForceClosure);
        let wfc = t.wrench(Verdict::ForceClosure);
        // A fraction of no grasp does not exist: NaN here, `null` in the JSON (serde_json
        // writes a non-finite number as null), never a made-up 0.
        let of = |k: u64| {
            if n == 0 {
                (f64::NAN, f64::NAN)
            } else {
                fraction(k, n)
            }
        };
        let (fc_fraction, fc_stderr) = of(fc);
        let (wrench_fc_fraction, wrench_fc_stderr) = of(wfc);
        Self {
            scenario: scenario.to_string(),
            grasps: n,
            seed,
            half_angle_deg: friction.half_angle_deg(),
            force_closure: fc,
            marginal: t.paper(Verdict::Marginal),
            fc_fraction,
            fc_stderr,
            wrench_force_closure: wfc,
            wrench_marginal: t.wrench(Verdict::Marginal),
            wrench_fc_fraction,
            wrench_fc_stderr,
            disagreements: t.disagreements(),
            disagreement_kinds: t.kinds(),
            torque_reference: [torque.reference.x, torque.reference.y],
            torque_scale: torque.scale,
            measures,
            expect: None,
        }
    }

    /// A few readable lines.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{}: {} grasps, seed {}, friction half-angle {}° (apex {}°)\n",
            self.scenario,
            self.grasps,
            self.seed,
            crate::short(self.half_angle_deg),
            crate::short(2.0 * self.half_angle_deg)
        );
        s += &format!(
            "  paper:  {} force closure ({:.4} ± {:.4}), {} marginal\n",
            self.force_closure, self.fc_fraction, self.fc_stderr, self.marginal
        );
        s += &format!(
            "  wrench: {} force closure ({:.4} ± {:.4}), {} marginal\n",
            self.wrench_force_closure,
            self.wrench_fc_fraction,
            self.wrench_fc_stderr,
            self.wrench_marginal
        );
        s += &format!("  disagreements: {}", self.disagreements);
        for (k, n) in &self.disagreement_kinds {
            s += &format!("  [{k}: {n}]");
        }
        s.push('\n');
        if let Some(m) = &self.measures {
            s += "  over force-closure grasps      mean       q1   median       q3\n";
            for (name, d) in [
                ("alpha (deg, paper)", &m.measure_deg),
                ("epsilon L1", &m.epsilon),
                ("epsilon Linf", &m.epsilon_linf),
                ("critical half-angle (deg)", &m.critical_half_angle_deg),
            ] {
                s += &format!(
                    "    {name:<26} {:>8.4} {:>8.4} {:>8.4} {:>8.4}\n",
                    d.mean, d.q1, d.median, d.q3
                );
            }
        }
        if let Some(g) = &self.expect {
            s += &g.to_text();
        }
        s
    }
}

/// One `[expect]` bound and whether it held.
#[derive(Clone, Debug, Serialize)]
pub struct GateCheck {
    /// The key.
    pub key: String,
    /// The bound, as written.
    pub bound: String,
    /// The measured value.
    pub value: f64,
    /// Whether the bound held.
    pub passed: bool,
}

/// The result of a scenario's `[expect]` table.
#[derive(Clone, Debug, Serialize)]
pub struct GateReport {
    /// Whether every check passed.
    pub passed: bool,
    /// The checks.
    pub checks: Vec<GateCheck>,
}

impl GateReport {
    /// One line per check.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        for c in &self.checks {
            s += &format!(
                "  expect {} {}: {} ({})\n",
                c.key,
                c.bound,
                crate::short(c.value),
                if c.passed { "ok" } else { "FAILED" }
            );
        }
        s
    }
}

/// Checks the summary against `[expect]`; `None` when the table sets nothing.
pub fn check_expect(expect: &Expect, s: &SampleSummary) -> Option<GateReport> {
    let mut checks = Vec::new();
    let mut interval = |key: &str, b: Option<[f64; 2]>, v: f64| {
        if let Some([lo, hi]) = b {
            checks.push(GateCheck {
                key: key.into(),
                bound: format!("in [{lo}, {hi}]"),
                value: v,
                passed: v >= lo && v <= hi,
            });
        }
    };
    interval("fc_fraction", expect.fc_fraction, s.fc_fraction);
    interval(
        "wrench_fc_fraction",
        expect.wrench_fc_fraction,
        s.wrench_fc_fraction,
    );
    if let Some(max) = expect.max_disagreements {
        checks.push(GateCheck {
            key: "max_disagreements".into(),
            bound: format!("<= {max}"),
            value: s.disagreements as f64,
            passed: s.disagreements <= max,
        });
    }
    if checks.is_empty() {
        return None;
    }
    Some(GateReport {
        passed: checks.iter().all(|c| c.passed),
        checks,
    })
}

/// Draws `grasps` grasps on the scenario's polygon (with `friction`, the scenario's or an
/// override), evaluates both methods and the measures on all cores, writes one CSV row per
/// grasp to `out` (in index order) when given, and returns the summary. With
/// `verdicts_only`, only the two verdicts are computed (the verdict-only fast paths, no
/// margin, no measures): the mode for very large campaigns.
///
/// The output is byte-identical for the same inputs whatever the thread count: each
/// grasp has its own random stream, and rows are written in index order.
pub fn sample(
    scenario: &Scenario,
    friction: Friction,
    grasps: u64,
    seed: u64,
    verdicts_only: bool,
    out: Option<&mut dyn Write>,
    progress: &Progress,
) -> Result<SampleSummary, Error> {
    let whole = crate::Shard::WHOLE;
    sample_shard(
        scenario,
        friction,
        grasps,
        seed,
        verdicts_only,
        whole,
        out,
        progress,
    )
}

/// [`sample`], for the grasps of `shard` only (global indices `K, K+N, …`; each row's
/// `id` is its global index, and each grasp is the same whatever N).
///
/// ```
/// let sc = trigrasp::Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml"))?;
/// let shard = trigrasp::Shard::parse("2/3")?;
/// let p = trigrasp::Progress::hidden();
/// let s = trigrasp::sample_shard(&sc, sc.friction, 10, 1, true, shard, None, &p)?;
/// assert_eq!(s.grasps, 3); // grasps 2, 5, 8
/// # Ok::<(), trigrasp::Error>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn sample_shard(
    scenario: &Scenario,
    friction: Friction,
    grasps: u64,
    seed: u64,
    verdicts_only: bool,
    shard: crate::Shard,
    mut out: Option<&mut dyn Write>,
    progress: &Progress,
) -> Result<SampleSummary, Error> {
    let grasps = shard.len(grasps);
    check_sample_grasps(grasps, verdicts_only)?;
    let label = "<output>";
    let mut writer = out.as_mut().map(csv::Writer::from_writer);
    if let Some(w) = writer.as_mut() {
        w.write_record(sample_columns(verdicts_only))
            .map_err(|e| Error::io(label, e.into()))?;
    }
    let mut start = 0;
    let key = StreamKey::new(seed);
    // Grasps `lo..hi` (shard-local), evaluated together: with verdicts only, the paper's
    // test runs on all of them at once by the batch path.
    let evaluate = |lo: u64, hi: u64| -> Vec<(Grasp, Evaluation, Measures)> {
        let gs: Vec<Grasp> = (lo..hi)
            .map(|j| random_grasp_keyed(&scenario.polygon, friction, &key, shard.global(j)))
            .collect();
        if verdicts_only {
            let mut paper = vec![Verdict::None; gs.len()];
            paper_verdicts(&gs, &mut paper);
            gs.into_iter()
                .zip(paper)
                .map(|(g, paper)| {
                    let e = Evaluation::verdicts_with_paper(&g, paper);
                    (g, e, Measures::default())
                })
                .collect()
        } else {
            gs.into_iter()
                .map(|g| {
                    let (e, m) = Evaluation::measured(&g, &scenario.torque);
                    (g, e, m)
                })
                .collect()
        }
    };
    // The pieces of `start..end`, as (lo, hi).
    let pieces = |start: u64, end: u64| {
        (0..(end - start).div_ceil(PIECE_GRASPS))
            .into_par_iter()
            .map(move |p| {
                (
                    start + p * PIECE_GRASPS,
                    (start + (p + 1) * PIECE_GRASPS).min(end),
                )
            })
    };
    let record = |(t, c): &mut (Tally, MeasureCollector), e: &Evaluation, m: &Measures| {
        t.add(e);
        if !verdicts_only {
            c.add(
                m,
                e.paper == Verdict::ForceClosure,
                e.wrench == Verdict::ForceClosure,
            );
        }
    };
    let mut acc = (Tally::default(), MeasureCollector::default());
    let frame = frame_fields(&scenario.torque);
    while start < grasps {
        let end = (start + BATCH_GRASPS).min(grasps);
        if let Some(w) = writer.as_mut() {
            // Rows in index order: evaluate the batch in parallel, then write it.
            let batch: Vec<Vec<(Grasp, Evaluation, Measures)>> = pieces(start, end)
                .map(|(lo, hi)| evaluate(lo, hi))
                .collect();
            for (j, (g, e, m)) in (start..end).zip(batch.iter().flatten()) {
                record(&mut acc, e, m);
                let mut row = vec![shard.global(j).to_string()];
                row.extend(grasp_fields(g));
                row.extend(frame.iter().cloned());
                row.extend([e.paper.to_string(), e.wrench.to_string()]);
                if !verdicts_only {
                    row.push(e.wrench_margin.to_string());
                    row.extend(m.fields());
                }
                w.write_record(&row)
                    .map_err(|e| Error::io(label, e.into()))?;
            }
        } else {
            // Nothing to write: reduce in parallel (counts add up and the measure
            // summary sorts its values, so the result does not depend on the threads).
            let part = pieces(start, end)
                .fold(
                    || (Tally::default(), MeasureCollector::default()),
                    |mut a, (lo, hi)| {
                        for (_, e, m) in evaluate(lo, hi) {
                            record(&mut a, &e, &m);
                        }
                        a
                    },
                )
                .reduce(
                    || (Tally::default(), MeasureCollector::default()),
                    |mut a, b| {
                        a.0.merge(&b.0);
                        a.1.merge(b.1);
                        a
                    },
                );
            acc.0.merge(&part.0);
            acc.1.merge(part.1);
        }
        progress.inc(end - start);
        start = end;
    }
    let (tally, collector) = acc;
    if let Some(mut w) = writer {
        w.flush().map_err(|e| Error::io(label, e))?;
    }
    Ok(SampleSummary::new(
        &scenario.name,
        seed,
        friction,
        &tally,
        &scenario.torque,
        (!verdicts_only).then(|| collector.finish()),
    ))
}
