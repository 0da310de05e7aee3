//! Per-trial cost of the simulation: one force-closure grasp of the paper's trapezoid,
//! settled once, then 16 hold trials. `cargo bench --bench sim`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use trigrasp::sim::{simulate, SimConfig};
use trigrasp::{plan_wrenches, random_grasp, trapezoid, WrenchPlan};
use trigrasp_core::{wrench_verdict, Friction, Verdict};

const WRENCHES: usize = 16;

fn sim(c: &mut Criterion) {
    let p = trapezoid();
    let f = Friction::from_half_angle_deg(10.0).expect("10° is valid");
    let g = (0..)
        .map(|i| random_grasp(&p, f, 1, i))
        .find(|g| wrench_verdict(g) == Verdict::ForceClosure)
        .expect("a force-closure grasp");
    let dirs: Vec<_> = plan_wrenches(
        &g,
        "0",
        true,
        &WrenchPlan::new(1, WRENCHES, &p, &SimConfig::default(), 0.0),
    )
    .iter()
    .map(|w| w.dir)
    .collect();
    let config = SimConfig::default();
    let mut group = c.benchmark_group("simulation");
    group.throughput(Throughput::Elements(WRENCHES as u64));
    group.sample_size(20);
    group.bench_function("settle_then_16_hold_trials", |b| {
        b.iter(|| simulate(&p, &g, &config, &dirs).trials.len())
    });
    group.finish();
}

criterion_group!(benches, sim);
criterion_main!(benches);
