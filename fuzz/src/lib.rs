//! # trigrasp-fuzz
//!
//! Fuzzing that runs on the stable toolchain: a seeded mutation fuzzer (no coverage
//! feedback) over four targets, each run under `catch_unwind` so that a panic is a
//! finding, not the end of the run.
//!
//! | target | input | a finding is |
//! |---|---|---|
//! | `csv` | bytes fed to `trigrasp::evaluate::analyze` | a panic |
//! | `scenario` | bytes parsed as a scenario file | a panic |
//! | `polygon` | arbitrary `f64` vertex lists | a panic, or an accepted polygon with a non-finite area, perimeter or centroid |
//! | `analytic` | arbitrary `f64` grasps | a panic, a NaN measure, a convex-polygon grasp where the paper and wrench verdicts differ, or a verdict that changes under exact power-of-two scaling |
//!
//! Inputs come from [`Mutator`]: seeds (the shipped scenarios, valid CSV rows) changed by
//! byte flips, insertions of hostile tokens (`nan`, `1e309`, subnormals, NUL, quotes,
//! long digit runs), deletions, duplications and splices. Every input is derived from
//! `(seed, iteration)`, so a finding is reproduced by its iteration number.

mod analytic;
mod mutate;
mod targets;

pub use analytic::{analytic_case, polygon_case};
pub use mutate::Mutator;
pub use targets::{run_target, Finding, Target};
