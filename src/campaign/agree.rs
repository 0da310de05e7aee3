//! `trigrasp agree`: the agreement study between the paper's method and the exact wrench
//! test over families of random grasps.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::Serialize;
use trigrasp_core::{paper_test, Degenerate, Grasp, Verdict};

use crate::{campaign::Tally, evaluate::Evaluation, grasps::Family, output::Progress};

/// What to run.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AgreeConfig {
    /// Grasps per family.
    pub grasps: u64,
    /// The seed.
    pub seed: u64,
    /// The smallest half-angle drawn, degrees.
    pub min_half_angle_deg: f64,
    /// The largest half-angle drawn, degrees.
    pub max_half_angle_deg: f64,
    /// How many disagreeing grasps to keep per family and kind (the lowest indices).
    pub examples: usize,
    /// Width of the half-angle bands of the breakdown, degrees.
    pub band_deg: f64,
}

impl Default for AgreeConfig {
    fn default() -> Self {
        Self {
            grasps: 1_000_000,
            seed: 1,
            min_half_angle_deg: 1.0,
            max_half_angle_deg: 60.0,
            examples: 5,
            band_deg: 10.0,
        }
    }
}

/// A disagreeing grasp, kept to be replayed.
#[derive(Clone, Debug, Serialize)]
pub struct Example {
    /// Its family.
    pub family: Family,
    /// Its index in the family's stream.
    pub index: u64,
    /// The grasp.
    pub grasp: Grasp,
    /// Both verdicts.
    pub evaluation: Evaluation,
}

/// One half-angle band of the breakdown.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Band {
    /// Lower edge, degrees.
    pub from_deg: f64,
    /// Upper edge, degrees.
    pub to_deg: f64,
    /// Grasps in the band.
    pub grasps: u64,
    /// Force closure by the wrench test.
    pub wrench_force_closure: u64,
    /// Disagreements.
    pub disagreements: u64,
}

/// The study's result for one family.
#[derive(Clone, Debug, Serialize)]
pub struct FamilyReport {
    /// The family.
    pub family: Family,
    /// Grasps drawn.
    pub grasps: u64,
    /// Force closure by the paper's method.
    pub paper_force_closure: u64,
    /// Force closure by the wrench test.
    pub wrench_force_closure: u64,
    /// Disagreements in all.
    pub disagreements: u64,
    /// By kind (`paper=…,wrench=…`).
    pub kinds: BTreeMap<String, u64>,
    /// By cause (see [`cause`]).
    pub causes: BTreeMap<String, u64>,
    /// By kind, then cause: which causes make up each kind.
    pub causes_by_kind: BTreeMap<String, BTreeMap<String, u64>>,
    /// The confusion matrix, `[paper][wrench]` in the order force closure, marginal, none.
    pub matrix: [[u64; 3]; 3],
    /// By half-angle band.
    pub bands: Vec<Band>,
    /// A few disagreeing grasps per kind.
    pub examples: Vec<Example>,
}

/// The whole study.
#[derive(Clone, Debug, Serialize)]
pub struct AgreeReport {
    /// What was run.
    pub config: AgreeConfig,
    /// One report per family.
    pub families: Vec<FamilyReport>,
}

impl AgreeReport {
    /// A readable table.
    pub fn to_text(&self) -> String {
        let c = &self.config;
        let mut s = format!(
            "agreement of paper vs wrench verdicts, {} grasps per family, half-angle uniform in [{}°, {}°) \
             (lattice families: 10°, 30°, 45° or 60° in [{}°, {}°]), seed {}\n",
            c.grasps,
            c.min_half_angle_deg,
            c.max_half_angle_deg,
            c.min_half_angle_deg,
            c.max_half_angle_deg,
            c.seed
        );
        s += &format!(
            "{:<17} {:>10} {:>10} {:>10} {:>8}  kinds; causes\n",
            "family", "grasps", "paper_fc", "wrench_fc", "disagree"
        );
        for f in &self.families {
            let kinds: Vec<String> = f
                .kinds
                .iter()
                .chain(&f.causes)
                .map(|(k, n)| format!("{k}: {n}"))
                .collect();
            s += &format!(
                "{:<17} {:>10} {:>10} {:>10} {:>8}  {}\n",
                f.family.name(),
                f.grasps,
                f.paper_force_closure,
                f.wrench_force_closure,
                f.disagreements,
                if kinds.is_empty() {
                    "-".into()
                } else {
                    kinds[..f.kinds.len()].join(", ") + "; " + &kinds[f.kinds.len()..].join(", ")
                }
            );
        }
        s
    }
}

/// Runs the study on every family in [`Family::ALL`].
pub fn agree(config: &AgreeConfig, progress: &Progress) -> AgreeReport {
    let families = Family::ALL
        .iter()
        .map(|&f| run_family(f, config, progress))
        .collect();
    AgreeReport {
        config: config.clone(),
        families,
    }
}

/// The cause of a disagreement, as one name. First, where the paper is silent (the
/// paper trace's [`Degenerate`], `docs/spec.md` §2.3):
///
/// - `three_coincident_contacts` (all three contacts at one point), `coincident_contacts`
///   (two), `collinear_contacts`, `candidate_at_third_contact`;
///
/// otherwise, the geometric cause:
///
/// - `edges_in_half_plane`: the six cone edges lie in one closed half-plane, so no
///   positive contact forces can balance (Proposition 2 fails) although three lines of
///   action meet (the paper's double-cone reading of Proposition 3);
/// - `edges_span_plane`: the edges do span the plane, but no three forces whose lines
///   meet in a point balance with positive magnitudes.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// use trigrasp::campaign::agree::cause;
/// use trigrasp_core::{Contact, Friction, Grasp};
/// let f = Friction::from_half_angle_deg(30.0).unwrap();
/// let at = |x: f64, y: f64, nx: f64, ny: f64| {
///     Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap()
/// };
/// // Three normals within 60° of +y: every cone edge points up.
/// let up = Grasp::new([at(0.0, 0.0, 0.0, 1.0), at(1.0, 0.0, 0.3, 1.0), at(2.0, 0.0, -0.3, 1.0)], f);
/// assert_eq!(cause(&up), "collinear_contacts");
/// let up = Grasp::new([at(0.0, 0.0, 0.0, 1.0), at(1.0, 0.5, 0.3, 1.0), at(2.0, 0.0, -0.3, 1.0)], f);
/// assert_eq!(cause(&up), "edges_in_half_plane");
/// ```
pub fn cause(grasp: &Grasp) -> &'static str {
    let [a, b, c] = grasp.contacts.map(|c| c.point);
    match paper_test(grasp).trace.degenerate {
        Some(Degenerate::CoincidentContacts(..)) if a == b && b == c => "three_coincident_contacts",
        Some(Degenerate::CoincidentContacts(..)) => "coincident_contacts",
        Some(Degenerate::CollinearContacts) => "collinear_contacts",
        Some(Degenerate::CandidateAtThirdContact(_)) => "candidate_at_third_contact",
        Some(_) => "degenerate",
        None if grasp.edges_span_plane() => "edges_span_plane",
        None => "edges_in_half_plane",
    }
}

fn run_family(family: Family, c: &AgreeConfig, progress: &Progress) -> FamilyReport {
    let band_count =
        (((c.max_half_angle_deg - c.min_half_angle_deg) / c.band_deg).ceil() as usize).max(1);
    let band_of = |d: f64| (((d - c.min_half_angle_deg) / c.band_deg) as usize).min(band_count - 1);
    let mut tally = Tally::default();
    let mut bands: Vec<Band> = (0..band_count)
        .map(|b| Band {
            from_deg: c.min_half_angle_deg + b as f64 * c.band_deg,
            to_deg: (c.min_half_angle_deg + (b + 1) as f64 * c.band_deg).min(c.max_half_angle_deg),
            ..Band::default()
        })
        .collect();
    let mut examples: Vec<Example> = Vec::new();
    let mut per_kind: BTreeMap<(Verdict, Verdict), usize> = BTreeMap::new();
    let mut causes: BTreeMap<String, u64> = BTreeMap::new();
    let mut causes_by_kind: BTreeMap<String, BTreeMap<String, u64>> = BTreeMap::new();
    let chunk = 1 << 16;
    let mut start = 0;
    while start < c.grasps {
        let end = (start + chunk).min(c.grasps);
        let batch: Vec<(u64, Grasp, Evaluation)> = (start..end)
            .into_par_iter()
            .map(|i| {
                let g = family.grasp(c.seed, i, c.min_half_angle_deg, c.max_half_angle_deg);
                (i, g, Evaluation::of(&g))
            })
            .collect();
        for (index, grasp, e) in batch {
            tally.add(&e);
            let band = &mut bands[band_of(grasp.friction.half_angle_deg())];
            band.grasps += 1;
            band.wrench_force_closure += u64::from(e.wrench == Verdict::ForceClosure);
            if !e.agrees() {
                band.disagreements += 1;
                let why = cause(&grasp);
                *causes.entry(why.to_string()).or_default() += 1;
                *causes_by_kind
                    .entry(kind(e.paper, e.wrench))
                    .or_default()
                    .entry(why.to_string())
                    .or_default() += 1;
                let kept = per_kind.entry((e.paper, e.wrench)).or_default();
                if *kept < c.examples {
                    *kept += 1;
                    examples.push(Example {
                        family,
                        index,
                        grasp,
                        evaluation: e,
                    });
                }
            }
        }
        progress.inc(end - start);
        start = end;
    }
    FamilyReport {
        family,
        grasps: tally.grasps(),
        paper_force_closure: tally.paper(Verdict::ForceClosure),
        wrench_force_closure: tally.wrench(Verdict::ForceClosure),
        disagreements: tally.disagreements(),
        kinds: tally.kinds(),
        causes,
        causes_by_kind,
        matrix: tally.matrix,
        bands,
        examples,
    }
}

/// The name of a disagreement's kind, as [`Tally::kinds`] spells it.
fn kind(paper: Verdict, wrench: Verdict) -> String {
    format!("paper={paper},wrench={wrench}")
}
