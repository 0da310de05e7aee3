//! Seeded random grasps for the core's integration tests.
#![allow(dead_code)]

use nalgebra::{Point2, Vector2};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trigrasp_core::{Contact, Friction, Grasp, Polygon, Verdict};

pub struct Stream(ChaCha8Rng);

impl Stream {
    pub fn new(seed: u64) -> Self {
        Self(ChaCha8Rng::seed_from_u64(seed))
    }
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

pub fn trapezoid() -> Polygon {
    trigrasp_core::paper_trapezoid()
}

pub fn contact(x: f64, y: f64, nx: f64, ny: f64) -> Contact {
    Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap()
}

pub fn friction(deg: f64) -> Friction {
    Friction::from_half_angle_deg(deg).unwrap()
}

/// Three contacts uniform by arc length on `polygon`.
pub fn on_polygon(s: &mut Stream, polygon: &Polygon, deg: f64) -> Grasp {
    let c = [(); 3].map(|_| loop {
        if let Ok(c) = polygon.contact_at_arc(s.uniform() * polygon.perimeter()) {
            break c;
        }
    });
    Grasp::new(c, friction(deg))
}

/// Three free contacts in the unit square with uniform random normals.
pub fn free(s: &mut Stream, deg: f64) -> Grasp {
    let c = [(); 3].map(|_| {
        let t = s.range(0.0, std::f64::consts::TAU);
        contact(s.uniform(), s.uniform(), t.cos(), t.sin())
    });
    Grasp::new(c, friction(deg))
}

/// A mix: trapezoid grasps at 10°, free grasps at 1°–60°.
pub fn mixed(seed: u64, n: usize) -> Vec<Grasp> {
    let mut s = Stream::new(seed);
    let t = trapezoid();
    (0..n)
        .map(|i| {
            if i % 2 == 0 {
                on_polygon(&mut s, &t, 10.0)
            } else {
                let d = s.range(1.0, 60.0);
                free(&mut s, d)
            }
        })
        .collect()
}

/// The paper's Fig. 8(a) grasp on the trapezoid.
pub fn fig8a() -> Grasp {
    let h = 3.0 * 3f64.sqrt() / 2.0;
    Grasp::new(
        [
            contact(1.5, 0.0, 0.0, 1.0),
            contact(4.5, 0.0, 0.0, 1.0),
            contact(3.0, h, 0.0, -1.0),
        ],
        friction(10.0),
    )
}

// The degenerate lattices (`paper_exact.rs`, `critical_fast.rs`).

/// The eight axis and diagonal normals.
pub const NORMALS: [(f64, f64); 8] = [
    (1.0, 0.0),
    (1.0, 1.0),
    (0.0, 1.0),
    (-1.0, 1.0),
    (-1.0, 0.0),
    (-1.0, -1.0),
    (0.0, -1.0),
    (1.0, -1.0),
];

/// The half-angles of the lattice grasps.
pub const HALF_ANGLES: [f64; 3] = [30.0, 45.0, 60.0];

/// One of a few values, seeded.
pub fn pick(s: &mut Stream, n: usize) -> usize {
    ((s.uniform() * n as f64) as usize).min(n - 1)
}

/// Free lattice grasps: integer points in [-3, 3]², axis or diagonal normals; a contact
/// repeats an earlier one's point (and, half the time, its normal) a quarter of the time.
pub fn free_lattice(s: &mut Stream) -> Grasp {
    let mut c: Vec<Contact> = Vec::with_capacity(3);
    for n in 0..3 {
        let (nx, ny) = NORMALS[pick(s, 8)];
        let point = if n > 0 && s.uniform() < 0.25 {
            c[pick(s, n)].point
        } else {
            Point2::new(pick(s, 7) as f64 - 3.0, pick(s, 7) as f64 - 3.0)
        };
        let normal = if n > 0 && s.uniform() < 0.125 {
            c[pick(s, n)].normal
        } else {
            Vector2::new(nx, ny)
        };
        c.push(Contact::new(point, normal).unwrap());
    }
    Grasp::new([c[0], c[1], c[2]], friction(HALF_ANGLES[pick(s, 3)]))
}

/// Trapezoid grasps at arc lengths that are multiples of 0.5 (repeats allowed).
pub fn trapezoid_lattice(s: &mut Stream, t: &Polygon) -> Grasp {
    let steps = (t.perimeter() / 0.5) as usize;
    let c = [(); 3].map(|_| loop {
        if let Ok(c) = t.contact_at_arc(pick(s, steps) as f64 * 0.5) {
            break c;
        }
    });
    Grasp::new(c, friction(HALF_ANGLES[pick(s, 3)]))
}

/// The regular `n`-gon on the unit circle, a vertex at (1, 0).
pub fn regular(n: usize) -> Polygon {
    let v = (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            Point2::new(t.cos(), t.sin())
        })
        .collect();
    Polygon::new(v).unwrap()
}

/// Proptest strategies: any contact in a 2,000-wide square, any unit normal; any grasp of
/// three of them at a half-angle in [0.01°, 89.99°).
pub mod arb {
    use super::*;
    use proptest::prelude::*;

    pub fn contact() -> impl Strategy<Value = Contact> {
        (-1e3..1e3f64, -1e3..1e3f64, 0.0..std::f64::consts::TAU).prop_map(|(x, y, t)| {
            Contact::new(Point2::new(x, y), Vector2::new(t.cos(), t.sin())).unwrap()
        })
    }

    pub fn grasp() -> impl Strategy<Value = Grasp> {
        (contact(), contact(), contact(), 0.01..89.99f64).prop_map(|(a, b, c, d)| {
            Grasp::new([a, b, c], Friction::from_half_angle_deg(d).unwrap())
        })
    }
}

/// The verdicts of a batch path (`paper_verdicts`, `wrench_verdicts`) on `grasps`.
pub fn run_batch(grasps: &[Grasp], batch: fn(&[Grasp], &mut [Verdict])) -> Vec<Verdict> {
    let mut out = vec![Verdict::Marginal; grasps.len()];
    batch(grasps, &mut out);
    out
}

/// Asserts that `batch` gives `scalar`'s verdict on every grasp; the counts of the three
/// verdicts, by `Verdict as usize`.
pub fn assert_batch_matches(
    grasps: &[Grasp],
    batch: fn(&[Grasp], &mut [Verdict]),
    scalar: fn(&Grasp) -> Verdict,
) -> [usize; 3] {
    let mut counts = [0; 3];
    for (g, v) in grasps.iter().zip(run_batch(grasps, batch)) {
        assert_eq!(v, scalar(g), "{g:?}");
        counts[v as usize] += 1;
    }
    counts
}
