//! `trigrasp analyze`: verdicts for every row of a grasp CSV, streamed in order.

use std::io::{Read, Write};

use rayon::prelude::*;

use crate::input::bounded::csv_error;
use crate::input::csvrow::GraspCsv;
use crate::output::columns::ANALYZE_OUTPUT_COLUMNS;
use crate::{evaluate::Evaluation, output::Progress, Error};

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
    let GraspCsv {
        mut reader,
        header,
        columns,
    } = GraspCsv::open(input, file)?;
    let mut writer = csv::Writer::from_writer(output);
    let out_label = "<output>";
    writer
        .write_record(ANALYZE_OUTPUT_COLUMNS)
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
        let results: Vec<Result<Vec<String>, Error>> = batch
            .par_iter()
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
                let row = columns.parse(record, file, *line)?;
                let (e, m) = Evaluation::measured(&row.grasp, &row.torque);
                let mut out = vec![
                    row.id,
                    e.paper.to_string(),
                    e.wrench.to_string(),
                    e.wrench_margin.to_string(),
                ];
                out.extend(m.fields());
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
