//! An error as the one line `main` prints: its causes joined, each said once, cut to
//! a bounded length.

/// The longest error line printed, in bytes: a message that quotes a field of a hostile
/// input (a megabyte of one CSV field) is cut there, saying how much was left out.
pub(crate) const MAX_ERROR_BYTES: usize = 400;

/// `msg` cut to at most [`MAX_ERROR_BYTES`] (on a character boundary), with the number of
/// bytes left out.
pub(crate) fn cut_message(msg: String) -> String {
    if msg.len() <= MAX_ERROR_BYTES {
        return msg;
    }
    let mut end = MAX_ERROR_BYTES;
    while !msg.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… ({} more bytes)", &msg[..end], msg.len() - end)
}

/// The error as one line: its causes joined by `: `, each said once (an I/O error's
/// cause is already part of its message), cut to [`MAX_ERROR_BYTES`].
pub(crate) fn one_line(e: &anyhow::Error) -> String {
    cut_message(joined(e))
}

fn joined(e: &anyhow::Error) -> String {
    let mut msg = String::new();
    for cause in e.chain() {
        let s = cause.to_string();
        if msg.contains(&s) {
            continue;
        }
        if !msg.is_empty() {
            msg.push_str(": ");
        }
        msg.push_str(&s);
    }
    msg
}
