//! The rows of a grasp CSV as raw bytes cut at line ends, without tokenising them: the
//! cheap path of `analyze`'s reading thread, for the common file whose rows are plain
//! lines (no quotes, no CR, no blank lines). Anything else is left to the CSV parser.

use std::io::{self, Read};

/// The longest line [`RawLines`] passes, in bytes: half of
/// [`crate::input::MAX_RECORD_BYTES`], so that no line it passes is one that
/// [`crate::input::RecordBound`] would refuse.
const MAX_RAW_LINE: usize = (crate::input::MAX_RECORD_BYTES / 2) as usize;

/// Bytes asked of the input per read.
const READ_BYTES: usize = 1 << 20;

/// Up to a number of whole rows as one byte buffer, cut into pieces of a fixed number
/// of rows each.
#[derive(Default)]
pub(crate) struct RawBatch {
    /// The rows' bytes: every row a line ended by `\n`, but for a last row at the end
    /// of the input.
    pub(crate) bytes: Vec<u8>,
    /// Where each piece starts in `bytes`, then `bytes.len()`.
    pub(crate) cuts: Vec<usize>,
    /// Rows in `bytes`.
    pub(crate) rows: usize,
    /// Lines of the input before `bytes`.
    pub(crate) lines_before: u64,
}

/// What [`RawLines::next_batch`] found.
pub(crate) enum Next {
    /// A batch of rows (no rows: the input is over).
    Batch,
    /// The next rows are not all plain lines: read the rest with the CSV parser
    /// ([`RawLines::into_rest`]).
    NotPlain,
}

/// Cuts an input, positioned at the start of a row, into batches of plain lines: lines
/// with no `"`, no `\r`, none empty and none longer than `MAX_RAW_LINE`, where the CSV
/// parser would find one record per line, each the line without its `\n`.
pub(crate) struct RawLines<R> {
    inner: R,
    /// Bytes read and not yet in a batch.
    pending: Vec<u8>,
    eof: bool,
    /// Lines before `pending`.
    lines: u64,
}

impl<R: Read> RawLines<R> {
    /// `inner` after `pending` (the bytes read beyond a header that ended `lines` lines).
    pub(crate) fn new(pending: Vec<u8>, inner: R, lines: u64) -> Self {
        Self {
            inner,
            pending,
            eof: false,
            lines,
        }
    }

    /// The unread bytes, the rest of the input and the lines before them.
    pub(crate) fn into_rest(self) -> (io::Cursor<Vec<u8>>, R, u64) {
        (io::Cursor::new(self.pending), self.inner, self.lines)
    }

    /// Fills `batch` with the next `rows` rows (fewer at the end of the input), cut into
    /// pieces of `piece` rows; leaves the input as it was if they are not all plain.
    pub(crate) fn next_batch(
        &mut self,
        rows: usize,
        piece: usize,
        batch: &mut RawBatch,
    ) -> io::Result<Next> {
        batch.cuts.clear();
        batch.cuts.push(0);
        batch.rows = 0;
        batch.lines_before = self.lines;
        let mut scanned = 0;
        // The end of the last line found, relative to `pending`.
        let mut line_start = 0;
        let end = loop {
            for nl in memchr::memchr_iter(b'\n', &self.pending[scanned..]) {
                let nl = scanned + nl;
                if nl == line_start || nl - line_start >= MAX_RAW_LINE {
                    return Ok(Next::NotPlain);
                }
                line_start = nl + 1;
                batch.rows += 1;
                if batch.rows == rows {
                    break;
                }
                if batch.rows.is_multiple_of(piece) {
                    batch.cuts.push(line_start);
                }
            }
            scanned = self.pending.len();
            if batch.rows == rows {
                break line_start;
            }
            if self.pending.len() - line_start >= MAX_RAW_LINE {
                return Ok(Next::NotPlain);
            }
            if self.eof {
                // A last row without its `\n`.
                if line_start < self.pending.len() {
                    batch.rows += 1;
                }
                break self.pending.len();
            }
            self.fill()?;
        };
        if memchr::memchr2(b'"', b'\r', &self.pending[..end]).is_some() {
            return Ok(Next::NotPlain);
        }
        if batch.cuts.last() == Some(&end) && end > 0 {
            batch.cuts.pop();
        }
        batch.cuts.push(end);
        std::mem::swap(&mut batch.bytes, &mut self.pending);
        self.pending.clear();
        self.pending.extend_from_slice(&batch.bytes[end..]);
        batch.bytes.truncate(end);
        self.lines += memchr::memchr_iter(b'\n', &batch.bytes).count() as u64;
        Ok(Next::Batch)
    }

    /// Reads more input into `pending`.
    fn fill(&mut self) -> io::Result<()> {
        let old = self.pending.len();
        self.pending.resize(old + READ_BYTES, 0);
        let n = loop {
            match self.inner.read(&mut self.pending[old..]) {
                Ok(n) => break n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => {
                    self.pending.truncate(old);
                    return Err(e);
                }
            }
        };
        self.pending.truncate(old + n);
        self.eof = n == 0;
        Ok(())
    }
}

/// Passes the bytes of `inner` through, keeping a copy of them: what a CSV reader has
/// read ahead of the header is in it.
pub(crate) struct Recording<R> {
    inner: R,
    seen: Vec<u8>,
}

impl<R> Recording<R> {
    pub(crate) fn new(inner: R) -> Self {
        Self {
            inner,
            seen: Vec::new(),
        }
    }

    /// The input, and the bytes read from it so far.
    pub(crate) fn into_parts(self) -> (R, Vec<u8>) {
        (self.inner, self.seen)
    }
}

impl<R: Read> Read for Recording<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.seen.extend_from_slice(&buf[..n]);
        Ok(n)
    }
}
