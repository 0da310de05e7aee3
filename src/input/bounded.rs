//! A reader that refuses CSV records longer than a bound, before the CSV parser buffers
//! them: the parser keeps a whole record in memory, so an endless line would otherwise
//! take all of it. Where a record ends is decided by the CSV parser itself (`csv_core`,
//! configured as `analyze`'s reader is), so that no quoting trick (a stray `"` inside an
//! unquoted field) makes the bound count other records than the parser buffers, and
//! every terminator the parser accepts (`\n`, `\r\n`, a lone `\r`) ends a record.

use std::io::{self, Read};

use super::record_lines::RecordLines;
use crate::Error;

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

/// Passes bytes through, counting the bytes of the current CSV record as the CSV parser
/// delimits it (a newline inside a quoted field does not end it; a `"` inside an
/// unquoted field is an ordinary byte), and fails with [`RecordTooLong`] as soon as one
/// exceeds `max`.
///
/// ```
/// use std::io::Read;
/// let mut r = trigrasp::input::RecordBound::new(&b"a,b\n\"x\ny\",2\n"[..], 8);
/// let mut s = String::new();
/// assert!(r.read_to_string(&mut s).is_ok());
/// let mut long = trigrasp::input::RecordBound::new(&b"a,b\n123456789\n"[..], 8);
/// assert!(long.read_to_string(&mut s).is_err());
/// // Records ended by a lone CR (old Mac files) are records too.
/// let mut cr = trigrasp::input::RecordBound::new(&b"a,b\r1234,5\r6789,0\r"[..], 8);
/// assert!(cr.read_to_string(&mut s).is_ok());
/// ```
pub struct RecordBound<R> {
    inner: R,
    max: u64,
    len: u64,
    parser: csv_core::Reader,
    lines: RecordLines,
}

impl<R: Read> RecordBound<R> {
    /// Wraps `inner`, refusing records over `max` bytes.
    pub fn new(inner: R, max: u64) -> Self {
        Self {
            inner,
            max,
            len: 0,
            parser: csv_core::Reader::new(),
            lines: RecordLines::new(),
        }
    }

    /// The line (1-based, `\n`, `\r\n` and a lone `\r` each ending one) on which the
    /// CSV reader's record `index` starts (`csv::Position::record`: the header is record
    /// 0 of a reader that has one), if this reader has passed its start and still
    /// remembers it; the records before it are forgotten.
    pub(crate) fn line_of(&mut self, index: u64) -> Option<u64> {
        self.lines.line_of(index)
    }

    /// The wrapped reader.
    pub(crate) fn into_inner(self) -> R {
        self.inner
    }
}

impl<R: Read> Read for RecordBound<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        let mut input = &buf[..n];
        // The fields themselves are not kept: only where records end matters.
        let (mut out, mut ends) = ([0u8; 4096], [0usize; 64]);
        while !input.is_empty() {
            let (res, nin, _, _) = self.parser.read_record(input, &mut out, &mut ends);
            // Blank lines between records are not part of one.
            self.len += self.lines.consume(&input[..nin]) as u64;
            input = &input[nin..];
            if self.len > self.max {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidData,
                    RecordTooLong {
                        line: self.lines.current_start().unwrap_or(self.lines.line()),
                        max: self.max,
                    },
                ));
            }
            match res {
                csv_core::ReadRecordResult::Record => {
                    self.len = 0;
                    self.lines.record_ended();
                }
                csv_core::ReadRecordResult::InputEmpty | csv_core::ReadRecordResult::End => break,
                _ => {}
            }
        }
        Ok(n)
    }
}

/// One line from a CSV reader error.
pub(crate) fn csv_error(file: &str, e: &csv::Error) -> Error {
    csv_error_after(file, e, 0)
}

/// [`csv_error`] of a reader that started `lines` lines into the file: its line numbers
/// (those it knows) moved by `lines`. Only for plain lines (no blank lines, no `\r`),
/// where the parser's position is the record's line; see [`record_error`].
pub(crate) fn csv_error_after(file: &str, e: &csv::Error, lines: u64) -> Error {
    error_on_line(file, e, e.position().map(|p| p.line() + lines), lines)
}

/// [`csv_error`] of a reader over a [`RecordBound`] that started `lines` lines into the
/// file, on the line where the failing record starts.
pub(crate) fn record_error<R: Read>(
    file: &str,
    e: &csv::Error,
    reader: &mut csv::Reader<RecordBound<R>>,
    lines: u64,
) -> Error {
    let line = e.position().map(|p| record_line(reader, p) + lines);
    error_on_line(file, e, line, lines)
}

/// The line (1-based, in the reader's own count) on which the record at `position`
/// starts, by [`RecordBound::line_of`]; the parser's line where it no longer knows.
pub(crate) fn record_line<R: Read>(
    reader: &mut csv::Reader<RecordBound<R>>,
    position: &csv::Position,
) -> u64 {
    reader
        .get_mut()
        .line_of(position.record())
        .unwrap_or(position.line())
}

fn error_on_line(file: &str, e: &csv::Error, line: Option<u64>, lines: u64) -> Error {
    if let csv::ErrorKind::Io(io) = e.kind() {
        if let Some(t) = io.get_ref().and_then(|x| x.downcast_ref::<RecordTooLong>()) {
            return Error::Line {
                file: file.to_string(),
                line: t.line + lines,
                problem: format!("a record longer than {} bytes", t.max),
            };
        }
    }
    let problem = match e.kind() {
        csv::ErrorKind::Utf8 { .. } => "invalid UTF-8".to_string(),
        csv::ErrorKind::Io(io) => io.to_string(),
        _ => e.to_string(),
    };
    Error::Line {
        file: file.to_string(),
        line: line.unwrap_or(0),
        problem,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stray_quote_in_an_unquoted_field_does_not_hide_a_long_record() {
        // `x"` (a stray quote) then a quoted field spanning ten lines: a quote-toggling
        // count was out of step with the parser after the stray quote, and restarted
        // at every newline while the parser buffered one ever longer record.
        let mut data = b"a,b\nx\",1\n\"".to_vec();
        for _ in 0..10 {
            data.extend(std::iter::repeat_n(b'9', 40));
            data.push(b'\n');
        }
        let mut s = Vec::new();
        let e = RecordBound::new(&data[..], 50)
            .read_to_end(&mut s)
            .unwrap_err();
        assert!(
            e.to_string()
                .contains("line 3: a record longer than 50 bytes"),
            "{e}"
        );
        // The same records, each short: accepted.
        let ok = b"a,b\nx\",1\n9,9\n";
        assert!(RecordBound::new(&ok[..], 50).read_to_end(&mut s).is_ok());
    }
}
