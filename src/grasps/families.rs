//! Families of random grasps for the agreement study.

use std::f64::consts::TAU;

use nalgebra::{Point2, Vector2};
use serde::Serialize;
use trigrasp_core::{Contact, Friction, Grasp, Polygon};

use crate::{grasps::random_contact, grasps::GraspRng};

/// A family of random grasps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// The paper's isosceles trapezoid with sides 3, 3, 3, 6.
    Trapezoid,
    /// A random convex polygon per grasp: 3–12 vertices on the unit circle.
    Convex,
    /// A random star-shaped polygon per grasp: 5–16 vertices at sorted angles, radii in
    /// [0.3, 1] (almost always non-convex).
    Star,
    /// No polygon: three points uniform in the unit square with uniform random normals.
    Free,
    /// Degenerate grasps on the paper's trapezoid: each contact at an arc length that is
    /// a multiple of 0.5 (vertices skipped), so contacts repeat and share edges; the
    /// half-angle one of [`LATTICE_HALF_ANGLES_DEG`].
    TrapezoidLattice,
    /// Degenerate grasps without a polygon: integer points in [-3, 3]² with axis or
    /// diagonal normals (rounded once by `Contact::new`); a contact repeats an earlier
    /// one's point a quarter of the time and its normal an eighth of the time; the
    /// half-angle one of [`LATTICE_HALF_ANGLES_DEG`].
    FreeLattice,
}

/// The half-angles of the lattice families, degrees: where cone edges of axis and
/// diagonal normals align with each other and with the lattice's lines. A lattice grasp
/// takes one of those in the study's closed range `[min, max]` (uniformly), or the range's
/// lower end when none lies in it.
pub const LATTICE_HALF_ANGLES_DEG: [f64; 4] = [10.0, 30.0, 45.0, 60.0];

/// The arc-length step of [`Family::TrapezoidLattice`].
const LATTICE_ARC_STEP: f64 = 0.5;

/// The eight axis and diagonal normals of [`Family::FreeLattice`] (unnormalised).
const LATTICE_NORMALS: [(f64, f64); 8] = [
    (1.0, 0.0),
    (1.0, 1.0),
    (0.0, 1.0),
    (-1.0, 1.0),
    (-1.0, 0.0),
    (-1.0, -1.0),
    (0.0, -1.0),
    (1.0, -1.0),
];

impl Family {
    /// All six, in report order.
    pub const ALL: [Family; 6] = [
        Family::Trapezoid,
        Family::Convex,
        Family::Star,
        Family::Free,
        Family::TrapezoidLattice,
        Family::FreeLattice,
    ];

    /// The family's name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Family::Trapezoid => "trapezoid",
            Family::Convex => "convex",
            Family::Star => "star",
            Family::Free => "free",
            Family::TrapezoidLattice => "trapezoid_lattice",
            Family::FreeLattice => "free_lattice",
        }
    }

    /// Grasp `index` of this family, with a half-angle uniform in `[lo_deg, hi_deg)` (the
    /// lattice families: one of [`LATTICE_HALF_ANGLES_DEG`] in `[lo_deg, hi_deg]`).
    /// Deterministic in `(seed, index)`.
    ///
    /// ```
    /// use trigrasp::grasps::Family;
    /// let a = Family::Star.grasp(3, 17, 1.0, 60.0);
    /// // Grasp 17 of seed 3, on every machine: its half-angle, drawn in [1, 60)…
    /// assert_eq!(a.friction.half_angle_deg(), 29.926186965332295);
    /// // … and its first contact, on the star's boundary (trigonometry: to rounding).
    /// let c = a.contacts[0];
    /// assert!((c.point.x - -0.4787483440721243).abs() < 1e-12);
    /// assert!((c.point.y - -0.383672056602711).abs() < 1e-12);
    /// assert!((c.normal.x - 0.8110273562382374).abs() < 1e-12);
    /// // Another index, another grasp.
    /// assert_ne!(a, Family::Star.grasp(3, 18, 1.0, 60.0));
    /// ```
    pub fn grasp(self, seed: u64, index: u64, lo_deg: f64, hi_deg: f64) -> Grasp {
        // Each family has its own key so that the families are independent.
        let mut rng = GraspRng::new(
            seed ^ (0x9e37_79b9_7f4a_7c15u64.wrapping_mul(self as u64 + 1)),
            index,
        );
        if let Some(g) = self.lattice_grasp(&mut rng, lo_deg, hi_deg) {
            return g;
        }
        let friction = loop {
            if let Ok(f) = Friction::from_half_angle_deg(rng.range(lo_deg, hi_deg)) {
                break f;
            }
        };
        let contacts = match self {
            Family::Free => [(); 3].map(|_| {
                let p = Point2::new(rng.uniform(), rng.uniform());
                let t = rng.range(0.0, TAU);
                Contact::new(p, Vector2::new(t.cos(), t.sin())).unwrap_or(Contact {
                    point: p,
                    normal: Vector2::y(),
                })
            }),
            _ => {
                let polygon = self.polygon(&mut rng);
                [(); 3].map(|_| random_contact(&polygon, &mut rng))
            }
        };
        Grasp::new(contacts, friction)
    }

    /// The polygon that [`Family::grasp`] draws its contacts on for grasp `index` (the
    /// same stream, replayed); `None` for [`Family::Free`], which has no polygon. Lets a
    /// disagreeing grasp of the study be simulated on its object.
    pub fn polygon_of(self, seed: u64, index: u64, lo_deg: f64, hi_deg: f64) -> Option<Polygon> {
        match self {
            Family::Free | Family::FreeLattice => return None,
            Family::TrapezoidLattice => return Some(trigrasp_core::paper_trapezoid()),
            _ => {}
        }
        let mut rng = GraspRng::new(
            seed ^ (0x9e37_79b9_7f4a_7c15u64.wrapping_mul(self as u64 + 1)),
            index,
        );
        while Friction::from_half_angle_deg(rng.range(lo_deg, hi_deg)).is_err() {}
        Some(self.polygon(&mut rng))
    }

    /// A grasp of a lattice family (`None` for the random families).
    fn lattice_grasp(self, rng: &mut GraspRng, lo_deg: f64, hi_deg: f64) -> Option<Grasp> {
        let contacts = match self {
            Family::TrapezoidLattice => {
                let t = trigrasp_core::paper_trapezoid();
                let steps = (t.perimeter() / LATTICE_ARC_STEP) as u64;
                [(); 3].map(|_| loop {
                    // Arc lengths at vertices have no normal: draw again.
                    if let Ok(c) = t.contact_at_arc(rng.below(steps) as f64 * LATTICE_ARC_STEP) {
                        break c;
                    }
                })
            }
            Family::FreeLattice => {
                let mut c: Vec<Contact> = Vec::with_capacity(3);
                for n in 0..3 {
                    let (nx, ny) = LATTICE_NORMALS[rng.below(8) as usize];
                    let point = if n > 0 && rng.uniform() < 0.25 {
                        c[rng.below(n as u64) as usize].point
                    } else {
                        let mut coordinate = || rng.below(7) as f64 - 3.0;
                        Point2::new(coordinate(), coordinate())
                    };
                    let normal = if n > 0 && rng.uniform() < 0.125 {
                        c[rng.below(n as u64) as usize].normal
                    } else {
                        Vector2::new(nx, ny)
                    };
                    // Axis and diagonal normals are never zero.
                    c.push(Contact::new(point, normal).unwrap_or(Contact { point, normal }));
                }
                [c[0], c[1], c[2]]
            }
            _ => return None,
        };
        let angles: Vec<f64> = LATTICE_HALF_ANGLES_DEG
            .into_iter()
            .filter(|a| (lo_deg..=hi_deg).contains(a))
            .collect();
        let deg = if angles.is_empty() {
            lo_deg
        } else {
            angles[rng.below(angles.len() as u64) as usize]
        };
        // The study's range is validated before any grasp is drawn.
        let friction = Friction::from_half_angle_deg(deg).ok()?;
        Some(Grasp::new(contacts, friction))
    }

    fn polygon(self, rng: &mut GraspRng) -> Polygon {
        loop {
            let v = match self {
                Family::Trapezoid => return trigrasp_core::paper_trapezoid(),
                Family::Convex => {
                    let n = 3 + rng.below(10) as usize;
                    ring(rng, n, |_| 1.0)
                }
                _ => {
                    let n = 5 + rng.below(12) as usize;
                    ring(rng, n, |r| r.range(0.3, 1.0))
                }
            };
            if let Ok(p) = Polygon::new(v) {
                return p;
            }
        }
    }
}

fn ring(
    rng: &mut GraspRng,
    n: usize,
    mut radius: impl FnMut(&mut GraspRng) -> f64,
) -> Vec<Point2<f64>> {
    let mut angles: Vec<f64> = (0..n).map(|_| rng.range(0.0, TAU)).collect();
    angles.sort_by(f64::total_cmp);
    angles
        .into_iter()
        .map(|t| {
            let r = radius(rng);
            Point2::new(r * t.cos(), r * t.sin())
        })
        .collect()
}
