//! TOML scenario files: an object, its friction, how to sample grasps, explicit grasps,
//! and the expectations that make a run a CI gate.

use std::path::Path;

use nalgebra::Point2;
use serde::{Deserialize, Serialize};
use trigrasp_core::{Contact, Friction, Polygon, TorqueFrame, Verdict};

use crate::{sim::SimConfig, Error};

/// The largest scenario file read, in bytes (1 MiB: a 10,000-vertex polygon at full
/// precision is about 0.4 MiB). Parsing takes up to about 100 times the file size in
/// memory (arrays of tiny numbers), so this also bounds memory: ≈ 100 MB at worst.
pub const MAX_SCENARIO_BYTES: u64 = 1 << 20;

/// `[sampling]`: how many random grasps to draw, and from which seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sampling {
    /// How many grasps (default 10,000, the paper's count).
    pub grasps: u64,
    /// The campaign seed (default 1).
    pub seed: u64,
}

impl Default for Sampling {
    fn default() -> Self {
        Self {
            grasps: 10_000,
            seed: 1,
        }
    }
}

/// `[expect]`: bounds that turn a run into a CI gate (exit 1 when one fails).
///
/// Fractions are closed intervals `[lo, hi]`; absent keys are not checked.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Expect {
    /// Bounds on the paper method's force-closure fraction.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fc_fraction: Option<[f64; 2]>,
    /// Bounds on the wrench method's force-closure fraction.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wrench_fc_fraction: Option<[f64; 2]>,
    /// The most grasps on which the two methods may disagree.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_disagreements: Option<u64>,
    /// `validate`: the most the exact method's per-grasp disagreement rate with the
    /// simulation may be.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_disagreement_rate: Option<f64>,
    /// `validate`: the most the exact per-wrench disagreement rate may be.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_wrench_disagreement_rate: Option<f64>,
    /// `validate`: the most the capacity's per-trial disagreement rate (of the trials
    /// that are not borderline) may be.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_capacity_disagreement_rate: Option<f64>,
}

/// An explicit grasp of the scenario, with normals taken from the polygon.
#[derive(Clone, Debug, PartialEq)]
pub struct ExplicitGrasp {
    /// Its id (`grasp-1`, … unless given).
    pub id: String,
    /// The three contacts.
    pub contacts: [Contact; 3],
    /// The exact test's verdict this grasp must have (`expect = "force_closure"`,
    /// `"marginal"` or `"none"` in its `[[grasps]]` entry): `check` exits 1 otherwise.
    pub expect: Option<Verdict>,
}

/// A validated scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Its name.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// The object.
    pub polygon: Polygon,
    /// The friction at every contact.
    pub friction: Friction,
    /// Random sampling settings.
    pub sampling: Sampling,
    /// Explicit grasps (`[[grasps]]`).
    pub grasps: Vec<ExplicitGrasp>,
    /// The CI gate.
    pub expect: Expect,
    /// Torque reference and scale for ε (`[measures]`; default the polygon's centroid
    /// and 1).
    pub torque: TorqueFrame,
    /// The physics of `validate` (`[simulation]`, optional; defaults otherwise).
    pub simulation: SimConfig,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: String,
    description: Option<String>,
    object: ObjectTable,
    friction: FrictionTable,
    #[serde(default)]
    sampling: Sampling,
    #[serde(default)]
    grasps: Vec<GraspTable>,
    #[serde(default)]
    expect: Expect,
    #[serde(default)]
    measures: MeasuresTable,
    #[serde(default)]
    simulation: SimConfig,
}

#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct MeasuresTable {
    torque_reference: Option<[f64; 2]>,
    torque_scale: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectTable {
    vertices: Vec<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrictionTable {
    half_angle_deg: Option<f64>,
    mu: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GraspTable {
    id: Option<String>,
    contacts: [ContactSpec; 3],
    expect: Option<String>,
}

/// A contact of `[[grasps]]`: a point `[x, y]` on the boundary, or `{ edge = i, t = s }`,
/// the point `a + s·(b − a)` of edge `i` (1-based: edge `i` runs from vertex `i` to vertex
/// `i + 1`, the last one back to vertex 1) with `0 < s < 1`.
#[derive(Deserialize)]
#[serde(untagged)]
enum ContactSpec {
    Point([f64; 2]),
    Edge(EdgeParameter),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EdgeParameter {
    edge: usize,
    t: f64,
}

impl Scenario {
    /// Reads and validates a scenario file.
    ///
    /// Errors name the file and the key (or line and column for TOML syntax): unknown
    /// keys, a polygon that is not simple, friction out of range, a contact off the
    /// boundary or at a vertex, inverted bounds in `[expect]`.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = crate::output::io::read_bounded(path, MAX_SCENARIO_BYTES)?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Parses and validates scenario text; `file` names it in errors.
    ///
    /// ```
    /// let s = trigrasp::input::Scenario::parse(r#"
    ///     name = "square"
    ///     [object]
    ///     vertices = [[0, 0], [1, 0], [1, 1], [0, 1]]
    ///     [friction]
    ///     half_angle_deg = 10
    ///     [[grasps]]
    ///     contacts = [[0.5, 0], [1, 0.5], [0.5, 1]]
    /// "#, "square.toml")?;
    /// assert_eq!(s.grasps[0].contacts[2].normal.y, -1.0);
    /// # Ok::<(), trigrasp::Error>(())
    /// ```
    pub fn parse(text: &str, file: &str) -> Result<Self, Error> {
        let raw: File = toml::from_str(text).map_err(|e| toml_error(file, text, &e))?;
        let key = |key: &str, problem: String| Error::Key {
            file: file.to_string(),
            key: key.to_string(),
            problem,
        };
        if raw.name.trim().is_empty() {
            return Err(key("name", "must not be empty".into()));
        }
        // Names and ids reach the terminal and the pictures' XML as they are.
        let printable = |k: &str, s: &str| match s.chars().find(|c| c.is_control()) {
            Some(c) => Err(key(
                k,
                format!("{s:?} holds the control character {c:?}; use printable text"),
            )),
            None => Ok(()),
        };
        printable("name", &raw.name)?;
        let vertices = raw
            .object
            .vertices
            .iter()
            .map(|v| Point2::new(v[0], v[1]))
            .collect();
        let listed: Vec<Point2<f64>> = vertices;
        let polygon =
            Polygon::new(listed.clone()).map_err(|e| key("[object] vertices", e.to_string()))?;
        let friction = match (raw.friction.half_angle_deg, raw.friction.mu) {
            (Some(d), None) => Friction::from_half_angle_deg(d)
                .map_err(|e| key("[friction] half_angle_deg", e.to_string()))?,
            (None, Some(mu)) => {
                Friction::from_mu(mu).map_err(|e| key("[friction] mu", e.to_string()))?
            }
            _ => {
                return Err(key(
                    "[friction]",
                    "give exactly one of half_angle_deg and mu".into(),
                ))
            }
        };
        let mut grasps = Vec::with_capacity(raw.grasps.len());
        for (n, g) in raw.grasps.iter().enumerate() {
            let contacts = g
                .contacts
                .iter()
                .enumerate()
                .map(|(c, spec)| {
                    crate::input::boundary::contact(&polygon, &listed, spec_point(spec)).map_err(
                        |problem| key(&format!("[[grasps]] #{} contact {}", n + 1, c + 1), problem),
                    )
                })
                .collect::<Result<Vec<Contact>, Error>>()?;
            let contacts = [contacts[0], contacts[1], contacts[2]];
            let expect = g
                .expect
                .as_deref()
                .map(|v| {
                    v.parse::<Verdict>()
                        .map_err(|e| key(&format!("[[grasps]] #{} expect", n + 1), e.to_string()))
                })
                .transpose()?;
            let id = g.id.clone().unwrap_or_else(|| format!("grasp-{}", n + 1));
            let here = format!("[[grasps]] #{} id", n + 1);
            printable(&here, &id)?;
            if let Some(k) = grasps.iter().position(|e: &ExplicitGrasp| e.id == id) {
                return Err(key(
                    &here,
                    format!("{id:?} is also the id of [[grasps]] #{}", k + 1),
                ));
            }
            // The range and coincidence checks that `analyze` applies to a CSV row.
            trigrasp_core::check_grasp_range(&trigrasp_core::Grasp::new(contacts, friction))
                .map_err(|e| key(&format!("[[grasps]] #{}", n + 1), e.to_string()))?;
            grasps.push(ExplicitGrasp {
                id,
                contacts,
                expect,
            });
        }
        for (name, bounds) in [
            ("fc_fraction", raw.expect.fc_fraction),
            ("wrench_fc_fraction", raw.expect.wrench_fc_fraction),
        ] {
            if let Some([lo, hi]) = bounds {
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return Err(key(
                        &format!("[expect] {name}"),
                        format!("[{lo}, {hi}] is not an interval"),
                    ));
                }
            }
        }
        let reference = raw
            .measures
            .torque_reference
            .map_or(polygon.centroid(), |[x, y]| Point2::new(x, y));
        let torque = TorqueFrame::new(reference, raw.measures.torque_scale.unwrap_or(1.0))
            .map_err(|e| {
                let k = if matches!(e, trigrasp_core::TorqueFrameError::NonFiniteReference) {
                    "[measures] torque_reference"
                } else {
                    "[measures] torque_scale"
                };
                key(k, e.to_string())
            })?;
        for (name, bound) in [
            ("max_disagreement_rate", raw.expect.max_disagreement_rate),
            (
                "max_wrench_disagreement_rate",
                raw.expect.max_wrench_disagreement_rate,
            ),
            (
                "max_capacity_disagreement_rate",
                raw.expect.max_capacity_disagreement_rate,
            ),
        ] {
            if let Some(r) = bound {
                if !(0.0..=1.0).contains(&r) {
                    return Err(key(
                        &format!("[expect] {name}"),
                        format!("must be a rate in [0, 1], got {r}"),
                    ));
                }
            }
        }
        raw.simulation.validate().map_err(|e| Error::Key {
            file: file.to_string(),
            key: e.key.to_string(),
            problem: e.problem,
        })?;
        Ok(Self {
            name: raw.name,
            description: raw.description,
            polygon,
            friction,
            sampling: raw.sampling,
            grasps,
            expect: raw.expect,
            torque,
            simulation: raw.simulation,
        })
    }
}

/// One line from a TOML error: file, line and column, and the message.
fn toml_error(file: &str, text: &str, e: &toml::de::Error) -> Error {
    let (line, col) = match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            (line, col)
        }
        None => (0, 0),
    };
    Error::Key {
        file: file.to_string(),
        key: format!("line {line}, column {col}"),
        problem: if e.message().contains("untagged enum ContactSpec") {
            "a contact is a point [x, y] or { edge = i, t = s } (edge i from vertex i to \
             vertex i + 1, counted from 1; 0 < s < 1)"
                .into()
        } else {
            e.message().replace('\n', " ")
        },
    }
}

/// A contact spec as the boundary module takes it.
fn spec_point(spec: &ContactSpec) -> crate::input::boundary::Spec {
    match spec {
        ContactSpec::Point([x, y]) => crate::input::boundary::Spec::Point(Point2::new(*x, *y)),
        ContactSpec::Edge(e) => crate::input::boundary::Spec::Edge {
            edge: e.edge,
            t: e.t,
        },
    }
}
