//! Merging `sample` shards.

use std::fs::File;
use std::io::BufReader;

use trigrasp_core::{Friction, Verdict};

use super::{refuse, ShardSet};
use crate::{
    campaign::sample::check_expect, campaign::sample::SampleSummary, campaign::sample::SAMPLE_CSV,
    campaign::Tally, evaluate::Evaluation, evaluate::MeasureCollector, evaluate::Measures,
    output::columns::sample_columns_with, output::OutputDir, Error,
};

/// Merges the shards of a `sample` run into `out`: `grasps.csv` interleaved by global
/// index, and the summary (counts, fractions, quartiles, the `[expect]` gate) rebuilt
/// from the rows, which read back bit for bit.
pub fn merge_sample(set: &ShardSet, out: OutputDir) -> Result<SampleSummary, Error> {
    let grasps: u64 = set.param("grasps")?;
    let seed: u64 = set.param("seed")?;
    let verdicts_only: bool = set.param("verdicts_only")?;
    let half: String = set.param("half_angle_deg")?;
    let friction = half
        .parse::<f64>()
        .ok()
        .and_then(|d| Friction::from_half_angle_deg(d).ok())
        .ok_or_else(|| refuse(format!("the run's half-angle {half:?} is damaged")))?;
    let mut readers = Vec::new();
    for k in 0..set.dirs.len() {
        let p = set.data_file(k, SAMPLE_CSV)?;
        let f = File::open(&p).map_err(|e| Error::io(&p, e))?;
        readers.push((
            p.display().to_string(),
            csv::Reader::from_reader(BufReader::new(f)),
        ));
    }
    let target = out.path(SAMPLE_CSV);
    let io = |e: csv::Error| Error::io(&target, e.into());
    let mut w = csv::Writer::from_path(&target).map_err(io)?;
    // A run with p_fc has its three columns last; rows are copied as they are.
    let robust = set
        .identity
        .params
        .get(crate::campaign::sample::ROBUSTNESS_KEY)
        .is_some();
    w.write_record(sample_columns_with(verdicts_only, robust))
        .map_err(io)?;
    let (mut tally, mut collector) = (Tally::default(), MeasureCollector::default());
    let mut row = csv::StringRecord::new();
    let base = crate::input::framed_grasp_columns().len();
    for i in 0..grasps {
        let (file, r) = &mut readers[(i % set.count) as usize];
        let line = r.position().line() + 1;
        let bad = |what: &str| Error::Line {
            file: file.clone(),
            line,
            problem: what.to_string(),
        };
        if !r
            .read_record(&mut row)
            .map_err(|e| crate::input::bounded::csv_error(file, &e))?
        {
            return Err(bad("fewer rows than the shard's grasps"));
        }
        let field = |k: usize| row.get(base + k).unwrap_or("");
        let verdict = |k: usize| {
            field(k)
                .parse::<Verdict>()
                .map_err(|_| bad("not a verdict"))
        };
        let num = |k: usize| field(k).parse::<f64>().map_err(|_| bad("not a number"));
        let e = Evaluation {
            paper: verdict(0)?,
            wrench: verdict(1)?,
            wrench_margin: if verdicts_only { 0.0 } else { num(2)? },
        };
        tally.add(&e);
        if !verdicts_only {
            let m = Measures {
                measure_deg: num(3)?,
                epsilon: num(4)?,
                epsilon_linf: num(5)?,
                critical_half_angle_deg: num(6)?,
            };
            collector.add(
                &m,
                e.paper == Verdict::ForceClosure,
                e.wrench == Verdict::ForceClosure,
            );
        }
        w.write_record(&row).map_err(io)?;
    }
    for (file, r) in &mut readers {
        if r.read_record(&mut row)
            .map_err(|e| crate::input::bounded::csv_error(file, &e))?
        {
            return Err(Error::Line {
                file: file.clone(),
                line: r.position().line(),
                problem: "more rows than the shard's grasps".into(),
            });
        }
    }
    w.flush().map_err(|e| Error::io(&target, e))?;
    drop(w);
    let sc = &set.scenario;
    let mut summary = SampleSummary::new(
        &sc.name,
        seed,
        friction,
        &tally,
        &sc.torque,
        (!verdicts_only).then(|| collector.finish()),
    );
    summary.expect = check_expect(&sc.expect, &summary);
    crate::campaign::sample::finish_sample_dir(
        &out.path(""),
        &set.identity,
        set.source.as_bytes(),
        &summary,
        grasps,
    )?;
    out.commit(&[
        SAMPLE_CSV,
        crate::campaign::sample::SAMPLE_SUMMARY,
        crate::output::journal::JOURNAL_DIR,
    ])?;
    Ok(summary)
}
