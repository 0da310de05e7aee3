//! `verdicts`: force-closure verdicts of N grasps, by the exact wrench test, the paper's
//! method (its batch path) or both.

use numpy::{IntoPyArray, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use trigrasp_core::{paper_verdicts, wrench_verdict, Verdict};

use crate::chunks::map_chunks;
use crate::input::GraspArrays;

/// A verdict as an int8: 1 force closure, 0 marginal, -1 none.
pub fn verdict_code(v: Verdict) -> i8 {
    match v {
        Verdict::ForceClosure => 1,
        Verdict::Marginal => 0,
        Verdict::None => -1,
    }
}

/// Which test(s) to run.
#[derive(Clone, Copy, PartialEq)]
enum Method {
    Wrench,
    Paper,
    Both,
}

/// The native `verdicts` (see `trigrasp.verdicts`): int8 arrays of shape (N,), one, or
/// `(paper, wrench)` for `method="both"`. Runs on all cores with the GIL released.
#[pyfunction]
#[pyo3(signature = (points, normals, half_angle, method = "wrench"))]
pub fn verdicts<'py>(
    py: Python<'py>,
    points: PyReadonlyArrayDyn<'py, f64>,
    normals: PyReadonlyArrayDyn<'py, f64>,
    half_angle: PyReadonlyArrayDyn<'py, f64>,
    method: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let method = match method {
        "wrench" => Method::Wrench,
        "paper" => Method::Paper,
        "both" => Method::Both,
        m => {
            return Err(PyValueError::new_err(format!(
                "method: must be \"wrench\", \"paper\" or \"both\", got {m:?}"
            )))
        }
    };
    let grasps = GraspArrays::new(&points, &normals, &half_angle)?;
    let codes = py.detach(|| {
        map_chunks(grasps.len(), |range| {
            let gs = range
                .map(|i| grasps.grasp(i))
                .collect::<Result<Vec<_>, _>>()?;
            let mut paper = vec![Verdict::None; gs.len()];
            if method != Method::Wrench {
                paper_verdicts(&gs, &mut paper);
            }
            Ok(gs
                .iter()
                .zip(paper)
                .map(|(g, p)| {
                    let w = match method {
                        Method::Paper => Verdict::None,
                        _ => wrench_verdict(g),
                    };
                    (verdict_code(p), verdict_code(w))
                })
                .collect())
        })
    })?;
    let (paper, wrench): (Vec<i8>, Vec<i8>) = codes.into_iter().unzip();
    Ok(match method {
        Method::Wrench => wrench.into_pyarray(py).into_any(),
        Method::Paper => paper.into_pyarray(py).into_any(),
        Method::Both => PyTuple::new(
            py,
            [
                paper.into_pyarray(py).into_any(),
                wrench.into_pyarray(py).into_any(),
            ],
        )?
        .into_any(),
    })
}
