//! File plumbing: bounded reads, `-` for standard streams, and atomic writes.

use std::fs::File;
use std::io::{self, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use crate::Error;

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
/// The error is [`Error::Usage`] naming `option` and the input's option (exit code 2).
///
/// ```
/// use trigrasp::output::io::refuse_output_over_input;
/// let d = tempfile::tempdir()?;
/// let f = d.path().join("f.csv");
/// std::fs::write(&f, "x")?;
/// let name = f.to_str().unwrap();
/// assert!(refuse_output_over_input(name, "--output", &[("--input", name)]).is_err());
/// let other = d.path().join("g.csv");
/// assert!(refuse_output_over_input(other.to_str().unwrap(), "--output", &[("--input", name)]).is_ok());
/// assert!(refuse_output_over_input("-", "--output", &[("--input", "-")]).is_ok());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn refuse_output_over_input(
    output: &str,
    option: &str,
    inputs: &[(&str, &str)],
) -> Result<(), Error> {
    if output == "-" {
        return Ok(());
    }
    for (input_option, input) in inputs {
        if *input != "-" && same_file(Path::new(output), Path::new(input)) {
            return Err(Error::Usage {
                option: option.into(),
                problem: format!(
                    "{output} is the {input_option} file {input}: writing it would replace \
                     the input; choose another output"
                ),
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
/// [`Error::Output`] naming `option`.
///
/// ```
/// let d = tempfile::tempdir()?;
/// let target = d.path().join("a/b/out.csv");
/// let parent = trigrasp::output::io::output_parent(&target, "--output")?;
/// assert!(parent.is_dir() && parent.ends_with("a/b"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn output_parent(target: &Path, option: &str) -> Result<PathBuf, Error> {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if let Some(file) = dir.ancestors().find(|a| a.is_file()) {
        let problem = format!("{} is not a directory", file.display());
        let e = io::Error::new(io::ErrorKind::NotADirectory, problem);
        return Err(output_error(option, target, e));
    }
    std::fs::create_dir_all(&dir).map_err(|e| output_error(option, target, e))?;
    Ok(dir)
}

/// [`Error::Output`], with the cause reduced to its operating-system message (the
/// `tempfile` crate's errors repeat the path).
pub(crate) fn output_error(option: &str, path: &Path, e: io::Error) -> Error {
    let source = match e.raw_os_error() {
        Some(code) => io::Error::from_raw_os_error(code),
        None => e,
    };
    Error::Output {
        option: option.into(),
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
    option: String,
    target: Option<PathBuf>,
    temp: Option<BufWriter<NamedTempFile>>,
    stdout: Option<BufWriter<io::Stdout>>,
    direct: Option<BufWriter<File>>,
}

impl Output {
    /// Opens `path` (`-` for standard output) for writing, given by `--output`.
    pub fn create(path: &str) -> Result<Self, Error> {
        Self::create_for(path, "--output")
    }

    /// Opens `path` (`-` for standard output) for writing; `option` names it in errors.
    /// A missing parent directory is created.
    pub fn create_for(path: &str, option: &str) -> Result<Self, Error> {
        if path == "-" {
            return Ok(Self {
                option: option.into(),
                target: None,
                temp: None,
                stdout: Some(BufWriter::with_capacity(1 << 16, io::stdout())),
                direct: None,
            });
        }
        if path.is_empty() {
            return Err(Error::Usage {
                option: "--output".into(),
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
                    .map_err(|e| output_error(option, &target, e))?;
                return Ok(Self {
                    option: option.into(),
                    target: Some(target),
                    temp: None,
                    stdout: None,
                    direct: Some(BufWriter::with_capacity(1 << 16, f)),
                });
            }
        }
        let dir = output_parent(&target, option)?;
        crate::output::temp::remove_stray_temps(&dir, false)?;
        let temp = crate::output::temp::locked_temp_file(&dir)?;
        Ok(Self {
            option: option.into(),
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
        let option = self.option;
        if let Some(mut out) = self.direct {
            return out
                .flush()
                .map_err(|e| output_error(&option, Path::new(&label), e));
        }
        if let (Some(temp), Some(target)) = (self.temp, self.target) {
            let temp = temp
                .into_inner()
                .map_err(|e| output_error(&option, &target, e.into_error()))?;
            temp.as_file()
                .sync_all()
                .map_err(|e| output_error(&option, &target, e))?;
            temp.persist(&target)
                .map_err(|e| output_error(&option, &target, e.error))?;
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
