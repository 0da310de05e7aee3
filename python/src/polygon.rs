//! `Polygon`: a validated simple polygon, its boundary normals, and the paper's
//! trapezoid.

use nalgebra::Point2;
use numpy::ndarray::{Array2, ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArray2, PyArrayDyn};
use pyo3::prelude::*;
use trigrasp_core::{paper_trapezoid, Polygon};

use crate::error::InputError;
use crate::input::{float_array, shape_text};

/// A simple polygon (vertices in either orientation, the last not repeating the first),
/// validated as a scenario's `[object] vertices`.
#[pyclass(name = "Polygon", module = "trigrasp", frozen)]
#[derive(Clone)]
pub struct PyPolygon {
    /// The validated polygon.
    pub inner: Polygon,
}

/// `index` (flat, over `outer`) as Python writes it: `[3]`, `[3, 1]`.
fn index_text(mut index: usize, outer: &[usize]) -> String {
    let mut parts = vec![0; outer.len()];
    for (p, d) in parts.iter_mut().zip(outer).rev() {
        *p = index % d;
        index /= d;
    }
    let parts: Vec<String> = parts.iter().map(ToString::to_string).collect();
    format!("[{}]", parts.join(", "))
}

#[pymethods]
impl PyPolygon {
    /// A polygon from its vertices, shape (M, 2), 3 <= M <= 10000.
    #[new]
    fn new(py: Python<'_>, vertices: &Bound<'_, PyAny>) -> PyResult<Self> {
        let vertices = float_array(py, "vertices", vertices)?;
        let v = vertices.as_array();
        if v.ndim() != 2 || v.shape()[1] != 2 {
            return Err(InputError::new(
                "vertices",
                format!("expected shape (M, 2), got {}", shape_text(v.shape())),
            )
            .into());
        }
        let points = v
            .rows()
            .into_iter()
            .map(|r| Point2::new(r[0], r[1]))
            .collect();
        let inner = Polygon::new(points).map_err(|e| InputError::new("vertices", e.to_string()))?;
        Ok(Self { inner })
    }

    /// The trapezoid of Li, Jin & Liu (2003), Section IV: sides 3, 3, 3, 6.
    #[staticmethod]
    fn trapezoid() -> Self {
        Self {
            inner: paper_trapezoid(),
        }
    }

    /// The vertices, shape (M, 2), as stored (counter-clockwise).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v = self.inner.vertices();
        PyArray2::from_owned_array(py, Array2::from_shape_fn((v.len(), 2), |(i, k)| v[i][k]))
    }

    /// The perimeter.
    #[getter]
    fn perimeter(&self) -> f64 {
        self.inner.perimeter()
    }

    /// The area.
    #[getter]
    fn area(&self) -> f64 {
        self.inner.area()
    }

    /// The centroid, `(x, y)` (the default torque reference of a scenario).
    #[getter]
    fn centroid(&self) -> (f64, f64) {
        let c = self.inner.centroid();
        (c.x, c.y)
    }

    /// Whether the polygon is convex.
    #[getter]
    fn is_convex(&self) -> bool {
        self.inner.is_convex()
    }

    /// The inward unit normals at boundary points, shape (..., 2) like `points`
    /// ((N, 3, 2) grasps or (M, 2) points).
    fn normals_at<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let points = float_array(py, "points", points)?;
        let v = points.as_array();
        let shape = v.shape().to_vec();
        if !(2..=3).contains(&shape.len()) || shape[shape.len() - 1] != 2 {
            return Err(InputError::new(
                "points",
                format!(
                    "expected shape (N, 3, 2) or (M, 2), got {}",
                    shape_text(&shape)
                ),
            )
            .into());
        }
        let outer = &shape[..shape.len() - 1];
        let mut out = Vec::with_capacity(v.len());
        for (k, r) in v.rows().into_iter().enumerate() {
            let c = self
                .inner
                .contact_at_point(Point2::new(r[0], r[1]))
                .map_err(|e| {
                    InputError::new(format!("points{}", index_text(k, outer)), e.to_string())
                })?;
            out.extend([c.normal.x, c.normal.y]);
        }
        let normals = ArrayD::from_shape_vec(IxDyn(&shape), out).expect("one normal a point");
        Ok(normals.into_pyarray(py))
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Polygon({} vertices, perimeter {}, area {})",
            self.inner.len(),
            self.inner.perimeter(),
            self.inner.area()
        )
    }
}
