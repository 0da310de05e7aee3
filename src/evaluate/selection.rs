//! Which of `analyze`'s output columns a run computes: only those asked for.

use trigrasp_core::{
    critical_half_angle_deg, ferrari_canny_with_verdict, paper_measure, paper_test, paper_verdict,
    paper_verdicts, wrench_test, wrench_verdict, wrench_verdicts, Grasp, TorqueFrame, Verdict,
};

use crate::output::columns::ANALYZE_OUTPUT_COLUMNS;
use crate::{Error, Setting};

/// A subset of [`ANALYZE_OUTPUT_COLUMNS`], in the order asked for. Each row computes only
/// what its columns need, and every value is bit for bit the one the full row has:
///
/// ```text
/// paper                 paper_verdict          (paper_test's verdict when α is asked for)
/// wrench                wrench_verdict         (wrench_test's when its margin is asked for)
/// wrench_margin         wrench_test
/// measure_deg           paper_measure(paper_test)
/// epsilon, epsilon_linf ferrari_canny_with_verdict(exact verdict)
/// critical_half_angle   critical_half_angle_deg
/// ```
///
/// ```
/// use trigrasp::evaluate::ColumnSelection;
/// let s = ColumnSelection::parse("id,wrench,epsilon")?;
/// assert_eq!(s.names(), ["id", "wrench", "epsilon"]);
/// assert_eq!(ColumnSelection::verdicts_only().names(), ["id", "paper", "wrench"]);
/// assert_eq!(ColumnSelection::all().names(), trigrasp::output::columns::ANALYZE_OUTPUT_COLUMNS);
/// assert!(ColumnSelection::parse("id,Epsilon").is_err()); // names are exact
/// assert!(ColumnSelection::parse("id,id").is_err());
/// # Ok::<(), trigrasp::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ColumnSelection {
    /// Indices into [`ANALYZE_OUTPUT_COLUMNS`], in output order.
    columns: Vec<usize>,
}

/// Verdicts of one grasp known beforehand, for [`ColumnSelection::fields_given`]: each,
/// when given, the one [`ColumnSelection::fields`] would compute itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct KnownVerdicts {
    /// [`paper_verdict`] of the grasp.
    pub paper: Option<Verdict>,
    /// [`wrench_verdict`] of the grasp.
    pub wrench: Option<Verdict>,
}

/// Positions in [`ANALYZE_OUTPUT_COLUMNS`].
const ID: usize = 0;
const PAPER: usize = 1;
const WRENCH: usize = 2;
const MARGIN: usize = 3;
const MEASURE: usize = 4;
const EPSILON: usize = 5;
const EPSILON_LINF: usize = 6;
const CRITICAL: usize = 7;

impl ColumnSelection {
    /// Every column, in [`ANALYZE_OUTPUT_COLUMNS`] order (what `analyze` writes by default).
    pub fn all() -> Self {
        Self {
            columns: (0..ANALYZE_OUTPUT_COLUMNS.len()).collect(),
        }
    }

    /// `id,paper,wrench`: the two verdicts, no measure.
    pub fn verdicts_only() -> Self {
        Self {
            columns: vec![ID, PAPER, WRENCH],
        }
    }

    /// A comma-separated list of column names (each of [`ANALYZE_OUTPUT_COLUMNS`], at most
    /// once, at least one).
    ///
    /// Edge cases: an unknown name (names are exact: `Epsilon` is unknown), a repeated
    /// one or an empty list is an [`Error::Usage`] naming [`Setting::Columns`].
    pub fn parse(list: &str) -> Result<Self, Error> {
        let mut columns = Vec::new();
        for name in list.split(',').map(str::trim) {
            let Some(i) = ANALYZE_OUTPUT_COLUMNS.iter().position(|c| *c == name) else {
                return Err(Error::usage(
                    Setting::Columns,
                    format!(
                        "unknown column {name:?}: the columns are {}",
                        ANALYZE_OUTPUT_COLUMNS.join(", ")
                    ),
                ));
            };
            if columns.contains(&i) {
                return Err(Error::usage(
                    Setting::Columns,
                    format!("column {name:?} is given twice"),
                ));
            }
            columns.push(i);
        }
        Ok(Self { columns })
    }

    /// The column names, in output order.
    pub fn names(&self) -> Vec<&'static str> {
        self.columns
            .iter()
            .map(|&i| ANALYZE_OUTPUT_COLUMNS[i])
            .collect()
    }

    fn has(&self, column: usize) -> bool {
        self.columns.contains(&column)
    }

    /// The selected fields of one row, as text that reads back bit for bit.
    pub fn fields(&self, id: &str, grasp: &Grasp, frame: &TorqueFrame) -> Vec<String> {
        self.fields_given(id, grasp, frame, KnownVerdicts::default())
    }

    /// The verdicts [`ColumnSelection::fields`] would compute one grasp at a time by the
    /// verdict-only paths, for many grasps at once by the batch paths ([`paper_verdicts`],
    /// [`wrench_verdicts`]: the same verdicts bit for bit); none where it takes them
    /// from the full tests instead (α or the margin asked for) or needs none.
    ///
    /// ```
    /// use trigrasp::evaluate::ColumnSelection;
    /// use trigrasp::grasps::random_grasp;
    /// use trigrasp_core::{paper_trapezoid, Friction, TorqueFrame, Verdict};
    /// let f = Friction::from_half_angle_deg(10.0).unwrap();
    /// let gs: Vec<_> = (0..9).map(|i| random_grasp(&paper_trapezoid(), f, 1, i)).collect();
    /// let s = ColumnSelection::verdicts_only();
    /// let known = s.known_verdicts(&gs);
    /// // Grasp 3 of seed 1 closes by both tests, grasp 4 by neither.
    /// assert_eq!((known[3].paper, known[3].wrench), (Some(Verdict::ForceClosure), Some(Verdict::ForceClosure)));
    /// assert_eq!(known[4].wrench, Some(Verdict::None));
    /// let frame = TorqueFrame::new(nalgebra::Point2::origin(), 1.0).unwrap();
    /// for (g, k) in gs.iter().zip(known) {
    ///     assert_eq!(s.fields_given("a", g, &frame, k), s.fields("a", g, &frame));
    /// }
    /// // With the margin asked for, the wrench verdict comes from the full test.
    /// let m = ColumnSelection::parse("id,wrench,wrench_margin")?;
    /// assert_eq!(m.known_verdicts(&gs[..1])[0].wrench, None);
    /// # Ok::<(), trigrasp::Error>(())
    /// ```
    pub fn known_verdicts(&self, grasps: &[Grasp]) -> Vec<KnownVerdicts> {
        let mut known = vec![KnownVerdicts::default(); grasps.len()];
        let mut out = vec![Verdict::None; grasps.len()];
        if self.has(PAPER) && !self.has(MEASURE) {
            paper_verdicts(grasps, &mut out);
            known
                .iter_mut()
                .zip(&out)
                .for_each(|(k, &v)| k.paper = Some(v));
        }
        if self.needs_wrench_verdict() && !self.has(MARGIN) {
            wrench_verdicts(grasps, &mut out);
            known
                .iter_mut()
                .zip(&out)
                .for_each(|(k, &v)| k.wrench = Some(v));
        }
        known
    }

    /// Whether a selected column needs the exact verdict.
    fn needs_wrench_verdict(&self) -> bool {
        self.has(WRENCH) || self.has(EPSILON) || self.has(EPSILON_LINF)
    }

    /// [`ColumnSelection::fields`], with the verdicts in `known` taken as given (they must
    /// be the grasp's: from [`ColumnSelection::known_verdicts`]) instead of computed.
    pub fn fields_given(
        &self,
        id: &str,
        grasp: &Grasp,
        frame: &TorqueFrame,
        known: KnownVerdicts,
    ) -> Vec<String> {
        let mut fields = Vec::with_capacity(self.columns.len());
        self.each_field(id, grasp, frame, known, &mut String::new(), |f| {
            fields.push(f.to_string())
        });
        fields
    }

    /// [`ColumnSelection::fields_given`], written as the fields of one CSV record to `out`
    /// (the record not terminated), the numbers formatted in `buf` (reused: no allocation
    /// per field); the same texts, byte for byte.
    pub(crate) fn write_fields_given<W: std::io::Write>(
        &self,
        id: &str,
        grasp: &Grasp,
        frame: &TorqueFrame,
        known: KnownVerdicts,
        out: &mut csv::Writer<W>,
        buf: &mut String,
    ) -> csv::Result<()> {
        let mut result = Ok(());
        self.each_field(id, grasp, frame, known, buf, |f| {
            if result.is_ok() {
                result = out.write_field(f);
            }
        });
        result
    }

    /// Calls `emit` with the text of each selected field in order, numbers and verdicts
    /// formatted by `Display` (as `to_string` does) in `buf`.
    fn each_field(
        &self,
        id: &str,
        grasp: &Grasp,
        frame: &TorqueFrame,
        known: KnownVerdicts,
        buf: &mut String,
        mut emit: impl FnMut(&str),
    ) {
        use std::fmt::Write as _;
        let outcome = self.has(MEASURE).then(|| paper_test(grasp));
        let paper = self.has(PAPER).then(|| match &outcome {
            Some(p) => p.verdict,
            None => known.paper.unwrap_or_else(|| paper_verdict(grasp)),
        });
        let test = self.has(MARGIN).then(|| wrench_test(grasp));
        let wrench = self.needs_wrench_verdict().then(|| match &test {
            Some(t) => t.verdict,
            None => known.wrench.unwrap_or_else(|| wrench_verdict(grasp)),
        });
        let epsilon = (self.has(EPSILON) || self.has(EPSILON_LINF))
            .then(|| wrench.map(|v| ferrari_canny_with_verdict(grasp, frame, v)))
            .flatten();
        for &c in &self.columns {
            buf.clear();
            // Writing into a String cannot fail.
            let _ = match c {
                ID => buf.write_str(id),
                PAPER => paper.map_or(Ok(()), |v| write!(buf, "{v}")),
                WRENCH => wrench.map_or(Ok(()), |v| write!(buf, "{v}")),
                MARGIN => test
                    .as_ref()
                    .map_or(Ok(()), |t| write!(buf, "{}", t.margin)),
                MEASURE => outcome.as_ref().map_or(Ok(()), |p| {
                    write!(buf, "{}", paper_measure(grasp, p).alpha_deg)
                }),
                EPSILON => epsilon.map_or(Ok(()), |e| write!(buf, "{}", e.l1)),
                EPSILON_LINF => epsilon.map_or(Ok(()), |e| write!(buf, "{}", e.linf)),
                CRITICAL => write!(buf, "{}", critical_half_angle_deg(grasp)),
                // Every index comes from ANALYZE_OUTPUT_COLUMNS.
                _ => Ok(()),
            };
            emit(buf);
        }
    }
}
