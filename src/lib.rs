//! # trigrasp
//!
//! The tool around [`trigrasp_core`]: scenario files, streaming CSV analysis, random
//! sampling campaigns, the rapier2d validator, sweeps, pictures, and the run journal
//! that makes a killed run resumable and a sharded run mergeable.
//!
//! The modules follow the data path, scenario → grasps → verdicts → trials → tally →
//! files:
//!
//! - [`input`]: scenario files, grasp CSV rows, bounded reading;
//! - [`grasps`]: random contacts and grasps (one stream per grasp), the study's families;
//! - [`evaluate`]: the verdicts and measures of one grasp, and of a CSV or a scenario's
//!   explicit grasps; certified contact regions;
//! - [`sim`]: the rapier2d validator (the grip, settling, holds);
//! - [`campaign`]: `sample`, `validate`, `sweep`, `calibrate`, `agree`, `bench`, and the
//!   tallies and gates they share;
//! - [`output`]: atomic files, the run journal, shards and `merge`, progress;
//! - [`picture`]: one grasp as an SVG, and the sweep's charts.
//!
//! Each item has one path (`trigrasp::campaign::validate::ValidateConfig`,
//! `trigrasp::sim::SimConfig`); the crate root holds only [`Error`] and the [`Setting`]
//! an error names. The library never prints, and its errors carry data (which setting,
//! which file, how far a run got) rather than the command line's flags. The binary,
//! `src/bin/trigrasp/`, does the talking: `main.rs` dispatches, `args.rs` is the
//! grammar, one file per command (`sample.rs`, `validate.rs`, …) holds its flags and
//! composes the stages above, and the files it shares say what they do (`overrides.rs`,
//! `run_dir.rs`, `gates.rs`, `print.rs`, `message.rs` (which words every library error
//! as the flags say it), `signals.rs`, `sim_help.rs`).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod campaign;
mod error;
pub mod evaluate;
pub mod grasps;
pub mod input;
pub mod output;
pub mod picture;
mod setting;
pub mod sim;

pub use error::Error;
pub use setting::Setting;
