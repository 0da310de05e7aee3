//! `random_grasps`: the grasps of `trigrasp sample`, index for index.

use numpy::ndarray::Array3;
use numpy::PyArray3;
use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;
use trigrasp::{grasps::random_grasp_keyed, grasps::StreamKey};
use trigrasp_core::Friction;

use crate::chunks::CHUNK;
use crate::polygon::PyPolygon;

/// Numbers per grasp in each output: 3 fingers × (x, y).
const PER_GRASP: usize = 6;

/// Points and normals, each of shape (n, 3, 2).
type GraspPair<'py> = (Bound<'py, PyArray3<f64>>, Bound<'py, PyArray3<f64>>);

/// The native `random_grasps` (see `trigrasp.random_grasps`): grasps `start..start+n` of
/// campaign `seed` on `polygon`, as `(points, normals)`, each of shape (n, 3, 2).
#[pyfunction]
#[pyo3(signature = (polygon, n, seed = 1, start = 0))]
pub fn random_grasps<'py>(
    py: Python<'py>,
    polygon: &PyPolygon,
    n: u64,
    seed: u64,
    start: u64,
) -> PyResult<GraspPair<'py>> {
    if start.checked_add(n).is_none() {
        return Err(PyValueError::new_err(format!(
            "start: start + n must be at most 2^64 - 1, got {start} + {n}"
        )));
    }
    let len = usize::try_from(n)
        .ok()
        .and_then(|n| n.checked_mul(PER_GRASP))
        .ok_or_else(|| PyMemoryError::new_err(format!("n: {n} grasps do not fit in memory")))?;
    let alloc = || -> PyResult<Vec<f64>> {
        let mut v = Vec::new();
        v.try_reserve_exact(len)
            .map_err(|_| PyMemoryError::new_err(format!("n: {n} grasps do not fit in memory")))?;
        v.resize(len, 0.0);
        Ok(v)
    };
    let (mut points, mut normals) = (alloc()?, alloc()?);
    let key = StreamKey::new(seed);
    // Friction does not enter the contacts drawn; any valid one will do.
    let friction = Friction::from_half_angle_deg(45.0).expect("45 is in range");
    let poly = &polygon.inner;
    py.detach(|| {
        points
            .par_chunks_mut(PER_GRASP * CHUNK)
            .zip(normals.par_chunks_mut(PER_GRASP * CHUNK))
            .enumerate()
            .for_each(|(c, (p, q))| {
                let first = start + (c * CHUNK) as u64;
                for (j, (p, q)) in p
                    .chunks_mut(PER_GRASP)
                    .zip(q.chunks_mut(PER_GRASP))
                    .enumerate()
                {
                    let g = random_grasp_keyed(poly, friction, &key, first + j as u64);
                    for (f, c) in g.contacts.iter().enumerate() {
                        p[2 * f..2 * f + 2].copy_from_slice(&[c.point.x, c.point.y]);
                        q[2 * f..2 * f + 2].copy_from_slice(&[c.normal.x, c.normal.y]);
                    }
                }
            });
    });
    let shape = (n as usize, 3, 2);
    let as_array = |v: Vec<f64>| Array3::from_shape_vec(shape, v).expect("6 numbers a grasp");
    Ok((
        PyArray3::from_owned_array(py, as_array(points)),
        PyArray3::from_owned_array(py, as_array(normals)),
    ))
}
