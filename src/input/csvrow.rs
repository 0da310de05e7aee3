//! The grasp CSV format shared by `analyze` (input) and every grasp CSV trigrasp writes
//! (`sample`, `check --csv`, `agree --examples`): the grasp, then its torque frame, so
//! that `analyze` of a written file reproduces the file's own measures.

use nalgebra::{Point2, Vector2};
use trigrasp_core::{Contact, Friction, Grasp, TorqueFrame};

use crate::Error;

/// The required input columns of `trigrasp analyze`, in the order `sample` writes them.
pub const GRASP_COLUMNS: [&str; 14] = [
    "id",
    "x1",
    "y1",
    "nx1",
    "ny1",
    "x2",
    "y2",
    "nx2",
    "ny2",
    "x3",
    "y3",
    "nx3",
    "ny3",
    "half_angle_deg",
];

/// The optional input columns: torque reference point and divisor for the measures.
/// Every grasp CSV trigrasp writes has them, right after [`GRASP_COLUMNS`].
pub const OPTIONAL_COLUMNS: [&str; 3] = ["ref_x", "ref_y", "torque_scale"];

/// The columns of a grasp with its torque frame, as trigrasp writes them:
/// [`GRASP_COLUMNS`] then [`OPTIONAL_COLUMNS`].
///
/// ```
/// let c = trigrasp::input::framed_grasp_columns();
/// assert_eq!(c.len(), 17);
/// assert_eq!(c[14..], ["ref_x", "ref_y", "torque_scale"]);
/// ```
pub fn framed_grasp_columns() -> Vec<&'static str> {
    let mut c = GRASP_COLUMNS.to_vec();
    c.extend(OPTIONAL_COLUMNS);
    c
}

/// The torque frame's fields in [`OPTIONAL_COLUMNS`] order, as text that reads back bit
/// for bit.
pub fn frame_fields(t: &TorqueFrame) -> [String; 3] {
    [t.reference.x, t.reference.y, t.scale].map(|x| x.to_string())
}

/// Whether `name` is a column that some trigrasp output has beside the grasp (a
/// verdict, a measure, a simulated outcome…): `analyze` reads such a file and ignores
/// these. Any other unknown column is an error (a misspelt `ref_X` must not be
/// silently ignored).
fn is_output_column(name: &str) -> bool {
    crate::campaign::sample::sample_columns(false).contains(&name)
        || crate::campaign::validate::grasp_csv_columns().contains(&name)
        || crate::evaluate::ANALYZE_OUTPUT_COLUMNS.contains(&name)
        || crate::evaluate::ROBUST_COLUMNS.contains(&name)
        || name == "family"
}

/// One parsed input row.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspRow {
    /// The row's id, copied to the output.
    pub id: String,
    /// The grasp.
    pub grasp: Grasp,
    /// Torque reference point and divisor for the measures (default the origin and 1).
    pub torque: TorqueFrame,
}

/// Where each column is in the header.
#[derive(Clone, Debug)]
pub struct Columns {
    required: [usize; 14],
    optional: [Option<usize>; 3],
    /// Whether the friction column (`required[13]`) is `mu` instead of
    /// `half_angle_deg`.
    mu: bool,
}

/// The friction coefficient column, read instead of `half_angle_deg` (exactly one of
/// the two): `mu = tan(half-angle)`.
pub const MU_COLUMN: &str = "mu";

/// A grasp CSV opened for reading: records bounded by
/// [`crate::input::MAX_RECORD_BYTES`], rows of any length (a short row is an error of
/// [`Columns::parse`], naming it), and its header and [`Columns`] read and checked.
pub(crate) struct GraspCsv<R: std::io::Read> {
    /// The reader, positioned after the header.
    pub(crate) reader: csv::Reader<crate::input::RecordBound<R>>,
    /// The header row.
    pub(crate) header: csv::StringRecord,
    /// Where the grasp's fields are.
    pub(crate) columns: Columns,
}

impl<R: std::io::Read> GraspCsv<R> {
    /// Opens `input` (named `file` in errors) and checks its header
    /// ([`Columns::from_header`]).
    pub(crate) fn open(input: R, file: &str) -> Result<Self, Error> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .from_reader(crate::input::RecordBound::new(
                input,
                crate::input::MAX_RECORD_BYTES,
            ));
        let header = reader
            .headers()
            .map_err(|e| crate::input::bounded::csv_error(file, &e))?
            .clone();
        let columns = Columns::from_header(&header, file)?;
        Ok(Self {
            reader,
            header,
            columns,
        })
    }
}

impl Columns {
    /// Finds the columns by name. The columns of trigrasp's own outputs (verdicts,
    /// measures, simulation results) are accepted and ignored.
    ///
    /// The friction is `half_angle_deg` or `mu` (exactly one of the two).
    ///
    /// Edge cases: a missing required column, a column given twice, both or neither of
    /// `half_angle_deg` and `mu`, and a column that is neither read nor written by
    /// trigrasp (e.g. `ref_X`) are [`Error::Line`] errors on line 1 naming it.
    pub fn from_header(header: &csv::StringRecord, file: &str) -> Result<Self, Error> {
        let find = |name: &str| header.iter().position(|h| h.trim() == name);
        let header_error = |problem: String| Error::Line {
            file: file.to_string(),
            line: 1,
            problem,
        };
        for (i, h) in header.iter().enumerate() {
            let h = h.trim();
            if header.iter().take(i).any(|e| e.trim() == h) {
                return Err(header_error(format!("column {h:?} appears twice")));
            }
            let read =
                GRASP_COLUMNS.contains(&h) || OPTIONAL_COLUMNS.contains(&h) || h == MU_COLUMN;
            if !read && !is_output_column(h) {
                let lower = h.to_ascii_lowercase();
                let hint = GRASP_COLUMNS
                    .iter()
                    .chain(&OPTIONAL_COLUMNS)
                    .find(|c| **c == lower)
                    .map_or_else(String::new, |c| format!(" (did you mean {c}?)"));
                return Err(header_error(format!(
                    "unknown column {h:?}{hint}; analyze reads {} and optionally {}",
                    GRASP_COLUMNS.join(","),
                    OPTIONAL_COLUMNS.join(",")
                )));
            }
        }
        let mut required = [0; 14];
        let mut missing = Vec::new();
        for (slot, name) in required.iter_mut().zip(&GRASP_COLUMNS[..13]) {
            match find(name) {
                Some(i) => *slot = i,
                None => missing.push(*name),
            }
        }
        let mu = match (find(GRASP_COLUMNS[13]), find(MU_COLUMN)) {
            (Some(i), None) => {
                required[13] = i;
                false
            }
            (None, Some(i)) => {
                required[13] = i;
                true
            }
            (Some(_), Some(_)) => {
                return Err(header_error(
                    "columns half_angle_deg and mu both given: give exactly one".into(),
                ))
            }
            (None, None) => {
                missing.push("half_angle_deg (or mu)");
                false
            }
        };
        if !missing.is_empty() {
            return Err(Error::Line {
                file: file.to_string(),
                line: 1,
                problem: format!("header lacks column(s) {}", missing.join(", ")),
            });
        }
        Ok(Self {
            required,
            optional: OPTIONAL_COLUMNS.map(find),
            mu,
        })
    }

    /// Parses and validates one record (`line` is its 1-based line number).
    pub fn parse(
        &self,
        record: &csv::StringRecord,
        file: &str,
        line: u64,
    ) -> Result<GraspRow, Error> {
        let bad = |field: &str, problem: String| Error::Field {
            file: file.to_string(),
            line,
            field: field.to_string(),
            problem,
        };
        let text = |i: usize| record.get(i).unwrap_or("").trim();
        let parse = |name: &str, s: &str| -> Result<f64, Error> {
            let x: f64 = s
                .parse()
                .map_err(|_| bad(name, format!("{s:?} is not a number")))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(bad(name, format!("{s} is not a finite number")))
            }
        };
        let number = |k: usize| parse(GRASP_COLUMNS[k], text(self.required[k]));
        let contact = |f: usize| -> Result<Contact, Error> {
            let b = 1 + 4 * f;
            let p = Point2::new(number(b)?, number(b + 1)?);
            let n = Vector2::new(number(b + 2)?, number(b + 3)?);
            Contact::new(p, n).map_err(|e| {
                bad(
                    &format!("{},{}", GRASP_COLUMNS[b + 2], GRASP_COLUMNS[b + 3]),
                    e.to_string(),
                )
            })
        };
        let contacts = [contact(0)?, contact(1)?, contact(2)?];
        let friction = if self.mu {
            let mu = parse(MU_COLUMN, text(self.required[13]))?;
            Friction::from_mu(mu).map_err(|e| bad(MU_COLUMN, e.to_string()))?
        } else {
            Friction::from_half_angle_deg(number(13)?)
                .map_err(|e| bad("half_angle_deg", e.to_string()))?
        };
        let grasp = Grasp::new(contacts, friction);
        trigrasp_core::check_grasp_range(&grasp).map_err(|e| bad("x1..y3", e.to_string()))?;
        let optional = |k: usize, default: f64| match self.optional[k].map(text) {
            None | Some("") => Ok(default),
            Some(s) => parse(OPTIONAL_COLUMNS[k], s),
        };
        let reference = Point2::new(optional(0, 0.0)?, optional(1, 0.0)?);
        let torque_scale = optional(2, 1.0)?;
        let torque = TorqueFrame::new(reference, torque_scale).map_err(|e| {
            let field = match e {
                trigrasp_core::TorqueFrameError::BadScale { .. } => "torque_scale",
                _ => "ref_x,ref_y",
            };
            bad(field, e.to_string())
        })?;
        Ok(GraspRow {
            id: text(self.required[0]).to_string(),
            grasp,
            torque,
        })
    }
}

/// The 13 numbers of a grasp in column order, as text that reads back bit for bit.
pub fn grasp_fields(g: &Grasp) -> [String; 13] {
    let c = &g.contacts;
    [
        c[0].point.x,
        c[0].point.y,
        c[0].normal.x,
        c[0].normal.y,
        c[1].point.x,
        c[1].point.y,
        c[1].normal.x,
        c[1].normal.y,
        c[2].point.x,
        c[2].point.y,
        c[2].normal.x,
        c[2].normal.y,
        g.friction.half_angle_deg(),
    ]
    .map(|x| x.to_string())
}
