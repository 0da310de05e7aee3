//! The last stage: what goes out, and how it survives a crash. Atomic files and
//! output paths (`io`), the run journal (`journal`) and its directory, temporary files,
//! checksums, shards and `merge`, number formatting, progress on standard error.

pub(crate) mod checksum;
pub mod columns;
pub mod io;
pub mod journal;
pub(crate) mod merge;
pub(crate) mod nofollow;
pub(crate) mod numfmt;
pub(crate) mod outdir;
pub(crate) mod progress;
pub(crate) mod shard;
pub(crate) mod temp;

pub use checksum::FileSum;
pub use merge::{merge, merge_sample, merge_sweep, merge_validate, Merged, ShardSet};
pub use numfmt::{short, SHORT_DIGITS};
pub use outdir::OutputDir;
pub use progress::Progress;
pub use shard::{Shard, ShardChoice, ShardEnvProblem, ShardSource, SHARD_ENV};
pub use temp::{remove_stray_temps, TEMP_PREFIX, TEMP_SUFFIX};
