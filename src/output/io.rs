//! File plumbing: bounded reads, `-` for standard streams, and atomic writes.

use std::fs::File;
use std::io::{self, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use crate::{Error, Setting};

/// Reads a whole text file, refusing one larger than `max` bytes or not UTF-8.
pub fn read_bounded(path: &Path, max: u64) -> Result<String, Error> {
    let file = File::open(path).map_err(|e| Error::io(path, e))?;
    let mut bytes = Vec::new();
    file.take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > max {
        return Err(Error::Key {
            file: path.display().to_string(),
            key: "file".into(),
            problem: format!("larger than {max} bytes"),
        });
    }
    String::from_utf8(bytes).map_err(|e| Error::Key {
        file: path.display().to_string(),
        key: "file".into(),
        problem: format!("not UTF-8 ({e})"),
    })
}

/// Refuses an output that is one of the inputs: the same file through any path, hard
/// link or symlink (`analyze -i f.csv -o f.csv` would replace its own input). `-` (a
/// standard stream) and an output that does not exist yet are never the same file.
/// The error is [`Error::OutputOverInput`], naming the output's `setting` and the input's
/// (exit code 2).
///
/// ```
/// use trigrasp::output::io::refuse_output_over_input;
/// use trigrasp::Setting;
/// let d = tempfile::tempdir()?;
/// let f = d.path().join("f.csv");
/// std::fs::write(&f, "x")?;
/// let name = f.to_str().unwrap();
/// let err = refuse_output_over_input(name, Setting::Output, &[(Setting::Input, name)]).unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     format!("output: {name} is the input file {name}: writing it would replace the input")
/// );
/// let other = d.path().join("g.csv");
/// assert!(refuse_output_over_input(other.to_str().unwrap(), Setting::Output, &[(Setting::Input, name)]).is_ok());
/// assert!(refuse_output_over_input("-", Setting::Output, &[(Setting::Input, "-")]).is_ok());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn refuse_output_over_input(
    output: &str,
    setting: Setting,
    inputs: &[(Setting, &str)],
) -> Result<(), Error> {
    if output == "-" {
        return Ok(());
    }
    for &(input, path) in inputs {
        if path != "-" && same_file(Path::new(output), Path::new(path)) {
            return Err(Error::OutputOverInput {
                setting,
                output: output.to_string(),
                input,
                path: path.to_string(),
            });
        }
    }
    Ok(())
}

/// Whether `a` and `b` are the same existing file (symlinks followed).
fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        #[cfg(unix)]
        (Ok(x), Ok(y)) => {
            use std::os::unix::fs::MetadataExt;
            x.dev() == y.dev() && x.ino() == y.ino()
        }
        #[cfg(not(unix))]
        (Ok(_), Ok(_)) => match (a.canonicalize(), b.canonicalize()) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        },
        _ => false,
    }
}

/// An input: a file, or standard input for `-`.
pub fn open_input(path: &str) -> Result<(Box<dyn Read + Send>, String), Error> {
    if path == "-" {
        Ok((Box::new(io::stdin()), "<stdin>".into()))
    } else {
        let f = File::open(path).map_err(|e| Error::io(path, e))?;
        Ok((Box::new(BufReader::with_capacity(1 << 16, f)), path.into()))
    }
}

/// The directory an output file or directory `target` goes into, created (with its
/// parents) when missing, as `validate` and `sweep` do for their directories; errors are
/// [`Error::Output`] naming `setting`.
///
/// ```
/// let d = tempfile::tempdir()?;
/// let target = d.path().join("a/b/out.csv");
/// let parent = trigrasp::output::io::output_parent(&target, trigrasp::Setting::Output)?;
/// assert!(parent.is_dir() && parent.ends_with("a/b"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn output_parent(target: &Path, setting: Setting) -> Result<PathBuf, Error> {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if let Some(file) = dir.ancestors().find(|a| a.is_file()) {
        let problem = format!("{} is not a directory", file.display());
        let e = io::Error::new(io::ErrorKind::NotADirectory, problem);
        return Err(output_error(setting, target, e));
    }
    std::fs::create_dir_all(&dir).map_err(|e| output_error(setting, target, e))?;
    Ok(dir)
}

/// [`Error::Output`], with the cause reduced to its operating-system message (the
/// `tempfile` crate's errors repeat the path).
pub(crate) fn output_error(setting: Setting, path: &Path, e: io::Error) -> Error {
    let source = match e.raw_os_error() {
        Some(code) => io::Error::from_raw_os_error(code),
        None => e,
    };
    Error::Output {
        setting,
        path: path.to_path_buf(),
        source,
    }
}

/// An output that appears only when finished: standard output for `-`, otherwise a
/// temporary file beside the target, renamed over it by [`Output::commit`]. Dropped
/// without a commit, it leaves nothing behind; killed, it leaves a temporary file that
/// the next start of any command writing into that directory removes (see
/// [`crate::output::remove_stray_temps`]). An existing target that is not a regular file nor a
/// directory (a device such as `/dev/null` or `/dev/stdout`, a FIFO) is written
/// directly: only regular files are replaced.
pub struct Output {
    setting: Setting,
    target: Option<PathBuf>,
    temp: Option<BufWriter<NamedTempFile>>,
    stdout: Option<BufWriter<io::Stdout>>,
    direct: Option<BufWriter<File>>,
}

impl Output {
    /// Opens `path` (`-` for standard output) for writing, the [`Setting::Output`].
    pub fn create(path: &str) -> Result<Self, Error> {
        Self::create_for(path, Setting::Output)
    }

    /// Opens `path` (`-` for standard output) for writing; `setting` names it in errors.
    /// A missing parent directory is created.
    ///
    /// Edge cases: an empty path is an [`Error::Usage`] naming [`Setting::Output`]
    /// (whatever `setting`); a path under a file is an [`Error::Output`].
    ///
    /// ```
    /// use trigrasp::{output::io::Output, Setting};
    /// let d = tempfile::tempdir()?;
    /// std::fs::write(d.path().join("f"), "x")?;
    /// let under_file = d.path().join("f/x.csv");
    /// let err = Output::create_for(under_file.to_str().unwrap(), Setting::Examples).err().unwrap();
    /// assert!(err.to_string().starts_with("examples "));
    /// assert!(Output::create_for("", Setting::Examples).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn create_for(path: &str, setting: Setting) -> Result<Self, Error> {
        if path == "-" {
            return Ok(Self {
                setting,
                target: None,
                temp: None,
                stdout: Some(BufWriter::with_capacity(1 << 16, io::stdout())),
                direct: None,
            });
        }
        if path.is_empty() {
            return Err(Error::Usage {
                setting: Setting::Output,
                problem: "an empty path is not a file (use - for standard output)".into(),
            });
        }
        let target = PathBuf::from(path);
        // A device or a FIFO (symlinks followed: /dev/stdout) is written in place.
        if let Ok(m) = std::fs::metadata(&target) {
            if !m.is_file() && !m.is_dir() {
                let f = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(|e| output_error(setting, &target, e))?;
                return Ok(Self {
                    setting,
                    target: Some(target),
                    temp: None,
                    stdout: None,
                    direct: Some(BufWriter::with_capacity(1 << 16, f)),
                });
            }
        }
        let dir = output_parent(&target, setting)?;
        crate::output::temp::remove_stray_temps(&dir, false)?;
        let temp = crate::output::temp::locked_temp_file(&dir)?;
        Ok(Self {
            setting,
            target: Some(target),
            temp: Some(BufWriter::with_capacity(1 << 16, temp)),
            stdout: None,
            direct: None,
        })
    }

    /// Where it goes, for messages.
    pub fn label(&self) -> String {
        self.target
            .as_ref()
            .map_or_else(|| "<stdout>".into(), |p| p.display().to_string())
    }

    /// Flushes and moves the file into place.
    pub fn commit(self) -> Result<(), Error> {
        let label = self.label();
        if let Some(mut out) = self.stdout {
            return out.flush().map_err(|e| Error::io(label, e));
        }
        let setting = self.setting;
        if let Some(mut out) = self.direct {
            return out
                .flush()
                .map_err(|e| output_error(setting, Path::new(&label), e));
        }
        if let (Some(temp), Some(target)) = (self.temp, self.target) {
            let temp = temp
                .into_inner()
                .map_err(|e| output_error(setting, &target, e.into_error()))?;
            temp.as_file()
                .sync_all()
                .map_err(|e| output_error(setting, &target, e))?;
            temp.persist(&target)
                .map_err(|e| output_error(setting, &target, e.error))?;
        }
        Ok(())
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match (&mut self.temp, &mut self.stdout, &mut self.direct) {
            (Some(t), _, _) => t.write(buf),
            (_, Some(s), _) => s.write(buf),
            (_, _, Some(d)) => d.write(buf),
            _ => Ok(buf.len()),
        }
    }
    fn flush(&mut self) -> io::Result<()> {
        match (&mut self.temp, &mut self.stdout, &mut self.direct) {
            (Some(t), _, _) => t.flush(),
            (_, Some(s), _) => s.flush(),
            (_, _, Some(d)) => d.flush(),
            _ => Ok(()),
        }
    }
}
