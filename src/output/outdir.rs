//! Output directories written whole, then switched in by a two-phase protocol that a
//! killed run's next start finishes (`sample --shard`, `merge`).
//!
//! Everything is written into a staging directory inside the run directory's journal,
//! `DIR/.trigrasp-run/next/`, under the run lock. [`OutputDir::commit`] then:
//!
//! ```text
//! prepare  fsync every staged file and directory; write .trigrasp-run/switch.json
//!          (atomically: the entries to replace and the staged ones), fsync
//!          ── the commit point: from here on the new run wins ──
//! apply    1. the old manifest out (to .trigrasp-run/old/): the directory holds no
//!             finished run while it changes
//!          2. each old entry out, each staged entry in (grasps.csv, disagreements/,
//!             .trigrasp-run/records.jsonl, …), one rename each
//!             fsync the directory and its journal
//!          3. the new manifest in (one rename), fsync the directory and its journal
//!          4. switch.json removed, fsync; next/ and old/ removed
//! ```
//!
//! At every instant the directory holds the old finished run, or a `switch.json` (the
//! next start of any command on the directory redoes `apply`, each step being skipped
//! when already done), or the new finished run; a reader that trusts only a manifest
//! with `"complete": true` never sees a mix. A run killed before the commit point leaves
//! only `next/`, which the next start removes.

use std::fs;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::output::journal::{open_run_dir, Mode, RunLock, JOURNAL_DIR, LOCK_FILE, MANIFEST_FILE};
use crate::Error;

/// The staging directory's name inside [`JOURNAL_DIR`].
pub const STAGING_DIR: &str = "next";

/// Where the replaced entries wait for removal, inside [`JOURNAL_DIR`].
pub const REPLACED_DIR: &str = "old";

/// The switch record's name inside [`JOURNAL_DIR`]: present from the commit point of a
/// replacement until it is applied.
pub const SWITCH_FILE: &str = "switch.json";

/// What a switch replaces: top-level `entries` of the directory (removed whether or not
/// the new run has them), and the `staged` paths (relative to the directory) that move
/// in, the new manifest last.
#[derive(Debug, Serialize, Deserialize)]
struct Switch {
    entries: Vec<String>,
    staged: Vec<String>,
}

/// A directory of outputs written whole (see the module docs).
///
/// ```
/// use trigrasp::output::journal::Mode;
/// let parent = tempfile::tempdir()?;
/// let target = parent.path().join("out");
/// let dir = trigrasp::output::OutputDir::create(&target, "example", Mode::Fresh)?;
/// dir.write("a.txt", b"hello")?;
/// assert!(!target.join("a.txt").exists());
/// dir.commit(&["a.txt"])?;
/// assert_eq!(std::fs::read_to_string(target.join("a.txt"))?, "hello");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    _lock: RunLock,
}

impl OutputDir {
    /// Opens the output directory `dir` for a run of `command` in `mode` (created if
    /// absent): the shared start of every run directory (lock, recovery of a killed
    /// switch, [`crate::output::journal::claim`]), then an empty staging directory.
    ///
    /// Edge cases: whatever [`crate::output::journal::claim`] refuses, a directory in use by
    /// another run, an empty path or a symlink inside the directory are
    /// [`Error::Usage`] errors (exit code 2) that change nothing of a run there.
    pub fn create(dir: &Path, command: &str, mode: Mode) -> Result<Self, Error> {
        let (lock, _) = open_run_dir(dir, command, mode, false)?;
        let staging = dir.join(JOURNAL_DIR).join(STAGING_DIR);
        fs::create_dir(&staging).map_err(|e| Error::io(&staging, e))?;
        Ok(Self {
            target: dir.to_path_buf(),
            staging,
            _lock: lock,
        })
    }

    /// The final directory.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where the entry `name` is written now (inside the staging directory).
    pub fn path(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// Writes the file `name` (a path relative to the directory) in one go.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), Error> {
        let p = self.path(name);
        fs::write(&p, bytes).map_err(|e| Error::io(self.target.join(name), e))
    }

    /// Creates the subdirectory `name`.
    pub fn create_dir(&self, name: &str) -> Result<(), Error> {
        let p = self.path(name);
        fs::create_dir(&p).map_err(|e| Error::io(self.target.join(name), e))
    }

    /// Switches the staged run in (see the module docs): the top-level `entries`
    /// (files or directories) of the directory are replaced by the staged ones, and the
    /// journal by the staged journal; other files of the directory are kept.
    pub fn commit(self, entries: &[&str]) -> Result<(), Error> {
        let journal = self.target.join(JOURNAL_DIR);
        sync_tree(&self.staging)?;
        let mut staged: Vec<String> = Vec::new();
        for name in names(&self.staging)? {
            if name != JOURNAL_DIR {
                staged.push(name);
            }
        }
        let staged_journal = self.staging.join(JOURNAL_DIR);
        for name in names(&staged_journal)? {
            if name != LOCK_FILE && name != MANIFEST_FILE {
                staged.push(format!("{JOURNAL_DIR}/{name}"));
            }
        }
        if staged_journal.join(MANIFEST_FILE).exists() {
            staged.push(format!("{JOURNAL_DIR}/{MANIFEST_FILE}"));
        }
        let switch = Switch {
            entries: entries
                .iter()
                .filter(|e| **e != JOURNAL_DIR)
                .map(|e| e.to_string())
                .collect(),
            staged,
        };
        let text = serde_json::to_string_pretty(&switch)
            .map_err(|e| Error::io(&journal, std::io::Error::other(e)))?;
        crate::output::journal::write_file_atomic(&journal.join(SWITCH_FILE), text.as_bytes())?;
        sync_dir(&journal)?;
        apply(&self.target, &switch)
    }
}

/// The names in `dir` (none when it does not exist).
fn names(dir: &Path) -> Result<Vec<String>, Error> {
    let entries = match fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(Error::io(dir, e)),
    };
    let mut out = Vec::new();
    for e in entries {
        let e = e.map_err(|e| Error::io(dir, e))?;
        out.push(e.file_name().to_string_lossy().into_owned());
    }
    out.sort();
    Ok(out)
}

fn exists(p: &Path) -> bool {
    fs::symlink_metadata(p).is_ok()
}

fn rename(from: &Path, to: &Path) -> Result<(), Error> {
    if let Some(parent) = to.parent() {
        fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    }
    fs::rename(from, to).map_err(|e| Error::io(to, e))
}

/// Makes a directory's entries durable.
fn sync_dir(dir: &Path) -> Result<(), Error> {
    #[cfg(unix)]
    fs::File::open(dir)
        .and_then(|d| d.sync_all())
        .map_err(|e| Error::io(dir, e))?;
    Ok(())
}

/// fsyncs every file and directory under `dir` (symlinks are not followed).
fn sync_tree(dir: &Path) -> Result<(), Error> {
    for name in names(dir)? {
        let p = dir.join(&name);
        let t = fs::symlink_metadata(&p).map_err(|e| Error::io(&p, e))?;
        if t.is_dir() {
            sync_tree(&p)?;
        } else if t.is_file() {
            fs::File::open(&p)
                .and_then(|f| f.sync_all())
                .map_err(|e| Error::io(&p, e))?;
        }
    }
    sync_dir(dir)
}

/// The `apply` phase of a switch (see the module docs); each step is skipped when a
/// previous, killed attempt already did it.
fn apply(dir: &Path, switch: &Switch) -> Result<(), Error> {
    let journal = dir.join(JOURNAL_DIR);
    let (staging, old) = (journal.join(STAGING_DIR), journal.join(REPLACED_DIR));
    let manifest = format!("{JOURNAL_DIR}/{MANIFEST_FILE}");
    let manifest_pending = exists(&staging.join(&manifest));
    // 1. The old manifest out while the new one waits.
    if manifest_pending && exists(&dir.join(&manifest)) {
        rename(&dir.join(&manifest), &old.join(&manifest))?;
    }
    // 2. Every other entry: the old one out (unless it is the staged one, already in),
    // then the staged one in.
    let mut replaced: Vec<String> = switch.entries.clone();
    for name in names(&journal)? {
        if ![
            LOCK_FILE,
            STAGING_DIR,
            REPLACED_DIR,
            SWITCH_FILE,
            MANIFEST_FILE,
        ]
        .contains(&&*name)
            && !name.starts_with(crate::output::temp::TEMP_PREFIX)
        {
            replaced.push(format!("{JOURNAL_DIR}/{name}"));
        }
    }
    replaced.extend(switch.staged.iter().cloned());
    replaced.sort();
    replaced.dedup();
    for rel in replaced.iter().filter(|r| **r != manifest) {
        let is_staged = switch.staged.contains(rel);
        let pending = is_staged && exists(&staging.join(rel));
        let live = dir.join(rel);
        if (!is_staged || pending) && exists(&live) {
            let to = old.join(rel);
            if exists(&to) {
                remove_all(&to)?;
            }
            rename(&live, &to)?;
        }
        if pending {
            rename(&staging.join(rel), &live)?;
        }
    }
    // Every entry's rename is durable before the manifest that vouches for them.
    sync_dir(dir)?;
    sync_dir(&journal)?;
    // 3. The new manifest in: the directory holds the new finished run.
    if manifest_pending {
        rename(&staging.join(&manifest), &dir.join(&manifest))?;
    }
    sync_dir(dir)?;
    sync_dir(&journal)?;
    // 4. Done.
    let switch_file = journal.join(SWITCH_FILE);
    fs::remove_file(&switch_file).map_err(|e| Error::io(&switch_file, e))?;
    sync_dir(&journal)?;
    remove_all(&staging)?;
    remove_all(&old)
}

fn remove_all(p: &Path) -> Result<(), Error> {
    match fs::symlink_metadata(p) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(Error::io(p, e)),
        Ok(m) if m.is_dir() => fs::remove_dir_all(p).map_err(|e| Error::io(p, e)),
        Ok(_) => fs::remove_file(p).map_err(|e| Error::io(p, e)),
    }
}

/// At the start of any run on `dir` (under its lock): finishes a switch that a killed
/// run had committed (its `switch.json` is there), then removes what a killed run left
/// of a staging directory, of replaced entries and of temporary files.
pub(crate) fn recover(dir: &Path) -> Result<(), Error> {
    let journal = dir.join(JOURNAL_DIR);
    let switch_file = journal.join(SWITCH_FILE);
    if switch_file.is_file() {
        let text = crate::output::io::read_bounded(
            &switch_file,
            crate::output::journal::MAX_MANIFEST_BYTES,
        )?;
        let switch: Switch = serde_json::from_str(&text).map_err(|e| Error::Key {
            file: switch_file.display().to_string(),
            key: "switch".into(),
            problem: format!("damaged ({e}); remove the directory and start again"),
        })?;
        apply(dir, &switch)?;
    }
    remove_all(&journal.join(STAGING_DIR))?;
    remove_all(&journal.join(REPLACED_DIR))?;
    crate::output::temp::remove_stray_temps(&journal, true)
}
