//! Output directories that appear whole: files are written into a temporary directory
//! beside the target and moved into place by one commit.

use std::fs;
use std::path::{Path, PathBuf};

use tempfile::TempDir;

use crate::Error;

/// A directory of outputs written atomically (as far as the file system allows).
///
/// Everything goes to a temporary directory beside `target`. [`OutputDir::commit`]
/// renames the whole directory into place when `target` does not exist yet; otherwise it
/// replaces just the entries named (its other files are kept). Dropped without a commit,
/// it leaves nothing behind.
///
/// ```
/// let parent = tempfile::tempdir()?;
/// let target = parent.path().join("out");
/// let dir = trigrasp::OutputDir::create(&target, "example")?;
/// dir.write("a.txt", b"hello")?;
/// assert!(!target.exists());
/// dir.commit(&["a.txt"])?;
/// assert_eq!(std::fs::read_to_string(target.join("a.txt"))?, "hello");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct OutputDir {
    target: PathBuf,
    temp: TempDir,
}

impl OutputDir {
    /// Opens the output directory `dir` (created at commit if absent). `what` names the
    /// command in the temporary directory's name (`.trigrasp-<what>-…`).
    pub fn create(dir: &Path, what: &str) -> Result<Self, Error> {
        if dir.exists() && !dir.is_dir() {
            return Err(Error::Usage {
                option: "--output".into(),
                problem: format!("{} exists and is not a directory", dir.display()),
            });
        }
        let parent = crate::io::output_parent(dir, "--output")?;
        let temp = tempfile::Builder::new()
            .prefix(&format!(".trigrasp-{what}-"))
            .tempdir_in(&parent)
            .map_err(|e| crate::io::output_error("--output", dir, e))?;
        Ok(Self {
            target: dir.to_path_buf(),
            temp,
        })
    }

    /// The final directory.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where the entry `name` is written now (inside the temporary directory).
    pub fn path(&self, name: &str) -> PathBuf {
        self.temp.path().join(name)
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

    /// Moves everything into place: the whole directory when the target does not exist,
    /// else each of `entries` (files or directories), replacing what was there.
    pub fn commit(self, entries: &[&str]) -> Result<(), Error> {
        let Self { target, temp } = self;
        if !target.exists() {
            let path = temp.keep();
            return fs::rename(&path, &target).map_err(|e| Error::io(&target, e));
        }
        for name in entries {
            let (from, to) = (temp.path().join(name), target.join(name));
            if to.is_dir() && from.is_dir() {
                fs::remove_dir_all(&to).map_err(|e| Error::io(&to, e))?;
            }
            fs::rename(&from, &to).map_err(|e| Error::io(&to, e))?;
        }
        Ok(())
    }
}
