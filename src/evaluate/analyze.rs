//! `trigrasp analyze`: verdicts for every row of a grasp CSV, streamed in order.

use std::io::{Read, Write};

use rayon::prelude::*;
use trigrasp_core::Grasp;

use crate::evaluate::analyze_read::{Batch, Rows};
use crate::evaluate::ColumnSelection;
use crate::evaluate::{robust_fields, RobustEvaluator};
use crate::input::bounded::csv_error_after;
use crate::input::csvrow::{Columns, GraspCsv, GraspRow};
use crate::input::raw_lines::Recording;
use crate::output::columns::ROBUST_COLUMNS;
use crate::{output::Progress, Error};

/// Rows read, evaluated in parallel and written per batch: memory stays bounded by the
/// batch, whatever the file's length.
pub const BATCH_ROWS: usize = 16_384;

/// Rows evaluated together by one task, so that the verdicts run on the batch paths
/// ([`ColumnSelection::known_verdicts`]); one row per task with `p_fc` (each row costs
/// milliseconds: spread over the threads row by row).
const PIECE_ROWS: usize = 256;

/// Pieces of raw lines tokenised by one task (one CSV reader each, which is costly to
/// build); one row per task with `p_fc`.
const TASK_PIECES: usize = 8;

/// Reads grasp rows from `input` and writes one output row per input row, in input order.
///
/// Stops at the first bad row with an error naming `file`, the line and the field;
/// returns the number of rows written otherwise.
pub fn analyze(
    input: impl Read,
    file: &str,
    output: impl Write,
    progress: &Progress,
) -> Result<u64, Error> {
    analyze_with(input, file, output, progress, None)
}

/// [`analyze`], with the columns of `p_fc` ([`ROBUST_COLUMNS`]) last when `robust` is
/// given: data row `k` (0-based, in input order) is grasp `k` of the evaluator's run, so
/// `analyze` of a whole `sample --output` file with the same scenario, seed and noise
/// gives the same `p_fc`.
///
/// Edge cases: a row whose contact is off the evaluator's polygon (when placement noise
/// is asked for) is an [`Error::Line`] naming the contact.
///
/// ```
/// use trigrasp::evaluate::{analyze_with, RobustEvaluator, RobustnessConfig};
/// let csv = "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\n\
///            a,1.5,0,0,1,4.5,0,0,1,3,2.598076211353316,0,-1,10\n";
/// let t = trigrasp_core::paper_trapezoid();
/// let c = RobustnessConfig { placement_sigma: 0.01, ..Default::default() };
/// let r = RobustEvaluator::new(&t, c, 1);
/// let mut out = Vec::new();
/// analyze_with(csv.as_bytes(), "in.csv", &mut out, &trigrasp::output::Progress::hidden(), Some(&r))?;
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.lines().next().unwrap().ends_with(",p_fc,p_fc_se,p_fc_samples"));
/// assert!(text.lines().nth(1).unwrap().ends_with(",1,0,0")); // certified: exact
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn analyze_with(
    input: impl Read,
    file: &str,
    output: impl Write,
    progress: &Progress,
    robust: Option<&RobustEvaluator>,
) -> Result<u64, Error> {
    analyze_selected(
        input,
        file,
        output,
        progress,
        &ColumnSelection::all(),
        robust,
    )
}

/// [`analyze_with`], writing only the `columns` selected (and computing only what they
/// need: `--verdicts-only`, `--columns`); every value is bit for bit the one the full
/// row has.
///
/// ```
/// use trigrasp::evaluate::{analyze_selected, ColumnSelection};
/// let csv = "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\n\
///            a,1.5,0,0,1,4.5,0,0,1,3,2.598076211353316,0,-1,10\n";
/// let mut out = Vec::new();
/// let columns = ColumnSelection::parse("id,wrench,critical_half_angle_deg")?;
/// analyze_selected(csv.as_bytes(), "in.csv", &mut out, &trigrasp::output::Progress::hidden(), &columns, None)?;
/// // Fig. 8(a): its normal forces alone balance, so no friction is needed.
/// assert_eq!(String::from_utf8(out).unwrap(), "id,wrench,critical_half_angle_deg\na,force_closure,0\n");
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn analyze_selected(
    input: impl Read,
    file: &str,
    output: impl Write,
    progress: &Progress,
    selection: &ColumnSelection,
    robust: Option<&RobustEvaluator>,
) -> Result<u64, Error> {
    let GraspCsv {
        reader,
        header,
        columns,
    } = GraspCsv::open(Recording::new(input), file)?;
    let mut reader = Rows::after_header(reader);
    let mut output = output;
    let out_label = "<output>";
    let mut header_out = selection.names();
    if robust.is_some() {
        header_out.extend(ROBUST_COLUMNS);
    }
    let mut header_bytes = csv::Writer::from_writer(Vec::new());
    header_bytes
        .write_record(header_out)
        .map_err(|e| Error::io(out_label, e.into()))?;
    let header_bytes = header_bytes
        .into_inner()
        .map_err(|e| Error::io(out_label, e.into_error()))?;
    output
        .write_all(&header_bytes)
        .map_err(|e| Error::io(out_label, csv::Error::from(e).into()))?;
    // A pipeline of three stages over two batch buffers: while the pool evaluates
    // batch k, this thread writes batch k - 1's rows and reads batch k + 1 (buffers
    // reused, not reallocated per row). Errors come as without the pipeline: a batch's
    // rows are written (their errors reported) before a later batch's read error, and a
    // read error stops its own batch before any of it is evaluated (a raw batch's read
    // errors, invalid UTF-8, are found by the pool: the batch is then written as its
    // first one). The pool tokenises raw batches and formats the rows: this thread
    // only cuts the input at line ends and writes whole pieces of CSV text.
    let (mut current, mut next) = (Batch::default(), Batch::default());
    let piece = if robust.is_some() { 1 } else { PIECE_ROWS };
    let task = if robust.is_some() {
        1
    } else {
        PIECE_ROWS * TASK_PIECES
    };
    let mut read: Result<bool, Error> = reader.read(BATCH_ROWS, task, &mut current, file);
    let mut previous: Result<Vec<Piece>, Error> = Ok(Vec::new());
    let mut written = 0u64;
    let mut write = |pieces: Result<Vec<Piece>, Error>| -> Result<(), Error> {
        for p in pieces? {
            output
                .write_all(&p.text)
                .map_err(|e| Error::io(out_label, csv::Error::from(e).into()))?;
            if let Some(e) = p.error {
                return Err(e);
            }
        }
        Ok(())
    };
    loop {
        let more = match read {
            Ok(more) => more,
            Err(e) => {
                write(std::mem::replace(&mut previous, Ok(Vec::new())))?;
                return Err(e);
            }
        };
        if current.len == 0 {
            write(std::mem::replace(&mut previous, Ok(Vec::new())))?;
            break;
        }
        let first = written;
        let batch = &current;
        let mut results = Ok(Vec::new());
        let done = std::mem::replace(&mut previous, Ok(Vec::new()));
        let (wrote, next_read) = rayon::in_place_scope(|s| {
            s.spawn(|_| {
                let e = Evaluation {
                    header: &header,
                    columns: &columns,
                    file,
                    selection,
                    robust,
                };
                results = e.batch(batch, first, piece, task)
            });
            let wrote = write(done);
            let next_read = if more {
                reader.read(BATCH_ROWS, task, &mut next, file)
            } else {
                next.len = 0;
                Ok(false)
            };
            (wrote, next_read)
        });
        wrote?;
        written += current.len as u64;
        progress.inc(current.len as u64);
        previous = results;
        read = next_read;
        std::mem::swap(&mut current, &mut next);
    }
    output.flush().map_err(|e| Error::io(out_label, e))?;
    Ok(written)
}

/// The CSV text of a piece of consecutive output rows: the rows before the piece's first
/// error, then that error.
struct Piece {
    text: Vec<u8>,
    error: Option<Error>,
}

/// What evaluating a batch needs.
struct Evaluation<'a> {
    header: &'a csv::StringRecord,
    columns: &'a Columns,
    file: &'a str,
    selection: &'a ColumnSelection,
    robust: Option<&'a RobustEvaluator<'a>>,
}

impl Evaluation<'_> {
    /// The output rows of `batch` (data rows `first..` of the file), formatted in
    /// parallel, in pieces of `piece` rows (raw lines tokenised `task` rows at a time);
    /// the batch's first read error (invalid UTF-8 in a raw batch) instead if it has one.
    fn batch(
        &self,
        batch: &Batch,
        first: u64,
        piece: usize,
        task: usize,
    ) -> Result<Vec<Piece>, Error> {
        if !batch.is_raw {
            let rows = &batch.records[..batch.len];
            return Ok(rows
                .par_chunks(piece)
                .enumerate()
                .map(|(p, chunk)| {
                    let parsed = chunk.iter().map(|(line, r)| (*line, self.parse(*line, r)));
                    self.piece(parsed.collect(), first + (p * piece) as u64)
                })
                .collect());
        }
        let raw = &batch.raw;
        let tasks: Vec<Result<Vec<Piece>, Error>> = raw
            .cuts
            .par_windows(2)
            .enumerate()
            .map(|(t, cut)| {
                // Each row is one line: the task starts this many lines into the file.
                let lines = raw.lines_before + (t * task) as u64;
                let mut reader = csv::ReaderBuilder::new()
                    .has_headers(false)
                    .flexible(true)
                    .from_reader(&raw.bytes[cut[0]..cut[1]]);
                let mut record = csv::StringRecord::new();
                let mut parsed = Vec::with_capacity(task);
                loop {
                    match reader.read_record(&mut record) {
                        Ok(true) => {
                            let line = record.position().map_or(0, |p| p.line()) + lines;
                            parsed.push((line, self.parse(line, &record)));
                        }
                        Ok(false) => break,
                        Err(e) => return Err(csv_error_after(self.file, &e, lines)),
                    }
                }
                let mut pieces = Vec::with_capacity(parsed.len().div_ceil(piece));
                let mut start = first + (t * task) as u64;
                // Each row moved once into its piece (`split_off` moved the rest each time).
                let mut rows = parsed.into_iter();
                loop {
                    let chunk: Vec<_> = rows.by_ref().take(piece).collect();
                    if chunk.is_empty() {
                        break;
                    }
                    let n = chunk.len() as u64;
                    pieces.push(self.piece(chunk, start));
                    start += n;
                }
                Ok(pieces)
            })
            .collect();
        let mut pieces = Vec::with_capacity(raw.rows.div_ceil(piece));
        for t in tasks {
            pieces.extend(t?);
        }
        Ok(pieces)
    }

    /// One record (on `line`) parsed.
    fn parse(&self, line: u64, record: &csv::StringRecord) -> Result<GraspRow, Error> {
        if record.len() != self.header.len() {
            return Err(Error::Line {
                file: self.file.to_string(),
                line,
                problem: format!(
                    "{} fields, the header has {}",
                    record.len(),
                    self.header.len()
                ),
            });
        }
        self.columns.parse(record, self.file, line)
    }

    /// The output rows of `parsed` (data rows `first..` of the file).
    fn piece(&self, parsed: Vec<(u64, Result<GraspRow, Error>)>, first: u64) -> Piece {
        let grasps: Vec<Grasp> = parsed.iter().flat_map(|r| &r.1).map(|r| r.grasp).collect();
        let mut known = self.selection.known_verdicts(&grasps).into_iter();
        let mut out = csv::Writer::from_writer(Vec::with_capacity(64 * parsed.len()));
        let mut buf = String::new();
        let mut error = None;
        for (k, (line, row)) in parsed.into_iter().enumerate() {
            let robust = |g: &Grasp| -> Result<Option<[String; 3]>, Error> {
                let Some(r) = self.robust else {
                    return Ok(None);
                };
                r.evaluate(g, first + k as u64)
                    .map(|p| Some(robust_fields(&p)))
                    .map_err(|e| Error::Line {
                        file: self.file.to_string(),
                        line,
                        problem: e.to_string(),
                    })
            };
            if let Err(e) = format_row(row, self.selection, &mut known, &mut out, &mut buf, robust)
            {
                error = Some(e);
                break;
            }
        }
        match out.into_inner() {
            Ok(text) => Piece { text, error },
            Err(e) => Piece {
                text: Vec::new(),
                error: Some(Error::io("<output>", e.into_error())),
            },
        }
    }
}

/// Writes one output row to `out`: the selected fields, then those of `p_fc` if
/// `robust_fields` gives them.
fn format_row(
    row: Result<GraspRow, Error>,
    selection: &ColumnSelection,
    known: &mut impl Iterator<Item = crate::evaluate::KnownVerdicts>,
    out: &mut csv::Writer<Vec<u8>>,
    buf: &mut String,
    robust_fields: impl FnOnce(&Grasp) -> Result<Option<[String; 3]>, Error>,
) -> Result<(), Error> {
    let row = row?;
    let known = known.next().unwrap_or_default();
    let extra = robust_fields(&row.grasp)?;
    let io = |e: csv::Error| Error::io("<output>", e.into());
    selection
        .write_fields_given(&row.id, &row.grasp, &row.torque, known, out, buf)
        .map_err(io)?;
    if let Some(extra) = extra {
        out.write_record(extra).map_err(io)?;
    } else {
        out.write_record(None::<&[u8]>).map_err(io)?;
    }
    Ok(())
}
