//! `analyze` over the forms a grasp CSV can take beyond plain lines (quoted fields,
//! CRLF or CR line ends, blank lines, no final newline, a BOM, long and bad rows), each
//! far enough into a file of many batches that the reading switches from raw lines to
//! the CSV parser mid-file: the output and the error reported are those of the plain
//! file, the line numbers those of the file.

use trigrasp::evaluate::{analyze_selected, ColumnSelection};
use trigrasp::output::Progress;

const HEADER: &str = "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg";
/// Fig. 8(a) of the paper: force closure by both tests.
const CLOSES: &str = "1.5,0,0,1,4.5,0,0,1,3,2.598076211353316,0,-1,10";
/// Rows: more than two batches of 16384.
const ROWS: usize = 40_000;

fn rows() -> Vec<String> {
    (0..ROWS).map(|i| format!("{i},{CLOSES}")).collect()
}

fn file(rows: &[String], end: &str) -> Vec<u8> {
    let mut s = String::from(HEADER);
    for r in rows {
        s.push_str(end);
        s.push_str(r);
    }
    s.push_str(end);
    s.into_bytes()
}

fn analyze(input: &[u8]) -> Result<String, String> {
    let mut out = Vec::new();
    let s = ColumnSelection::verdicts_only();
    analyze_selected(input, "in.csv", &mut out, &Progress::hidden(), &s, None)
        .map(|_| String::from_utf8(out).unwrap())
        .map_err(|e| e.to_string())
}

/// The output for ids `0..ROWS`, written independently of `analyze`.
fn expected() -> String {
    let mut s = String::from("id,paper,wrench\n");
    for i in 0..ROWS {
        s.push_str(&format!("{i},force_closure,force_closure\n"));
    }
    s
}

#[test]
fn every_line_form_gives_the_plain_output() {
    let plain = rows();
    assert_eq!(analyze(&file(&plain, "\n")).unwrap(), expected());
    assert_eq!(analyze(&file(&plain, "\r\n")).unwrap(), expected());
    assert_eq!(analyze(&file(&plain, "\r")).unwrap(), expected());
    let mut no_final = file(&plain, "\n");
    no_final.pop();
    assert_eq!(analyze(&no_final).unwrap(), expected());
    let mut bom = b"\xef\xbb\xbf".to_vec();
    bom.extend(file(&plain, "\n"));
    assert_eq!(analyze(&bom).unwrap(), expected());
    // A quoted id, a blank line and a CRLF line end, mid-file.
    let mut mixed = plain.clone();
    mixed[20_000] = format!("\"20000\",{CLOSES}");
    mixed[25_000] = format!("\n25000,{CLOSES}");
    mixed[30_000] = format!("30000,{CLOSES}\r");
    assert_eq!(analyze(&file(&mixed, "\n")).unwrap(), expected());
    // A blank line right after a CRLF header.
    let mut s = format!("{HEADER}\r\n\n").into_bytes();
    s.extend(file(&plain, "\n").split_off(HEADER.len() + 1));
    assert_eq!(analyze(&s).unwrap(), expected());
}

#[test]
fn ids_with_commas_quotes_and_newlines_are_written_quoted() {
    let mut r = rows();
    r.truncate(3);
    r[0] = format!("\"a,b\",{CLOSES}");
    r[1] = format!("\"line\nbreak\",{CLOSES}");
    r[2] = format!("\"say \"\"x\"\"\",{CLOSES}");
    let out = analyze(&file(&r, "\n")).unwrap();
    assert_eq!(
        out,
        "id,paper,wrench\n\"a,b\",force_closure,force_closure\n\
         \"line\nbreak\",force_closure,force_closure\n\
         \"say \"\"x\"\"\",force_closure,force_closure\n"
    );
}

#[test]
fn a_header_alone_gives_a_header_alone() {
    assert_eq!(analyze(HEADER.as_bytes()).unwrap(), "id,paper,wrench\n");
    assert_eq!(
        analyze(format!("{HEADER}\n\n\n").as_bytes()).unwrap(),
        "id,paper,wrench\n"
    );
    assert!(analyze(b"")
        .unwrap_err()
        .starts_with("in.csv:1: header lacks column(s) id,"));
}

#[test]
fn errors_name_the_first_bad_row_and_its_line() {
    let bad = |i: usize| format!("{i},abc,0,0,1,4.5,0,0,1,3,2.598076211353316,0,-1,10");
    let not_a_number = |line: usize| format!("in.csv:{line}: field x1: \"abc\" is not a number");
    let mut r = rows();
    r[39_999] = bad(39_999);
    let mut no_final = file(&r, "\n");
    no_final.pop();
    assert_eq!(analyze(&no_final).unwrap_err(), not_a_number(40_001));
    // After the switch to the CSV parser at a quoted field.
    let mut r = rows();
    r[20_000] = format!("\"20000\",{CLOSES}");
    r[30_000] = bad(30_000);
    assert_eq!(analyze(&file(&r, "\n")).unwrap_err(), not_a_number(30_002));
    // After a blank line: lines count it.
    let mut r = rows();
    r[25_000] = format!("\n25000,{CLOSES}");
    r[30_000] = bad(30_000);
    assert_eq!(analyze(&file(&r, "\n")).unwrap_err(), not_a_number(30_003));
}

#[test]
fn a_read_error_comes_before_the_bad_rows_of_its_batch_only() {
    // Batches of 16384 rows: rows 16384.. are the second. Invalid UTF-8 is a read
    // error, which stops its batch before any of it is evaluated.
    let with = |bad_row: usize, utf8_row: usize| {
        let mut f = file(&rows(), "\n");
        let mut rows: Vec<Vec<u8>> = f.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
        rows[1 + bad_row] = format!("{bad_row},abc,0,0,1,4.5,0,0,1,3,1,0,-1,10").into_bytes();
        rows[1 + utf8_row] = b"\xff\xfe,1,0,0,1,4.5,0,0,1,3,1,0,-1,10".to_vec();
        f = rows.join(&b'\n');
        analyze(&f).unwrap_err()
    };
    assert_eq!(
        with(16_383, 16_384),
        "in.csv:16385: field x1: \"abc\" is not a number"
    );
    assert_eq!(with(16_384, 16_385), "in.csv:16387: invalid UTF-8");
    assert_eq!(with(16_390, 16_385), "in.csv:16387: invalid UTF-8");
    assert_eq!(
        with(32_767, 32_768),
        "in.csv:32769: field x1: \"abc\" is not a number"
    );
}

#[test]
fn a_record_too_long_is_refused_with_its_line() {
    let mut r = rows();
    r[30_000] = "7".repeat(2 << 20);
    assert_eq!(
        analyze(&file(&r, "\n")).unwrap_err(),
        "in.csv:30002: a record longer than 1048576 bytes"
    );
    // Long but within the bound: a row with too few fields.
    r[30_000] = "7".repeat(600 << 10);
    assert_eq!(
        analyze(&file(&r, "\n")).unwrap_err(),
        "in.csv:30002: 1 fields, the header has 14"
    );
}

/// The line an error names is the one an editor shows the bad row on, whatever ends the
/// lines: the CSV parser's own position is where the previous record ended, one line
/// early after a blank line and on every row of a CRLF file, and line 1 throughout a
/// file of lone `\r` ends.
#[test]
fn error_lines_count_crlf_cr_and_blank_lines_as_an_editor_does() {
    let bad = format!("7,abc,{}", &CLOSES[CLOSES.find(',').unwrap() + 1..]);
    let not_a_number = |line: usize| format!("in.csv:{line}: field x1: \"abc\" is not a number");
    for rows_before in [1, 30_000] {
        let mut r: Vec<String> = rows().into_iter().take(rows_before).collect();
        r.push(bad.clone());
        // Row k is on line k + 2 (after the header line).
        let line = rows_before + 2;
        for end in ["\n", "\r\n", "\r"] {
            assert_eq!(
                analyze(&file(&r, end)).unwrap_err(),
                not_a_number(line),
                "{end:?}, {rows_before} rows before"
            );
            // A blank line right before the bad row.
            let mut blank = r.clone();
            blank[rows_before] = format!("{end}{bad}");
            assert_eq!(
                analyze(&file(&blank, end)).unwrap_err(),
                not_a_number(line + 1),
                "{end:?} and a blank line, {rows_before} rows before"
            );
        }
        // A quoted field spanning two lines before the bad row: it starts on the line of
        // its quote, the bad row one line later than otherwise.
        let mut quoted = r.clone();
        quoted[rows_before - 1] = format!("\"two\r\nlines\",{CLOSES}");
        assert_eq!(
            analyze(&file(&quoted, "\r\n")).unwrap_err(),
            not_a_number(line + 1)
        );
    }
    // Invalid UTF-8 and a record too long, in a CRLF file.
    let mut r: Vec<String> = rows().into_iter().take(5).collect();
    r.push("7".repeat(2 << 20));
    assert_eq!(
        analyze(&file(&r, "\r\n")).unwrap_err(),
        "in.csv:7: a record longer than 1048576 bytes"
    );
    let mut f = file(&rows()[..5], "\r\n");
    f.extend(b"\xff\xfe,1,0,0,1,4.5,0,0,1,3,1,0,-1,10\r\n");
    assert_eq!(analyze(&f).unwrap_err(), "in.csv:7: invalid UTF-8");
}
