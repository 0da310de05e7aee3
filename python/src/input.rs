//! Grasps read from numpy arrays: shapes checked and every number validated at the door,
//! with the CLI's messages, naming the argument and the first bad index.
//!
//! ```text
//! points[i, f]   = (x, y) of finger f of grasp i        shape (N, 3, 2)
//! normals[i, f]  = its inward normal, any length > 0    shape (N, 3, 2)
//! half_angle     = degrees, in (0, 90)                   scalar or shape (N,)
//! ```
//!
//! The arrays are read through strided views: nothing is copied, whatever the layout.

use std::ops::Range;

use nalgebra::{Point2, Vector2};
use numpy::ndarray::{ArrayView1, ArrayView2, ArrayView3, ArrayViewD, Ix1, Ix2, Ix3};
use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use trigrasp_core::{check_grasp_range, Contact, Friction, Grasp, TorqueFrame};

use crate::error::InputError;

/// The shape of an array, as Python prints it: `(5, 3)`, `(4,)`, `()`.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `name` as an (N, 3, 2) view.
pub fn grasp_view<'a>(
    name: &str,
    a: &'a PyReadonlyArrayDyn<'_, f64>,
) -> Result<ArrayView3<'a, f64>, InputError> {
    let v: ArrayViewD<'a, f64> = a.as_array();
    let shape = v.shape().to_vec();
    if shape.len() != 3 || shape[1] != 3 || shape[2] != 2 {
        return Err(InputError::new(
            name,
            format!("expected shape (N, 3, 2), got {}", shape_text(&shape)),
        ));
    }
    Ok(v.into_dimensionality::<Ix3>().expect("shape checked"))
}

/// A scalar given once for all grasps, or one value per grasp.
#[derive(Clone, Copy)]
pub enum PerGrasp<'a> {
    /// One value for every grasp.
    Shared(f64),
    /// Value `i` for grasp `i`.
    Each(ArrayView1<'a, f64>),
}

impl<'a> PerGrasp<'a> {
    /// `name` as a scalar (shape `()`) or a shape-(N,) array.
    pub fn of(
        name: &str,
        a: &'a PyReadonlyArrayDyn<'_, f64>,
        n: usize,
    ) -> Result<Self, InputError> {
        let v = a.as_array();
        match v.shape() {
            [] => Ok(Self::Shared(v[[]])),
            [m] if *m == n => Ok(Self::Each(
                v.into_dimensionality::<Ix1>().expect("shape checked"),
            )),
            s => Err(InputError::new(
                name,
                format!(
                    "expected a scalar or shape (N,) with N = {n}, got {}",
                    shape_text(s)
                ),
            )),
        }
    }

    /// Value `i`, and the argument's name with the index that names it in errors.
    fn at(&self, name: &str, i: usize) -> (f64, String) {
        match self {
            Self::Shared(x) => (*x, name.to_string()),
            Self::Each(v) => (v[i], format!("{name}[{i}]")),
        }
    }
}

/// A torque reference point for all grasps, or one per grasp.
#[derive(Clone, Copy)]
pub enum References<'a> {
    /// One point, shape (2,).
    Shared(f64, f64),
    /// Point `i` for grasp `i`, shape (N, 2).
    Each(ArrayView2<'a, f64>),
}

impl<'a> References<'a> {
    /// `name` as a shape-(2,) or shape-(N, 2) array.
    pub fn of(
        name: &str,
        a: &'a PyReadonlyArrayDyn<'_, f64>,
        n: usize,
    ) -> Result<Self, InputError> {
        let v = a.as_array();
        match v.shape() {
            [2] => Ok(Self::Shared(v[[0]], v[[1]])),
            [m, 2] if *m == n => Ok(Self::Each(
                v.into_dimensionality::<Ix2>().expect("shape checked"),
            )),
            s => Err(InputError::new(
                name,
                format!(
                    "expected shape (2,) or (N, 2) with N = {n}, got {}",
                    shape_text(s)
                ),
            )),
        }
    }

    fn at(&self, name: &str, i: usize) -> (Point2<f64>, String) {
        match self {
            Self::Shared(x, y) => (Point2::new(*x, *y), name.to_string()),
            Self::Each(v) => (Point2::new(v[[i, 0]], v[[i, 1]]), format!("{name}[{i}]")),
        }
    }
}

/// The friction of every grasp: validated once when shared.
#[derive(Clone, Copy)]
enum Frictions<'a> {
    Shared(Friction),
    Each(ArrayView1<'a, f64>),
}

/// N grasps as three views: `grasp(i)` validates and builds grasp `i`.
#[derive(Clone, Copy)]
pub struct GraspArrays<'a> {
    points: ArrayView3<'a, f64>,
    normals: ArrayView3<'a, f64>,
    friction: Frictions<'a>,
}

impl<'a> GraspArrays<'a> {
    /// The grasps of `points`, `normals` (shape (N, 3, 2) each) and `half_angle`.
    ///
    /// Edge cases: shapes that differ, and a shared half-angle out of (0°, 90°), are
    /// errors here; a bad number of grasp `i` is an error of [`GraspArrays::grasp`].
    pub fn new(
        points: &'a PyReadonlyArrayDyn<'_, f64>,
        normals: &'a PyReadonlyArrayDyn<'_, f64>,
        half_angle: &'a PyReadonlyArrayDyn<'_, f64>,
    ) -> Result<Self, InputError> {
        let points = grasp_view("points", points)?;
        let normals = grasp_view("normals", normals)?;
        let n = points.shape()[0];
        if normals.shape()[0] != n {
            return Err(InputError::new(
                "normals",
                format!(
                    "expected shape ({n}, 3, 2) like points, got {}",
                    shape_text(normals.shape())
                ),
            ));
        }
        let friction = match PerGrasp::of("half_angle", half_angle, n)? {
            PerGrasp::Shared(d) => Frictions::Shared(
                Friction::from_half_angle_deg(finite(d, || "half_angle".into())?)
                    .map_err(|e| InputError::new("half_angle", e.to_string()))?,
            ),
            PerGrasp::Each(v) => Frictions::Each(v),
        };
        Ok(Self {
            points,
            normals,
            friction,
        })
    }

    /// How many grasps.
    pub fn len(&self) -> usize {
        self.points.shape()[0]
    }

    /// Grasp `i`, validated as `analyze` validates a row: finite numbers, non-zero
    /// normals, a half-angle in (0°, 90°), contacts within the exact range.
    pub fn grasp(&self, i: usize) -> Result<Grasp, InputError> {
        let contact = |f: usize| -> Result<Contact, InputError> {
            let read = |a: &ArrayView3<'a, f64>, name: &str, k: usize| {
                finite(a[[i, f, k]], || format!("{name}[{i}, {f}, {k}]"))
            };
            let (p, n) = (&self.points, &self.normals);
            let point = Point2::new(read(p, "points", 0)?, read(p, "points", 1)?);
            let normal = Vector2::new(read(n, "normals", 0)?, read(n, "normals", 1)?);
            Contact::new(point, normal)
                .map_err(|e| InputError::new(format!("normals[{i}, {f}]"), e.to_string()))
        };
        let contacts = [contact(0)?, contact(1)?, contact(2)?];
        let friction = match self.friction {
            Frictions::Shared(f) => f,
            Frictions::Each(v) => {
                let name = || format!("half_angle[{i}]");
                Friction::from_half_angle_deg(finite(v[i], name)?)
                    .map_err(|e| InputError::new(name(), e.to_string()))?
            }
        };
        let grasp = Grasp::new(contacts, friction);
        check_grasp_range(&grasp)
            .map_err(|e| InputError::new(format!("points[{i}]"), e.to_string()))?;
        Ok(grasp)
    }
}

impl GraspArrays<'_> {
    /// Grasps `range`, appended to `out` (cleared first): the grasps of
    /// [`GraspArrays::grasp`], bit for bit, or its error for the lowest bad index.
    ///
    /// When both arrays are C-contiguous their rows are read as slices and each contact
    /// is checked once, by [`Contact::new`]; the first grasp it (or the friction, or the
    /// range check) refuses is read again by [`GraspArrays::grasp`], which names the bad
    /// element. Other layouts go through [`GraspArrays::grasp`] for every grasp.
    pub fn grasps_into(&self, range: Range<usize>, out: &mut Vec<Grasp>) -> Result<(), InputError> {
        out.clear();
        let (Some(points), Some(normals)) = (self.points.as_slice(), self.normals.as_slice())
        else {
            for i in range {
                out.push(self.grasp(i)?);
            }
            return Ok(());
        };
        let rows = 6 * range.start..6 * range.end;
        let (points, normals) = (&points[rows.clone()], &normals[rows]);
        let mut i = range.start;
        let lanes = points.chunks(6 * LANE).zip(normals.chunks(6 * LANE));
        for (p, n) in lanes {
            match <&[f64; 6 * LANE]>::try_from(p).ok().zip(n.try_into().ok()) {
                Some((p, n)) => self.lane_into(i, p, n, out)?,
                None => {
                    for (k, (p, n)) in p.chunks_exact(6).zip(n.chunks_exact(6)).enumerate() {
                        out.push(self.row_grasp(i + k, p, n)?);
                    }
                }
            }
            i += p.len() / 6;
        }
        Ok(())
    }

    /// Grasps `i..i + LANE` from their rows `p`, `n`, their contacts built together by
    /// [`Contact::new_lanes`]; when it refuses one, grasp by grasp.
    fn lane_into(
        &self,
        i: usize,
        p: &[f64; 6 * LANE],
        n: &[f64; 6 * LANE],
        out: &mut Vec<Grasp>,
    ) -> Result<(), InputError> {
        let even = |a: &[f64; 6 * LANE]| std::array::from_fn::<f64, { 3 * LANE }, _>(|c| a[2 * c]);
        let odd =
            |a: &[f64; 6 * LANE]| std::array::from_fn::<f64, { 3 * LANE }, _>(|c| a[2 * c + 1]);
        let Some(contacts) = Contact::new_lanes(&even(p), &odd(p), &even(n), &odd(n)) else {
            for k in 0..LANE {
                out.push(self.row_grasp(i + k, &p[6 * k..6 * k + 6], &n[6 * k..6 * k + 6])?);
            }
            return Ok(());
        };
        for (k, c) in contacts.chunks_exact(3).enumerate() {
            let grasp = match self.checked_grasp(i + k, [c[0], c[1], c[2]]) {
                Some(g) => g,
                None => self.grasp(i + k)?,
            };
            out.push(grasp);
        }
        Ok(())
    }

    /// Grasp `i` from its rows `p`, `n` (six numbers each).
    fn row_grasp(&self, i: usize, p: &[f64], n: &[f64]) -> Result<Grasp, InputError> {
        // A refused grasp is refused again, by the checks that name the element.
        match self.contiguous_grasp(i, p, n) {
            Some(g) => Ok(g),
            None => self.grasp(i),
        }
    }

    /// Grasp `i` from its rows `p`, `n` (six numbers each), `None` if any check refuses it.
    #[inline]
    fn contiguous_grasp(&self, i: usize, p: &[f64], n: &[f64]) -> Option<Grasp> {
        let contact = |f: usize| {
            Contact::new(
                Point2::new(p[2 * f], p[2 * f + 1]),
                Vector2::new(n[2 * f], n[2 * f + 1]),
            )
            .ok()
        };
        self.checked_grasp(i, [contact(0)?, contact(1)?, contact(2)?])
    }

    /// Grasp `i` of valid `contacts`, `None` if its friction or its range is refused.
    #[inline]
    fn checked_grasp(&self, i: usize, contacts: [Contact; 3]) -> Option<Grasp> {
        let friction = match self.friction {
            Frictions::Shared(f) => f,
            Frictions::Each(v) => Friction::from_half_angle_deg(v[i]).ok()?,
        };
        let grasp = Grasp::new(contacts, friction);
        check_grasp_range(&grasp).ok()?;
        Some(grasp)
    }
}

/// Grasps read together from C-contiguous rows: their 3 × `LANE` contacts normalised
/// side by side (vectorised).
const LANE: usize = 8;

/// `x` if it is finite; else the CLI's error for a non-finite field (`NaN is not a finite
/// number`), naming the element `name()`.
fn finite(x: f64, name: impl FnOnce() -> String) -> Result<f64, InputError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(InputError::new(
            name(),
            format!("{x} is not a finite number"),
        ))
    }
}

/// The torque frames of the measures: reference points and scales.
#[derive(Clone, Copy)]
pub struct Frames<'a> {
    reference: Option<References<'a>>,
    scale: PerGrasp<'a>,
}

impl<'a> Frames<'a> {
    /// From the optional reference (`None`: the origin, as `analyze` without `ref_x`,
    /// `ref_y`) and the scale.
    pub fn new(reference: Option<References<'a>>, scale: PerGrasp<'a>) -> Self {
        Self { reference, scale }
    }

    /// The frame of grasp `i`, validated as `analyze` validates `ref_x,ref_y` and
    /// `torque_scale`.
    pub fn at(&self, i: usize) -> Result<TorqueFrame, InputError> {
        let (reference, ref_name) = match &self.reference {
            Some(r) => r.at("ref", i),
            None => (Point2::origin(), "ref".to_string()),
        };
        let (scale, scale_name) = self.scale.at("torque_scale", i);
        let reference = Point2::new(
            finite(reference.x, || format!("{ref_name}[0]").replace("][", ", "))?,
            finite(reference.y, || format!("{ref_name}[1]").replace("][", ", "))?,
        );
        let scale = finite(scale, || scale_name.clone())?;
        TorqueFrame::new(reference, scale).map_err(|e| {
            let name = match e {
                trigrasp_core::TorqueFrameError::BadScale { .. } => scale_name,
                _ => ref_name,
            };
            InputError::new(name, e.to_string())
        })
    }
}

/// `obj` as a float64 array, converted as the package converts every argument
/// (`trigrasp._floats`: no copy of a float64 array; a `ValueError` naming `name` for
/// anything numpy cannot read as numbers, ragged lists included).
pub fn float_array<'py>(
    py: Python<'py>,
    name: &str,
    obj: &Bound<'py, PyAny>,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let a = py
        .import("trigrasp")?
        .getattr("_floats")?
        .call1((name, obj))?;
    a.extract::<PyReadonlyArrayDyn<'py, f64>>()
}
