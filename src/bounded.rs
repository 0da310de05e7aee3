//! A reader that refuses CSV records longer than a bound, before the CSV parser buffers
//! them: the parser keeps a whole record in memory, so an endless line would otherwise
//! take all of it.

use std::io::{self, Read};

/// The longest CSV record `analyze` reads, in bytes (a grasp row is about 300).
pub const MAX_RECORD_BYTES: u64 = 1 << 20;

/// The error inside the `io::Error` that [`RecordBound`] returns.
#[derive(Debug, thiserror::Error)]
#[error("line {line}: a record longer than {max} bytes")]
pub struct RecordTooLong {
    /// The 1-based line where the record starts.
    pub line: u64,
    /// The bound.
    pub max: u64,
}

/// Passes bytes through, counting the bytes of the current record (a newline inside a
/// quoted field does not end it), and fails with [`RecordTooLong`] as soon as one
/// exceeds `max`.
///
/// ```
/// use std::io::Read;
/// let mut r = trigrasp::RecordBound::new(&b"a,b\n\"x\ny\",2\n"[..], 8);
/// let mut s = String::new();
/// assert!(r.read_to_string(&mut s).is_ok());
/// let mut long = trigrasp::RecordBound::new(&b"a,b\n123456789\n"[..], 8);
/// assert!(long.read_to_string(&mut s).is_err());
/// ```
pub struct RecordBound<R> {
    inner: R,
    max: u64,
    len: u64,
    quoted: bool,
    line: u64,
    record_line: u64,
}

impl<R: Read> RecordBound<R> {
    /// Wraps `inner`, refusing records over `max` bytes.
    pub fn new(inner: R, max: u64) -> Self {
        Self {
            inner,
            max,
            len: 0,
            quoted: false,
            line: 1,
            record_line: 1,
        }
    }
}

impl<R: Read> Read for RecordBound<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &b in &buf[..n] {
            match b {
                b'"' => self.quoted = !self.quoted,
                b'\n' => {
                    self.line += 1;
                    if !self.quoted {
                        self.len = 0;
                        self.record_line = self.line;
                        continue;
                    }
                }
                _ => {}
            }
            self.len += 1;
            if self.len > self.max {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidData,
                    RecordTooLong {
                        line: self.record_line,
                        max: self.max,
                    },
                ));
            }
        }
        Ok(n)
    }
}
