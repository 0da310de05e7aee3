//! `validate`: the rapier2d hold trials of `trigrasp validate`, as the per-trial table
//! (`trials.csv`'s columns) in memory.

use numpy::{IntoPyArray, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt};
use rayon::prelude::*;
use trigrasp::{
    campaign::validate::sim_chunks, campaign::validate::trial_fields,
    campaign::validate::validate_records, campaign::validate::validate_total,
    campaign::validate::ValidateConfig, campaign::validate::TRIAL_COLUMNS, input::Expect,
    input::ExplicitGrasp, input::Sampling, input::Scenario, output::Shard, sim::SimConfig,
};
use trigrasp_core::{Friction, TorqueFrame};

use crate::error::InputError;
use crate::input::shape_text;
use crate::polygon::PyPolygon;
use crate::scenario::PyScenario;

/// The integer columns of the table.
const INT_COLUMNS: [&str; 3] = ["trial", "steps", "extra_contacts"];

/// The text columns (categories, and booleans that are empty where a trial was never
/// simulated), kept as `trials.csv` writes them.
const TEXT_COLUMNS: [&str; 10] = [
    "grasp_id",
    "kind",
    "predicted",
    "outcome",
    "agrees",
    "in_cones",
    "paper",
    "error",
    "capacity_prediction",
    "capacity_agrees",
];

/// The most wrenches per grasp (as `--wrenches`).
const MAX_WRENCHES: usize = 1 << 16;

/// The scenario's `[simulation]` with the keys of `overrides` replaced, validated.
fn sim_config(base: &SimConfig, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<SimConfig> {
    let mut value = serde_json::to_value(base).expect("a SimConfig serialises");
    if let Some(d) = overrides {
        let map = value.as_object_mut().expect("a SimConfig is a table");
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let json = if v.is_instance_of::<PyBool>() {
                serde_json::Value::from(v.extract::<bool>()?)
            } else if v.is_instance_of::<PyInt>() {
                serde_json::Value::from(v.extract::<i64>()?)
            } else if v.is_instance_of::<PyFloat>() {
                let x: f64 = v.extract()?;
                serde_json::Number::from_f64(x)
                    .map(serde_json::Value::Number)
                    .ok_or_else(|| {
                        PyValueError::new_err(format!("{key}: {x} is not a finite number"))
                    })?
            } else {
                return Err(PyValueError::new_err(format!(
                    "{key}: expected a number, got {}",
                    v.get_type().name()?
                )));
            };
            map.insert(key, json);
        }
    }
    let sim: SimConfig = serde_json::from_value(value)
        .map_err(|e| PyValueError::new_err(format!("simulation: {e}")))?;
    sim.validate()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(sim)
}

/// One column of text as a typed column: ints, floats (empty is NaN), or the text.
fn column<'py>(py: Python<'py>, name: &str, values: Vec<String>) -> PyResult<Bound<'py, PyAny>> {
    let bad = |v: &str| PyValueError::new_err(format!("{name}: unreadable {v:?} (a bug)"));
    if INT_COLUMNS.contains(&name) {
        let v: Vec<i64> = values
            .iter()
            .map(|s| s.parse().map_err(|_| bad(s)))
            .collect::<PyResult<_>>()?;
        Ok(v.into_pyarray(py).into_any())
    } else if TEXT_COLUMNS.contains(&name) {
        Ok(values.into_pyobject(py)?.into_any())
    } else {
        let v: Vec<f64> = values
            .iter()
            .map(|s| {
                if s.is_empty() {
                    Ok(f64::NAN)
                } else {
                    s.parse().map_err(|_| bad(s))
                }
            })
            .collect::<PyResult<_>>()?;
        Ok(v.into_pyarray(py).into_any())
    }
}

/// The native `validate` on a loaded scenario (see `trigrasp.validate`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (scenario, grasps = None, wrenches = 16, seed = None, band = trigrasp::campaign::validate::DEFAULT_BAND, slide = trigrasp::campaign::validate::DEFAULT_SLIDE, sim = None))]
pub fn validate<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    grasps: Option<u64>,
    wrenches: usize,
    seed: Option<u64>,
    band: f64,
    slide: f64,
    sim: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let sc = &scenario.inner;
    if !(0.0..1.0).contains(&band) {
        return Err(InputError::new("band", format!("must be in [0, 1), got {band}")).into());
    }
    if !(0.0..=0.1).contains(&slide) {
        let problem = format!("must be in [0, 0.1] (of the object's size), got {slide}");
        return Err(InputError::new("slide", problem).into());
    }
    if wrenches > MAX_WRENCHES {
        let problem = format!("at most {MAX_WRENCHES}, got {wrenches}");
        return Err(InputError::new("wrenches", problem).into());
    }
    let default_grasps = if sc.grasps.is_empty() {
        sc.sampling.grasps
    } else {
        sc.grasps.len() as u64
    };
    let config = ValidateConfig {
        grasps: grasps.unwrap_or(default_grasps),
        wrenches,
        seed: seed.unwrap_or(sc.sampling.seed),
        sim: sim_config(&sc.simulation, sim)?,
        band,
        slide,
        shard: Shard::WHOLE,
        regions: false,
    };
    let plan = config.wrench_plan(&sc.polygon);
    let total = validate_total(sc, &config);
    // In chunks whose grasps are simulated together (the same records as one at a time),
    // cut as the CLI's `validate` cuts them.
    let chunks = sim_chunks(0..total, |j| j);
    let rows: Vec<[String; 31]> = py.detach(|| {
        chunks
            .into_par_iter()
            .flat_map_iter(|c| validate_records(sc, &config, &plan, &c))
            .map(|r| trial_fields(&r, &config))
            .collect::<Vec<_>>()
            .into_iter()
            .flatten()
            .collect()
    });
    let out = PyDict::new(py);
    for (k, name) in TRIAL_COLUMNS.iter().enumerate() {
        let values: Vec<String> = rows.iter().map(|r| r[k].clone()).collect();
        out.set_item(name, column(py, name, values)?)?;
    }
    Ok(out)
}

/// A scenario made of `polygon`, explicit grasps at `points` (normals from the polygon)
/// and `half_angle`, with the defaults of a scenario file otherwise (torques about the
/// centroid, the default `[simulation]`, seed 1): what `validate` runs on arrays.
#[pyfunction]
pub fn arrays_scenario(
    polygon: &PyPolygon,
    points: PyReadonlyArrayDyn<'_, f64>,
    half_angle: f64,
) -> PyResult<PyScenario> {
    let v = points.as_array();
    if v.ndim() != 3 || v.shape()[1] != 3 || v.shape()[2] != 2 {
        let problem = format!("expected shape (N, 3, 2), got {}", shape_text(v.shape()));
        return Err(InputError::new("points", problem).into());
    }
    let poly = &polygon.inner;
    let friction = Friction::from_half_angle_deg(half_angle)
        .map_err(|e| InputError::new("half_angle", e.to_string()))?;
    let mut grasps = Vec::with_capacity(v.shape()[0]);
    for i in 0..v.shape()[0] {
        let contact = |f: usize| {
            let p = nalgebra::Point2::new(v[[i, f, 0]], v[[i, f, 1]]);
            poly.contact_at_point(p)
                .map_err(|e| InputError::new(format!("points[{i}, {f}]"), e.to_string()))
        };
        grasps.push(ExplicitGrasp {
            id: format!("grasp-{}", i + 1),
            contacts: [contact(0)?, contact(1)?, contact(2)?],
            expect: None,
        });
    }
    let torque = TorqueFrame::new(poly.centroid(), 1.0)
        .map_err(|e| InputError::new("polygon", e.to_string()))?;
    Ok(PyScenario {
        inner: Scenario {
            name: "arrays".into(),
            description: None,
            polygon: poly.clone(),
            friction,
            sampling: Sampling::default(),
            grasps,
            expect: Expect::default(),
            torque,
            simulation: SimConfig::default(),
        },
    })
}
