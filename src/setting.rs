//! The settings of a run that an error can be about, named for what they are: the
//! library says which setting is wrong, and whoever called it (the `trigrasp` binary, a
//! Python module) words it as its own flag or keyword.

use std::fmt;

/// A setting of a run: an input, an output, a count, a physical parameter. An
/// [`Error`](crate::Error) about a setting carries it as this value, so that the binary
/// can say `--output` where a library user or the Python module says `output`.
///
/// Its [`Display`](fmt::Display) is the setting's name in snake case, as a keyword
/// argument would be spelt (`half_angles`); an environment variable is its own name.
///
/// ```
/// use trigrasp::Setting;
/// assert_eq!(Setting::Output.to_string(), "output");
/// assert_eq!(Setting::HalfAngles.to_string(), "half_angles");
/// assert_eq!(Setting::EnvironmentVariable("SLURM_ARRAY_TASK_ID").to_string(), "SLURM_ARRAY_TASK_ID");
/// let e = trigrasp::Error::Usage { setting: Setting::Grasps, problem: "must be at least 1".into() };
/// assert_eq!(e.to_string(), "grasps: must be at least 1");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Setting {
    /// The scenario file (a command's positional argument).
    Scenario,
    /// A scenario file given as an option (`analyze --scenario`, the polygon of `p_fc`).
    ScenarioOption,
    /// The grasp CSV that is read (`analyze`, `render`).
    Input,
    /// Where the results go: a file, or a run directory.
    Output,
    /// The file of example grasps (`agree`).
    Examples,
    /// Continuing the run that the output directory holds.
    Resume,
    /// Dropping the finished run's journal.
    DropJournal,
    /// The shard of a run: K of N, or one read from a scheduler's environment.
    Shard,
    /// The shard count, with the shard index read from the environment.
    Shards,
    /// An environment variable that a shard is read from (one of
    /// [`SHARD_ENV`](crate::output::SHARD_ENV)).
    EnvironmentVariable(&'static str),
    /// The shard directories that a merge combines.
    MergedShards,
    /// How many grasps.
    Grasps,
    /// The friction half-angle, in degrees.
    HalfAngle,
    /// The friction half-angles of a sweep, in degrees.
    HalfAngles,
    /// The friction coefficient (or a sweep's list of them).
    Mu,
    /// The smallest half-angle of a comparison (`agree`).
    MinHalfAngle,
    /// The largest half-angle of a comparison (`agree`).
    MaxHalfAngle,
    /// How many load directions per grasp (`calibrate`).
    Directions,
    /// How many wrenches per grasp (`validate`).
    Wrenches,
    /// The load, as a fraction of the fingers' force limit.
    LoadRatio,
    /// The borderline band of the capacity's predictions.
    Band,
    /// How far each contact may slide along its edge.
    Slide,
    /// Using the scenario's explicit grasps.
    Explicit,
    /// One grasp: an explicit grasp's id or a sample index (`render`).
    Grasp,
    /// A row's id in the input CSV (`render`).
    Id,
    /// The certified contact regions of a grasp.
    Regions,
    /// How many grasps' contact regions are certified (`sweep`).
    RegionsGrasps,
    /// The scenario file a best grasp is written to (`best`).
    ScenarioOut,
    /// The standard deviation of the contacts' placement error, in units of the object's
    /// size (`p_fc`).
    PlacementSigma,
    /// The standard deviation of the half-angle's error, in degrees (`p_fc`).
    FrictionSigma,
    /// How many perturbed grasps estimate `p_fc`.
    RobustSamples,
    /// The output columns `analyze` writes.
    Columns,
}

impl Setting {
    /// The setting's name (see the type's documentation).
    ///
    /// ```
    /// assert_eq!(trigrasp::Setting::LoadRatio.name(), "load_ratio");
    /// assert_eq!(trigrasp::Setting::MergedShards.name(), "merge");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Setting::Scenario | Setting::ScenarioOption => "scenario",
            Setting::Input => "input",
            Setting::Output => "output",
            Setting::Examples => "examples",
            Setting::Resume => "resume",
            Setting::DropJournal => "drop_journal",
            Setting::Shard => "shard",
            Setting::Shards => "shards",
            Setting::EnvironmentVariable(name) => name,
            Setting::MergedShards => "merge",
            Setting::Grasps => "grasps",
            Setting::HalfAngle => "half_angle",
            Setting::HalfAngles => "half_angles",
            Setting::Mu => "mu",
            Setting::MinHalfAngle => "min_half_angle",
            Setting::MaxHalfAngle => "max_half_angle",
            Setting::Directions => "directions",
            Setting::Wrenches => "wrenches",
            Setting::LoadRatio => "load_ratio",
            Setting::Band => "band",
            Setting::Slide => "slide",
            Setting::Explicit => "explicit",
            Setting::Grasp => "grasp",
            Setting::Id => "id",
            Setting::Regions => "regions",
            Setting::RegionsGrasps => "regions_grasps",
            Setting::ScenarioOut => "scenario_out",
            Setting::PlacementSigma => "placement_sigma",
            Setting::FrictionSigma => "friction_sigma",
            Setting::RobustSamples => "robust_samples",
            Setting::Columns => "columns",
        }
    }
}

impl fmt::Display for Setting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
