//! `trigrasp analyze`: verdicts for every row of a grasp CSV, streamed in order.

use std::io::{Read, Write};

use rayon::prelude::*;
use trigrasp_core::Grasp;

use crate::evaluate::ColumnSelection;
use crate::evaluate::{robust_fields, RobustEvaluator};
use crate::input::bounded::csv_error;
use crate::input::csvrow::{Columns, GraspCsv, GraspRow};
use crate::output::columns::ROBUST_COLUMNS;
use crate::{output::Progress, Error};

/// Rows read, evaluated in parallel and written per batch: memory stays bounded by the
/// batch, whatever the file's length.
pub const BATCH_ROWS: usize = 16_384;

/// Rows evaluated together by one task, so that the verdicts run on the batch paths
/// ([`ColumnSelection::known_verdicts`]); one row per task with `p_fc` (each row costs
/// milliseconds: spread over the threads row by row).
const PIECE_ROWS: usize = 256;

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
        mut reader,
        header,
        columns,
    } = GraspCsv::open(input, file)?;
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
    // A pipeline of three stages over two record buffers: while the pool evaluates
    // batch k, this thread writes batch k - 1's rows and reads batch k + 1 (records
    // reused, not reallocated per row). Errors come as without the pipeline: a batch's
    // rows are written (their errors reported) before a later batch's read error, and a
    // read error stops its own batch before any of it is evaluated. The pool formats
    // the rows too: this thread writes whole pieces of CSV text.
    let (mut current, mut next) = (Batch::default(), Batch::default());
    let mut read: Result<bool, Error> = current.read(&mut reader, file);
    let mut previous: Vec<Piece> = Vec::new();
    let mut written = 0u64;
    let mut write = |pieces: Vec<Piece>| -> Result<(), Error> {
        for p in pieces {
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
                write(std::mem::take(&mut previous))?;
                return Err(e);
            }
        };
        if current.len == 0 {
            write(std::mem::take(&mut previous))?;
            break;
        }
        let first = written;
        let rows = &current.records[..current.len];
        let mut results = Vec::new();
        let done = std::mem::take(&mut previous);
        let (wrote, next_read) = rayon::in_place_scope(|s| {
            s.spawn(|_| {
                results = evaluate(rows, first, &header, &columns, file, selection, robust)
            });
            let wrote = write(done);
            let next_read = if more {
                next.read(&mut reader, file)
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

/// Up to [`BATCH_ROWS`] records with their line numbers; `len` of them are this batch's.
#[derive(Default)]
struct Batch {
    records: Vec<(u64, csv::StringRecord)>,
    len: usize,
}

impl Batch {
    /// Reads the next batch over the old one; whether more rows may follow.
    fn read<R: Read>(&mut self, reader: &mut csv::Reader<R>, file: &str) -> Result<bool, Error> {
        self.len = 0;
        while self.len < BATCH_ROWS {
            if self.records.len() == self.len {
                self.records.push((0, csv::StringRecord::new()));
            }
            let (line, record) = &mut self.records[self.len];
            match reader.read_record(record) {
                Ok(true) => {
                    *line = record.position().map_or(0, |p| p.line());
                    self.len += 1;
                }
                Ok(false) => return Ok(false),
                Err(e) => return Err(csv_error(file, &e)),
            }
        }
        Ok(true)
    }
}

/// The CSV text of a piece of consecutive output rows: the rows before the piece's first
/// error, then that error.
struct Piece {
    text: Vec<u8>,
    error: Option<Error>,
}

/// The output rows of `rows` (data rows `first..` of the file), formatted in parallel.
fn evaluate(
    rows: &[(u64, csv::StringRecord)],
    first: u64,
    header: &csv::StringRecord,
    columns: &Columns,
    file: &str,
    selection: &ColumnSelection,
    robust: Option<&RobustEvaluator>,
) -> Vec<Piece> {
    let piece = if robust.is_some() { 1 } else { PIECE_ROWS };
    rows.par_chunks(piece)
        .enumerate()
        .map(|(p, chunk)| {
            let parsed: Vec<Result<GraspRow, Error>> = chunk
                .iter()
                .map(|(line, record)| {
                    if record.len() != header.len() {
                        return Err(Error::Line {
                            file: file.to_string(),
                            line: *line,
                            problem: format!(
                                "{} fields, the header has {}",
                                record.len(),
                                header.len()
                            ),
                        });
                    }
                    columns.parse(record, file, *line)
                })
                .collect();
            let grasps: Vec<Grasp> = parsed.iter().flatten().map(|r| r.grasp).collect();
            let mut known = selection.known_verdicts(&grasps).into_iter();
            let mut out = csv::Writer::from_writer(Vec::with_capacity(64 * chunk.len()));
            let mut buf = String::new();
            let mut error = None;
            for (k, row) in parsed.into_iter().enumerate() {
                match format_row(row, selection, &mut known, &mut out, &mut buf, |g| {
                    let Some(r) = robust else { return Ok(None) };
                    r.evaluate(g, first + (p * piece + k) as u64)
                        .map(|p| Some(robust_fields(&p)))
                        .map_err(|e| Error::Line {
                            file: file.to_string(),
                            line: chunk[k].0,
                            problem: e.to_string(),
                        })
                }) {
                    Ok(()) => {}
                    Err(e) => {
                        error = Some(e);
                        break;
                    }
                }
            }
            let text = out.into_inner().map_err(|e| e.into_error());
            match text {
                Ok(text) => Piece { text, error },
                Err(e) => Piece {
                    text: Vec::new(),
                    error: Some(Error::io("<output>", csv::Error::from(e).into())),
                },
            }
        })
        .collect()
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
