//! Merging `validate` shards.

use std::fs::File;
use std::io::BufReader;
use std::time::Instant;

use super::ShardSet;
use crate::output::journal::Mode;
use crate::sim::SimConfig;
use crate::{
    campaign::validate::validate_total, campaign::validate::SummaryEntry,
    campaign::validate::ValidateConfig, campaign::validate::ValidateOutput,
    campaign::validate::ValidateSummary, campaign::validate::REGIONS_CSV, output::OutputDir, Error,
};

/// One shard's `grasps.csv` or `trials.csv`, read row by row.
struct Rows {
    file: String,
    reader: csv::Reader<BufReader<File>>,
    row: csv::ByteRecord,
}

impl Rows {
    fn open(set: &ShardSet, k: usize, name: &str) -> Result<Self, Error> {
        let path = set.data_file(k, name)?;
        let f = File::open(&path).map_err(|e| Error::io(&path, e))?;
        Ok(Self {
            file: path.display().to_string(),
            reader: csv::Reader::from_reader(BufReader::new(f)),
            row: csv::ByteRecord::new(),
        })
    }

    fn next(&mut self) -> Result<&csv::ByteRecord, Error> {
        match self.reader.read_byte_record(&mut self.row) {
            Ok(true) => Ok(&self.row),
            Ok(false) => Err(Error::Line {
                file: self.file.clone(),
                line: self.reader.position().line(),
                problem: "fewer rows than the journal records".into(),
            }),
            Err(e) => Err(crate::input::bounded::csv_error(&self.file, &e)),
        }
    }

    fn end(mut self) -> Result<(), Error> {
        match self.reader.read_byte_record(&mut self.row) {
            Ok(false) => Ok(()),
            Ok(true) => Err(Error::Line {
                file: self.file.clone(),
                line: self.reader.position().line(),
                problem: "more rows than the journal records".into(),
            }),
            Err(e) => Err(crate::input::bounded::csv_error(&self.file, &e)),
        }
    }
}

/// Merges the shards of a validation into `out`: `grasps.csv`, `trials.csv` and the
/// journal records interleaved by global index, the disagreement files renumbered in
/// global order, and the summary rebuilt from the records as the unsharded run builds it.
pub fn merge_validate(
    set: &ShardSet,
    out: OutputDir,
    keep_journal: bool,
) -> Result<ValidateSummary, Error> {
    let started = Instant::now();
    let config = ValidateConfig {
        grasps: set.param("grasps")?,
        wrenches: set.param("wrenches")?,
        seed: set.param("seed")?,
        sim: set.param::<SimConfig>("simulation")?,
        band: set.param("band")?,
        slide: set.param("slide")?,
        shard: crate::output::Shard::WHOLE,
        regions: set.param::<Option<bool>>("regions")?.unwrap_or(false),
    };
    let total = validate_total(&set.scenario, &config);
    let target = out.path("");
    let mut merged =
        ValidateOutput::open(&target, &set.identity, set.source.as_bytes(), Mode::Fresh)?;
    if !keep_journal {
        merged.skip_journal();
    }
    let mut records = set.records()?;
    let n = set.dirs.len();
    let mut grasps = (0..n)
        .map(|k| Rows::open(set, k, "grasps.csv"))
        .collect::<Result<Vec<_>, _>>()?;
    let mut trials = (0..n)
        .map(|k| Rows::open(set, k, "trials.csv"))
        .collect::<Result<Vec<_>, _>>()?;
    let mut corners = if config.regions {
        (0..n)
            .map(|k| Rows::open(set, k, REGIONS_CSV).map(Some))
            .collect::<Result<Vec<_>, _>>()?
    } else {
        (0..n).map(|_| None).collect()
    };
    let mut found = vec![0u64; n];
    let mut summary = ValidateSummary::new(&set.scenario, &config);
    for i in 0..total {
        let k = (i % set.count) as usize;
        let (entry, line): (SummaryEntry, String) = records[k].next_record()?;
        let row = grasps[k].next()?;
        let id = String::from_utf8_lossy(row.get(0).unwrap_or_default()).into_owned();
        merged.copy_row(0, row)?;
        for _ in 0..entry.wrenches {
            merged.copy_row(1, trials[k].next()?)?;
        }
        let rows = entry.regions.map_or(0, |c| c.corners);
        match corners[k].as_mut() {
            Some(c) => {
                for _ in 0..rows {
                    merged.copy_row(2, c.next()?)?;
                }
            }
            None if rows > 0 => {
                return Err(super::refuse(format!(
                    "{}: a journal record has region corners, the run has none",
                    set.dirs[k].display()
                )))
            }
            None => {}
        }
        merged.copy_entry(&line)?;
        if entry.has_disagreement_file() {
            merged.copy_disagreement(&set.dirs[k], found[k], &id)?;
            found[k] += 1;
        }
        summary.add_entry(&entry);
    }
    for (((r, g), t), c) in records.into_iter().zip(grasps).zip(trials).zip(corners) {
        r.end()?;
        g.end()?;
        t.end()?;
        if let Some(c) = c {
            c.end()?;
        }
    }
    summary.disagreement_files = merged.disagreement_count();
    merged.finish(total)?;
    summary.finish(started.elapsed().as_secs_f64());
    summary.expect =
        crate::campaign::validate::check_validate_expect(&set.scenario.expect, &summary);
    let mut entries = vec![
        "grasps.csv",
        "trials.csv",
        "disagreements",
        crate::output::journal::JOURNAL_DIR,
    ];
    if config.regions {
        entries.push(REGIONS_CSV);
    }
    out.commit(&entries)?;
    Ok(summary)
}
