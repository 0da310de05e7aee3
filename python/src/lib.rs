//! The native module `trigrasp._trigrasp`, wrapped by the Python package `trigrasp`
//! (python/trigrasp/__init__.py converts the arguments to float64 arrays, without a
//! copy when they already are, and documents the functions).
//!
//! Every function reads its arrays through strided views (no copy of the input), checks
//! every number at the door with the CLI's messages (a `ValueError` naming the argument
//! and the first bad index), and runs on all cores with the GIL released.

mod chunks;
mod error;
mod input;
mod measures;
mod polygon;
mod sample;
mod scenario;
mod validate;
mod verdicts;

use pyo3::prelude::*;

/// The module.
#[pymodule]
fn _trigrasp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(verdicts::verdicts, m)?)?;
    m.add_function(wrap_pyfunction!(measures::measures, m)?)?;
    m.add_function(wrap_pyfunction!(sample::random_grasps, m)?)?;
    m.add_function(wrap_pyfunction!(validate::validate, m)?)?;
    m.add_function(wrap_pyfunction!(validate::arrays_scenario, m)?)?;
    m.add_class::<polygon::PyPolygon>()?;
    m.add_class::<scenario::PyScenario>()?;
    m.add(
        "TRIAL_COLUMNS",
        trigrasp::campaign::validate::TRIAL_COLUMNS.to_vec(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
