//! `trigrasp merge`: shard outputs combined into exactly the results one unsharded run writes
//! (`sample`'s directory form, `validate`, `sweep`).
//!
//! ```text
//! 1. every DIR holds a finished run (its journal manifest says complete), and every
//!    data file its manifest lists has the recorded length and BLAKE3 checksum (an
//!    edited verdict, a cut shard, an edited journal record are refused)
//! 2. they are one run: same version, command and parameters once the shard is removed
//!    (scenario hash, seed, counts, physics…); their shard counts agree; their shard
//!    indices are exactly 0..N, each once
//! 3. the rows and journal records are interleaved by global index (grasp i is the
//!    (i div N)-th of shard i mod N), and everything derived (summaries, quantiles,
//!    critical.csv, charts, disagreement numbering) is recomputed by the code paths of
//!    the unsharded run, from the same records
//! 4. all of it goes to a temporary directory beside --output, renamed into place;
//!    the merged run's own journal records only with keep_journal (otherwise the
//!    shards keep theirs and the merged run is final: neither resumable nor mergeable)
//! ```
//!
//! Any refusal is an [`Error`] naming the shards ([`Setting::MergedShards`]), or
//! [`Error::UnfinishedShard`], [`Error::OutputIsShard`] (exit code 2), and writes nothing.

mod sample;
mod sweep;
mod validate;

use std::fs::File;
use std::io::{BufRead, BufReader, Lines};
use std::path::{Path, PathBuf};

use crate::output::journal::{
    fnv1a64, Manifest, Mode, RunIdentity, JOURNAL_DIR, MANIFEST_FORMAT, RECORDS_FILE, SCENARIO_FILE,
};
use crate::{
    input::Scenario, input::MAX_SCENARIO_BYTES, output::OutputDir, output::Shard, Error, Setting,
};

pub use sample::merge_sample;
pub use sweep::merge_sweep;
pub use validate::merge_validate;

/// A set of shard directories, checked to be one whole run.
///
/// ```
/// let err = trigrasp::output::ShardSet::open(&[]).unwrap_err();
/// assert!(err.to_string().contains("no shard"));
/// ```
#[derive(Debug)]
pub struct ShardSet {
    /// The shard directories, by shard index.
    pub dirs: Vec<PathBuf>,
    /// The identity of the unsharded run they make up.
    pub identity: RunIdentity,
    /// The shard count N.
    pub count: u64,
    /// The scenario file's bytes (the copy kept in the journals).
    pub source: String,
    /// The scenario.
    pub scenario: Scenario,
    /// The data files each shard's manifest lists (checked), by shard index.
    files: Vec<std::collections::BTreeMap<String, crate::output::FileSum>>,
}

fn refuse(problem: String) -> Error {
    Error::usage(Setting::MergedShards, problem)
}

/// The shard of an identity, and the identity without it.
fn split_shard(identity: &RunIdentity, dir: &Path) -> Result<(Shard, RunIdentity), Error> {
    let mut whole = identity.clone();
    let shard = match whole.params.as_object_mut().and_then(|m| m.remove("shard")) {
        None => Shard::WHOLE,
        Some(v) => {
            let s: Shard = serde_json::from_value(v).map_err(|e| {
                refuse(format!(
                    "{}: damaged shard in the manifest ({e})",
                    dir.display()
                ))
            })?;
            Shard::new(s.index, s.count, Setting::MergedShards)?
        }
    };
    Ok((shard, whole))
}

impl ShardSet {
    /// Reads and checks the shard directories (any order).
    ///
    /// Edge cases: no directory, a directory without a run, a shard of another journal
    /// format ([`MANIFEST_FORMAT`]), an unfinished shard, shards
    /// of different runs (scenario, seed, parameters, version), different shard counts,
    /// a shard given twice, a missing shard, or a scenario copy that does not match its
    /// hash are each refused with a one-line error ([`Error::Usage`] naming
    /// [`Setting::MergedShards`], [`Error::UnfinishedShard`]).
    pub fn open(dirs: &[PathBuf]) -> Result<Self, Error> {
        if dirs.is_empty() {
            return Err(refuse("no shard directories given".into()));
        }
        let mut shards: Vec<(Shard, PathBuf, Manifest)> = Vec::new();
        let mut first: Option<(RunIdentity, PathBuf)> = None;
        for dir in dirs {
            let m = Manifest::read(dir)?.ok_or_else(|| {
                refuse(format!(
                    "{} holds no trigrasp run (no {JOURNAL_DIR}/manifest.json)",
                    dir.display()
                ))
            })?;
            if m.format != MANIFEST_FORMAT {
                return Err(refuse(format!(
                    "{} was written in journal format {}, this trigrasp writes {}: merge it \
                     with the trigrasp that wrote it",
                    dir.display(),
                    m.format,
                    MANIFEST_FORMAT
                )));
            }
            if m.journal_dropped {
                return Err(refuse(format!(
                    "{} is a finished {} run whose journal was dropped: it cannot be merged \
                     (a shard keeps its journal until merged)",
                    dir.display(),
                    m.identity.command
                )));
            }
            if !m.complete {
                return Err(Error::UnfinishedShard {
                    dir: dir.clone(),
                    command: m.identity.command,
                    units_done: m.units_done,
                });
            }
            let (shard, whole) = split_shard(&m.identity, dir)?;
            match &first {
                None => first = Some((whole, dir.clone())),
                Some((id, d)) if *id != whole => {
                    return Err(refuse(format!(
                        "{} and {} are shards of different runs ({} differs)",
                        d.display(),
                        dir.display(),
                        id.difference(&whole)
                    )))
                }
                Some(_) => {}
            }
            for (name, sum) in &m.files {
                crate::output::checksum::verify(&dir.join(name), sum, true, Setting::MergedShards)?;
            }
            if let Some((s, d, _)) = shards.iter().find(|(s, _, _)| s.count != shard.count) {
                return Err(refuse(format!(
                    "{} is shard {s} but {} is shard {shard}: the shard counts differ",
                    d.display(),
                    dir.display()
                )));
            }
            if let Some((_, d, _)) = shards.iter().find(|(s, _, _)| s.index == shard.index) {
                return Err(refuse(format!(
                    "shard {shard} is given twice ({} and {})",
                    d.display(),
                    dir.display()
                )));
            }
            shards.push((shard, dir.clone(), m));
        }
        let count = shards[0].0.count;
        let missing: Vec<String> = (0..count)
            .filter(|k| !shards.iter().any(|(s, _, _)| s.index == *k))
            .map(|k| format!("{k}/{count}"))
            .collect();
        if !missing.is_empty() {
            return Err(refuse(format!(
                "shard{} {} missing ({} of {count} given)",
                if missing.len() > 1 { "s" } else { "" },
                missing.join(", "),
                shards.len()
            )));
        }
        shards.sort_by_key(|(s, _, _)| s.index);
        let (identity, _) = first.ok_or_else(|| refuse("no shard directories given".into()))?;
        let (dirs, files): (Vec<PathBuf>, Vec<_>) =
            shards.into_iter().map(|(_, d, m)| (d, m.files)).unzip();
        let path = dirs[0].join(JOURNAL_DIR).join(SCENARIO_FILE);
        let source = crate::output::io::read_bounded(&path, MAX_SCENARIO_BYTES)?;
        let hash = format!("{:016x}", fnv1a64(source.as_bytes()));
        if identity
            .params
            .get("scenario_fnv1a64")
            .and_then(|v| v.as_str())
            != Some(hash.as_str())
        {
            return Err(refuse(format!(
                "{} does not match the scenario hash of the run",
                path.display()
            )));
        }
        let scenario = Scenario::parse(&source, &path.display().to_string())?;
        Ok(Self {
            dirs,
            identity,
            count,
            source,
            scenario,
            files,
        })
    }

    /// The shard `k` (`k < count`).
    pub fn shard(&self, k: u64) -> Shard {
        Shard {
            index: k,
            count: self.count,
        }
    }

    /// A parameter of the run, deserialized (a missing or damaged one is refused).
    pub(crate) fn param<T: serde::de::DeserializeOwned>(&self, key: &str) -> Result<T, Error> {
        let v = self.identity.params.get(key).cloned().unwrap_or_default();
        serde_json::from_value(v)
            .map_err(|e| refuse(format!("the run's parameter {key} is damaged ({e})")))
    }

    /// The path of the data file `name` of shard `k`, which its manifest must list
    /// (so that [`ShardSet::open`] checked it).
    pub(crate) fn data_file(&self, k: usize, name: &str) -> Result<PathBuf, Error> {
        if !self.files[k].contains_key(name) {
            return Err(refuse(format!(
                "{}: its manifest lists no {name} (no checksum to check it by)",
                self.dirs[k].display()
            )));
        }
        Ok(self.dirs[k].join(name))
    }

    /// The journal records of every shard, each read line by line in order.
    pub(crate) fn records(&self) -> Result<Vec<RecordLines>, Error> {
        let name = format!("{JOURNAL_DIR}/{RECORDS_FILE}");
        (0..self.dirs.len())
            .map(|k| RecordLines::open(&self.data_file(k, &name)?))
            .collect()
    }
}

/// The lines of one shard's journal records.
pub(crate) struct RecordLines {
    path: PathBuf,
    lines: Lines<BufReader<File>>,
    line: u64,
}

impl RecordLines {
    fn open(path: &Path) -> Result<Self, Error> {
        let path = path.to_path_buf();
        let f = File::open(&path).map_err(|e| Error::io(&path, e))?;
        Ok(Self {
            path,
            lines: BufReader::new(f).lines(),
            line: 0,
        })
    }

    /// The next line; running out early is an error (a damaged shard).
    pub(crate) fn next_line(&mut self) -> Result<String, Error> {
        self.line += 1;
        match self.lines.next() {
            Some(l) => l.map_err(|e| Error::io(&self.path, e)),
            None => Err(self.damaged("fewer records than the run's units")),
        }
    }

    /// The next record, parsed, with its line.
    pub(crate) fn next_record<T: serde::de::DeserializeOwned>(
        &mut self,
    ) -> Result<(T, String), Error> {
        let line = self.next_line()?;
        let v = serde_json::from_str(&line)
            .map_err(|e| self.damaged(&format!("damaged record ({e})")))?;
        Ok((v, line))
    }

    /// Checks that every record was used.
    pub(crate) fn end(mut self) -> Result<(), Error> {
        match self.lines.next() {
            None => Ok(()),
            Some(_) => Err(self.damaged("more records than the run's units")),
        }
    }

    /// An error found in the record just read (its problem), placed at this file and
    /// line instead of wherever it was reported.
    pub(crate) fn here(&self, e: Error) -> Error {
        match e {
            Error::Line { problem, .. } | Error::Field { problem, .. } => self.damaged(&problem),
            e => e,
        }
    }

    pub(crate) fn damaged(&self, problem: &str) -> Error {
        Error::Line {
            file: self.path.display().to_string(),
            line: self.line,
            problem: problem.to_string(),
        }
    }
}

/// What `merge` produced: the command merged and its summary (as printed by the
/// unsharded run).
#[derive(Debug)]
pub enum Merged {
    /// A `sample` run.
    Sample(Box<crate::campaign::sample::SampleSummary>),
    /// A `validate` run.
    Validate(Box<crate::campaign::validate::ValidateSummary>),
    /// A `sweep` run.
    Sweep(Box<crate::campaign::sweep::SweepReport>),
}

/// Merges the shard directories `dirs` into `output` (see the module docs): dispatches on
/// the command that wrote them.
///
/// ```
/// let d = tempfile::tempdir()?;
/// let out = d.path().join("out");
/// let err = trigrasp::output::merge(&[d.path().to_path_buf()], &out, Mode::Fresh, false).unwrap_err();
/// assert!(err.to_string().contains("holds no trigrasp run"));
/// # use trigrasp::output::journal::Mode;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// `mode` is [`Mode::Fresh`], or [`Mode::Force`] to replace a merged run already in
/// `output` (see [`crate::output::journal::claim`], which refuses the rest). Without
/// `keep_journal` the merged `sweep` or `validate` run has no records file (the shards
/// hold them; see [`crate::output::journal::Journal::drop_records_at_finish`]): its results are
/// the unsharded run's, byte for byte, but it can be neither resumed nor merged again.
/// With it, the merged directory is the unsharded run's whole, journal included.
pub fn merge(
    dirs: &[PathBuf],
    output: &Path,
    mode: Mode,
    keep_journal: bool,
) -> Result<Merged, Error> {
    let set = ShardSet::open(dirs)?;
    if dirs.iter().any(|d| same_path(d, output)) {
        return Err(Error::OutputIsShard {
            dir: output.to_path_buf(),
        });
    }
    let out = OutputDir::create(output, &set.identity.command, mode)?;
    match set.identity.command.as_str() {
        "sample" => merge_sample(&set, out).map(|s| Merged::Sample(Box::new(s))),
        "sweep" => merge_sweep(&set, out, keep_journal).map(|r| Merged::Sweep(Box::new(r))),
        "validate" => {
            merge_validate(&set, out, keep_journal).map(|s| Merged::Validate(Box::new(s)))
        }
        other => Err(refuse(format!("cannot merge {other} runs"))),
    }
}

fn same_path(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}
