//! ns per grasp of every analytic test and measure, on the same pre-generated grasps of
//! the paper's trapezoid at half-angle 10° (seed 1). `cargo bench --bench analytic`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use trigrasp::evaluate::lp_test;
use trigrasp::grasps::random_grasp;
use trigrasp_core::{
    critical_half_angle_deg, ferrari_canny, paper_measure, paper_test, paper_trapezoid,
    paper_verdict, paper_verdicts, paper_verdicts_columns, wrench_test, wrench_verdict,
    wrench_verdicts, Friction, Grasp, GraspColumns, TorqueFrame, Verdict,
};

const GRASPS: u64 = 4096;

fn grasps() -> Vec<Grasp> {
    let p = paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).expect("10° is valid");
    (0..GRASPS).map(|i| random_grasp(&p, f, 1, i)).collect()
}

fn analytic(c: &mut Criterion) {
    let gs = grasps();
    let frame = TorqueFrame::new(paper_trapezoid().centroid(), 1.0).expect("finite");
    let outcomes: Vec<_> = gs.iter().map(|g| (*g, paper_test(g))).collect();
    let mut group = c.benchmark_group("per_grasp");
    group.throughput(Throughput::Elements(GRASPS));
    let mut out = vec![Verdict::None; gs.len()];
    group.bench_function("paper_verdicts_batch", |b| {
        b.iter(|| {
            paper_verdicts(black_box(&gs), &mut out);
            out.iter().map(|&v| v as u32).sum::<u32>()
        })
    });
    let columns = GraspColumns::from_grasps(&gs);
    group.bench_function("paper_verdicts_columns", |b| {
        b.iter(|| {
            paper_verdicts_columns(black_box(&columns), &mut out).expect("one verdict each");
            out.iter().map(|&v| v as u32).sum::<u32>()
        })
    });
    group.bench_function("paper_verdict", |b| {
        b.iter(|| {
            gs.iter()
                .map(|g| paper_verdict(black_box(g)) as u32)
                .sum::<u32>()
        })
    });
    group.bench_function("paper_test_with_trace", |b| {
        b.iter(|| {
            gs.iter()
                .map(|g| paper_test(black_box(g)).verdict as u32)
                .sum::<u32>()
        })
    });
    group.bench_function("wrench_verdict", |b| {
        b.iter(|| {
            gs.iter()
                .map(|g| wrench_verdict(black_box(g)) as u32)
                .sum::<u32>()
        })
    });
    group.bench_function("wrench_verdicts_batch", |b| {
        b.iter(|| {
            wrench_verdicts(black_box(&gs), &mut out);
            out.iter().map(|&v| v as u32).sum::<u32>()
        })
    });
    group.bench_function("wrench_test_with_margin", |b| {
        b.iter(|| {
            gs.iter()
                .map(|g| wrench_test(black_box(g)).margin)
                .sum::<f64>()
        })
    });
    group.bench_function("measure_alpha", |b| {
        b.iter(|| {
            outcomes
                .iter()
                .map(|(g, o)| paper_measure(black_box(g), o).alpha_deg)
                .sum::<f64>()
        })
    });
    group.bench_function("epsilon_l1_linf", |b| {
        b.iter(|| {
            gs.iter()
                .map(|g| ferrari_canny(black_box(g), &frame).l1)
                .sum::<f64>()
        })
    });
    group.bench_function("critical_half_angle", |b| {
        b.iter(|| {
            gs.iter()
                .map(|g| critical_half_angle_deg(black_box(g)))
                .sum::<f64>()
        })
    });
    group.finish();
    // The LP is ~1000x slower: time it on a sixteenth of the grasps.
    let few = &gs[..GRASPS as usize / 16];
    let mut group = c.benchmark_group("per_grasp_lp");
    group.throughput(Throughput::Elements(few.len() as u64));
    group.sample_size(10);
    group.bench_function("lp_microlp", |b| {
        b.iter(|| {
            few.iter()
                .map(|g| lp_test(black_box(g)) as u32)
                .sum::<u32>()
        })
    });
    group.finish();
}

criterion_group!(benches, analytic);
criterion_main!(benches);
