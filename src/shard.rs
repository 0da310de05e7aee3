//! `--shard K/N`: which grasps of a campaign one shard runs.

use serde::{Deserialize, Serialize};

use crate::Error;

/// Shard `index` of `count`: the grasps whose global index `i` has `i mod count ==
/// index`. Every grasp keeps its global index (its random streams, its id), so a shard's
/// results do not depend on `count`, and `count` shards together are the whole run.
///
/// ```
/// let s = trigrasp::Shard::parse("1/4")?;
/// assert_eq!(s.len(10), 3); // grasps 1, 5, 9
/// assert_eq!(s.global(2), 9);
/// assert!(trigrasp::Shard::parse("4/4").is_err());
/// assert!(trigrasp::Shard::WHOLE.is_whole());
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

/// The environment variables a shard is read from.
pub const SHARD_ENV: [&str; 3] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_COUNT",
    "JOB_COMPLETION_INDEX",
];

fn usage(option: &str, problem: String) -> Error {
    Error::Usage {
        option: option.into(),
        problem,
    }
}

impl Shard {
    /// The whole run: shard 0 of 1.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`; `option` names the source in errors (exit code 2).
    pub fn new(index: u64, count: u64, option: &str) -> Result<Self, Error> {
        if count == 0 {
            return Err(usage(option, "the shard count N must be at least 1".into()));
        }
        if index >= count {
            return Err(usage(
                option,
                format!("shard index {index} is not below the shard count {count}"),
            ));
        }
        Ok(Self { index, count })
    }

    /// Parses `K/N` (errors name `--shard`).
    pub fn parse(spec: &str) -> Result<Self, Error> {
        let bad = || usage("--shard", format!("{spec:?} is not K/N (e.g. 3/8)"));
        let (k, n) = spec.split_once('/').ok_or_else(bad)?;
        let k: u64 = k.trim().parse().map_err(|_| bad())?;
        let n: u64 = n.trim().parse().map_err(|_| bad())?;
        Self::new(k, n, "--shard")
    }

    /// The shard of a run: `--shard K/N` if given; else `--shards N` with K from
    /// `JOB_COMPLETION_INDEX` (Kubernetes Indexed Jobs) or `SLURM_ARRAY_TASK_ID`; else
    /// `SLURM_ARRAY_TASK_ID` / `SLURM_ARRAY_TASK_COUNT` (Slurm arrays); else `None` (an
    /// unsharded run). Explicit flags win over the environment; `env` looks a variable up.
    ///
    /// ```
    /// use trigrasp::Shard;
    /// let env = |k: &str| (k == "JOB_COMPLETION_INDEX").then(|| "2".to_string());
    /// assert_eq!(Shard::resolve(None, Some(4), env)?, Some(Shard { index: 2, count: 4 }));
    /// let slurm = |k: &str| match k {
    ///     "SLURM_ARRAY_TASK_ID" => Some("5".to_string()),
    ///     "SLURM_ARRAY_TASK_COUNT" => Some("8".to_string()),
    ///     _ => None,
    /// };
    /// assert_eq!(Shard::resolve(None, None, slurm)?, Some(Shard { index: 5, count: 8 }));
    /// assert_eq!(Shard::resolve(Some("1/3"), None, slurm)?, Some(Shard { index: 1, count: 3 }));
    /// assert!(Shard::resolve(Some("1/3"), Some(4), env).is_err()); // one or the other
    /// assert_eq!(Shard::resolve(None, None, |_| None)?, None);
    /// assert!(Shard::resolve(None, Some(4), |_| None).is_err());
    /// # Ok::<(), trigrasp::Error>(())
    /// ```
    pub fn resolve(
        shard: Option<&str>,
        shards: Option<u64>,
        env: impl Fn(&str) -> Option<String>,
    ) -> Result<Option<Self>, Error> {
        if let Some(spec) = shard {
            if shards.is_some() {
                return Err(usage(
                    "--shards",
                    "give --shard K/N or --shards N, not both".into(),
                ));
            }
            return Self::parse(spec).map(Some);
        }
        let num = |var: &str| -> Result<Option<u64>, Error> {
            match env(var) {
                None => Ok(None),
                Some(v) if v.trim().is_empty() => Ok(None),
                Some(v) => v
                    .trim()
                    .parse()
                    .map(Some)
                    .map_err(|_| usage(var, format!("{v:?} is not a whole number"))),
            }
        };
        if let Some(n) = shards {
            let k = match num(SHARD_ENV[2])? {
                Some(k) => k,
                None => num(SHARD_ENV[0])?.ok_or_else(|| {
                    usage(
                        "--shards",
                        "needs the shard index in JOB_COMPLETION_INDEX or SLURM_ARRAY_TASK_ID \
                         (or give --shard K/N)"
                            .into(),
                    )
                })?,
            };
            return Self::new(k, n, "--shards").map(Some);
        }
        match (num(SHARD_ENV[0])?, num(SHARD_ENV[1])?) {
            (Some(k), Some(n)) => Self::new(k, n, SHARD_ENV[0]).map(Some),
            (Some(_), None) => Err(usage(
                "SLURM_ARRAY_TASK_ID",
                "is set but SLURM_ARRAY_TASK_COUNT is not; give --shards N".into(),
            )),
            _ => Ok(None),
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
