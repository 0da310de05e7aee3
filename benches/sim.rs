//! Per-trial cost of the simulation: one force-closure grasp of the paper's trapezoid,
//! settled once, then 16 hold trials. `cargo bench --bench sim`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use trigrasp::campaign::validate::{plan_wrenches, WrenchPlan};
use trigrasp::grasps::random_grasp;
use trigrasp::sim::{simulate, SimConfig};
use trigrasp_core::{paper_trapezoid, wrench_verdict, Friction, Verdict};

const WRENCHES: usize = 16;

fn sim(c: &mut Criterion) {
    let p = paper_trapezoid();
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
