//! `measures`: both verdicts, the exact test's margin and the four measures of N grasps,
//! the numbers `trigrasp analyze` prints; with a force limit, the bounded-force capacity.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trigrasp::evaluate::Evaluation;
use trigrasp_core::{ForceLimit, WrenchCapacity};

use crate::chunks::map_chunks;
use crate::error::InputError;
use crate::input::{Frames, GraspArrays, PerGrasp, References};
use crate::verdicts::verdict_code;

/// One grasp's numbers.
struct Row {
    paper: i8,
    wrench: i8,
    values: [f64; 5],
    capacity: Option<(f64, [f64; 3])>,
}

/// The float columns, in `Row::values` order (`analyze`'s columns).
const COLUMNS: [&str; 5] = [
    "wrench_margin",
    "measure_deg",
    "epsilon",
    "epsilon_linf",
    "critical_half_angle_deg",
];

/// The force model of the capacity, from its name and limit.
fn force_limit(limit: Option<f64>, model: &str) -> PyResult<Option<ForceLimit>> {
    let Some(limit) = limit else { return Ok(None) };
    match model {
        "per_finger" => Ok(Some(ForceLimit::PerFinger { limit })),
        "total_normal" => Ok(Some(ForceLimit::TotalNormal { budget: limit })),
        m => Err(PyValueError::new_err(format!(
            "force_model: must be \"per_finger\" or \"total_normal\", got {m:?}"
        ))),
    }
}

/// The native `measures` (see `trigrasp.measures`): a dict of arrays of shape (N,)
/// (`capacity_direction`: (N, 3)). Runs on all cores with the GIL released.
#[pyfunction]
#[pyo3(signature = (points, normals, half_angle, reference, torque_scale, force_limit = None, force_model = "per_finger"))]
#[allow(clippy::too_many_arguments)]
pub fn measures<'py>(
    py: Python<'py>,
    points: PyReadonlyArrayDyn<'py, f64>,
    normals: PyReadonlyArrayDyn<'py, f64>,
    half_angle: PyReadonlyArrayDyn<'py, f64>,
    reference: Option<PyReadonlyArrayDyn<'py, f64>>,
    torque_scale: PyReadonlyArrayDyn<'py, f64>,
    force_limit: Option<f64>,
    force_model: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let limit = self::force_limit(force_limit, force_model)?;
    let grasps = GraspArrays::new(&points, &normals, &half_angle)?;
    let n = grasps.len();
    let reference = reference
        .as_ref()
        .map(|r| References::of("ref", r, n))
        .transpose()?;
    let frames = Frames::new(reference, PerGrasp::of("torque_scale", &torque_scale, n)?);
    let rows = py.detach(|| {
        map_chunks(n, |range| {
            range
                .map(|i| {
                    let g = grasps.grasp(i)?;
                    let frame = frames.at(i)?;
                    let (e, m) = Evaluation::measured(&g, &frame);
                    let capacity = limit
                        .map(|l| {
                            WrenchCapacity::new(&g, &frame, l)
                                .map(|c| {
                                    let w = c.worst();
                                    (w.capacity, [w.direction.x, w.direction.y, w.direction.z])
                                })
                                .map_err(|e| InputError::new("force_limit", e.to_string()))
                        })
                        .transpose()?;
                    Ok(Row {
                        paper: verdict_code(e.paper),
                        wrench: verdict_code(e.wrench),
                        values: [
                            e.wrench_margin,
                            m.measure_deg,
                            m.epsilon,
                            m.epsilon_linf,
                            m.critical_half_angle_deg,
                        ],
                        capacity,
                    })
                })
                .collect()
        })
    })?;
    let out = PyDict::new(py);
    out.set_item(
        "paper",
        rows.iter()
            .map(|r| r.paper)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    out.set_item(
        "wrench",
        rows.iter()
            .map(|r| r.wrench)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    for (k, name) in COLUMNS.iter().enumerate() {
        let column: Vec<f64> = rows.iter().map(|r| r.values[k]).collect();
        out.set_item(name, column.into_pyarray(py))?;
    }
    if limit.is_some() {
        let caps: Vec<(f64, [f64; 3])> = rows.iter().filter_map(|r| r.capacity).collect();
        let capacity: Vec<f64> = caps.iter().map(|c| c.0).collect();
        let dirs = Array2::from_shape_fn((caps.len(), 3), |(i, k)| caps[i].1[k]);
        out.set_item("capacity", capacity.into_pyarray(py))?;
        out.set_item("capacity_direction", PyArray2::from_owned_array(py, dirs))?;
    }
    Ok(out)
}
