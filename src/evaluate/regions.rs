//! `trigrasp regions`: the certified independent contact regions of a scenario's explicit
//! grasps.

use nalgebra::Point2;
use serde::Serialize;
use trigrasp_core::{
    contact_regions, wrench_verdict, ContactRegions, EdgeGrasp, Friction, Grasp, Polygon,
    RegionsError, Verdict,
};

use crate::{input::Scenario, Error};

/// One contact's interval: the edge (0-based, edge `i` runs from vertex `i` to `i + 1`)
/// and the interval's ends, in the edge's direction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EdgeInterval {
    /// The edge, 0-based.
    pub edge: usize,
    /// The end nearer the edge's first vertex.
    pub from: [f64; 2],
    /// The end nearer the edge's second vertex.
    pub to: [f64; 2],
}

/// The regions of one explicit grasp.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraspRegions {
    /// The grasp's id from the scenario.
    pub id: String,
    /// The exact test's verdict on the grasp itself.
    pub wrench: Verdict,
    /// The three intervals, in finger order; empty when the grasp is not force closure.
    pub regions: Vec<EdgeInterval>,
    /// The smallest interval as a fraction of its edge's length (0 without regions).
    pub min_fraction: f64,
    /// The first stage's uniform half-width, as a fraction of each edge (0 without regions).
    pub uniform_fraction: f64,
    /// The regions as edge parameters (`None` without regions).
    #[serde(skip)]
    pub parameters: Option<ContactRegions>,
}

/// What `regions` reports.
#[derive(Clone, Debug, Serialize)]
pub struct RegionsReport {
    /// The scenario's name.
    pub scenario: String,
    /// The friction half-angle used, degrees.
    pub half_angle_deg: f64,
    /// One entry per explicit grasp, in scenario order.
    pub grasps: Vec<GraspRegions>,
}

/// The edge a contact point lies on: the nearest one, as [`Polygon::contact_at_point`]
/// chooses it.
pub fn edge_of(polygon: &Polygon, p: Point2<f64>) -> usize {
    let distance = |i: usize| {
        let (a, b) = polygon.edge(i);
        let d = b - a;
        let t = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        (p - (a + d * t)).norm()
    };
    (0..polygon.len())
        .min_by(|&i, &j| distance(i).total_cmp(&distance(j)))
        .unwrap_or(0)
}

/// The regions of one grasp on a polygon: `Ok(None)` when the grasp is not force closure.
pub fn grasp_regions(
    polygon: &Polygon,
    grasp: &Grasp,
) -> Result<Option<([usize; 3], ContactRegions)>, RegionsError> {
    let edges = grasp.contacts.map(|c| edge_of(polygon, c.point));
    let eg = EdgeGrasp {
        edges: edges.map(|e| polygon.edge(e)),
        grasp: *grasp,
    };
    match contact_regions(&eg) {
        Ok(r) => Ok(Some((edges, r))),
        Err(RegionsError::NotForceClosure) => Ok(None),
        Err(e) => Err(e),
    }
}

/// The intervals of `regions` as points on the polygon's edges.
pub fn edge_intervals(
    polygon: &Polygon,
    edges: [usize; 3],
    r: &ContactRegions,
) -> Vec<EdgeInterval> {
    (0..3)
        .map(|i| {
            let (a, b) = polygon.edge(edges[i]);
            let at = |u: f64| {
                let p = a + (b - a) * u;
                [p.x, p.y]
            };
            EdgeInterval {
                edge: edges[i],
                from: at(r.intervals[i][0]),
                to: at(r.intervals[i][1]),
            }
        })
        .collect()
}

/// The regions of every `[[grasps]]` entry of the scenario with `friction`.
///
/// Errors when the scenario has no explicit grasps ([`Error::Key`] naming `[[grasps]]`).
/// A grasp that is not force closure is reported with no regions.
///
/// ```
/// let s = trigrasp::input::Scenario::parse(r#"
///     name = "triangle"
///     [object]
///     vertices = [[0, 0], [3, 0], [1.5, 2.598076211353316]]
///     [friction]
///     half_angle_deg = 15
///     [[grasps]]
///     contacts = [[1.5, 0], [2.25, 1.299038105676658], [0.75, 1.299038105676658]]
/// "#, "t.toml")?;
/// let r = trigrasp::evaluate::regions(&s, s.friction, "t.toml")?;
/// let g = &r.grasps[0];
/// assert_eq!(g.regions.iter().map(|i| i.edge).collect::<Vec<_>>(), [0, 1, 2]);
/// // Each contact may slide by r·tan 15° either way (r = √3/2, the inradius: the three
/// // cones still meet at a point), a fraction 0.0774 of the side of 3.
/// let half = 3f64.sqrt() / 2.0 * 15f64.to_radians().tan() / 3.0;
/// assert!((g.uniform_fraction - half).abs() < 1e-4, "{}", g.uniform_fraction);
/// assert!((g.min_fraction - 2.0 * half).abs() < 2e-4);
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn regions(
    scenario: &Scenario,
    friction: Friction,
    file: &str,
) -> Result<RegionsReport, Error> {
    if scenario.grasps.is_empty() {
        return Err(Error::Key {
            file: file.to_string(),
            key: "[[grasps]]".into(),
            problem: "the scenario has no explicit grasps to find regions for".into(),
        });
    }
    let mut grasps = Vec::with_capacity(scenario.grasps.len());
    for g in &scenario.grasps {
        let grasp = Grasp::new(g.contacts, friction);
        let found = grasp_regions(&scenario.polygon, &grasp).map_err(|e| Error::Key {
            file: file.to_string(),
            key: format!("[[grasps]] {}", g.id),
            problem: e.to_string(),
        })?;
        let (regions, min_fraction, uniform_fraction, parameters) = match found {
            Some((edges, r)) => (
                edge_intervals(&scenario.polygon, edges, &r),
                r.min_fraction(),
                r.uniform_fraction,
                Some(r),
            ),
            None => (Vec::new(), 0.0, 0.0, None),
        };
        grasps.push(GraspRegions {
            id: g.id.clone(),
            wrench: wrench_verdict(&grasp),
            regions,
            min_fraction,
            uniform_fraction,
            parameters,
        });
    }
    Ok(RegionsReport {
        scenario: scenario.name.clone(),
        half_angle_deg: friction.half_angle_deg(),
        grasps,
    })
}

impl RegionsReport {
    /// A readable table: per grasp, its verdict and each interval with its edge.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{}: friction half-angle {}°; independent contact regions (edges 0-based)\n",
            self.scenario, self.half_angle_deg
        );
        for g in &self.grasps {
            if g.regions.is_empty() {
                s += &format!("{}: {} — no regions\n", g.id, g.wrench);
                continue;
            }
            s += &format!(
                "{}: {} — min fraction {:.4}, uniform {:.4}\n",
                g.id, g.wrench, g.min_fraction, g.uniform_fraction
            );
            for (k, r) in g.regions.iter().enumerate() {
                s += &format!(
                    "  C{} edge {}: ({:.6}, {:.6}) – ({:.6}, {:.6})\n",
                    k + 1,
                    r.edge,
                    r.from[0],
                    r.from[1],
                    r.to[0],
                    r.to[1]
                );
            }
        }
        s
    }
}
