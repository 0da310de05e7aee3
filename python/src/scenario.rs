//! `Scenario.load`: a TOML scenario file, read and validated by the CLI's loader.

use std::path::PathBuf;

use numpy::ndarray::Array3;
use numpy::PyArray3;
use pyo3::prelude::*;
use trigrasp_core::Contact;

use crate::error::library_error;
use crate::polygon::PyPolygon;

/// A validated scenario: its polygon, friction, sampling settings, explicit grasps and
/// torque frame.
#[pyclass(name = "Scenario", module = "trigrasp", frozen)]
pub struct PyScenario {
    /// The scenario as the CLI reads it.
    pub inner: trigrasp::input::Scenario,
}

/// Contact coordinates (`field` 0: points, 1: normals) of the explicit grasps, shape
/// (K, 3, 2).
fn explicit<'py>(
    py: Python<'py>,
    sc: &trigrasp::input::Scenario,
    field: usize,
) -> Bound<'py, PyArray3<f64>> {
    let pick = |c: &Contact, k: usize| match field {
        0 => c.point[k],
        _ => c.normal[k],
    };
    let a = Array3::from_shape_fn((sc.grasps.len(), 3, 2), |(i, f, k)| {
        pick(&sc.grasps[i].contacts[f], k)
    });
    PyArray3::from_owned_array(py, a)
}

#[pymethods]
impl PyScenario {
    /// Reads and validates a scenario file (errors as the CLI's: `ValueError` naming the
    /// file and the key, `OSError` when it cannot be read).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let inner = trigrasp::input::Scenario::load(&path).map_err(library_error)?;
        Ok(Self { inner })
    }

    /// Its name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Its description, if any.
    #[getter]
    fn description(&self) -> Option<&str> {
        self.inner.description.as_deref()
    }

    /// The object.
    #[getter]
    fn polygon(&self) -> PyPolygon {
        PyPolygon {
            inner: self.inner.polygon.clone(),
        }
    }

    /// The friction half-angle, degrees (the paper's "20° cone" is 10).
    #[getter]
    fn half_angle(&self) -> f64 {
        self.inner.friction.half_angle_deg()
    }

    /// The friction coefficient, `tan(half_angle)`.
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.friction.mu()
    }

    /// `[sampling] grasps`.
    #[getter]
    fn sampling_grasps(&self) -> u64 {
        self.inner.sampling.grasps
    }

    /// `[sampling] seed`.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.sampling.seed
    }

    /// The ids of the explicit grasps (`[[grasps]]`).
    #[getter]
    fn grasp_ids(&self) -> Vec<String> {
        self.inner.grasps.iter().map(|g| g.id.clone()).collect()
    }

    /// The contact points of the explicit grasps, shape (K, 3, 2).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        explicit(py, &self.inner, 0)
    }

    /// Their inward unit normals, shape (K, 3, 2).
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        explicit(py, &self.inner, 1)
    }

    /// The torque reference point of ε, `(x, y)` (`[measures]`; default the centroid).
    #[getter]
    fn torque_reference(&self) -> (f64, f64) {
        let r = self.inner.torque.reference;
        (r.x, r.y)
    }

    /// The torque scale of ε (`[measures]`; default 1).
    #[getter]
    fn torque_scale(&self) -> f64 {
        self.inner.torque.scale
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, {} vertices, half-angle {}°, {} explicit grasps)",
            self.inner.name,
            self.inner.polygon.len(),
            self.inner.friction.half_angle_deg(),
            self.inner.grasps.len()
        )
    }
}
