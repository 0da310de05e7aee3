//! The exact critical half-angle of 20,000 trapezoid grasps at 10°, drawn as `bench`
//! draws its grasps (uniform by arc length) but from an xorshift stream from seed 1, not
//! `bench`'s own streams (the BENCHMARKS.md figures call them "the bench's grasps"),
//! repeated: a steady loop for `valgrind --tool=callgrind`
//! (instruction counts, which a busy machine does not disturb) or `perf stat`. Prints
//! the sum of the finite angles, 683277.4553096696 for every correct build.
//!
//! ```text
//! cargo build --release -p trigrasp-core --example critical_cycles
//! valgrind --tool=callgrind target/release/examples/critical_cycles run 1
//! valgrind --tool=callgrind target/release/examples/critical_cycles setup 1
//! perf stat -e task-clock target/release/examples/critical_cycles run 20
//! ```
//!
//! `setup` builds the grasps and does nothing else: subtract its counts. Per grasp:
//! (counts − setup's) / (20,000 × repetitions).

use std::hint::black_box;
use trigrasp_core::{critical_half_angle_deg, paper_trapezoid, Friction, Grasp};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().unwrap_or_default();
    let reps: usize = args.next().and_then(|r| r.parse().ok()).unwrap_or(1);
    let t = paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).expect("10° is valid");
    let mut s = 1u64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let grasps: Vec<Grasp> = (0..20_000)
        .map(|_| {
            let c = [(); 3].map(|_| loop {
                if let Ok(c) = t.contact_at_arc(next() * t.perimeter()) {
                    break c;
                }
            });
            Grasp::new(c, f)
        })
        .collect();
    let mut sum = 0.0;
    for _ in 0..reps {
        if path == "setup" {
            continue;
        }
        for g in black_box(&grasps) {
            let a = critical_half_angle_deg(g);
            if a.is_finite() {
                sum += a;
            }
        }
    }
    println!("{sum}");
}
