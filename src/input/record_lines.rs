//! The line on which each CSV record starts, as an editor numbers lines: `\n`, `\r\n` and
//! a lone `\r` each end one line.
//!
//! The CSV parser's own positions cannot give it: a record's position there is where the
//! previous record ended, so a record after a blank line, or any record of a CRLF file
//! (the `\n` of `\r\n` is read as the start of the next record), is reported one line
//! early, and a file with lone `\r` ends is all on line 1.

use std::collections::VecDeque;

/// How many records' lines are kept for readers that ask late (or never): more than
/// one read-ahead buffer of the CSV reader holds (8 KiB, two bytes a record at least).
const KEPT: usize = 8192;

/// Lines counted over a byte stream, and the line of each record that begins in it.
///
/// ```text
/// line:    1 + (number of \r) + (number of \n not right after a \r)
/// record:  begins at the first byte after a record end (or the start) that is not \r, \n
/// ```
#[derive(Debug)]
pub(crate) struct RecordLines {
    line: u64,
    after_cr: bool,
    between: bool,
    started: u64,
    starts: VecDeque<(u64, u64)>,
}

impl RecordLines {
    /// At line 1, before the first record.
    pub(crate) fn new() -> Self {
        Self {
            line: 1,
            after_cr: false,
            between: true,
            started: 0,
            starts: VecDeque::new(),
        }
    }

    /// The line of the next byte.
    pub(crate) fn line(&self) -> u64 {
        self.line
    }

    /// The line on which the record being read starts (`None` between records).
    pub(crate) fn current_start(&self) -> Option<u64> {
        (!self.between)
            .then(|| self.starts.back().map(|&(_, line)| line))
            .flatten()
    }

    /// Counts `bytes`, the next ones the parser consumed, noting where a record begins;
    /// returns how many of them are in a record (the blank lines before one are not).
    pub(crate) fn consume(&mut self, bytes: &[u8]) -> usize {
        let mut rest = bytes;
        if self.between {
            match rest.iter().position(|&b| b != b'\r' && b != b'\n') {
                Some(k) => {
                    self.count(&rest[..k]);
                    rest = &rest[k..];
                    if self.starts.len() == KEPT {
                        self.starts.pop_front();
                    }
                    self.starts.push_back((self.started, self.line));
                    self.started += 1;
                    self.between = false;
                }
                None => {
                    self.count(rest);
                    return 0;
                }
            }
        }
        self.count(rest);
        rest.len()
    }

    /// The parser has just ended a record.
    pub(crate) fn record_ended(&mut self) {
        self.between = true;
    }

    /// The line on which record `index` (0-based, in the order the parser reads them)
    /// starts, if it has started and is still kept; the records before it are
    /// forgotten.
    pub(crate) fn line_of(&mut self, index: u64) -> Option<u64> {
        while self.starts.front().is_some_and(|&(i, _)| i < index) {
            self.starts.pop_front();
        }
        self.starts
            .front()
            .filter(|&&(i, _)| i == index)
            .map(|&(_, line)| line)
    }

    fn count(&mut self, bytes: &[u8]) {
        for k in memchr::memchr2_iter(b'\r', b'\n', bytes) {
            let cr = bytes[k] == b'\r';
            let after_cr = if k == 0 {
                self.after_cr
            } else {
                bytes[k - 1] == b'\r'
            };
            if cr || !after_cr {
                self.line += 1;
            }
        }
        if let Some(&last) = bytes.last() {
            self.after_cr = last == b'\r';
        }
    }
}

/// The lines `bytes` end: [`RecordLines`]'s count, from a line start.
pub(crate) fn lines_in(bytes: &[u8]) -> u64 {
    let mut l = RecordLines::new();
    l.count(bytes);
    l.line - 1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The records' lines by splitting the text into lines first, independently.
    fn by_lines(text: &str) -> Vec<u64> {
        let unified = text.replace("\r\n", "\n").replace('\r', "\n");
        let mut out = Vec::new();
        for (i, l) in unified.split('\n').enumerate() {
            if !l.is_empty() {
                out.push(i as u64 + 1);
            }
        }
        out
    }

    #[test]
    fn records_start_on_the_lines_an_editor_shows() {
        for text in [
            "a,b\n1,2\n3,4\n",
            "a,b\r\n1,2\r\n3,4\r\n",
            "a,b\r1,2\r3,4\r",
            "a,b\n\n1,2\n\n\n3,4",
            "a,b\r\n\r\n1,2\r\n\n3,4\r\n",
            "\n\na,b\r\r1,2\n\r\n3,4",
        ] {
            // Every split of the bytes into chunks counts the same.
            for chunk in [1, 2, 3, 100] {
                let mut l = RecordLines::new();
                let mut r = csv_core::Reader::new();
                let (mut out, mut ends) = ([0u8; 64], [0usize; 8]);
                for piece in text.as_bytes().chunks(chunk) {
                    let mut input = piece;
                    while !input.is_empty() {
                        let (res, nin, _, _) = r.read_record(input, &mut out, &mut ends);
                        l.consume(&input[..nin]);
                        input = &input[nin..];
                        if let csv_core::ReadRecordResult::Record = res {
                            l.record_ended();
                        }
                    }
                }
                let lines: Vec<u64> = (0..3).filter_map(|i| l.line_of(i)).collect();
                assert_eq!(lines, by_lines(text), "{text:?} in chunks of {chunk}");
            }
        }
    }

    #[test]
    fn the_lines_of_a_prefix() {
        assert_eq!(lines_in(b"a\r\nb\rc\n\nd"), 4);
        assert_eq!(lines_in(b""), 0);
        assert_eq!(lines_in(b"a,b\r"), 1);
    }
}
