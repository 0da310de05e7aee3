//! Counting verdicts of the two methods side by side.

use std::collections::BTreeMap;

use serde::Serialize;
use trigrasp_core::Verdict;

use crate::evaluate::Evaluation;

fn slot(v: Verdict) -> usize {
    match v {
        Verdict::ForceClosure => 0,
        Verdict::Marginal => 1,
        Verdict::None => 2,
    }
}

/// The 3×3 confusion matrix of paper verdicts (rows) against wrench verdicts (columns),
/// in the order force closure, marginal, none. Serialised (`sweep --json`), it says so:
/// `{"rows": "paper", "columns": "wrench", "order": ["force_closure", "marginal",
/// "none"], "matrix": [[…], […], […]]}`.
///
/// ```
/// use trigrasp::{evaluate::Evaluation, campaign::Tally};
/// use trigrasp_core::Verdict;
/// let mut t = Tally::default();
/// t.add(&Evaluation { paper: Verdict::ForceClosure, wrench: Verdict::None, wrench_margin: -0.1 });
/// assert_eq!((t.grasps(), t.disagreements()), (1, 1));
/// assert_eq!(t.kinds()["paper=force_closure,wrench=none"], 1);
/// let v = serde_json::to_value(t).unwrap();
/// assert_eq!((v["rows"].as_str(), v["columns"].as_str()), (Some("paper"), Some("wrench")));
/// assert_eq!(v["order"][2], "none");
/// assert_eq!(v["matrix"][0][2], 1); // paper force closure, wrench none
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// `matrix[paper][wrench]`.
    pub matrix: [[u64; 3]; 3],
}

impl Tally {
    /// Counts one grasp.
    pub fn add(&mut self, e: &Evaluation) {
        self.matrix[slot(e.paper)][slot(e.wrench)] += 1;
    }

    /// Adds another tally.
    pub fn merge(&mut self, other: &Tally) {
        for (r, o) in self.matrix.iter_mut().zip(other.matrix) {
            for (x, y) in r.iter_mut().zip(o) {
                *x += y;
            }
        }
    }

    /// All grasps counted.
    pub fn grasps(&self) -> u64 {
        self.matrix.iter().flatten().sum()
    }

    /// Grasps with this paper verdict.
    pub fn paper(&self, v: Verdict) -> u64 {
        self.matrix[slot(v)].iter().sum()
    }

    /// Grasps with this wrench verdict.
    pub fn wrench(&self, v: Verdict) -> u64 {
        self.matrix.iter().map(|r| r[slot(v)]).sum()
    }

    /// Grasps where the verdicts differ.
    pub fn disagreements(&self) -> u64 {
        self.grasps() - (0..3).map(|i| self.matrix[i][i]).sum::<u64>()
    }

    /// The non-zero disagreement cells, keyed `paper=…,wrench=…`.
    pub fn kinds(&self) -> BTreeMap<String, u64> {
        let mut out = BTreeMap::new();
        for p in Verdict::ALL {
            for w in Verdict::ALL {
                let n = self.matrix[slot(p)][slot(w)];
                if p != w && n > 0 {
                    out.insert(format!("paper={p},wrench={w}"), n);
                }
            }
        }
        out
    }
}

impl Serialize for Tally {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        // The label of each row and column, placed where `slot` counts it.
        let mut order = [""; 3];
        for v in Verdict::ALL {
            order[slot(v)] = v.as_str();
        }
        let mut st = s.serialize_struct("Tally", 4)?;
        st.serialize_field("rows", "paper")?;
        st.serialize_field("columns", "wrench")?;
        st.serialize_field("order", &order)?;
        st.serialize_field("matrix", &self.matrix)?;
        st.end()
    }
}

/// A fraction with its binomial standard error, `sqrt(p (1 − p) / n)`.
///
/// ```
/// let (p, se) = trigrasp::campaign::fraction(1394, 10_000);
/// assert_eq!(p, 0.1394);
/// assert!((se - 0.003464).abs() < 1e-6);
/// ```
pub fn fraction(count: u64, n: u64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 0.0);
    }
    let p = count as f64 / n as f64;
    (p, (p * (1.0 - p) / n as f64).sqrt())
}

/// The two-sided 95% normal quantile.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval of a binomial proportion at 95%: `(lo, hi)`, within [0, 1]
/// and sensible at 0 and n successes (where the normal interval collapses).
///
/// ```text
/// p = k/n,  centre = (p + z²/2n) / (1 + z²/n),
/// half = z·sqrt(p(1 − p)/n + z²/4n²) / (1 + z²/n),   z = 1.96
/// ```
///
/// ```
/// let (lo, hi) = trigrasp::campaign::wilson_interval(0, 100);
/// assert_eq!(lo, 0.0);
/// assert!((hi - 0.0370).abs() < 1e-4);
/// assert_eq!(trigrasp::campaign::wilson_interval(0, 0), (0.0, 1.0));
/// ```
pub fn wilson_interval(successes: u64, n: u64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (successes as f64, n as f64);
    let p = k / n;
    let z2 = Z95 * Z95;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    // At 0 and n successes the ends are exactly 0 and 1 (rounding would leave ±1e-17).
    let lo = if successes == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if k == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    (lo, hi)
}
