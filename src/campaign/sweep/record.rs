//! What a sweep journals per unit of work, and the accumulator that turns units into a
//! report. A fresh run, a resumed run and `trigrasp merge` all build the report from
//! these records through [`Accumulator::add`], so they agree to the bit.

use serde::{Deserialize, Serialize};
use trigrasp_core::{Friction, Verdict};

use super::{
    is_paper_trapezoid, sim::SimCounts, CriticalTable, SweepConfig, SweepReport, SweepRow,
};
use crate::{
    campaign::Tally, evaluate::Distribution, evaluate::Evaluation, input::Scenario, Error,
};

/// One committed unit of a sweep: a grasp (at every half-angle), or the simulation at
/// one half-angle (with `--sim`, after all the grasps).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepUnit {
    /// One grasp.
    Grasp(GraspUnit),
    /// The simulation's counts at the next half-angle.
    Sim(SimCounts),
}

/// One grasp at every half-angle, compactly: the bits of its critical half-angle, two
/// verdict letters per half-angle (`f`, `m`, `n`: paper then exact), and the bits of α
/// (where the paper says force closure) and ε (where the exact test does), in
/// half-angle order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraspUnit {
    /// `critical_half_angle_deg.to_bits()`.
    pub c: u64,
    /// The verdicts.
    pub v: String,
    /// α bits.
    pub a: Vec<u64>,
    /// ε bits.
    pub e: Vec<u64>,
    /// With `--regions`, for the grasps whose regions are certified: the bits of the
    /// regions' size where the exact test says force closure, in half-angle order (one
    /// per ε); absent otherwise, so that a run without `--regions` journals what it
    /// always did.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub r: Vec<u64>,
}

fn letter(v: Verdict) -> char {
    match v {
        Verdict::ForceClosure => 'f',
        Verdict::Marginal => 'm',
        Verdict::None => 'n',
    }
}

fn verdict(c: u8) -> Option<Verdict> {
    match c {
        b'f' => Some(Verdict::ForceClosure),
        b'm' => Some(Verdict::Marginal),
        b'n' => Some(Verdict::None),
        _ => None,
    }
}

impl GraspUnit {
    /// From the critical angle and the `(paper, wrench, α, ε)` of each half-angle.
    pub(super) fn new(critical: f64, points: &[(Verdict, Verdict, f64, f64)]) -> Self {
        let mut u = GraspUnit {
            c: critical.to_bits(),
            v: String::with_capacity(2 * points.len()),
            a: Vec::new(),
            e: Vec::new(),
            r: Vec::new(),
        };
        for &(p, w, alpha, eps) in points {
            u.v.push(letter(p));
            u.v.push(letter(w));
            if p == Verdict::ForceClosure {
                u.a.push(alpha.to_bits());
            }
            if w == Verdict::ForceClosure {
                u.e.push(eps.to_bits());
            }
        }
        u
    }
}

/// Sums units into the sweep's tallies, measure lists and critical angles.
pub(crate) struct Accumulator {
    tallies: Vec<Tally>,
    alphas: Vec<Vec<f64>>,
    epsilons: Vec<Vec<f64>>,
    regions: Vec<Vec<f64>>,
    critical: Vec<f64>,
    sims: Vec<SimCounts>,
}

impl Accumulator {
    pub(crate) fn new(angles: usize) -> Self {
        Self {
            tallies: vec![Tally::default(); angles],
            alphas: vec![Vec::new(); angles],
            epsilons: vec![Vec::new(); angles],
            regions: vec![Vec::new(); angles],
            critical: Vec::new(),
            sims: Vec::new(),
        }
    }

    /// Grasps added.
    pub(crate) fn grasps(&self) -> u64 {
        self.critical.len() as u64
    }

    /// Half-angles simulated.
    pub(crate) fn sims(&self) -> usize {
        self.sims.len()
    }

    /// Adds one unit; a unit of another shape (a damaged or foreign journal) is an error
    /// naming `file`.
    pub(crate) fn add(&mut self, unit: &SweepUnit, file: &str) -> Result<(), Error> {
        let line = self.grasps() + self.sims.len() as u64 + 1;
        let bad = |problem: &str| Error::Line {
            file: file.to_string(),
            line,
            problem: format!("damaged sweep record: {problem}"),
        };
        match unit {
            SweepUnit::Grasp(g) => {
                let n = self.tallies.len();
                if !self.sims.is_empty() {
                    return Err(bad("a grasp after the simulation"));
                }
                if g.v.len() != 2 * n {
                    return Err(bad("wrong number of half-angles"));
                }
                let verdicts: Option<Vec<Verdict>> = g.v.bytes().map(verdict).collect();
                let verdicts = verdicts.ok_or_else(|| bad("not a verdict letter"))?;
                let fc = |k: usize| verdicts.iter().skip(k).step_by(2);
                let count = |k: usize| fc(k).filter(|v| **v == Verdict::ForceClosure).count();
                if count(0) != g.a.len() || count(1) != g.e.len() {
                    return Err(bad("measures do not match the verdicts"));
                }
                if !g.r.is_empty() && g.r.len() != g.e.len() {
                    return Err(bad("region sizes do not match the verdicts"));
                }
                let mut r = g.r.iter();
                let (mut a, mut e) = (g.a.iter().peekable(), g.e.iter().peekable());
                for k in 0..n {
                    let (p, w) = (verdicts[2 * k], verdicts[2 * k + 1]);
                    self.tallies[k].add(&Evaluation {
                        paper: p,
                        wrench: w,
                        wrench_margin: 0.0,
                    });
                    // The counts were checked: `next` has a value for each force closure.
                    if let (Verdict::ForceClosure, Some(x)) =
                        (p, a.next_if(|_| p == Verdict::ForceClosure))
                    {
                        self.alphas[k].push(f64::from_bits(*x));
                    }
                    if let (Verdict::ForceClosure, Some(x)) =
                        (w, e.next_if(|_| w == Verdict::ForceClosure))
                    {
                        self.epsilons[k].push(f64::from_bits(*x));
                        if let Some(size) = r.next() {
                            self.regions[k].push(f64::from_bits(*size));
                        }
                    }
                }
                self.critical.push(f64::from_bits(g.c));
            }
            SweepUnit::Sim(s) => {
                if self.sims.len() >= self.tallies.len() {
                    return Err(bad("more simulated half-angles than half-angles"));
                }
                self.sims.push(*s);
            }
        }
        Ok(())
    }

    /// The report over the units added.
    pub(crate) fn report(
        self,
        scenario: &Scenario,
        config: &SweepConfig,
        frictions: &[Friction],
        elapsed_s: f64,
    ) -> SweepReport {
        let sim = config.sim.is_some();
        let regions = config.regions.is_some();
        let mut sims = self.sims.into_iter();
        let rows: Vec<SweepRow> = self
            .tallies
            .into_iter()
            .zip(self.alphas)
            .zip(self.epsilons)
            .zip(self.regions)
            .zip(frictions)
            .map(|((((t, a), e), r), f)| SweepRow {
                half_angle_deg: f.half_angle_deg(),
                tally: t,
                measure_deg: Distribution::of(a),
                epsilon: Distribution::of(e),
                sim: if sim {
                    Some(sims.next().unwrap_or_default().point())
                } else {
                    None
                },
                regions: regions.then(|| Distribution::of(r)),
            })
            .collect();
        let grasps = self.critical.len() as u64;
        let critical = CriticalTable::from_values(self.critical);
        let count = |pred: fn(f64) -> bool| {
            critical
                .rows()
                .iter()
                .filter(|r| pred(r.critical_half_angle_deg))
                .map(|r| r.grasps)
                .sum()
        };
        let torque = scenario.torque;
        SweepReport {
            scenario: scenario.name.clone(),
            grasps,
            seed: config.seed,
            explicit: config.explicit,
            torque_reference: [torque.reference.x, torque.reference.y],
            torque_scale: torque.scale,
            paper_trapezoid: is_paper_trapezoid(scenario),
            rows,
            critical_zero: count(|c| c == 0.0),
            critical_infinite: count(f64::is_infinite),
            critical,
            elapsed_s,
        }
    }
}
