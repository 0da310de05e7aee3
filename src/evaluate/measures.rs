//! The four measures of one grasp, as output columns, and their distribution over many.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::campaign::stats::{rank_correlation, ranks};
use crate::output::columns::MEASURE_COLUMNS;
use trigrasp_core::{
    critical_half_angle_deg, ferrari_canny_with_verdict, paper_measure, Grasp, PaperOutcome,
    TorqueFrame, Verdict,
};

/// The measures of one grasp.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp_core::{paper_test, wrench_test, Contact, Friction, Grasp, TorqueFrame};
/// let h = 3.0 * 3f64.sqrt() / 2.0;
/// let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
/// let g = Grasp::new(
///     [c(1.5, 0.0, 0.0, 1.0), c(4.5, 0.0, 0.0, 1.0), c(3.0, h, 0.0, -1.0)],
///     Friction::from_half_angle_deg(10.0).unwrap(),
/// );
/// let frame = TorqueFrame::new(Point2::new(3.0, 4.0 * h / 9.0), 1.0).unwrap();
/// let m = trigrasp::evaluate::Measures::of(&g, &paper_test(&g), wrench_test(&g).verdict, &frame);
/// assert!((m.measure_deg - 20.0).abs() < 1e-9);
/// assert_eq!(m.fields()[3], "0");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Measures {
    /// The paper's α, degrees, apex convention (0 unless the paper says force closure).
    pub measure_deg: f64,
    /// Ferrari–Canny ε, L1 (0 unless the exact test says force closure).
    pub epsilon: f64,
    /// Ferrari–Canny ε, L∞.
    pub epsilon_linf: f64,
    /// The critical half-angle, degrees (`inf` when none below 90° closes the grasp).
    pub critical_half_angle_deg: f64,
}

impl Measures {
    /// All four, from the grasp, its paper outcome, the exact test's verdict on it and
    /// the torque frame.
    pub fn of(grasp: &Grasp, paper: &PaperOutcome, wrench: Verdict, frame: &TorqueFrame) -> Self {
        let e = ferrari_canny_with_verdict(grasp, frame, wrench);
        Self {
            measure_deg: paper_measure(grasp, paper).alpha_deg,
            epsilon: e.l1,
            epsilon_linf: e.linf,
            critical_half_angle_deg: critical_half_angle_deg(grasp),
        }
    }

    /// The values in [`MEASURE_COLUMNS`] order, as text that reads back bit for bit.
    pub fn fields(&self) -> [String; 4] {
        [
            self.measure_deg,
            self.epsilon,
            self.epsilon_linf,
            self.critical_half_angle_deg,
        ]
        .map(|x| x.to_string())
    }
}

/// Mean and quartiles of one measure over a set of grasps. Serialised (`--json`), the
/// mean and quartiles of no value are `null`, not 0.
///
/// ```
/// let none = serde_json::to_value(trigrasp::evaluate::Distribution::of(vec![])).unwrap();
/// assert_eq!(none["count"], 0);
/// assert!(none["mean"].is_null() && none["median"].is_null());
/// let one = serde_json::to_value(trigrasp::evaluate::Distribution::of(vec![0.0])).unwrap();
/// assert_eq!(one["mean"], 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Distribution {
    /// How many values.
    pub count: u64,
    /// Their mean (0 in memory when there are none; `null` serialised).
    pub mean: f64,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
}

impl Serialize for Distribution {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        // A statistic over no value does not exist: null, never a made-up 0.
        let stat = |v: f64| (self.count > 0).then_some(v);
        let mut st = s.serialize_struct("Distribution", 5)?;
        st.serialize_field("count", &self.count)?;
        st.serialize_field("mean", &stat(self.mean))?;
        st.serialize_field("q1", &stat(self.q1))?;
        st.serialize_field("median", &stat(self.median))?;
        st.serialize_field("q3", &stat(self.q3))?;
        st.end()
    }
}

impl Distribution {
    /// From the values, sorted here; quantiles interpolate linearly between order
    /// statistics (type 7, the default of R and NumPy). Infinite values count in the
    /// quantiles but make the mean infinite.
    ///
    /// ```
    /// let d = trigrasp::evaluate::Distribution::of(vec![4.0, 1.0, 3.0, 2.0]);
    /// assert_eq!((d.count, d.mean, d.q1, d.median, d.q3), (4, 2.5, 1.75, 2.5, 3.25));
    /// ```
    pub fn of(mut values: Vec<f64>) -> Self {
        if values.is_empty() {
            return Self::default();
        }
        values.sort_by(f64::total_cmp);
        let n = values.len();
        let q = |p: f64| {
            let h = p * (n - 1) as f64;
            let (lo, frac) = (h.floor() as usize, h - h.floor());
            if lo + 1 < n && frac > 0.0 {
                values[lo] + frac * (values[lo + 1] - values[lo])
            } else {
                values[lo]
            }
        };
        Self {
            count: n as u64,
            mean: values.iter().sum::<f64>() / n as f64,
            q1: q(0.25),
            median: q(0.5),
            q3: q(0.75),
        }
    }
}

/// The distribution of each measure over the force-closure grasps of a run: α over the
/// paper's, the others over the exact test's.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct MeasureSummary {
    /// α over the paper's force-closure grasps.
    pub measure_deg: Distribution,
    /// ε (L1) over the exact test's force-closure grasps.
    pub epsilon: Distribution,
    /// ε (L∞) over the exact test's force-closure grasps.
    pub epsilon_linf: Distribution,
    /// The critical half-angle over the exact test's force-closure grasps.
    pub critical_half_angle_deg: Distribution,
    /// Spearman rank correlation of each pair of measures (`a~b`) over the grasps both
    /// methods call force closure. A low critical angle is good, so it correlates
    /// negatively with the others when they agree.
    pub spearman: BTreeMap<String, f64>,
}

/// Collects the measures of force-closure grasps for a [`MeasureSummary`].
#[derive(Clone, Debug, Default)]
pub struct MeasureCollector {
    alpha: Vec<f64>,
    epsilon: Vec<f64>,
    epsilon_linf: Vec<f64>,
    critical: Vec<f64>,
    both: Vec<[f64; 4]>,
}

impl MeasureCollector {
    /// Records one grasp's measures, given which method called it force closure.
    pub fn add(&mut self, m: &Measures, paper_fc: bool, wrench_fc: bool) {
        if paper_fc {
            self.alpha.push(m.measure_deg);
        }
        if wrench_fc {
            self.epsilon.push(m.epsilon);
            self.epsilon_linf.push(m.epsilon_linf);
            self.critical.push(m.critical_half_angle_deg);
        }
        if paper_fc && wrench_fc {
            self.both.push([
                m.measure_deg,
                m.epsilon,
                m.epsilon_linf,
                m.critical_half_angle_deg,
            ]);
        }
    }

    /// Adds another collector's values (the summary sorts them, so the order of merging
    /// does not change it).
    pub fn merge(&mut self, other: MeasureCollector) {
        self.alpha.extend(other.alpha);
        self.epsilon.extend(other.epsilon);
        self.epsilon_linf.extend(other.epsilon_linf);
        self.critical.extend(other.critical);
        self.both.extend(other.both);
    }

    /// The summary.
    pub fn finish(self) -> MeasureSummary {
        let ranks: Vec<Vec<f64>> = (0..4)
            .map(|k| ranks(&self.both.iter().map(|m| m[k]).collect::<Vec<_>>()))
            .collect();
        let mut spearman = BTreeMap::new();
        for a in 0..4 {
            for b in a + 1..4 {
                let key = format!("{}~{}", MEASURE_COLUMNS[a], MEASURE_COLUMNS[b]);
                spearman.insert(key, rank_correlation(&ranks[a], &ranks[b]));
            }
        }
        MeasureSummary {
            spearman,
            measure_deg: Distribution::of(self.alpha),
            epsilon: Distribution::of(self.epsilon),
            epsilon_linf: Distribution::of(self.epsilon_linf),
            critical_half_angle_deg: Distribution::of(self.critical),
        }
    }
}
