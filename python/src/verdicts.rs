//! `verdicts`: force-closure verdicts of N grasps, by the exact wrench test, the paper's
//! method (its batch path) or both.

use numpy::{IntoPyArray, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use trigrasp_core::{paper_verdicts, wrench_verdict, Verdict};

use crate::chunks::{fill_chunks, CHUNK};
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
    // One [paper, wrench] pair per grasp, written in place; grasps and verdicts of a
    // chunk in buffers reused by the chunks of a rayon job.
    let mut codes = vec![[0i8; 2]; grasps.len()];
    py.detach(|| {
        fill_chunks(
            &mut codes,
            || (Vec::with_capacity(CHUNK), vec![Verdict::None; CHUNK]),
            |(gs, paper), range, out| {
                grasps.grasps_into(range, gs)?;
                let paper = &mut paper[..gs.len()];
                if method != Method::Wrench {
                    paper_verdicts(gs, paper);
                }
                for ((o, g), p) in out.iter_mut().zip(gs.iter()).zip(paper.iter()) {
                    o[0] = verdict_code(*p);
                    if method != Method::Paper {
                        o[1] = verdict_code(wrench_verdict(g));
                    }
                }
                Ok(())
            },
        )
    })?;
    let column = |k: usize| codes.iter().map(|c| c[k]).collect::<Vec<i8>>();
    let (paper, wrench) = match method {
        Method::Wrench => (Vec::new(), column(1)),
        Method::Paper => (column(0), Vec::new()),
        Method::Both => (column(0), column(1)),
    };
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
