//! `trigrasp bench`: a quick, user-facing measurement of what each test and measure costs
//! per grasp on this machine, and of the simulation's throughput.

use std::hint::black_box;
use std::time::{Duration, Instant};

use nalgebra::Vector3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use trigrasp_core::{
    critical_half_angle_deg, ferrari_canny, paper_measure, paper_test, paper_verdict,
    paper_verdicts, paper_verdicts_columns, wrench_test, wrench_verdict, wrench_verdicts,
    ForceLimit, Friction, Grasp, GraspColumns, TorqueFrame, Verdict, WrenchCapacity,
};

use crate::sim::{simulate_many, SimConfig, MAX_RIGS};
use trigrasp_core::paper_trapezoid;

use crate::evaluate::analyze;
use crate::input::{frame_fields, framed_grasp_columns, grasp_fields};
use crate::output::Progress;
use crate::{
    campaign::validate::plan_wrenches, campaign::validate::WrenchPlan, evaluate::lp_test,
    grasps::random_grasp,
};

/// What to measure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BenchConfig {
    /// Pre-generated grasps on the paper's trapezoid at half-angle 10°.
    pub grasps: u64,
    /// Their seed.
    pub seed: u64,
    /// Each method is repeated over the grasps until it has run this long, seconds.
    pub min_time_s: f64,
    /// The LP test runs on at most this many of the grasps (it is slow).
    pub lp_grasps: u64,
    /// Force-closure grasps simulated for the trial throughput.
    pub sim_grasps: u64,
    /// Wrenches per simulated grasp.
    pub sim_wrenches: usize,
}

impl Default for BenchConfig {
    fn default() -> Self {
        Self {
            grasps: 20_000,
            seed: 1,
            min_time_s: 0.25,
            lp_grasps: 2_000,
            sim_grasps: 64,
            sim_wrenches: 16,
        }
    }
}

/// Nanoseconds per grasp, single-threaded, each method on the same grasps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct NsPerGrasp {
    /// The paper's test, verdict only, by the batch path
    /// ([`trigrasp_core::paper_verdicts`], what `sample` uses).
    pub paper: f64,
    /// The same batch path reading the grasps as columns
    /// ([`trigrasp_core::paper_verdicts_columns`] of a [`GraspColumns`] with one
    /// friction; building the columns is not timed).
    pub paper_columns: f64,
    /// The paper's test, verdict only, one grasp at a time
    /// ([`trigrasp_core::paper_verdict`]).
    pub paper_scalar: f64,
    /// The paper's test with its trace ([`trigrasp_core::paper_test`]).
    pub paper_with_trace: f64,
    /// The exact wrench-space test, verdict only ([`trigrasp_core::wrench_verdict`]).
    pub wrench: f64,
    /// The exact test, verdict only, by its batch path
    /// ([`trigrasp_core::wrench_verdicts`]).
    pub wrench_batch: f64,
    /// The exact test with its margin ([`trigrasp_core::wrench_test`]).
    pub wrench_with_margin: f64,
    /// The LP test ([`crate::evaluate::lp_test`]).
    pub lp: f64,
    /// The paper's measure α, given the paper test's outcome.
    pub measure: f64,
    /// Ferrari–Canny ε, L1 and L∞ (including its exact test).
    pub epsilon: f64,
    /// The exact critical half-angle.
    pub critical: f64,
    /// `analyze` end to end on one thread, all measures, ns per row: parsing the grasp
    /// CSV (the same grasps, with the torque frame's columns), every verdict, the margin,
    /// the measures and the critical angle, and formatting the output CSV (to memory).
    /// `null` in `--json` (NaN) when a one-thread pool cannot be started.
    pub analyze_row: f64,
    /// The bounded-force capacity, per-finger model: [`WrenchCapacity::new`] and one
    /// [`WrenchCapacity::along`].
    pub capacity: f64,
    /// One [`WrenchCapacity::along`] on a prepared capacity (per-finger model), the cost of
    /// each further direction (every grasp's capacity prepared beforehand, one direction
    /// each, cycling through 16).
    pub capacity_along: f64,
}

/// What `bench` reports; `--json` prints it as one object.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// What was measured.
    pub config: BenchConfig,
    /// Grasps timed per method (the LP's count is `lp_grasps`).
    pub grasps: u64,
    /// Per-grasp cost, single-threaded.
    pub ns_per_grasp: NsPerGrasp,
    /// `lp / paper`: how many times faster the paper's test (batch path) is than the LP.
    pub speedup_over_lp: f64,
    /// `wrench / paper`: the paper's batch path against the exact test's verdict.
    pub speedup_over_wrench: f64,
    /// `wrench / paper_scalar`: both one grasp at a time.
    pub scalar_speedup_over_wrench: f64,
    /// Grasps on which the batch path and the scalar paper test disagree (always 0: the
    /// batch path is exact; counted so that every run checks it).
    pub batch_mismatches: u64,
    /// Grasps on which the batch path over columns and the scalar paper test disagree
    /// (always 0, as `batch_mismatches`).
    pub columns_mismatches: u64,
    /// Grasps on which the wrench batch path and the scalar exact test disagree (always
    /// 0, as `batch_mismatches`).
    pub wrench_batch_mismatches: u64,
    /// Grasps on which the LP and the exact test disagree (LP tolerance, rounding).
    pub lp_disagreements: u64,
    /// Force closure by the exact test, out of `grasps`.
    pub force_closure: u64,
    /// Simulated hold trials per second, on all cores.
    pub sim_trials_per_s: f64,
    /// Threads used for the simulation.
    pub sim_threads: usize,
}

impl BenchReport {
    /// A readable table.
    pub fn to_text(&self) -> String {
        let n = &self.ns_per_grasp;
        let mut s = format!(
            "{} trapezoid grasps at half-angle 10° (seed {}), single-threaded, ns per grasp:\n",
            self.grasps, self.config.seed
        );
        for (name, v) in [
            ("paper (batch)", n.paper),
            ("paper (batch, columns)", n.paper_columns),
            ("paper (one by one)", n.paper_scalar),
            ("paper with trace", n.paper_with_trace),
            ("wrench (exact)", n.wrench),
            ("wrench (exact, batch)", n.wrench_batch),
            ("wrench with margin", n.wrench_with_margin),
            ("lp (microlp)", n.lp),
            ("measure (alpha)", n.measure),
            ("epsilon (L1 + Linf)", n.epsilon),
            ("critical half-angle", n.critical),
            ("analyze row (all)", n.analyze_row),
            ("capacity (new + along)", n.capacity),
            ("capacity along", n.capacity_along),
        ] {
            s += &format!("  {name:<22} {v:>12.1}\n");
        }
        s += &format!(
            "  paper (batch) is {:.0}x faster than the LP and {:.2}x the exact test's speed \
             ({:.2}x one by one); batch vs one by one mismatches: {} (columns: {})\n",
            self.speedup_over_lp,
            self.speedup_over_wrench,
            self.scalar_speedup_over_wrench,
            self.batch_mismatches,
            self.columns_mismatches
        );
        s += &format!(
            "  exact test: batch vs one by one mismatches: {}\n",
            self.wrench_batch_mismatches
        );
        s += &format!(
            "  LP vs exact disagreements: {} of {}\n",
            self.lp_disagreements,
            self.config.lp_grasps.min(self.grasps)
        );
        s += &format!(
            "simulation: {:.0} hold trials/s on {} threads\n",
            self.sim_trials_per_s, self.sim_threads
        );
        s
    }
}

/// Runs the measurement. Deterministic inputs; the timings are this machine's.
pub fn bench(config: &BenchConfig) -> BenchReport {
    let polygon = paper_trapezoid();
    let friction = Friction::from_half_angle_deg(10.0)
        .unwrap_or_else(|e| unreachable!("10° is a valid half-angle: {e}"));
    let grasps: Vec<Grasp> = (0..config.grasps)
        .map(|i| random_grasp(&polygon, friction, config.seed, i))
        .collect();
    let frame = TorqueFrame::new(polygon.centroid(), 1.0)
        .unwrap_or_else(|e| unreachable!("the centroid is finite: {e}"));
    let min = Duration::from_secs_f64(config.min_time_s.max(0.0));
    let outcomes: Vec<_> = grasps.iter().map(|g| (*g, paper_test(g))).collect();
    let lp_count = (config.lp_grasps as usize).min(grasps.len());
    let lp_set = &grasps[..lp_count];
    let mut batch = vec![Verdict::None; grasps.len()];
    let columns = GraspColumns::from_grasps(&grasps);
    let mut columns_out = vec![Verdict::None; grasps.len()];
    let mut wrench_batch = vec![Verdict::None; grasps.len()];
    let per_finger = ForceLimit::PerFinger { limit: 1.0 };
    let prepare = |g: &Grasp| {
        WrenchCapacity::new(g, &frame, per_finger)
            .unwrap_or_else(|e| unreachable!("a valid grasp, frame and limit: {e}"))
    };
    // One direction per grasp, cycling through a fixed set (as `validate` plans several).
    let directions: Vec<_> = (0..grasps.len()).map(bench_direction).collect();
    let with_direction: Vec<_> = grasps.iter().zip(&directions).collect();
    let prepared: Vec<_> = grasps.iter().map(prepare).zip(&directions).collect();
    let ns = NsPerGrasp {
        paper: time_batch(&grasps, &mut batch, min, paper_verdicts),
        paper_columns: time_columns(&columns, &mut columns_out, min),
        paper_scalar: time_per(&grasps, min, |g| paper_verdict(g) as u8 as f64),
        paper_with_trace: time_per(&grasps, min, |g| paper_test(g).verdict as u8 as f64),
        wrench: time_per(&grasps, min, |g| wrench_verdict(g) as u8 as f64),
        wrench_batch: time_batch(&grasps, &mut wrench_batch, min, wrench_verdicts),
        wrench_with_margin: time_per(&grasps, min, |g| wrench_test(g).margin),
        lp: time_per(lp_set, min, |g| lp_test(g) as u8 as f64),
        measure: time_per(&outcomes, min, |(g, o)| paper_measure(g, o).alpha_deg),
        epsilon: time_per(&grasps, min, |g| ferrari_canny(g, &frame).l1),
        critical: time_per(&grasps, min, critical_half_angle_deg),
        analyze_row: time_analyze(&grasps, &frame, min),
        capacity: time_per(&with_direction, min, |(g, d)| prepare(g).along(**d)),
        capacity_along: time_per(&prepared, min, |(c, d)| c.along(**d)),
    };
    let batch_mismatches = grasps
        .iter()
        .zip(&batch)
        .filter(|(g, v)| paper_verdict(g) != **v)
        .count() as u64;
    let columns_mismatches = grasps
        .iter()
        .zip(&columns_out)
        .filter(|(g, v)| paper_verdict(g) != **v)
        .count() as u64;
    let wrench_batch_mismatches = grasps
        .iter()
        .zip(&wrench_batch)
        .filter(|(g, v)| wrench_verdict(g) != **v)
        .count() as u64;
    let lp_disagreements = lp_set
        .iter()
        .filter(|g| lp_test(g) != wrench_test(g).verdict)
        .count() as u64;
    let force_closure = grasps
        .iter()
        .filter(|g| wrench_test(g).verdict == Verdict::ForceClosure)
        .count() as u64;
    BenchReport {
        config: config.clone(),
        grasps: config.grasps,
        ns_per_grasp: ns,
        speedup_over_lp: ns.lp / ns.paper,
        speedup_over_wrench: ns.wrench / ns.paper,
        scalar_speedup_over_wrench: ns.wrench / ns.paper_scalar,
        batch_mismatches,
        columns_mismatches,
        wrench_batch_mismatches,
        lp_disagreements,
        force_closure,
        sim_trials_per_s: sim_throughput(&grasps, config),
        sim_threads: rayon::current_num_threads(),
    }
}

/// The `i`-th of 16 fixed unit directions in wrench space (a spiral over the sphere).
fn bench_direction(i: usize) -> Vector3<f64> {
    let k = (i % 16) as f64;
    let z = 1.0 - (2.0 * k + 1.0) / 16.0;
    let (s, c) = (k * 2.399_963_229_728_653).sin_cos(); // the golden angle
    let r = (1.0 - z * z).sqrt();
    Vector3::new(r * c, r * s, z)
}

/// Mean nanoseconds per item of `f`, repeating the pass until `min` has elapsed.
fn time_per<T>(items: &[T], min: Duration, f: impl Fn(&T) -> f64) -> f64 {
    let mut sink = 0.0;
    let ns = mean_pass_ns(items.len(), min, || {
        for x in items {
            sink += f(black_box(x));
        }
    });
    black_box(sink);
    ns
}

/// Mean nanoseconds per row of [`analyze`] of `grasps` written as a grasp CSV (with the
/// columns of `frame`), on a pool of one thread, all columns, output to memory; NaN when
/// the pool cannot be started.
fn time_analyze(grasps: &[Grasp], frame: &TorqueFrame, min: Duration) -> f64 {
    // The rows as `sample` writes them.
    let mut csv = framed_grasp_columns().join(",") + "\n";
    let frame_text = frame_fields(frame).join(",");
    for (i, g) in grasps.iter().enumerate() {
        csv += &format!("{i},{},{frame_text}\n", grasp_fields(g).join(","));
    }
    let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(1).build() else {
        return f64::NAN;
    };
    let mut out = Vec::with_capacity(csv.len() * 2);
    let mut failed = false;
    let ns = mean_pass_ns(grasps.len(), min, || {
        out.clear();
        let rows = pool.install(|| {
            analyze(
                black_box(csv.as_bytes()),
                "<bench>",
                &mut out,
                &Progress::hidden(),
            )
        });
        failed |= rows.map_or(true, |n| n != grasps.len() as u64);
        black_box(&out);
    });
    if failed {
        f64::NAN
    } else {
        ns
    }
}

/// Mean nanoseconds per grasp of a batch path over all of `grasps` at once, repeated
/// until `min` has elapsed; the verdicts are left in `out`.
fn time_batch(
    grasps: &[Grasp],
    out: &mut [Verdict],
    min: Duration,
    batch: fn(&[Grasp], &mut [Verdict]),
) -> f64 {
    mean_pass_ns(grasps.len(), min, || {
        batch(black_box(grasps), out);
        black_box(&*out);
    })
}

/// [`time_batch`] of [`paper_verdicts_columns`] over `columns`.
fn time_columns(columns: &GraspColumns, out: &mut [Verdict], min: Duration) -> f64 {
    let mut refused = false;
    let ns = mean_pass_ns(columns.len(), min, || {
        refused |= paper_verdicts_columns(black_box(columns), out).is_err();
        black_box(&*out);
    });
    if refused {
        f64::NAN
    } else {
        ns
    }
}

/// Mean nanoseconds per item of `pass` (one pass over `items` items), repeating the pass
/// until `min` has elapsed (at least once); `0` for no items.
fn mean_pass_ns(items: usize, min: Duration, mut pass: impl FnMut()) -> f64 {
    if items == 0 {
        return 0.0;
    }
    let start = Instant::now();
    let mut passes = 0u64;
    while passes == 0 || start.elapsed() < min {
        pass();
        passes += 1;
    }
    start.elapsed().as_nanos() as f64 / (passes * items as u64) as f64
}

/// Hold trials per second over force-closure grasps (so that every trial is simulated),
/// [`MAX_RIGS`] grasps simulated together per task ([`simulate_many`], as `validate` does)
/// on all cores.
fn sim_throughput(grasps: &[Grasp], config: &BenchConfig) -> f64 {
    let polygon = paper_trapezoid();
    let sim = SimConfig::default();
    let chosen: Vec<&Grasp> = grasps
        .iter()
        .filter(|g| wrench_test(g).verdict == Verdict::ForceClosure)
        .take(config.sim_grasps as usize)
        .collect();
    let start = Instant::now();
    let plan = WrenchPlan::new(config.seed, config.sim_wrenches, &polygon, &sim, 0.0);
    let dirs: Vec<Vec<_>> = chosen
        .par_iter()
        .enumerate()
        .map(|(i, g)| {
            plan_wrenches(g, &i.to_string(), true, &plan)
                .iter()
                .map(|w| w.dir)
                .collect()
        })
        .collect();
    let jobs: Vec<_> = chosen
        .iter()
        .zip(&dirs)
        .map(|(g, d)| (*g, &d[..]))
        .collect();
    // As `validate` does: the grasps in chunks simulated together, one chunk per task.
    let trials: usize = jobs
        .par_chunks(MAX_RIGS)
        .map(|chunk| {
            simulate_many(&polygon, &sim, chunk)
                .iter()
                .filter(|s| s.settled)
                .map(|s| s.trials.len())
                .sum::<usize>()
        })
        .sum();
    trials as f64 / start.elapsed().as_secs_f64().max(1e-9)
}
