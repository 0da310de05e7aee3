//! A run directory never has its writes followed through a symbolic link: a link where
//! `trigrasp` writes (`grasps.csv → ../victim`, `.trigrasp-run → ../elsewhere`,
//! `disagreements → ../victim3`) would let a run overwrite or delete files outside its
//! output. Such a link is refused, with a message saying which and what to do.

use std::path::Path;

use crate::output::journal::JOURNAL_DIR;
use crate::{Error, Setting};

/// The subdirectories of a run directory that `trigrasp` writes or removes files in.
const WRITTEN_DIRS: [&str; 2] = [JOURNAL_DIR, "disagreements"];

/// Refuses `path` when it is a symbolic link (it may be absent, or anything else).
pub(crate) fn refuse_symlink(path: &Path) -> Result<(), Error> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => Err(Error::Usage {
            setting: Setting::Output,
            problem: format!(
                "{} is a symbolic link; trigrasp never writes through a link inside a run \
                 directory (it could overwrite or delete the file it points to): remove \
                 the link, or choose another directory",
                path.display()
            ),
        }),
        _ => Ok(()),
    }
}

/// Refuses a run directory `dir` whose journal or disagreement directory, or any entry
/// directly inside them, is a symbolic link. (`dir` itself may be a link: it is the
/// user's name for the output.)
pub(crate) fn refuse_symlinks(dir: &Path) -> Result<(), Error> {
    for sub in WRITTEN_DIRS {
        let d = dir.join(sub);
        refuse_symlink(&d)?;
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            refuse_symlink(&e.path())?;
        }
    }
    Ok(())
}
