//! The reading stage of `analyze`: the rows of a grasp CSV in batches, as raw lines
//! while they are plain ([`RawLines`]), by the CSV parser from the first batch that is
//! not (to the end: quotes, CRs and blank lines are rare).

use std::io::{Chain, Cursor, Read};

use crate::input::bounded::{record_error, record_line};
use crate::input::raw_lines::{Next, RawBatch, RawLines, Recording};
use crate::input::record_lines::lines_in;
use crate::input::{RecordBound, MAX_RECORD_BYTES};
use crate::Error;

/// The CSV reader of the rows after the first batch that is not plain lines.
type Parsed<R> = csv::Reader<RecordBound<Chain<Cursor<Vec<u8>>, R>>>;

/// Where the rows come from.
pub(crate) enum Rows<R> {
    /// Raw lines, tokenised by the pool.
    Raw(RawLines<R>),
    /// The CSV parser, which began `lines` lines into the file.
    Parsed { reader: Box<Parsed<R>>, lines: u64 },
    /// While switching from one to the other.
    Switching,
}

/// One batch of rows: raw lines, or records with their line numbers.
#[derive(Default)]
pub(crate) struct Batch {
    /// Whether the rows are `raw`'s (else `records[..len]`).
    pub(crate) is_raw: bool,
    pub(crate) raw: RawBatch,
    pub(crate) records: Vec<(u64, csv::StringRecord)>,
    /// Rows in the batch.
    pub(crate) len: usize,
}

impl<R: Read> Rows<R> {
    /// The rows after the header of `reader` (a reader over a [`Recording`] of the
    /// input), as raw lines from the byte after the header: what the CSV reader read
    /// ahead of it, then the rest of the input. (A header ended by CRLF ends at its
    /// `\r`: the `\n` after it is the same line end, and is dropped.)
    pub(crate) fn after_header(reader: csv::Reader<RecordBound<Recording<R>>>) -> Self {
        let end = reader.position().byte() as usize;
        let (inner, seen) = reader.into_inner().into_inner().into_parts();
        let end = end.min(seen.len());
        let lines = lines_in(&seen[..end]);
        let mut start = end;
        if end > 0 && seen[end - 1] == b'\r' && seen.get(end) == Some(&b'\n') {
            start += 1;
        }
        let pending = seen.get(start..).unwrap_or_default().to_vec();
        Rows::Raw(RawLines::new(pending, inner, lines))
    }

    /// Reads the next batch of up to `rows` rows (pieces of `piece` rows) over `batch`;
    /// whether more rows may follow.
    pub(crate) fn read(
        &mut self,
        rows: usize,
        piece: usize,
        batch: &mut Batch,
        file: &str,
    ) -> Result<bool, Error> {
        if let Rows::Raw(raw) = self {
            match raw.next_batch(rows, piece, &mut batch.raw) {
                Ok(Next::Batch) => {
                    batch.is_raw = true;
                    batch.len = batch.raw.rows;
                    return Ok(batch.len == rows);
                }
                Ok(Next::NotPlain) => {
                    let Rows::Raw(raw) = std::mem::replace(self, Rows::Switching) else {
                        unreachable!("matched above")
                    };
                    let (pending, inner, lines) = raw.into_rest();
                    let reader = csv::ReaderBuilder::new()
                        .has_headers(false)
                        .flexible(true)
                        .from_reader(RecordBound::new(pending.chain(inner), MAX_RECORD_BYTES));
                    *self = Rows::Parsed {
                        reader: Box::new(reader),
                        lines,
                    };
                }
                Err(e) => {
                    return Err(Error::Line {
                        file: file.to_string(),
                        line: 0,
                        problem: e.to_string(),
                    })
                }
            }
        }
        batch.is_raw = false;
        batch.len = 0;
        let Rows::Parsed { reader, lines } = self else {
            return Ok(false);
        };
        while batch.len < rows {
            if batch.records.len() == batch.len {
                batch.records.push((0, csv::StringRecord::new()));
            }
            let (line, record) = &mut batch.records[batch.len];
            match reader.read_record(record) {
                Ok(true) => {
                    *line = record.position().map_or(0, |p| record_line(reader, p)) + *lines;
                    batch.len += 1;
                }
                Ok(false) => return Ok(false),
                Err(e) => return Err(record_error(file, &e, reader, *lines)),
            }
        }
        Ok(true)
    }
}
