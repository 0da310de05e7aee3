//! The length and BLAKE3 checksum of every data file of a run, as its manifest records
//! them, so that `merge` and `--resume` refuse a file changed since it was written
//! (an edited verdict, a truncated shard, an edited journal record).

use std::fs::File;
use std::io::{Read, Write};
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::{Error, Setting};

/// A file's committed length in bytes and the BLAKE3 hash of those bytes (64 hex
/// digits). A file that grows (a journalled CSV) is summed over its committed prefix.
///
/// ```
/// let s = trigrasp::output::FileSum::of(b"abc");
/// assert_eq!(s.len, 3);
/// assert_eq!(s.blake3, "6437b3ac38465133ffb63b75273a8db548c558465d79db03fd359c6cd5bd9d85");
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileSum {
    /// Bytes.
    pub len: u64,
    /// BLAKE3 of the bytes, lower-case hex.
    pub blake3: String,
}

impl FileSum {
    /// The sum of `bytes`.
    pub fn of(bytes: &[u8]) -> Self {
        Self {
            len: bytes.len() as u64,
            blake3: blake3::hash(bytes).to_hex().to_string(),
        }
    }

    fn of_hasher(len: u64, h: &blake3::Hasher) -> Self {
        Self {
            len,
            blake3: h.finalize().to_hex().to_string(),
        }
    }
}

/// Reads the first `len` bytes of `path` into a hasher; `None` when the file is shorter.
fn hash_prefix(path: &Path, len: u64) -> Result<Option<blake3::Hasher>, Error> {
    let f = File::open(path).map_err(|e| Error::io(path, e))?;
    let mut h = blake3::Hasher::new();
    let mut r = f.take(len);
    let mut buf = vec![0u8; 1 << 16];
    let mut read = 0u64;
    loop {
        let n = r.read(&mut buf).map_err(|e| Error::io(path, e))?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
        read += n as u64;
    }
    Ok((read == len).then_some(h))
}

/// Checks that `path` holds the bytes `sum` records: exactly them when `whole`, else
/// at least them as its prefix (a journalled file with a torn uncommitted tail). Returns
/// the hasher over those bytes, to continue a journalled file.
///
/// Edge cases: a missing, shorter, longer (when `whole`) or changed file is an
/// [`Error::Usage`] naming `setting`, the file and what differs (exit code 2).
pub(crate) fn verify(
    path: &Path,
    sum: &FileSum,
    whole: bool,
    setting: Setting,
) -> Result<blake3::Hasher, Error> {
    let bad = |problem: String| Error::Usage {
        setting,
        problem: format!(
            "{} {problem}: the run directory was changed since it was written",
            path.display()
        ),
    };
    let meta = std::fs::symlink_metadata(path).map_err(|e| bad(format!("is unreadable ({e})")))?;
    if !meta.is_file() {
        return Err(bad("is not a regular file".into()));
    }
    if meta.len() < sum.len || (whole && meta.len() != sum.len) {
        return Err(bad(format!(
            "has {} bytes, its manifest records {}",
            meta.len(),
            sum.len
        )));
    }
    let h = hash_prefix(path, sum.len)?
        .ok_or_else(|| bad(format!("is shorter than its recorded {} bytes", sum.len)))?;
    if h.finalize().to_hex().as_str() != sum.blake3 {
        return Err(bad(format!(
            "does not match its recorded BLAKE3 checksum (first {} bytes)",
            sum.len
        )));
    }
    Ok(h)
}

/// The sum of the whole file `path`.
pub(crate) fn sum_file(path: &Path) -> Result<FileSum, Error> {
    let len = std::fs::metadata(path)
        .map_err(|e| Error::io(path, e))?
        .len();
    let h = hash_prefix(path, len)?.ok_or_else(|| {
        Error::io(
            path,
            std::io::Error::other("the file shrank while it was summed"),
        )
    })?;
    Ok(FileSum::of_hasher(len, &h))
}

/// An appended result file of a journal: every byte written goes to the file and to its
/// running checksum, so a commit records the sum of the committed prefix without
/// reading the file again.
pub(crate) struct SummedFile {
    pub(crate) file: File,
    hasher: blake3::Hasher,
    len: u64,
}

impl SummedFile {
    /// A file whose first `len` bytes (hashed by `hasher`) are kept; writes append.
    pub(crate) fn new(file: File, hasher: blake3::Hasher, len: u64) -> Self {
        Self { file, hasher, len }
    }

    /// The sum of everything written so far (flush the buffer above it first).
    pub(crate) fn sum(&self) -> FileSum {
        FileSum::of_hasher(self.len, &self.hasher)
    }
}

impl Write for SummedFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.hasher.update(&buf[..n]);
        self.len += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verify_refuses_an_edited_a_cut_and_a_grown_file() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("f.csv");
        std::fs::write(&p, "id,v\n1,force_closure\n").unwrap();
        let sum = sum_file(&p).unwrap();
        assert_eq!(sum, FileSum::of(b"id,v\n1,force_closure\n"));
        assert!(verify(&p, &sum, true, Setting::MergedShards).is_ok());
        std::fs::write(&p, "id,v\n1,force_closurE\n").unwrap();
        let e = verify(&p, &sum, true, Setting::MergedShards)
            .unwrap_err()
            .to_string();
        assert!(e.contains("does not match its recorded BLAKE3"), "{e}");
        std::fs::write(&p, "id,v\n1,force_clos").unwrap();
        let e = verify(&p, &sum, true, Setting::MergedShards)
            .unwrap_err()
            .to_string();
        assert!(e.contains("has 17 bytes, its manifest records 21"), "{e}");
        std::fs::write(&p, "id,v\n1,force_closure\ntorn").unwrap();
        assert!(verify(&p, &sum, true, Setting::MergedShards).is_err());
        // A journalled file may carry a torn tail beyond its committed prefix.
        assert!(verify(&p, &sum, false, Setting::Resume).is_ok());
    }
}
