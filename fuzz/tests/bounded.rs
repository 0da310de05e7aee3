//! A bounded run of every fuzz target, part of `cargo test`: a fixed seed and a fixed
//! number of inputs, so it is deterministic and quick.

use trigrasp_fuzz::{run_target, Finding, Target};

fn bounded(target: Target, inputs: u64) {
    for i in 0..inputs {
        if let Finding::Failure(s) = run_target(target, 7, i) {
            panic!("{} iteration {i}: {s}", target.name());
        }
    }
}

#[test]
fn csv_reader_survives_mutated_input() {
    bounded(Target::Csv, 3000);
}

#[test]
fn scenario_reader_survives_mutated_input() {
    bounded(Target::Scenario, 1500);
}

#[test]
fn polygon_validation_survives_arbitrary_doubles() {
    bounded(Target::Polygon, 20000);
}

#[test]
fn analytic_tests_survive_arbitrary_doubles_and_are_scale_exact() {
    bounded(Target::Analytic, 20000);
}
