//! Profiling aid: the paper's test on 200,000 trapezoid grasps, ten times.
use trigrasp_core::{paper_verdict, Friction};
fn main() {
    let p = trigrasp_core::paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).unwrap();
    let g: Vec<_> = (0..200_000)
        .map(|i| trigrasp::grasps::random_grasp(&p, f, 1, i))
        .collect();
    let mut n = 0;
    for _ in 0..10 {
        for x in &g {
            n += paper_verdict(x) as u32;
        }
    }
    println!("{n}");
}
