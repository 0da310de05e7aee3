//! The search of one scenario: a grid per edge triple, then pattern searches.

use trigrasp_core::{
    contact_regions, critical_half_angle_deg, ferrari_canny_with_verdict, wrench_verdict, Contact,
    EdgeGrasp, Friction, Grasp, Polygon, TorqueFrame, Verdict,
};

use crate::evaluate::RobustEvaluator;

use super::{
    BestConfig, Objective, CRITICAL_RESOLUTION_DEG, CRITICAL_TOLERANCE, EDGE_MARGIN,
    REGION_TOLERANCE,
};

/// A grasp's standing: compared lexicographically, larger is better.
pub(super) type Score = (f64, f64);

/// A triple's best grasp (its standing and edge parameters), if any, and the grasps
/// evaluated to find it.
pub(super) type TripleBest = (Option<(Score, [f64; 3])>, u64);

/// The worst standing: a grasp the objective cannot rank (not force closure, or two
/// contacts at one point).
const UNRANKED: Score = (f64::NEG_INFINITY, f64::NEG_INFINITY);

/// The search of one scenario: the polygon's edges, the friction, the frame.
pub(super) struct Search<'a> {
    pub(super) polygon: &'a Polygon,
    pub(super) friction: Friction,
    pub(super) frame: &'a TorqueFrame,
    pub(super) config: BestConfig,
    /// The `p_fc` estimator (when a noise is given).
    pub(super) robust: Option<RobustEvaluator<'a>>,
}

impl Search<'_> {
    pub(super) fn grasp(&self, edges: [usize; 3], u: [f64; 3]) -> Grasp {
        let contacts = [0, 1, 2].map(|i| {
            let (a, b) = self.polygon.edge(edges[i]);
            Contact {
                point: a + (b - a) * u[i],
                normal: self.polygon.inward_normal(edges[i]),
            }
        });
        Grasp::new(contacts, self.friction)
    }

    fn score(&self, objective: Objective, edges: [usize; 3], u: [f64; 3]) -> Score {
        let g = self.grasp(edges, u);
        let [a, b, c] = g.contacts.map(|c| c.point);
        if a == b || b == c || a == c {
            return UNRANKED;
        }
        let verdict = wrench_verdict(&g);
        let epsilon = ferrari_canny_with_verdict(&g, self.frame, verdict).l1;
        match objective {
            Objective::Epsilon if verdict == Verdict::ForceClosure => (epsilon, 0.0),
            Objective::Critical => match critical_half_angle_deg(&g) {
                d if d.is_finite() => (-(d / CRITICAL_RESOLUTION_DEG).round(), epsilon),
                _ => UNRANKED,
            },
            Objective::Region if verdict == Verdict::ForceClosure => {
                let eg = EdgeGrasp {
                    edges: edges.map(|e| self.polygon.edge(e)),
                    grasp: g,
                };
                let fraction = contact_regions(&eg).map_or(0.0, |r| r.min_fraction());
                (fraction, epsilon)
            }
            // Common noise for every candidate: stream 0.
            Objective::PFc => match self.robust.as_ref().map(|r| r.evaluate(&g, 0)) {
                Some(Ok(r)) => (r.p_fc, epsilon),
                _ => UNRANKED,
            },
            _ => UNRANKED,
        }
    }

    /// The best grasp of one triple under the scenario's objective. Its starts: the
    /// grid's best `starts` points and, for `critical` and `region`, the triple's ε
    /// optimum (their plateaus, where ε breaks the ties, are surfaces a pattern search
    /// rarely stays on: the many grasps that close with no friction, say). With the count
    /// of grasps evaluated.
    pub(super) fn triple(&self, edges: [usize; 3]) -> TripleBest {
        // (Called once per triple, in parallel.)
        let objective = self.config.objective;
        // The regions and p_fc are costly (a certified box search, or N exact tests, per
        // grasp): their starts are the ε grid's.
        // The ε grid, computed once: the ε search's starts and, for the costly objectives,
        // theirs too.
        let eps_grid =
            (objective != Objective::Epsilon).then(|| self.grid(Objective::Epsilon, edges));
        let (mut starts, mut evaluations) = match (&eps_grid, objective) {
            (Some(g), Objective::Region | Objective::PFc) => {
                let mut starts = g.0.clone();
                for (s, u) in &mut starts {
                    *s = self.score(objective, edges, *u);
                }
                let scored = starts.len() as u64;
                starts.retain(|(s, _)| *s != UNRANKED);
                (starts, scored)
            }
            _ => self.grid(objective, edges),
        };
        if let Some(g) = eps_grid {
            let (eps, count) = self.search(Objective::Epsilon, edges, g);
            evaluations += count;
            if let Some((_, u)) = eps {
                let s = self.score(objective, edges, u);
                evaluations += 1;
                if s != UNRANKED {
                    starts.push((s, u));
                }
            }
        }
        let (best, count) = self.search(objective, edges, (starts, 0));
        (best, evaluations + count)
    }

    /// The grid's best `starts` points under `objective`, and the grasps evaluated.
    fn grid(&self, objective: Objective, edges: [usize; 3]) -> (Vec<(Score, [f64; 3])>, u64) {
        let n = self.config.grid.max(1);
        let at = |m: usize| (m as f64 + 0.5) / n as f64;
        let mut grid: Vec<(Score, [f64; 3])> = Vec::with_capacity(n * n * n);
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let u = [at(i), at(j), at(k)];
                    grid.push((self.score(objective, edges, u), u));
                }
            }
        }
        let evaluations = grid.len() as u64;
        grid.retain(|(s, _)| *s != UNRANKED);
        // Stable: equal scores keep grid order, so the result does not depend on threads.
        grid.sort_by(|x, y| y.0.partial_cmp(&x.0).unwrap_or(std::cmp::Ordering::Equal));
        grid.truncate(self.config.starts.max(1));
        (grid, evaluations)
    }

    /// The best of the pattern searches from each start, and the grasps evaluated.
    fn search(
        &self,
        objective: Objective,
        edges: [usize; 3],
        (starts, mut evaluations): (Vec<(Score, [f64; 3])>, u64),
    ) -> TripleBest {
        let step = 0.5 / self.config.grid.max(1) as f64;
        let mut best: Option<(Score, [f64; 3])> = None;
        for (s, u) in starts {
            let (found, count) = self.refine(objective, edges, s, u, step);
            evaluations += count;
            if best.is_none_or(|(b, _)| found.0 > b) {
                best = Some(found);
            }
        }
        (best, evaluations)
    }

    /// Pattern search from `u`: try a step along each of the 26 directions of
    /// `{−1, 0, 1}³ \ {0}` (the axes alone stall on the ridges of a max-min measure such
    /// as ε), move to the first improvement, halve the step when none improves, stop
    /// below the tolerance.
    fn refine(
        &self,
        objective: Objective,
        edges: [usize; 3],
        mut score: Score,
        mut u: [f64; 3],
        mut step: f64,
    ) -> ((Score, [f64; 3]), u64) {
        let mut evaluations = 0;
        let tolerance = match objective {
            Objective::Epsilon => self.config.tolerance,
            Objective::Critical => self.config.tolerance.max(CRITICAL_TOLERANCE),
            Objective::Region | Objective::PFc => self.config.tolerance.max(REGION_TOLERANCE),
        };
        while step >= tolerance {
            let mut moved = false;
            for d in DIRECTIONS {
                let v =
                    [0, 1, 2].map(|i| (u[i] + d[i] * step).clamp(EDGE_MARGIN, 1.0 - EDGE_MARGIN));
                if v == u {
                    continue;
                }
                let s = self.score(objective, edges, v);
                evaluations += 1;
                if s > score {
                    (score, u, moved) = (s, v, true);
                    break;
                }
            }
            if !moved {
                step /= 2.0;
            }
        }
        ((score, u), evaluations)
    }
}

/// The 26 directions of the pattern search, the axes first.
const DIRECTIONS: [[f64; 3]; 26] = {
    let mut out = [[0.0; 3]; 26];
    let mut n = 0;
    // Directions with one non-zero entry, then two, then three.
    let mut nonzero = 1;
    while nonzero <= 3 {
        let mut code: i32 = 0;
        while code < 27 {
            let d = [code % 3 - 1, (code / 3) % 3 - 1, code / 9 - 1];
            let count = (d[0] != 0) as i32 + (d[1] != 0) as i32 + (d[2] != 0) as i32;
            if count == nonzero {
                out[n] = [d[0] as f64, d[1] as f64, d[2] as f64];
                n += 1;
            }
            code += 1;
        }
        nonzero += 1;
    }
    out
};

/// Every triple of edges `i ≤ j ≤ k` of an `n`-gon (finger order does not matter).
pub(super) fn triples(n: usize) -> Vec<[usize; 3]> {
    let mut out = Vec::new();
    for i in 0..n {
        for j in i..n {
            for k in j..n {
                out.push([i, j, k]);
            }
        }
    }
    out
}
