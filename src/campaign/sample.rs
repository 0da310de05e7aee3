//! `trigrasp sample`: random grasps on a polygon, both verdicts, and a summary.

mod dir;
mod gate;
mod summary;

use std::io::Write;

use rayon::prelude::*;
use trigrasp_core::{Friction, Grasp, Verdict};

use crate::evaluate::{robust_fields, RobustEvaluator, RobustnessConfig};
use crate::input::csvrow::{frame_fields, grasp_fields};
use crate::output::columns::sample_columns_with;
use crate::Setting;
use crate::{
    campaign::Tally, evaluate::Evaluation, evaluate::MeasureCollector, evaluate::Measures,
    grasps::random_grasp_keyed, grasps::StreamKey, input::Scenario, output::Progress, Error,
};

pub use dir::{
    add_robustness, finish_sample_dir, sample_identity, ROBUSTNESS_KEY, SAMPLE_CSV, SAMPLE_SUMMARY,
};
pub use gate::check_expect;
pub use summary::SampleSummary;
/// Grasps evaluated in parallel and written per batch.
pub const BATCH_GRASPS: u64 = 65_536;

/// The most grasps one `sample` process measures: the summary's quartiles keep the
/// measures of every force-closure grasp (up to 64 bytes each), so memory grows with the
/// run (at most about 1.3 GB here, 180 MB at the trapezoid's 14 % force closure). With
/// `--verdicts-only` memory does not depend on the number of grasps, and there is no
/// cap; a larger measured campaign is sharded (`--shard`, each shard under the cap).
pub const MAX_MEASURED_GRASPS: u64 = 20_000_000;

/// Refuses a measured sample of more than [`MAX_MEASURED_GRASPS`] grasps in one process
/// (`grasps` of them; [`Error::TooManyMeasured`], exit code 2): the verdicts alone, or
/// shards, keep the memory bounded.
///
/// ```
/// assert!(trigrasp::campaign::sample::check_sample_grasps(20_000_000, false).is_ok());
/// let err = trigrasp::campaign::sample::check_sample_grasps(20_000_001, false).unwrap_err();
/// assert!(err.to_string().starts_with("grasps: 20000001 grasps with measures is more than 20000000"));
/// assert!(trigrasp::campaign::sample::check_sample_grasps(1 << 40, true).is_ok());
/// ```
pub fn check_sample_grasps(grasps: u64, verdicts_only: bool) -> Result<(), Error> {
    if verdicts_only || grasps <= MAX_MEASURED_GRASPS {
        return Ok(());
    }
    Err(Error::TooManyMeasured {
        grasps,
        max: MAX_MEASURED_GRASPS,
    })
}

/// One evaluated grasp: the grasp, its verdicts, its measures and (when asked for) `p_fc`.
type Row = (Grasp, Evaluation, Measures, Option<trigrasp_core::RobustFc>);

/// Grasps evaluated together by one thread (the paper's batch path runs on all of them).
pub const PIECE_GRASPS: u64 = 1024;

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
    let draw = SampleDraw {
        friction,
        grasps,
        seed,
        verdicts_only,
        shard: crate::output::Shard::WHOLE,
        robustness: None,
    };
    sample_shard(scenario, &draw, out, progress)
}

/// What one `sample` process draws and evaluates: the friction, the whole run's grasp
/// count and seed, whether only the verdicts are computed, and the shard of the run.
#[derive(Clone, Copy, Debug)]
pub struct SampleDraw {
    /// The friction (the scenario's, or an override).
    pub friction: Friction,
    /// Grasps in the whole run (the shard takes its share of them).
    pub grasps: u64,
    /// The seed of the grasps' streams.
    pub seed: u64,
    /// Compute the two verdicts only (no margin, no measures).
    pub verdicts_only: bool,
    /// The shard evaluated ([`crate::output::Shard::WHOLE`] for the whole run).
    pub shard: crate::output::Shard,
    /// `p_fc` of every grasp, as [`ROBUST_COLUMNS`](crate::output::columns::ROBUST_COLUMNS) last in each row (`None`: no such
    /// columns). Grasp `i` draws its perturbations from stream `i` of the seed's
    /// perturbation family ([`RobustEvaluator`]). Needs an output to write them to.
    pub robustness: Option<RobustnessConfig>,
}

/// [`sample`], for the grasps of `shard` only (global indices `K, K+N, …`; each row's
/// `id` is its global index, and each grasp is the same whatever N).
///
/// ```
/// let sc = trigrasp::input::Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml"))?;
/// let shard = trigrasp::output::Shard::parse("2/3")?;
/// let p = trigrasp::output::Progress::hidden();
/// let draw = trigrasp::campaign::sample::SampleDraw {
///     friction: sc.friction, grasps: 10, seed: 1, verdicts_only: true, shard, robustness: None,
/// };
/// let s = trigrasp::campaign::sample::sample_shard(&sc, &draw, None, &p)?;
/// assert_eq!(s.grasps, 3); // grasps 2, 5, 8
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn sample_shard(
    scenario: &Scenario,
    draw: &SampleDraw,
    mut out: Option<&mut dyn Write>,
    progress: &Progress,
) -> Result<SampleSummary, Error> {
    let SampleDraw {
        friction,
        grasps,
        seed,
        verdicts_only,
        shard,
        robustness,
    } = *draw;
    let grasps = shard.len(grasps);
    check_sample_grasps(grasps, verdicts_only)?;
    if robustness.is_some() && out.is_none() {
        return Err(Error::usage(
            Setting::Output,
            "p_fc is a column of the grasps' CSV: it needs an output file".into(),
        ));
    }
    let robust = robustness.map(|c| RobustEvaluator::new(&scenario.polygon, c, seed));
    let label = "<output>";
    let mut writer = out.as_mut().map(csv::Writer::from_writer);
    if let Some(w) = writer.as_mut() {
        w.write_record(sample_columns_with(verdicts_only, robust.is_some()))
            .map_err(|e| Error::io(label, e.into()))?;
    }
    let mut start = 0;
    let key = StreamKey::new(seed);
    // Grasps `lo..hi` (shard-local), evaluated together: with verdicts only, both tests
    // run on all of them at once by their batch paths.
    let evaluate = |lo: u64, hi: u64| -> Result<Vec<Row>, Error> {
        let gs: Vec<Grasp> = (lo..hi)
            .map(|j| random_grasp_keyed(&scenario.polygon, friction, &key, shard.global(j)))
            .collect();
        let p_fc = |j: u64, g: &Grasp| match &robust {
            Some(r) => r
                .evaluate(g, shard.global(j))
                .map(Some)
                .map_err(|e| Error::usage(Setting::PlacementSigma, e.to_string())),
            None => Ok(None),
        };
        let rows: Vec<(Grasp, Evaluation, Measures)> = if verdicts_only {
            let evaluations = Evaluation::verdicts_of_all(&gs);
            gs.into_iter()
                .zip(evaluations)
                .map(|(g, e)| (g, e, Measures::default()))
                .collect()
        } else {
            gs.into_iter()
                .map(|g| {
                    let (e, m) = Evaluation::measured(&g, &scenario.torque);
                    (g, e, m)
                })
                .collect()
        };
        (lo..hi)
            .zip(rows)
            .map(|(j, (g, e, m))| Ok((g, e, m, p_fc(j, &g)?)))
            .collect()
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
            let batch: Vec<Vec<Row>> = pieces(start, end)
                .map(|(lo, hi)| evaluate(lo, hi))
                .collect::<Result<_, Error>>()?;
            for (j, (g, e, m, p)) in (start..end).zip(batch.iter().flatten()) {
                record(&mut acc, e, m);
                let mut row = vec![shard.global(j).to_string()];
                row.extend(grasp_fields(g));
                row.extend(frame.iter().cloned());
                row.extend([e.paper.to_string(), e.wrench.to_string()]);
                if !verdicts_only {
                    row.push(e.wrench_margin.to_string());
                    row.extend(m.fields());
                }
                if let Some(p) = p {
                    row.extend(robust_fields(p));
                }
                w.write_record(&row)
                    .map_err(|e| Error::io(label, e.into()))?;
            }
        } else {
            // Nothing to write: reduce in parallel (counts add up and the measure
            // summary sorts its values, so the result does not depend on the threads).
            let part = pieces(start, end)
                .try_fold(
                    || (Tally::default(), MeasureCollector::default()),
                    |mut a, (lo, hi)| {
                        for (_, e, m, _) in evaluate(lo, hi)? {
                            record(&mut a, &e, &m);
                        }
                        Ok::<_, Error>(a)
                    },
                )
                .try_reduce(
                    || (Tally::default(), MeasureCollector::default()),
                    |mut a, b| {
                        a.0.merge(&b.0);
                        a.1.merge(b.1);
                        Ok(a)
                    },
                )?;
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
