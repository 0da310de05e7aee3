//! A run directory as the flags ask for it: fresh, `--resume` or `--force`, the shard
//! it holds and the command line it records.

use trigrasp::output::journal::{write_file_atomic, Mode, JOURNAL_DIR};
use trigrasp::output::{Shard, ShardChoice};
use trigrasp::{Error, Setting};

use crate::message::shard_source;

/// `Mode::Resume` with `--resume`, `Mode::Force` with `--force`, else `Mode::Fresh`.
pub(crate) fn mode(resume: bool, force: bool) -> Mode {
    match (resume, force) {
        (true, _) => Mode::Resume,
        (false, true) => Mode::Force,
        (false, false) => Mode::Fresh,
    }
}

/// The shard asked for, or the whole run.
pub(crate) fn shard_of(choice: &Option<ShardChoice>) -> Shard {
    choice.as_ref().map_or(Shard::WHOLE, |c| c.shard)
}

/// Says on standard error that the run is one shard (which, how it was chosen, how many
/// of the run's `total` grasps it runs); nothing for an unsharded run. Called once the
/// output is open, so that a refused run prints its one error line only.
pub(crate) fn announce_shard(choice: &Option<ShardChoice>, total: u64) {
    let Some(c) = choice else {
        return;
    };
    let s = c.shard;
    if s.is_whole() {
        eprintln!(
            "shard {s} ({}): the whole run of {total} grasps",
            shard_source(&c.source)
        );
    } else {
        eprintln!(
            "shard {s} ({}): {} of the run's {total} grasps (global index {} mod {}); \
             `trigrasp merge` combines the {} shards and checks the [expect] gate",
            shard_source(&c.source),
            s.len(total),
            s.index,
            s.count,
            s.count
        );
    }
}

/// A sharded run records its command line and shard in DIR/.trigrasp-run/command.json
/// (the journal manifest holds the version, the scenario hash and every parameter),
/// without `--resume`. A resumed run keeps the file of the run it continues, so that its
/// directory is byte for byte that of an uninterrupted run.
pub(crate) fn record_command(
    dir: &std::path::Path,
    shard: Shard,
    mode: Mode,
) -> anyhow::Result<()> {
    let path = dir.join(JOURNAL_DIR).join("command.json");
    if shard.is_whole() || (mode == Mode::Resume && path.is_file()) {
        return Ok(());
    }
    // The command that starts the run: a resume (which writes this file when the run
    // was killed before it) records the same bytes as the uninterrupted run.
    let argv: Vec<String> = std::env::args().filter(|a| a != "--resume").collect();
    let text = serde_json::to_string_pretty(&serde_json::json!({
        "argv": argv,
        "shard": shard.to_string(),
        "version": env!("CARGO_PKG_VERSION"),
    }))? + "\n";
    write_file_atomic(&path, text.as_bytes())?;
    Ok(())
}

/// `--drop-journal` with a shard is a usage error: `merge` needs each shard's journal.
pub(crate) fn refuse_dropped_shard_journal(drop_journal: bool, shard: Shard) -> Result<(), Error> {
    if drop_journal && !shard.is_whole() {
        return Err(Error::Usage {
            setting: Setting::DropJournal,
            problem: "not with a shard: merge needs each shard's journal".into(),
        });
    }
    Ok(())
}
