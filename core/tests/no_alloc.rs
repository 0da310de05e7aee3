//! The analytic paths allocate nothing per grasp: a counting global allocator sees no
//! allocation while every test and measure runs on prepared grasps.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use common::*;
use nalgebra::Point2;
use trigrasp_core::*;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Only this thread's allocations count: the test harness's own threads allocate
    /// whenever they like.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn no_test_or_measure_allocates() {
    let grasps = mixed(3, 5000);
    let frame = TorqueFrame::new(Point2::new(3.0, 1.0), 1.0).unwrap();
    // Columns are built beforehand (building them allocates; evaluating them must not).
    let sets: Vec<GraspColumns> = grasps.chunks(64).map(GraspColumns::from_grasps).collect();
    let run = |gs: &[Grasp], columns: &[GraspColumns]| {
        let mut sink = 0.0;
        for g in gs {
            let p = paper_test(g);
            sink += paper_verdict(g) as u8 as f64;
            sink += wrench_verdict(g) as u8 as f64;
            sink += wrench_test(g).margin;
            sink += paper_measure(g, &p).alpha_deg;
            sink += ferrari_canny(g, &frame).l1;
            sink += critical_half_angle_deg(g).min(90.0);
            sink += g.edges_span_plane() as u8 as f64;
            for limit in [
                ForceLimit::TotalNormal { budget: 1.0 },
                ForceLimit::PerFinger { limit: 1.0 },
            ] {
                let c = WrenchCapacity::new(g, &frame, limit).unwrap();
                sink += c.along(nalgebra::Vector3::new(0.3, -1.0, 0.2));
            }
        }
        let mut verdicts = [Verdict::None; 64];
        for (chunk, set) in gs.chunks(64).zip(columns) {
            paper_verdicts_columns(set, &mut verdicts[..chunk.len()]).unwrap();
            sink += verdicts.iter().map(|&v| v as u8 as f64).sum::<f64>();
            paper_verdicts(chunk, &mut verdicts[..chunk.len()]);
            sink += verdicts.iter().map(|&v| v as u8 as f64).sum::<f64>();
            wrench_verdicts(chunk, &mut verdicts[..chunk.len()]);
            sink += verdicts.iter().map(|&v| v as u8 as f64).sum::<f64>();
        }
        sink
    };
    // A warm-up pass first: one-time lazy initialisation is not a per-grasp cost.
    let warm = [GraspColumns::from_grasps(&grasps[..10])];
    assert!(run(&grasps[..10], &warm).is_finite());
    COUNTING.with(|c| c.set(true));
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let sink = run(&grasps, &sets);
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(false));
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "allocations on the analytic paths");
}
