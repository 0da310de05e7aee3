//! `--shard K/N`, `--shard auto`, `--shards N`: which grasps of a campaign one shard runs.

use serde::{Deserialize, Serialize};

use crate::{Error, Setting};

/// Shard `index` of `count`: the grasps whose global index `i` has `i mod count ==
/// index`. Every grasp keeps its global index (its random streams, its id), so a shard's
/// results do not depend on `count`, and `count` shards together are the whole run.
///
/// ```
/// let s = trigrasp::output::Shard::parse("1/4")?;
/// assert_eq!(s.len(10), 3); // grasps 1, 5, 9
/// assert_eq!(s.global(2), 9);
/// assert!(trigrasp::output::Shard::parse("4/4").is_err());
/// assert!(trigrasp::output::Shard::WHOLE.is_whole());
/// # Ok::<(), trigrasp::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, in `0..count`.
    pub index: u64,
    /// N, at least 1.
    pub count: u64,
}

impl Default for Shard {
    fn default() -> Self {
        Self::WHOLE
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A shard and where it came from (the settings, and the variables they read), for the
/// note a sharded run prints.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShardChoice {
    /// The shard.
    pub shard: Shard,
    /// How it was chosen.
    pub source: ShardSource,
}

/// How a shard was chosen ([`Shard::resolve`]).
///
/// ```
/// use trigrasp::output::{Shard, ShardSource};
/// let env = |k: &str| (k == "JOB_COMPLETION_INDEX").then(|| "2".to_string());
/// let c = Shard::resolve(None, Some(4), env)?.unwrap();
/// assert_eq!(c.source, ShardSource::Count { count: 4, variable: "JOB_COMPLETION_INDEX", index: 2 });
/// let c = Shard::resolve(Some(" 1/3 "), None, |_| None)?.unwrap();
/// assert_eq!(c.source, ShardSource::Given("1/3".into())); // as given, trimmed
/// # Ok::<(), trigrasp::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ShardSource {
    /// Given as `K/N`: the text given (trimmed).
    Given(String),
    /// The shard count given, the index read from the environment variable `variable`.
    Count {
        /// The shard count N.
        count: u64,
        /// The variable that held the index.
        variable: &'static str,
        /// The index K it held.
        index: u64,
    },
    /// Both read from a Slurm job array (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`).
    Scheduler {
        /// The index K.
        index: u64,
        /// The count N.
        count: u64,
    },
}

/// Why a shard that was to be read from the environment is not there.
///
/// ```
/// use trigrasp::output::ShardEnvProblem;
/// assert_eq!(ShardEnvProblem::CountWithoutIndex.setting(), trigrasp::Setting::Shards);
/// assert!(ShardEnvProblem::NoScheduler.to_string().starts_with("shard: no scheduler shard"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ShardEnvProblem {
    /// The shard count was given, but neither `JOB_COMPLETION_INDEX` nor
    /// `SLURM_ARRAY_TASK_ID` holds the index.
    CountWithoutIndex,
    /// `SLURM_ARRAY_TASK_ID` is set but `SLURM_ARRAY_TASK_COUNT` is not: the count is
    /// missing.
    SlurmIndexWithoutCount,
    /// Only `JOB_COMPLETION_INDEX` (a Kubernetes Indexed Job) is set: the count is
    /// missing.
    IndexWithoutCount,
    /// No scheduler variable is set.
    NoScheduler,
}

impl ShardEnvProblem {
    /// The setting that asked for the environment: [`Setting::Shards`] for
    /// [`ShardEnvProblem::CountWithoutIndex`], else [`Setting::Shard`].
    ///
    /// ```
    /// use trigrasp::{output::ShardEnvProblem, Setting};
    /// assert_eq!(ShardEnvProblem::IndexWithoutCount.setting(), Setting::Shard);
    /// ```
    pub fn setting(self) -> Setting {
        match self {
            ShardEnvProblem::CountWithoutIndex => Setting::Shards,
            _ => Setting::Shard,
        }
    }
}

impl std::fmt::Display for ShardEnvProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let problem = match self {
            ShardEnvProblem::CountWithoutIndex => {
                "needs the shard index in JOB_COMPLETION_INDEX or SLURM_ARRAY_TASK_ID"
            }
            ShardEnvProblem::SlurmIndexWithoutCount => {
                "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not: the shard count \
                 is missing"
            }
            ShardEnvProblem::IndexWithoutCount => {
                "JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) gives the shard index but not \
                 the count"
            }
            ShardEnvProblem::NoScheduler => {
                "no scheduler shard in the environment (a Slurm job array sets \
                 SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT; a Kubernetes Indexed Job sets \
                 JOB_COMPLETION_INDEX, with a shard count)"
            }
        };
        write!(f, "{}: {problem}", self.setting())
    }
}

/// The environment variables a shard is read from, when a flag asks for it
/// (`--shard auto`, `--shards N`).
pub const SHARD_ENV: [&str; 3] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_COUNT",
    "JOB_COMPLETION_INDEX",
];

impl Shard {
    /// The whole run: shard 0 of 1.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`; `setting` names the source in errors (exit code 2).
    pub fn new(index: u64, count: u64, setting: Setting) -> Result<Self, Error> {
        if count == 0 {
            return Err(Error::usage(
                setting,
                "the shard count N must be at least 1".into(),
            ));
        }
        if index >= count {
            return Err(Error::usage(
                setting,
                format!("shard index {index} is not below the shard count {count}"),
            ));
        }
        Ok(Self { index, count })
    }

    /// Parses `K/N` (errors name [`Setting::Shard`]).
    pub fn parse(spec: &str) -> Result<Self, Error> {
        let bad = || {
            Error::usage(
                Setting::Shard,
                format!("{spec:?} is not K/N (e.g. 3/8) or auto"),
            )
        };
        let (k, n) = spec.split_once('/').ok_or_else(bad)?;
        let k: u64 = k.trim().parse().map_err(|_| bad())?;
        let n: u64 = n.trim().parse().map_err(|_| bad())?;
        Self::new(k, n, Setting::Shard)
    }

    /// The shard a run was asked for, or `None` (the whole run). Only the flags decide
    /// whether a run is sharded; the environment is read only when they say so:
    ///
    /// - `--shard K/N`: shard K of N;
    /// - `--shard auto`: K and N from a Slurm job array (`SLURM_ARRAY_TASK_ID`,
    ///   `SLURM_ARRAY_TASK_COUNT`); a Kubernetes Indexed Job sets only
    ///   `JOB_COMPLETION_INDEX`, so it needs `--shards N` as well;
    /// - `--shards N` (alone or with `--shard auto`): shard count N, K from
    ///   `JOB_COMPLETION_INDEX` or else `SLURM_ARRAY_TASK_ID`;
    /// - neither: `None`, whatever the environment holds (an array task may well be a
    ///   whole run of its own, e.g. one per load ratio).
    ///
    /// `env` looks a variable up. Errors name the setting (exit code 2): an
    /// [`Error::Usage`], [`Error::Conflicting`] for both `K/N` and a count, or
    /// [`Error::ShardEnvironment`] when the environment lacks what was asked of it.
    ///
    /// ```
    /// use trigrasp::output::Shard;
    /// let k8s = |k: &str| (k == "JOB_COMPLETION_INDEX").then(|| "2".to_string());
    /// let slurm = |k: &str| match k {
    ///     "SLURM_ARRAY_TASK_ID" => Some("5".to_string()),
    ///     "SLURM_ARRAY_TASK_COUNT" => Some("8".to_string()),
    ///     _ => None,
    /// };
    /// let shard = |s: Option<&str>, n, env: &dyn Fn(&str) -> Option<String>| {
    ///     Shard::resolve(s, n, env).map(|c| c.map(|c| c.shard))
    /// };
    /// assert_eq!(shard(None, None, &slurm)?, None); // the environment alone: whole run
    /// assert_eq!(shard(Some("auto"), None, &slurm)?, Some(Shard { index: 5, count: 8 }));
    /// assert_eq!(shard(Some("1/3"), None, &slurm)?, Some(Shard { index: 1, count: 3 }));
    /// assert_eq!(shard(None, Some(4), &k8s)?, Some(Shard { index: 2, count: 4 }));
    /// assert_eq!(shard(Some("auto"), Some(4), &k8s)?, Some(Shard { index: 2, count: 4 }));
    /// assert!(shard(Some("auto"), None, &k8s).is_err()); // no shard count
    /// assert!(shard(Some("auto"), None, &|_| None).is_err()); // no scheduler
    /// assert!(shard(Some("1/3"), Some(4), &k8s).is_err()); // one or the other
    /// assert!(shard(None, Some(4), &|_| None).is_err());
    /// # Ok::<(), trigrasp::Error>(())
    /// ```
    pub fn resolve(
        shard: Option<&str>,
        shards: Option<u64>,
        env: impl Fn(&str) -> Option<String>,
    ) -> Result<Option<ShardChoice>, Error> {
        let auto = match shard.map(str::trim) {
            None => false,
            Some("auto") => true,
            Some(spec) => {
                if shards.is_some() {
                    return Err(Error::Conflicting {
                        setting: Setting::Shards,
                        with: Setting::Shard,
                    });
                }
                return Ok(Some(ShardChoice {
                    shard: Self::parse(spec)?,
                    source: ShardSource::Given(spec.to_string()),
                }));
            }
        };
        let num = |var: &'static str| -> Result<Option<u64>, Error> {
            match env(var) {
                None => Ok(None),
                Some(v) if v.trim().is_empty() => Ok(None),
                Some(v) => v.trim().parse().map(Some).map_err(|_| {
                    Error::usage(
                        Setting::EnvironmentVariable(var),
                        format!("{v:?} is not a whole number"),
                    )
                }),
            }
        };
        if let Some(n) = shards {
            let (var, k) = match num(SHARD_ENV[2])? {
                Some(k) => (SHARD_ENV[2], k),
                None => (
                    SHARD_ENV[0],
                    num(SHARD_ENV[0])?
                        .ok_or(Error::ShardEnvironment(ShardEnvProblem::CountWithoutIndex))?,
                ),
            };
            return Ok(Some(ShardChoice {
                shard: Self::new(k, n, Setting::Shards)?,
                source: ShardSource::Count {
                    count: n,
                    variable: var,
                    index: k,
                },
            }));
        }
        if !auto {
            return Ok(None);
        }
        match (num(SHARD_ENV[0])?, num(SHARD_ENV[1])?) {
            (Some(k), Some(n)) => Ok(Some(ShardChoice {
                shard: Self::new(k, n, Setting::Shard)?,
                source: ShardSource::Scheduler { index: k, count: n },
            })),
            (Some(_), None) => Err(Error::ShardEnvironment(
                ShardEnvProblem::SlurmIndexWithoutCount,
            )),
            _ if num(SHARD_ENV[2])?.is_some() => {
                Err(Error::ShardEnvironment(ShardEnvProblem::IndexWithoutCount))
            }
            _ => Err(Error::ShardEnvironment(ShardEnvProblem::NoScheduler)),
        }
    }

    /// Whether this is the whole run (N = 1).
    pub fn is_whole(&self) -> bool {
        self.count == 1
    }

    /// How many of the grasps `0..total` this shard runs.
    pub fn len(&self, total: u64) -> u64 {
        if total <= self.index {
            0
        } else {
            (total - self.index - 1) / self.count + 1
        }
    }

    /// The global index of this shard's `local`-th grasp.
    pub fn global(&self, local: u64) -> u64 {
        self.index + local * self.count
    }

    /// The shard as identity parameters: `null` for the whole run, so that an unsharded
    /// run and `--shard 0/1` are the same run and a merge of shards is that run.
    pub fn identity(&self) -> serde_json::Value {
        if self.is_whole() {
            serde_json::Value::Null
        } else {
            serde_json::json!({ "index": self.index, "count": self.count })
        }
    }
}

/// Adds `"shard": {"index": K, "count": N}` to identity parameters, unless the shard is
/// the whole run (so an unsharded run's identity is unchanged by sharding support).
pub(crate) fn add_to_params(params: &mut serde_json::Value, shard: Shard) {
    if let (Some(map), false) = (params.as_object_mut(), shard.is_whole()) {
        map.insert("shard".into(), shard.identity());
    }
}
