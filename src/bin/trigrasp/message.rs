//! An error as the one line `main` prints: its causes joined, each said once, cut to
//! a bounded length; and the one place where the library's errors, which name settings
//! and carry facts, are worded as the command line says them: each [`Setting`] as its
//! flag, each refusal with the flag that gets past it.

use std::path::Path;

use trigrasp::output::journal::RunState;
use trigrasp::output::{ShardEnvProblem, ShardSource};
use trigrasp::{Error, Setting};

/// The longest error line printed, in bytes: a message that quotes a field of a hostile
/// input (a megabyte of one CSV field) is cut there, saying how much was left out.
pub(crate) const MAX_ERROR_BYTES: usize = 400;

/// `msg` cut to at most [`MAX_ERROR_BYTES`] (on a character boundary), with the number of
/// bytes left out.
pub(crate) fn cut_message(msg: String) -> String {
    if msg.len() <= MAX_ERROR_BYTES {
        return msg;
    }
    let mut end = MAX_ERROR_BYTES;
    while !msg.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… ({} more bytes)", &msg[..end], msg.len() - end)
}

/// The error as one line: its causes joined by `: `, each said once (an I/O error's
/// cause is already part of its message), cut to [`MAX_ERROR_BYTES`].
pub(crate) fn one_line(e: &anyhow::Error) -> String {
    cut_message(joined(e))
}

fn joined(e: &anyhow::Error) -> String {
    let mut msg = String::new();
    for cause in e.chain() {
        let s = match cause.downcast_ref::<Error>() {
            Some(e) => worded(e),
            None => cause.to_string(),
        };
        if msg.contains(&s) {
            continue;
        }
        if !msg.is_empty() {
            msg.push_str(": ");
        }
        msg.push_str(&s);
    }
    msg
}

/// The flag (or argument) that gives `setting` on the command line.
pub(crate) fn flag(setting: Setting) -> String {
    let flag = match setting {
        Setting::Scenario => "SCENARIO",
        Setting::ScenarioOption => "--scenario",
        Setting::MergedShards => "merge",
        Setting::EnvironmentVariable(name) => name,
        Setting::Input => "--input",
        Setting::Output => "--output",
        Setting::Examples => "--examples",
        Setting::Resume => "--resume",
        Setting::DropJournal => "--drop-journal",
        Setting::Shard => "--shard",
        Setting::Shards => "--shards",
        Setting::Grasps => "--grasps",
        Setting::HalfAngle => "--half-angle",
        Setting::HalfAngles => "--half-angles",
        Setting::Mu => "--mu",
        Setting::MinHalfAngle => "--min-half-angle",
        Setting::MaxHalfAngle => "--max-half-angle",
        Setting::Directions => "--directions",
        Setting::Wrenches => "--wrenches",
        Setting::LoadRatio => "--load-ratio",
        Setting::Band => "--band",
        Setting::Slide => "--slide",
        Setting::Explicit => "--explicit",
        Setting::Grasp => "--grasp",
        Setting::Id => "--id",
        Setting::Regions => "--regions",
        Setting::RegionsGrasps => "--regions-grasps",
        Setting::ScenarioOut => "--scenario-out",
        Setting::PlacementSigma => "--placement-sigma",
        Setting::FrictionSigma => "--friction-sigma",
        Setting::RobustSamples => "--robust-samples",
        Setting::Columns => "--columns",
        // A setting added to the library later: its name, as a flag.
        other => return format!("--{}", other.name().replace('_', "-")),
    };
    flag.to_string()
}

/// How the flags chose a shard, for the note a sharded run prints.
pub(crate) fn shard_source(source: &ShardSource) -> String {
    match source {
        ShardSource::Given(spec) => format!("--shard {spec}"),
        ShardSource::Count {
            count,
            variable,
            index,
        } => format!("--shards {count}, {variable}={index}"),
        ShardSource::Scheduler { index, count } => format!(
            "--shard auto: {}={index}, {}={count}",
            trigrasp::output::SHARD_ENV[0],
            trigrasp::output::SHARD_ENV[1]
        ),
        other => format!("{other:?}"),
    }
}

/// A library error as the command line says it: the settings as flags, and the flag
/// that gets past a refusal.
fn worded(e: &Error) -> String {
    match e {
        Error::Usage { setting, problem } => format!("{}: {problem}", flag(*setting)),
        Error::Output {
            setting,
            path,
            source,
        } => format!("{} {}: {source}", flag(*setting), path.display()),
        Error::Conflicting {
            setting: Setting::Shards,
            with: Setting::Shard,
        } => "--shards: give --shard K/N or --shards N, not both".into(),
        Error::Conflicting { setting, with } => {
            format!("{}: not with {}", flag(*setting), flag(*with))
        }
        Error::OutputOverInput {
            setting,
            output,
            input,
            path,
        } => format!(
            "{}: {output} is the {} file {path}: writing it would replace the input; \
             choose another output",
            flag(*setting),
            flag(*input)
        ),
        Error::RunHeld {
            dir,
            command,
            held,
            resumable,
        } => format!("--output: {}", held_run(dir, command, *held, *resumable)),
        Error::RunInUse { dir } => format!(
            "--output: {} is in use by another trigrasp run (it holds {}/{}); wait for it \
             to finish, or stop it, then --resume",
            dir.display(),
            trigrasp::output::journal::JOURNAL_DIR,
            trigrasp::output::journal::LOCK_FILE
        ),
        Error::ResumeMismatch { dir, difference } => format!(
            "--resume: {} was made by a different run ({difference} differs); rerun it \
             without --resume into another directory",
            dir.display()
        ),
        Error::JournalDropped { dir } => format!(
            "--resume: {} holds a finished run whose journal was dropped: its results are \
             final and there is nothing to resume (--force makes it again)",
            dir.display()
        ),
        Error::UnfinishedShard {
            dir,
            command,
            units_done,
        } => format!(
            "merge: {} is an unfinished {command} shard ({units_done} units done); finish \
             it with --resume first",
            dir.display()
        ),
        Error::OutputIsShard { dir } => {
            format!("merge: --output {} is one of the shards", dir.display())
        }
        Error::ShardEnvironment(problem) => shard_environment(*problem),
        Error::TooManyMeasured { grasps, max } => format!(
            "--grasps: {grasps} grasps with measures is more than {max} in one process (the \
             quartiles keep every force-closure grasp's measures in memory); add \
             --verdicts-only (constant memory), or run it in shards (--shard K/N)"
        ),
        other => other.to_string(),
    }
}

/// A fresh run refused because `dir` holds a run of the same command: what to add.
fn held_run(dir: &Path, command: &str, held: RunState, resumable: bool) -> String {
    let dir = dir.display();
    match held {
        _ if !resumable => format!(
            "{dir} holds {} {command} run; add --force to replace it, or choose another \
             directory",
            held.article()
        ),
        RunState::Unfinished { units_done } => format!(
            "{dir} holds an unfinished {command} run ({units_done} units done); add --resume \
             to continue it, --force to replace it, or choose another directory"
        ),
        _ => format!(
            "{dir} holds a finished {command} run; add --resume to keep it (with the same \
             parameters there is nothing to redo), --force to replace it, or choose another \
             directory"
        ),
    }
}

/// A shard the environment does not give: which flags give it.
fn shard_environment(problem: ShardEnvProblem) -> String {
    match problem {
        ShardEnvProblem::CountWithoutIndex => "--shards: needs the shard index in \
            JOB_COMPLETION_INDEX or SLURM_ARRAY_TASK_ID (or give --shard K/N)"
            .into(),
        ShardEnvProblem::SlurmIndexWithoutCount => "--shard: auto: SLURM_ARRAY_TASK_ID is set \
            but SLURM_ARRAY_TASK_COUNT is not; give --shards N"
            .into(),
        ShardEnvProblem::IndexWithoutCount => "--shard: auto: JOB_COMPLETION_INDEX (a \
            Kubernetes Indexed Job) gives the shard index but not the count; add --shards N"
            .into(),
        ShardEnvProblem::NoScheduler => "--shard: auto: no scheduler shard in the environment \
            (a Slurm job array sets SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT; a \
            Kubernetes Indexed Job sets JOB_COMPLETION_INDEX, used with --shards N); give \
            --shard K/N"
            .into(),
        other => other.to_string(),
    }
}
