//! The paper's batch path (or `scalar`: `paper_verdict` grasp by grasp) on 20,000
//! trapezoid grasps at 10°, repeated: a steady loop to
//! count with `perf stat` (cycles and instructions are the process's own, so a busy
//! machine disturbs them far less than the wall clock).
//!
//! ```text
//! cargo build --release -p trigrasp-core --example batch_cycles
//! perf stat -e cycles:u,instructions:u target/release/examples/batch_cycles slice 500
//! perf stat -e cycles:u,instructions:u target/release/examples/batch_cycles columns 500
//! perf stat -e cycles:u,instructions:u target/release/examples/batch_cycles scalar 100
//! perf stat -e cycles:u,instructions:u target/release/examples/batch_cycles setup 500
//! ```
//!
//! `setup` builds the grasps (and columns) and does nothing else: subtract its counts.
//! Per grasp: (counts − setup's) / (20,000 × repetitions). An optional third argument
//! sets the number of grasps (20,000 by default).

use std::hint::black_box;

use trigrasp_core::{
    paper_trapezoid, paper_verdict, paper_verdicts, paper_verdicts_columns, Friction, Grasp,
    GraspColumns, Verdict,
};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().unwrap_or_default();
    let reps: usize = args.next().and_then(|r| r.parse().ok()).unwrap_or(500);
    let count: usize = args.next().and_then(|n| n.parse().ok()).unwrap_or(20_000);
    let t = paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).expect("10° is valid");
    // A seeded xorshift stream: the same grasps every run.
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let grasps: Vec<Grasp> = (0..count)
        .map(|_| {
            let c = [(); 3].map(|_| loop {
                if let Ok(c) = t.contact_at_arc(next() * t.perimeter()) {
                    break c;
                }
            });
            Grasp::new(c, f)
        })
        .collect();
    let columns = GraspColumns::from_grasps(&grasps);
    let mut out = vec![Verdict::None; grasps.len()];
    for _ in 0..reps {
        match path.as_str() {
            "slice" => paper_verdicts(black_box(&grasps), &mut out),
            "columns" if paper_verdicts_columns(black_box(&columns), &mut out).is_err() => return,
            "scalar" => {
                for (v, g) in out.iter_mut().zip(black_box(&grasps)) {
                    *v = paper_verdict(g);
                }
            }
            _ => {}
        }
        black_box(&out);
    }
    let fc = out.iter().filter(|&&v| v == Verdict::ForceClosure).count();
    println!("{path} {reps} repetitions, {fc} force closure");
}
