//! What a command prints on standard output: its report as text or JSON, written so
//! that a full disk or a closed pipe is an error, never a panic.

use std::io::Write;

use trigrasp::Error;

/// A run's report as it is printed: one JSON object with `--json`, else its text.
pub(crate) fn report_text<T: serde::Serialize>(
    report: &T,
    text: impl FnOnce(&T) -> String,
    json: bool,
) -> anyhow::Result<String> {
    Ok(if json {
        serde_json::to_string_pretty(report)? + "\n"
    } else {
        text(report)
    })
}

/// Writes `text` to standard output and flushes it; a failure (a full disk, a closed
/// pipe) is an error naming `<stdout>`, never a panic.
pub(crate) fn print_out(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|source| Error::Io {
            path: "<stdout>".into(),
            source,
        })?;
    Ok(())
}

/// Whether the error is a write to a pipe whose reader has gone (EPIPE).
pub(crate) fn is_broken_pipe(e: &anyhow::Error) -> bool {
    fn csv_pipe(e: &csv::Error) -> bool {
        matches!(e.kind(), csv::ErrorKind::Io(io) if io_pipe(io))
    }
    // A CSV writer's error arrives wrapped in an io::Error of kind Other.
    fn io_pipe(e: &std::io::Error) -> bool {
        e.kind() == std::io::ErrorKind::BrokenPipe
            || e.get_ref()
                .and_then(|inner| inner.downcast_ref::<csv::Error>())
                .is_some_and(csv_pipe)
    }
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>().is_some_and(io_pipe)
            || c.downcast_ref::<csv::Error>().is_some_and(csv_pipe)
    })
}
