//! `trigrasp analyze`: verdicts for every row of a grasp CSV, streamed in order.

use std::io::{Read, Write};

use rayon::prelude::*;

use crate::evaluate::ColumnSelection;
use crate::evaluate::{robust_fields, RobustEvaluator};
use crate::input::bounded::csv_error;
use crate::input::csvrow::GraspCsv;
use crate::output::columns::ROBUST_COLUMNS;
use crate::{output::Progress, Error};

/// Rows read, evaluated in parallel and written per batch: memory stays bounded by the
/// batch, whatever the file's length.
pub const BATCH_ROWS: usize = 16_384;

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
    let mut writer = csv::Writer::from_writer(output);
    let out_label = "<output>";
    let mut header_out = selection.names();
    if robust.is_some() {
        header_out.extend(ROBUST_COLUMNS);
    }
    writer
        .write_record(header_out)
        .map_err(|e| Error::io(out_label, e.into()))?;
    let mut batch: Vec<(u64, csv::StringRecord)> = Vec::with_capacity(BATCH_ROWS);
    let mut written = 0u64;
    let mut done = false;
    while !done {
        batch.clear();
        while batch.len() < BATCH_ROWS {
            let mut record = csv::StringRecord::new();
            match reader.read_record(&mut record) {
                Ok(true) => {
                    let line = record.position().map_or(0, |p| p.line());
                    batch.push((line, record));
                }
                Ok(false) => {
                    done = true;
                    break;
                }
                Err(e) => return Err(csv_error(file, &e)),
            }
        }
        let first = written;
        let results: Vec<Result<Vec<String>, Error>> = batch
            .par_iter()
            .enumerate()
            .map(|(k, (line, record))| {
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
                let row = columns.parse(record, file, *line)?;
                let mut out = selection.fields(&row.id, &row.grasp, &row.torque);
                if let Some(r) = robust {
                    let p = r
                        .evaluate(&row.grasp, first + k as u64)
                        .map_err(|e| Error::Line {
                            file: file.to_string(),
                            line: *line,
                            problem: e.to_string(),
                        })?;
                    out.extend(robust_fields(&p));
                }
                Ok(out)
            })
            .collect();
        for r in results {
            writer
                .write_record(&r?)
                .map_err(|e| Error::io(out_label, e.into()))?;
            written += 1;
        }
        progress.inc(batch.len() as u64);
    }
    writer.flush().map_err(|e| Error::io(out_label, e))?;
    Ok(written)
}
