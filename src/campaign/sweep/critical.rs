//! `critical.csv`: the distribution of critical half-angles over a sweep's grasps, and
//! the exact force-closure fraction it implies at every friction.

use std::io::Read;

use serde::Serialize;

use crate::Error;

/// The columns of `critical.csv`.
pub const CRITICAL_COLUMNS: [&str; 4] = [
    "critical_half_angle_deg",
    "grasps",
    "cumulative_grasps",
    "fc_fraction_above",
];

/// Grasps sharing one critical half-angle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CriticalRow {
    /// The critical half-angle, degrees (`0`: any friction closes; `inf`: none below 90°).
    pub critical_half_angle_deg: f64,
    /// How many grasps have exactly this critical angle.
    pub grasps: u64,
    /// How many have this one or a smaller one.
    pub cumulative_grasps: u64,
}

/// The empirical distribution of critical half-angles: one row per distinct value,
/// ascending.
///
/// A grasp is force closure at half-angle `a` exactly when its critical angle is below
/// `a` (the set of closing half-angles is open), so the exact fraction at every friction
/// follows:
///
/// ```text
/// fc_fraction(a) = #{ grasps : critical < a } / grasps
///                = cumulative_grasps of the last row with critical < a, / grasps
/// fc_fraction_above (a column) = cumulative_grasps / grasps: the fraction at every
///                                a in (this row's angle, the next row's]
/// ```
///
/// ```
/// let t = trigrasp::campaign::sweep::CriticalTable::from_values(vec![0.0, 5.0, 0.0, f64::INFINITY]);
/// assert_eq!(t.rows().len(), 3);
/// assert_eq!(t.fc_count_at(5.0), 2);   // critical 5 is not force closure at 5
/// assert_eq!(t.fc_count_at(5.5), 3);
/// assert_eq!(t.fc_fraction_at(89.0), 0.75);
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CriticalTable {
    grasps: u64,
    rows: Vec<CriticalRow>,
}

impl CriticalTable {
    /// From the critical angles of all the grasps (any order; NaN is not expected and
    /// sorts last).
    pub fn from_values(mut values: Vec<f64>) -> Self {
        values.sort_by(f64::total_cmp);
        let mut rows: Vec<CriticalRow> = Vec::new();
        for (k, v) in values.iter().enumerate() {
            match rows.last_mut() {
                Some(r) if r.critical_half_angle_deg == *v => {
                    r.grasps += 1;
                    r.cumulative_grasps += 1;
                }
                _ => rows.push(CriticalRow {
                    critical_half_angle_deg: *v,
                    grasps: 1,
                    cumulative_grasps: k as u64 + 1,
                }),
            }
        }
        Self {
            grasps: values.len() as u64,
            rows,
        }
    }

    /// How many grasps in all.
    pub fn grasps(&self) -> u64 {
        self.grasps
    }

    /// The rows, ascending.
    pub fn rows(&self) -> &[CriticalRow] {
        &self.rows
    }

    /// How many grasps are force closure at half-angle `a`: those with critical < `a`.
    pub fn fc_count_at(&self, a: f64) -> u64 {
        let k = self.rows.partition_point(|r| r.critical_half_angle_deg < a);
        if k == 0 {
            0
        } else {
            self.rows[k - 1].cumulative_grasps
        }
    }

    /// The force-closure fraction at half-angle `a` (0 with no grasps).
    pub fn fc_fraction_at(&self, a: f64) -> f64 {
        if self.grasps == 0 {
            0.0
        } else {
            self.fc_count_at(a) as f64 / self.grasps as f64
        }
    }

    /// The rows as `critical.csv` fields, numbers that read back bit for bit.
    pub fn csv_rows(&self) -> impl Iterator<Item = [String; 4]> + '_ {
        self.rows.iter().map(|r| {
            [
                r.critical_half_angle_deg.to_string(),
                r.grasps.to_string(),
                r.cumulative_grasps.to_string(),
                (r.cumulative_grasps as f64 / self.grasps as f64).to_string(),
            ]
        })
    }

    /// Reads a `critical.csv` back (`file` names it in errors).
    ///
    /// ```
    /// let csv = "critical_half_angle_deg,grasps,cumulative_grasps,fc_fraction_above\n0,2,2,0.5\ninf,2,4,1\n";
    /// let t = trigrasp::campaign::sweep::CriticalTable::read(csv.as_bytes(), "critical.csv")?;
    /// assert_eq!((t.grasps(), t.fc_count_at(1.0)), (4, 2));
    /// # Ok::<(), trigrasp::Error>(())
    /// ```
    pub fn read(input: impl Read, file: &str) -> Result<Self, Error> {
        let mut reader = csv::Reader::from_reader(input);
        let mut rows: Vec<CriticalRow> = Vec::new();
        for (k, record) in reader.records().enumerate() {
            let line = k as u64 + 2;
            let record = record.map_err(|e| crate::input::bounded::csv_error(file, &e))?;
            let field = |i: usize| record.get(i).unwrap_or("");
            let bad = |i: usize| Error::Field {
                file: file.to_string(),
                line,
                field: CRITICAL_COLUMNS[i].to_string(),
                problem: format!("{:?} is not valid here", field(i)),
            };
            let angle: f64 = field(0).parse().map_err(|_| bad(0))?;
            let grasps: u64 = field(1).parse().map_err(|_| bad(1))?;
            let cumulative: u64 = field(2).parse().map_err(|_| bad(2))?;
            let previous = rows.last().map_or(0, |r| r.cumulative_grasps);
            if rows
                .last()
                .is_some_and(|r| r.critical_half_angle_deg >= angle)
            {
                return Err(bad(0));
            }
            if cumulative != previous + grasps {
                return Err(bad(2));
            }
            rows.push(CriticalRow {
                critical_half_angle_deg: angle,
                grasps,
                cumulative_grasps: cumulative,
            });
        }
        Ok(Self {
            grasps: rows.last().map_or(0, |r| r.cumulative_grasps),
            rows,
        })
    }
}
