//! An open run directory: result files appended batch by batch, records, commits,
//! the finish.

use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::output::checksum::{FileSum, SummedFile};
use crate::output::temp::remove_stray_temps;
use crate::{Error, Setting};

use super::claim::{no_run_to_resume, Mode};
use super::identity::RunIdentity;
use super::lock::{open_run_dir, RunLock};
use super::manifest::{write_file_atomic, write_manifest, Manifest};
use super::{JOURNAL_DIR, MANIFEST_FORMAT, RECORDS_FILE, SCENARIO_FILE};

/// An open run directory (see the module docs).
pub struct Journal {
    dir: PathBuf,
    manifest: Manifest,
    writers: Vec<(String, BufWriter<SummedFile>)>,
    started: bool,
    keep_records: bool,
    write_records: bool,
    _lock: RunLock,
}

impl Journal {
    /// Opens the run directory `dir` for a run of `identity` writing the result files
    /// `files` (relative paths, directly in `dir`).
    ///
    /// The directory's [`RunLock`] is taken first and held until the journal is dropped
    /// (after [`Journal::finish`]): a second writer is refused while this one runs.
    ///
    /// Edge cases: a directory in use, whatever [`claim`](super::claim) refuses, and [`Mode::Resume`]
    /// on a run of another format ([`Error::Usage`] naming [`Setting::Resume`]), another
    /// identity ([`Error::ResumeMismatch`]), a dropped journal ([`Error::JournalDropped`]),
    /// or with a data file that does not match its recorded length and checksum (edited,
    /// cut, replaced: [`Error::Usage`] naming [`Setting::Resume`]), are refused (exit code
    /// 2 in the binary), and change nothing.
    pub fn open(
        dir: &Path,
        identity: &RunIdentity,
        files: &[&str],
        mode: Mode,
    ) -> Result<Self, Error> {
        let (lock, old) = open_run_dir(dir, &identity.command, mode, true)?;
        let mut names: Vec<String> = files.iter().map(|s| s.to_string()).collect();
        names.push(format!("{JOURNAL_DIR}/{RECORDS_FILE}"));
        match mode {
            Mode::Fresh | Mode::Force => Self::start(dir, identity, &names, lock),
            Mode::Resume => {
                let Some(manifest) = old else {
                    return Err(no_run_to_resume(dir));
                };
                if manifest.format != MANIFEST_FORMAT {
                    return Err(Error::usage(
                        Setting::Resume,
                        format!(
                            "{} was written in journal format {}, this trigrasp writes {}",
                            dir.display(),
                            manifest.format,
                            MANIFEST_FORMAT
                        ),
                    ));
                }
                if manifest.identity != *identity || manifest.identity_hash != identity.hash() {
                    return Err(Error::ResumeMismatch {
                        dir: dir.to_path_buf(),
                        difference: identity.difference(&manifest.identity),
                    });
                }
                if manifest.journal_dropped {
                    return Err(Error::JournalDropped {
                        dir: dir.to_path_buf(),
                    });
                }
                if manifest.units_done == 0 && !manifest.complete {
                    // Nothing of the run is committed, not even what it writes before its
                    // first unit (CSV headers): start it again, as a fresh run would.
                    return Self::start(dir, identity, &names, lock);
                }
                // Every committed byte is checked before anything changes: the appended
                // files' committed prefixes, the side files whole.
                let mut hashers = Vec::new();
                for (n, sum) in &manifest.files {
                    let whole = !names.contains(n);
                    let h =
                        crate::output::checksum::verify(&dir.join(n), sum, whole, Setting::Resume)?;
                    hashers.push((n.clone(), h));
                }
                remove_stray_temps(dir, true)?;
                remove_stray_temps(&dir.join(JOURNAL_DIR), true)?;
                let mut writers = Vec::new();
                for n in &names {
                    let (committed, hasher) = manifest
                        .files
                        .get(n)
                        .zip(hashers.iter().find(|(m, _)| m == n).map(|(_, h)| h.clone()))
                        .ok_or_else(|| {
                            Error::usage(Setting::Resume, format!("the manifest does not list {n}"))
                        })?;
                    let p = dir.join(n);
                    crate::output::nofollow::refuse_symlink(&p)?;
                    let f = OpenOptions::new()
                        .append(true)
                        .open(&p)
                        .map_err(|e| Error::io(&p, e))?;
                    // Drop the torn tail of the batch that was being written.
                    f.set_len(committed.len).map_err(|e| Error::io(&p, e))?;
                    let file = SummedFile::new(f, hasher, committed.len);
                    writers.push((n.clone(), BufWriter::with_capacity(1 << 16, file)));
                }
                Ok(Self {
                    dir: dir.to_path_buf(),
                    manifest,
                    writers,
                    started: false,
                    keep_records: true,
                    write_records: true,
                    _lock: lock,
                })
            }
        }
    }

    /// A run from nothing: the manifest (no unit done), then every file truncated.
    fn start(
        dir: &Path,
        identity: &RunIdentity,
        names: &[String],
        lock: RunLock,
    ) -> Result<Self, Error> {
        fs::create_dir_all(dir.join(JOURNAL_DIR)).map_err(|e| Error::io(dir, e))?;
        remove_stray_temps(dir, true)?;
        remove_stray_temps(&dir.join(JOURNAL_DIR), true)?;
        let manifest = Manifest {
            format: MANIFEST_FORMAT,
            identity_hash: identity.hash(),
            identity: identity.clone(),
            units_done: 0,
            complete: false,
            files: names
                .iter()
                .map(|n| (n.clone(), FileSum::of(b"")))
                .collect(),
            extra: serde_json::Value::Null,
            journal_dropped: false,
        };
        // The manifest first: a crash between it and the truncation leaves a resumable
        // empty run (which a resume starts again), never a "complete" one with truncated
        // files.
        write_manifest(dir, &manifest)?;
        let mut writers = Vec::new();
        for n in names {
            let p = dir.join(n);
            crate::output::nofollow::refuse_symlink(&p)?;
            let f = File::create(&p).map_err(|e| Error::io(&p, e))?;
            let file = SummedFile::new(f, blake3::Hasher::new(), 0);
            writers.push((n.clone(), BufWriter::with_capacity(1 << 16, file)));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            manifest,
            writers,
            started: true,
            keep_records: true,
            write_records: true,
            _lock: lock,
        })
    }

    /// Whether the run starts from nothing (a fresh run, or a resumed one that had
    /// committed nothing): the command writes what precedes its first unit (headers)
    /// and commits it. Otherwise it continues after [`Journal::units_done`] units.
    pub fn started(&self) -> bool {
        self.started
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Keeps a copy of the scenario's bytes in the journal ([`SCENARIO_FILE`]), written
    /// atomically.
    pub fn save_scenario(&mut self, source: &[u8]) -> Result<(), Error> {
        self.write_side(&format!("{JOURNAL_DIR}/{SCENARIO_FILE}"), source)
    }

    /// Writes the side file `name` (a path relative to the directory: a disagreement
    /// file, a chart…) atomically, and records its length and checksum for the next
    /// commit.
    pub fn write_side(&mut self, name: &str, bytes: &[u8]) -> Result<(), Error> {
        write_file_atomic(&self.dir.join(name), bytes)?;
        self.manifest
            .files
            .insert(name.to_string(), FileSum::of(bytes));
        Ok(())
    }

    /// Records the length and checksum of the file `name` (relative to the directory),
    /// written whole by the command itself, for the next commit.
    pub fn seal(&mut self, name: &str) -> Result<(), Error> {
        let sum = crate::output::checksum::sum_file(&self.dir.join(name))?;
        self.manifest.files.insert(name.to_string(), sum);
        Ok(())
    }

    /// Forgets the side file `name` (removed by the command): the next commit no longer
    /// lists it.
    pub fn forget(&mut self, name: &str) {
        self.manifest.files.remove(name);
    }

    /// The records file's path.
    pub fn records_path(&self) -> PathBuf {
        self.dir.join(JOURNAL_DIR).join(RECORDS_FILE)
    }

    /// The identity the run was opened with.
    pub fn identity(&self) -> &RunIdentity {
        &self.manifest.identity
    }

    /// Units whose output is committed: where a resumed run continues.
    pub fn units_done(&self) -> u64 {
        self.manifest.units_done
    }

    /// The command's state as of the last commit (`null` before the first).
    pub fn extra(&self) -> &serde_json::Value {
        &self.manifest.extra
    }

    /// The appending writer of result file `name` (one of those given to
    /// [`Journal::open`]).
    pub fn writer(&mut self, name: &str) -> Result<&mut dyn Write, Error> {
        let dir = self.dir.clone();
        self.writers
            .iter_mut()
            .find(|(n, _)| n == name)
            .map(|(_, w)| w as &mut dyn Write)
            .ok_or_else(|| Error::io(dir.join(name), std::io::Error::other("not a result file")))
    }

    /// Appends one state record (one JSON line) for a finished unit.
    pub fn record<T: Serialize>(&mut self, value: &T) -> Result<(), Error> {
        if !self.write_records {
            return Ok(());
        }
        let name = format!("{JOURNAL_DIR}/{RECORDS_FILE}");
        let path = self.dir.join(&name);
        let w = self.writer(&name)?;
        serde_json::to_writer(&mut *w, value)
            .map_err(|e| Error::io(&path, std::io::Error::other(e)))?;
        w.write_all(b"\n").map_err(|e| Error::io(&path, e))
    }

    /// The committed state records, in order (call before writing new ones).
    pub fn records<T: DeserializeOwned>(&self) -> Result<Vec<T>, Error> {
        let path = self.dir.join(JOURNAL_DIR).join(RECORDS_FILE);
        let f = File::open(&path).map_err(|e| Error::io(&path, e))?;
        let mut out = Vec::new();
        for (i, line) in BufReader::new(f).lines().enumerate() {
            let line = line.map_err(|e| Error::io(&path, e))?;
            out.push(serde_json::from_str(&line).map_err(|e| Error::Line {
                file: path.display().to_string(),
                line: i as u64 + 1,
                problem: format!("damaged journal record ({e})"),
            })?);
        }
        Ok(out)
    }

    /// Makes everything written so far durable and records `units_done` and `extra` in
    /// the manifest (see the module docs for the order of operations).
    pub fn commit(&mut self, units_done: u64, extra: serde_json::Value) -> Result<(), Error> {
        for (name, w) in &mut self.writers {
            let p = self.dir.join(&*name);
            w.flush().map_err(|e| Error::io(&p, e))?;
            let f = w.get_ref();
            f.file.sync_data().map_err(|e| Error::io(&p, e))?;
            self.manifest.files.insert(name.clone(), f.sum());
        }
        self.manifest.units_done = units_done;
        self.manifest.extra = extra;
        write_manifest(&self.dir, &self.manifest)
    }

    /// The last commit: as [`Journal::commit`], and marks the run complete; then, after
    /// [`Journal::drop_records_at_finish`], drops the records file.
    ///
    /// ```text
    /// dropping: 1. the complete manifest with its records (a finished run as any other)
    ///           2. the manifest without them, journal_dropped (atomic rename, fsync)
    ///           3. the records file unlinked
    /// ```
    ///
    /// A kill between 2 and 3 leaves an unlisted records file, which nothing reads (a
    /// resume and a merge of the run are refused, whatever its bytes).
    pub fn finish(mut self, units_done: u64, extra: serde_json::Value) -> Result<(), Error> {
        self.manifest.complete = true;
        self.commit(units_done, extra)?;
        if self.keep_records {
            return Ok(());
        }
        let name = format!("{JOURNAL_DIR}/{RECORDS_FILE}");
        self.manifest.files.remove(&name);
        self.manifest.journal_dropped = true;
        write_manifest(&self.dir, &self.manifest)?;
        self.writers.retain(|(n, _)| *n != name);
        let path = self.dir.join(&name);
        match fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(&path, e)),
            _ => Ok(()),
        }
    }

    /// Makes [`Journal::finish`] drop the records file of the finished run, for a run
    /// nobody will resume or merge (a merged run, a whole run that need not be kept
    /// resumable): its results and their checksums stay; the records, about 15 bytes
    /// per grasp and half-angle of a sweep and 560 per grasp of a validate run, go.
    pub fn drop_records_at_finish(&mut self) {
        self.keep_records = false;
    }

    /// Writes no records at all ([`Journal::record`] does nothing) and drops the empty
    /// records file at [`Journal::finish`]: for a run written in one go into a staging
    /// directory that a crash discards (a merge), never for one that may be resumed.
    pub fn skip_records(&mut self) {
        self.keep_records = false;
        self.write_records = false;
    }
}
