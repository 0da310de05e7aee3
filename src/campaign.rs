//! Campaigns: many grasps, their trials and tallies, and the gates on them. One module
//! per campaign (`sample`, `validate`, `sweep`, `calibrate`, `agree`, `bench`), and what
//! they share: the verdict tally and its intervals, rank statistics, the `[expect]`
//! gate, stopping on a signal.

pub mod agree;
pub mod bench;
pub mod calibrate;
pub(crate) mod gates;
pub mod sample;
pub(crate) mod stats;
pub(crate) mod stop;
pub mod sweep;
pub(crate) mod tally;
pub mod validate;

pub use gates::{GateCheck, GateReport};
pub use stats::{quantile, rank_correlation, ranks, spearman};
pub use tally::{fraction, wilson_interval, Tally, Z95};
