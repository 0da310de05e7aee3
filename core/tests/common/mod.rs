//! Seeded random grasps for the core's integration tests.
#![allow(dead_code)]

use nalgebra::{Point2, Vector2};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trigrasp_core::{Contact, Friction, Grasp, Polygon};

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
