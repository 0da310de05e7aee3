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

/// The directory of the disagreement scenarios, in the output directory.
const DISAGREEMENTS: &str = "disagreements";

/// The output directory of a `validate` run (see the module docs and
/// [`crate::output::journal`]): rows are appended as grasps finish, in grasp order, and made
/// durable by `ValidateOutput::commit` after each batch; each disagreement file
/// appears whole (written atomically).
pub struct ValidateOutput {
    journal: Journal,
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
    /// Edge cases: see [`Journal::open`]; on resume, disagreement files of the batch
    /// that was being written when the run stopped are removed.
    pub fn open(
        dir: &Path,
        identity: &RunIdentity,
        source: &[u8],
        mode: Mode,
    ) -> Result<Self, Error> {
        let mut journal = Journal::open(dir, identity, &FILES, mode)?;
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
                disagreements: 0,
                row: Vec::new(),
            };
            out.write_row(0, &crate::output::columns::grasp_csv_columns())?;
            out.write_row(1, &super::TRIAL_COLUMNS)?;
            out
        } else {
            let n = journal.extra()["disagreements"].as_u64().unwrap_or(0);
            fs::create_dir_all(&ddir).map_err(|e| Error::io(&ddir, e))?;
            prune_disagreements(&ddir, n)?;
            Self {
                journal,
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
        self.row.clear();
        {
            let mut w = csv::Writer::from_writer(&mut self.row);
            w.write_record(row)
                .map_err(|e| Error::io(FILES[file], e.into()))?;
            w.flush().map_err(|e| Error::io(FILES[file], e))?;
        }
        let bytes = std::mem::take(&mut self.row);
        let r = self.journal.writer(FILES[file])?.write_all(&bytes);
        self.row = bytes;
        r.map_err(|e| Error::io(self.journal.dir().join(FILES[file]), e))
    }

    /// Appends a row read back from another run (`merge`), to `grasps.csv` (`file` 0)
    /// or `trials.csv` (1).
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
            disagreement_scenario(r, scenario, config).as_bytes(),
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

/// A replayable scenario for one disagreeing grasp: the object, friction, seed, the
/// physics and the grasp itself, headed by comments saying what disagreed and how to
/// replay it (`trigrasp validate FILE --wrenches K` gives the same wrenches: they depend
/// on the seed and the grasp id only).
pub fn disagreement_scenario(
    r: &GraspRecord,
    scenario: &Scenario,
    config: &ValidateConfig,
) -> String {
    let mut s = String::new();
    s += &format!(
        "# Disagreement found by `trigrasp validate` on scenario {:?}, grasp {:?}.\n",
        scenario.name, r.id
    );
    s += &format!(
        "# paper: {}, wrench: {}, sim_margin {}; simulation: {}.\n",
        r.evaluation.paper,
        r.evaluation.wrench,
        r.margin,
        r.outcome().as_str(),
    );
    let load = config.sim.load_ratio * r.sim.force_limit;
    for (k, p) in r.capacity_disagreements(config) {
        let (w, (o, m)) = (&r.wrenches[k], &r.sim.trials[k]);
        let f = &m.forces;
        s += &format!(
            "# trial {k} ({}): direction ({}, {}, {}), load {} = {} x capacity {} (band {}): predicted {}, but {} ({}). Final state: displacement {}, rotation {} rad, {} steps, finger normal forces {}, {}, {} (limit {}).\n",
            w.kind.as_str(),
            w.dir.x,
            w.dir.y,
            w.dir.z,
            load,
            if w.capacity > 0.0 { load / w.capacity } else { f64::INFINITY },
            w.capacity,
            config.band,
            p.as_str(),
            o.as_str(),
            match p {
                super::Prediction::Hold => "hold_slipped: it slipped below the capacity",
                _ => "slip_held: it held above the capacity",
            },
            m.displacement,
            m.rotation,
            m.steps,
            f[0].normal,
            f[1].normal,
            f[2].normal,
            r.sim.force_limit
        );
    }
    s += &format!(
        "# Replay: trigrasp validate THIS_FILE --wrenches {}\n",
        config.wrenches
    );
    s += &format!(
        "name = {}\n",
        toml_str(&format!("{}-{}", scenario.name, r.id))
    );
    s += "\n[object]\nvertices = [";
    let v: Vec<String> = scenario
        .polygon
        .vertices()
        .iter()
        .map(|p| format!("[{:?}, {:?}]", p.x, p.y))
        .collect();
    s += &v.join(", ");
    s += "]\n\n[friction]\n";
    s += &format!(
        "half_angle_deg = {:?}\n",
        scenario.friction.half_angle_deg()
    );
    s += &format!("\n[sampling]\nseed = {}\n", config.seed);
    s += "\n[simulation]\n";
    s += &toml::to_string(&config.sim).unwrap_or_default();
    s += "\n[[grasps]]\n";
    s += &format!("id = {}\n", toml_str(&r.id));
    let c: Vec<String> = r
        .grasp
        .contacts
        .iter()
        .map(|c| format!("[{:?}, {:?}]", c.point.x, c.point.y))
        .collect();
    s += &format!("contacts = [{}]\n", c.join(", "));
    s
}

/// A TOML basic string.
fn toml_str(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out += "\\\"",
            '\\' => out += "\\\\",
            c if c.is_control() => out += &format!("\\u{:04X}", c as u32),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
