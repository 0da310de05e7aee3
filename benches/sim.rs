//! Per-trial cost of the simulation: one force-closure grasp of the paper's trapezoid,
//! settled once, then 16 hold trials; and 16 such grasps, 256 trials, each in its own world
//! (`simulate`) and together in one (`simulate_many`, as `validate` does).
//! `cargo bench --bench sim`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use trigrasp::campaign::validate::{plan_wrenches, WrenchPlan};
use trigrasp::grasps::random_grasp;
use trigrasp::sim::{simulate, simulate_many, SimConfig, MAX_RIGS};
use trigrasp_core::{paper_trapezoid, wrench_verdict, Friction, Verdict};

const WRENCHES: usize = 16;

fn sim(c: &mut Criterion) {
    let p = paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).expect("10° is valid");
    let grasps: Vec<_> = (0..)
        .map(|i| random_grasp(&p, f, 1, i))
        .filter(|g| wrench_verdict(g) == Verdict::ForceClosure)
        .take(MAX_RIGS)
        .collect();
    let plan = WrenchPlan::new(1, WRENCHES, &p, &SimConfig::default(), 0.0);
    let all_dirs: Vec<Vec<_>> = grasps
        .iter()
        .enumerate()
        .map(|(i, g)| {
            plan_wrenches(g, &i.to_string(), true, &plan)
                .iter()
                .map(|w| w.dir)
                .collect()
        })
        .collect();
    let (g, dirs) = (grasps[0], &all_dirs[0]);
    let jobs: Vec<_> = grasps
        .iter()
        .zip(&all_dirs)
        .map(|(g, d)| (g, &d[..]))
        .collect();
    let config = SimConfig::default();
    let mut group = c.benchmark_group("simulation");
    group.throughput(Throughput::Elements(WRENCHES as u64));
    group.sample_size(20);
    group.bench_function("settle_then_16_hold_trials", |b| {
        b.iter(|| simulate(&p, &g, &config, dirs).trials.len())
    });
    group.throughput(Throughput::Elements((WRENCHES * MAX_RIGS) as u64));
    group.bench_function("16_grasps_alone_256_trials", |b| {
        b.iter(|| {
            jobs.iter()
                .map(|(g, d)| simulate(&p, g, &config, d).trials.len())
                .sum::<usize>()
        })
    });
    group.bench_function("16_grasps_together_256_trials", |b| {
        b.iter(|| simulate_many(&p, &config, &jobs).len())
    });
    group.finish();
}

criterion_group!(benches, sim);
criterion_main!(benches);
