//! The output directory of `validate`: `grasps.csv`, `trials.csv` and
//! `disagreements/*.toml`, written batch by batch through a [`Journal`], so that a killed
//! run can be resumed (`--resume`) to exactly the bytes of an uninterrupted one.

use std::fs;
use std::path::Path;

use super::{GraspRecord, SummaryEntry, ValidateConfig};
use crate::output::journal::{Journal, Mode, RunIdentity};
use crate::{input::Scenario, Error};

/// The result files, in the output directory.
const FILES: [&str; 2] = ["grasps.csv", "trials.csv"];

/// The file of the region corners (`--regions`), in the output directory.
pub const REGIONS_CSV: &str = "regions.csv";

/// The directory of the disagreement scenarios, in the output directory.
const DISAGREEMENTS: &str = "disagreements";

/// The output directory of a `validate` run (see the module docs and
/// [`crate::output::journal`]): rows are appended as grasps finish, in grasp order, and made
/// durable by `ValidateOutput::commit` after each batch; each disagreement file
/// appears whole (written atomically).
pub struct ValidateOutput {
    journal: Journal,
    files: Vec<&'static str>,
    disagreements: u64,
    row: Vec<u8>,
}

impl ValidateOutput {
    /// Drops the journal's records file when the run finishes (see
    /// [`Journal::drop_records_at_finish`]): a finished run that cannot be resumed or
    /// merged, without its largest file.
    pub fn drop_journal_at_finish(&mut self) {
        self.journal.drop_records_at_finish();
    }

    /// Writes no journal records at all (see [`Journal::skip_records`]): for a merge,
    /// written in one go into a staging directory.
    pub fn skip_journal(&mut self) {
        self.journal.skip_records();
    }

    /// Opens `dir` for the run `identity`, keeping a copy of the scenario's `source` in
    /// the journal (for `merge`): [`Mode::Fresh`] starts it (creating `dir` if
    /// absent; an existing directory holding no run keeps its other files),
    /// [`Mode::Force`] replaces the validate run there (its `grasps.csv`, `trials.csv`
    /// and `disagreements/`), [`Mode::Resume`] continues the run left there.
    ///
    /// A run whose identity has `"regions": true` (`--regions`) also writes
    /// [`REGIONS_CSV`]; any other removes one left by a replaced run.
    ///
    /// Edge cases: see [`Journal::open`]; on resume, disagreement files of the batch
    /// that was being written when the run stopped are removed.
    pub fn open(
        dir: &Path,
        identity: &RunIdentity,
        source: &[u8],
        mode: Mode,
    ) -> Result<Self, Error> {
        let regions = identity.params.get("regions") == Some(&serde_json::Value::Bool(true));
        let mut files = FILES.to_vec();
        if regions {
            files.push(REGIONS_CSV);
        }
        let mut journal = Journal::open(dir, identity, &files, mode)?;
        let stale = dir.join(REGIONS_CSV);
        if !regions && mode != Mode::Resume && stale.is_file() {
            fs::remove_file(&stale).map_err(|e| Error::io(&stale, e))?;
        }
        journal.save_scenario(source)?;
        let ddir = dir.join(DISAGREEMENTS);
        // A fresh run, or a resumed one that had committed nothing (not even its
        // headers), starts from nothing.
        let mut out = if journal.started() {
            if ddir.is_dir() {
                fs::remove_dir_all(&ddir).map_err(|e| Error::io(&ddir, e))?;
            }
            fs::create_dir_all(&ddir).map_err(|e| Error::io(&ddir, e))?;
            let mut out = Self {
                journal,
                files,
                disagreements: 0,
                row: Vec::new(),
            };
            out.write_row(0, &crate::output::columns::grasp_csv_columns())?;
            out.write_row(1, &super::TRIAL_COLUMNS)?;
            if regions {
                out.write_row(2, &super::REGION_CORNER_COLUMNS)?;
            }
            out
        } else {
            let n = journal.extra()["disagreements"].as_u64().unwrap_or(0);
            fs::create_dir_all(&ddir).map_err(|e| Error::io(&ddir, e))?;
            prune_disagreements(&ddir, n)?;
            Self {
                journal,
                files,
                disagreements: n,
                row: Vec::new(),
            }
        };
        if out.journal.units_done() == 0 {
            out.commit(0)?;
        }
        Ok(out)
    }

    /// Grasps already committed (where a resumed run continues).
    pub fn grasps_done(&self) -> u64 {
        self.journal.units_done()
    }

    /// The summary contributions of the committed grasps, in order.
    pub(super) fn entries(&self) -> Result<Vec<SummaryEntry>, Error> {
        self.journal.records()
    }

    fn write_row<S: AsRef<[u8]>>(&mut self, file: usize, row: &[S]) -> Result<(), Error> {
        let name = self.files[file];
        self.row.clear();
        {
            let mut w = csv::Writer::from_writer(&mut self.row);
            w.write_record(row).map_err(|e| Error::io(name, e.into()))?;
            w.flush().map_err(|e| Error::io(name, e))?;
        }
        let bytes = std::mem::take(&mut self.row);
        let r = self.journal.writer(name)?.write_all(&bytes);
        self.row = bytes;
        r.map_err(|e| Error::io(self.journal.dir().join(name), e))
    }

    /// Whether the run writes [`REGIONS_CSV`].
    pub(crate) fn has_regions(&self) -> bool {
        self.files.len() > FILES.len()
    }

    /// Appends a row read back from another run (`merge`), to `grasps.csv` (`file` 0),
    /// `trials.csv` (1) or `regions.csv` (2, with `--regions`).
    pub(crate) fn copy_row(&mut self, file: usize, row: &csv::ByteRecord) -> Result<(), Error> {
        let fields: Vec<&[u8]> = row.iter().collect();
        self.write_row(file, &fields)
    }

    /// Appends a journal record line read back from another run (`merge`).
    pub(crate) fn copy_entry(&mut self, line: &str) -> Result<(), Error> {
        let name = format!(
            "{}/{}",
            crate::output::journal::JOURNAL_DIR,
            crate::output::journal::RECORDS_FILE
        );
        let path = self.journal.dir().join(&name);
        let w = self.journal.writer(&name)?;
        w.write_all(line.as_bytes())
            .and_then(|_| w.write_all(b"\n"))
            .map_err(|e| Error::io(path, e))
    }

    /// Copies the `from`-th disagreement files of grasp `id` from the run directory
    /// `dir` as the next ones of this run (`merge` renumbers them in global order).
    pub(crate) fn copy_disagreement(
        &mut self,
        dir: &Path,
        from: u64,
        id: &str,
    ) -> Result<(), Error> {
        let (src, dst) = (
            dir.join(DISAGREEMENTS),
            self.journal.dir().join(DISAGREEMENTS),
        );
        let old = disagreement_file_name(from, id);
        let new = disagreement_file_name(self.disagreements, id);
        for (a, b) in [
            (old.clone(), new.clone()),
            (old.replace(".toml", ".svg"), new.replace(".toml", ".svg")),
        ] {
            let p = src.join(&a);
            let bytes = fs::read(&p).map_err(|e| Error::io(&p, e))?;
            debug_assert!(dst.ends_with(DISAGREEMENTS));
            self.journal
                .write_side(&format!("{DISAGREEMENTS}/{b}"), &bytes)?;
        }
        self.disagreements += 1;
        Ok(())
    }

    pub(super) fn grasp_row(&mut self, row: &[String]) -> Result<(), Error> {
        self.write_row(0, row)
    }

    pub(super) fn trial_row(&mut self, row: &[String]) -> Result<(), Error> {
        self.write_row(1, row)
    }

    pub(super) fn corner_row(&mut self, row: &[String]) -> Result<(), Error> {
        self.write_row(2, row)
    }

    pub(super) fn entry(&mut self, e: &SummaryEntry) -> Result<(), Error> {
        self.journal.record(e)
    }

    /// Writes the replayable scenario of a disagreeing grasp and, beside it, its picture
    /// (`NNNNNN-id.toml` and `NNNNNN-id.svg`).
    pub(super) fn add_disagreement(
        &mut self,
        r: &GraspRecord,
        scenario: &Scenario,
        config: &ValidateConfig,
    ) -> Result<(), Error> {
        let name = disagreement_file_name(self.disagreements, &r.id);
        self.journal.write_side(
            &format!("{DISAGREEMENTS}/{name}"),
            super::disagreement_scenario(r, scenario, config).as_bytes(),
        )?;
        self.journal.write_side(
            &format!("{DISAGREEMENTS}/{}", name.replace(".toml", ".svg")),
            disagreement_picture(r, scenario, config)?.as_bytes(),
        )?;
        self.disagreements += 1;
        Ok(())
    }

    /// How many disagreement files were written.
    pub fn disagreement_count(&self) -> u64 {
        self.disagreements
    }

    /// Makes the rows of the first `grasps_done` grasps durable.
    pub(crate) fn commit(&mut self, grasps_done: u64) -> Result<(), Error> {
        let extra = serde_json::json!({ "disagreements": self.disagreements });
        self.journal.commit(grasps_done, extra)
    }

    /// The last commit: the run is complete.
    pub fn finish(self, grasps_done: u64) -> Result<(), Error> {
        let extra = serde_json::json!({ "disagreements": self.disagreements });
        self.journal.finish(grasps_done, extra)
    }
}

/// Removes disagreement files numbered `keep` or more (written by a batch that was never
/// committed) and stray temporary files.
fn prune_disagreements(dir: &Path, keep: u64) -> Result<(), Error> {
    for entry in fs::read_dir(dir).map_err(|e| Error::io(dir, e))? {
        let entry = entry.map_err(|e| Error::io(dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let index = name.get(..6).and_then(|n| n.parse::<u64>().ok());
        let stale = match index {
            Some(i) => i >= keep,
            None => name.starts_with(".trigrasp-"),
        };
        if stale {
            let p = entry.path();
            fs::remove_file(&p).map_err(|e| Error::io(&p, e))?;
        }
    }
    Ok(())
}

/// The picture of a disagreeing grasp, as `trigrasp render` draws it.
fn disagreement_picture(
    r: &GraspRecord,
    scenario: &Scenario,
    config: &ValidateConfig,
) -> Result<String, Error> {
    let title = format!(
        "{}, grasp {}: {} disagree with the simulation ({})",
        scenario.name,
        r.id,
        r.disagreement(config),
        r.outcome().as_str()
    );
    let picture = crate::picture::GraspPicture::new(
        &title,
        &r.grasp,
        Some(&scenario.polygon),
        &scenario.torque,
    );
    crate::picture::render_svg(&picture, &crate::picture::RenderConfig::default())
}

/// The file name of the `n`-th disagreement: `NNNNNN-<id>.toml`, the id reduced to
/// `[A-Za-z0-9_-]` (anything else becomes `_`) and at most 64 characters, so that the
/// file always stays inside `disagreements/` and names never collide.
///
/// ```
/// assert_eq!(trigrasp::campaign::validate::disagreement_file_name(3, "../etc/passwd"), "000003-___etc_passwd.toml");
/// ```
pub fn disagreement_file_name(n: u64, id: &str) -> String {
    let clean: String = id
        .chars()
        .take(64)
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{n:06}-{clean}.toml")
}
