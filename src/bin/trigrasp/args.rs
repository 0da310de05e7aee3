//! The command line's grammar: commands, flags and their help.

use std::path::PathBuf;

use clap::{ArgGroup, Parser, Subcommand};
use trigrasp::{campaign::agree::AgreeConfig, Error};

pub(crate) const CONVENTION: &str =
    "Friction is given as the cone HALF-angle in degrees (mu = tan(half-angle)); \
the paper's \"friction cone of 20°\" is the apex angle, i.e. half-angle 10.

Exit codes: 0 ok; 1 a scenario's [expect] gate (or a grasp's expect) failed; 2 bad input \
or usage; 130 / 143 stopped by SIGINT (Ctrl-C) / SIGTERM (validate, sweep, calibrate: \
resumable with --resume).";

#[derive(Parser)]
#[command(name = "trigrasp", version, about = "Three-finger force closure of planar polygons: \
the Li-Jin-Liu (ICRA 2003) test, cross-checked by an exact wrench-space test", after_help = CONVENTION)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Verdicts for every grasp of a CSV file (streamed, in input order, on all cores).
    ///
    /// Input columns (by name, header required): id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,
    /// nx3,ny3,half_angle_deg and optionally ref_x,ref_y,torque_scale. The other columns
    /// of trigrasp's own grasp CSVs (verdicts, measures…) are ignored; any other column is
    /// an error. Normals point into the object, any non-zero length.
    /// Output columns: id,paper,wrench,wrench_margin,measure_deg,epsilon,epsilon_linf,
    /// critical_half_angle_deg; verdicts are force_closure, marginal or none. The torque of
    /// epsilon is taken about (ref_x, ref_y) and divided by torque_scale (defaults 0, 0, 1).
    #[command(after_help = CONVENTION)]
    Analyze {
        /// Input CSV (`-` for standard input).
        #[arg(long, short, default_value = "-")]
        input: String,
        /// Output CSV (`-` for standard output); written atomically.
        #[arg(long, short, default_value = "-")]
        output: String,
    },
    /// Random grasps on a scenario's polygon, both verdicts, the measures and a summary.
    ///
    /// The grasps are uniform by arc length. Exit code 1 when the scenario's [expect]
    /// gate (fc_fraction, wrench_fc_fraction, max_disagreements) fails; its validate
    /// keys are not checked (said on standard error).
    #[command(after_help = CONVENTION)]
    Sample {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// How many grasps (default: the scenario's [sampling] grasps, 10000 without one).
        #[arg(long)]
        grasps: Option<u64>,
        /// The seed (default: the scenario's [sampling] seed, 1 without one).
        #[arg(long)]
        seed: Option<u64>,
        /// The friction: --half-angle DEG or --mu MU, overriding the scenario's.
        #[command(flatten)]
        half_angle: FrictionArgs,
        /// Write the grasps with their verdicts to this CSV (`-` for standard output, in
        /// which case the summary goes to standard error). With --shard or --shards it
        /// names a directory (grasps.csv, summary.json and the run manifest).
        #[arg(long, short)]
        output: Option<String>,
        /// Print the summary as one JSON object.
        #[arg(long)]
        json: bool,
        /// Compute the two verdicts only (no margin, no measures): the fastest mode.
        #[arg(long)]
        verdicts_only: bool,
        /// Do not check the scenario's [expect] gate (exit 0 whatever it says): for runs
        /// whose overrides (--half-angle, --grasps, --seed…) the gate was not written for.
        #[arg(long)]
        no_expect: bool,
        /// With a shard: replace the finished sample run in --output DIR (without it
        /// such a directory is refused, exit 2).
        #[arg(long)]
        force: bool,
        /// Sharding; with a shard, --output names a directory: DIR/grasps.csv,
        /// DIR/summary.json and the run manifest, for `merge`.
        #[command(flatten)]
        shard: ShardArgs,
    },
    /// Verdicts and measures of a scenario's explicit [[grasps]]: a table, or CSV/JSON.
    ///
    /// A [[grasps]] entry with `expect = "force_closure"` (or "marginal", "none") makes
    /// check a CI gate: exit 1 when the exact (wrench) verdict differs. The scenario's
    /// [expect] table is sample's and validate's gate; check says on standard error that
    /// it does not check it.
    #[command(after_help = CONVENTION)]
    Check {
        /// The scenario file (TOML), with [[grasps]].
        scenario: PathBuf,
        /// The friction: --half-angle DEG or --mu MU, overriding the scenario's.
        #[command(flatten)]
        half_angle: FrictionArgs,
        /// Print CSV (the `analyze` input columns with the torque frame, verdicts and
        /// measures: `analyze` of it gives the same verdicts and measures).
        #[arg(long, conflicts_with = "json")]
        csv: bool,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Do not check the grasps' `expect` verdicts (exit 0 whatever they say).
        #[arg(long)]
        no_expect: bool,
    },
    /// A quick measurement of what each test and measure costs per grasp here, and of
    /// the simulation's throughput (a few seconds).
    Bench {
        /// Pre-generated trapezoid grasps to time each method on.
        #[arg(long, default_value_t = trigrasp::campaign::bench::BenchConfig::default().grasps)]
        grasps: u64,
        /// The LP test runs on at most this many of them.
        #[arg(long, default_value_t = trigrasp::campaign::bench::BenchConfig::default().lp_grasps)]
        lp_grasps: u64,
        /// Print the report as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// The agreement study: paper vs exact verdicts on the trapezoid, random convex and
    /// star-shaped polygons, and free contacts.
    #[command(after_help = CONVENTION)]
    Agree {
        /// Grasps per family.
        #[arg(long, default_value_t = AgreeConfig::default().grasps)]
        grasps: u64,
        /// The seed.
        #[arg(long, default_value_t = AgreeConfig::default().seed)]
        seed: u64,
        /// Smallest half-angle drawn, degrees.
        #[arg(long, default_value_t = AgreeConfig::default().min_half_angle_deg)]
        min_half_angle: f64,
        /// Largest half-angle drawn, degrees.
        #[arg(long, default_value_t = AgreeConfig::default().max_half_angle_deg)]
        max_half_angle: f64,
        /// Write the kept disagreeing grasps to this CSV, in `analyze` input format.
        #[arg(long, value_name = "FILE")]
        examples: Option<String>,
        /// How many disagreeing grasps to keep per family and kind (lowest indices).
        #[arg(long, default_value_t = AgreeConfig::default().examples)]
        keep: usize,
        /// Print the report as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Checks both methods against rapier2d physics.
    ///
    /// Three force-limited fingers press on the object with the squeeze of largest
    /// margin, it settles, then each grasp is loaded by K random external wrenches (and,
    /// when it is not force closure by the exact test, one escape wrench), ramped up
    /// while the fingers are commanded the forces that balance it within their limit F.
    /// Each trial is predicted by the bounded-force capacity (hold below capacity·(1 −
    /// band), slip above capacity·(1 + band), borderline between). Uses the scenario's
    /// [[grasps]] if any, else samples as `sample` does; physics from its [simulation]
    /// table. Exit code 1 when the scenario's [expect] validate keys
    /// (max_disagreement_rate, max_wrench_disagreement_rate,
    /// max_capacity_disagreement_rate) fail.
    #[command(after_help = CONVENTION)]
    Validate {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// How many grasps (default: all explicit grasps, else the scenario's [sampling]
        /// grasps).
        #[arg(long)]
        grasps: Option<u64>,
        /// Random wrenches per grasp.
        #[arg(long, default_value_t = 16)]
        wrenches: usize,
        /// The friction: --half-angle DEG or --mu MU, overriding the scenario's (not
        /// with a shard: merge reads the friction from the scenario file).
        #[command(flatten)]
        half_angle: FrictionArgs,
        /// The seed of the sampling and of the wrench streams (default: the scenario's
        /// [sampling] seed).
        #[arg(long)]
        seed: Option<u64>,
        /// The load as a fraction of the fingers' force limit F, overriding [simulation]
        /// load_ratio (default 0.1).
        #[arg(long, value_name = "RATIO", allow_negative_numbers = true)]
        load_ratio: Option<f64>,
        /// The relative band around the capacity whose trials are borderline, in [0, 1).
        #[arg(long, default_value_t = trigrasp::campaign::validate::DEFAULT_BAND, allow_negative_numbers = true)]
        band: f64,
        /// How far each contact may slide along its edge, as a fraction of the object's
        /// size ρ, in the prediction: a trial is predicted to hold only when the grasp
        /// resists its load with its contacts slid anywhere that far, to slip only when
        /// it resists it nowhere.
        #[arg(long, default_value_t = trigrasp::campaign::validate::DEFAULT_SLIDE, allow_negative_numbers = true)]
        slide: f64,
        /// Also simulate the run's first 200 grasps again with half the time step and
        /// twice the substeps, and report how many trial outcomes flip.
        #[arg(long)]
        convergence: bool,
        /// Do not check the scenario's [expect] gate (exit 0 whatever it says): for runs
        /// whose overrides (--half-angle, --grasps, --seed…) the gate was not written for.
        #[arg(long)]
        no_expect: bool,
        /// Write grasps.csv, trials.csv and disagreements/*.toml into this directory,
        /// batch by batch as grasps finish (committed in .trigrasp-run/manifest.json).
        #[arg(long, short, value_name = "DIR")]
        output: Option<PathBuf>,
        /// Continue the interrupted run in --output DIR (same command, same scenario
        /// file): completed grasps are skipped, and the result is byte for byte that of
        /// an uninterrupted run.
        #[arg(long, requires = "output")]
        resume: bool,
        /// Replace the finished (or unfinished) run of this command in --output DIR;
        /// without it such a directory is refused (exit 2).
        #[arg(long, requires = "output", conflicts_with = "resume")]
        force: bool,
        /// When the run finishes, drop its journal's records (DIR/.trigrasp-run/records.jsonl,
        /// about 560 bytes a grasp with 2 wrenches): the results stay, but the run can be
        /// neither resumed nor merged. Not with a shard (merge needs its journal).
        #[arg(long, requires = "output")]
        drop_journal: bool,
        /// Sharding (see `ShardArgs`).
        #[command(flatten)]
        shard: ShardArgs,
        /// Print the summary as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Breaking loads of force-closure grasps in the simulation against their
    /// bounded-force capacity.
    #[command(long_about = CALIBRATE_ABOUT, after_help = CONVENTION)]
    Calibrate(CalibrateArgs),
    /// Force closure and the measures against friction, with SVG plots.
    ///
    /// The same random grasps (as `sample` draws them) at every half-angle. No [expect]
    /// gate is checked (said on standard error when the scenario has one). Journals each grasp (and, with --sim,
    /// each simulated half-angle) in DIR/.trigrasp-run as it finishes, so that a killed
    /// run can be resumed; when the run finishes, writes DIR/sweep.csv (one row per
    /// half-angle), DIR/critical.csv (the distribution of the grasps' critical
    /// half-angles), DIR/fc_fraction.svg and DIR/measures.svg, and with --sim
    /// DIR/disagreement.svg, each atomically.
    #[command(after_help = CONVENTION)]
    Sweep {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// The half-angles, degrees: FROM:TO:STEP with 0 < FROM <= TO < 90 (e.g. 1:45:1),
        /// or a strictly ascending list A,B,C (e.g. 5,10,30).
        #[arg(
            long,
            value_name = "FROM:TO:STEP|A,B,C",
            allow_hyphen_values = true,
            required_unless_present = "mu"
        )]
        half_angles: Option<String>,
        /// Or the friction coefficients mu = tan(half-angle), FROM:TO:STEP or A,B,C.
        #[arg(
            long,
            value_name = "FROM:TO:STEP|A,B,C",
            allow_hyphen_values = true,
            conflicts_with = "half_angles"
        )]
        mu: Option<String>,
        /// Grasps per half-angle (default: the scenario's [sampling] grasps, 10000 without
        /// one; with --explicit, all the explicit grasps).
        #[arg(long)]
        grasps: Option<u64>,
        /// Sweep the scenario's explicit [[grasps]] instead of random ones (the first N
        /// with --grasps N, all of them when N is larger); with --sim they are the
        /// simulated ones too, as `validate` takes them. Exit 2 when the scenario has none.
        #[arg(long)]
        explicit: bool,
        /// The seed (default: the scenario's [sampling] seed; with --explicit it seeds
        /// the simulated wrenches only).
        #[arg(long)]
        seed: Option<u64>,
        /// Also run the rapier2d validator at each half-angle.
        #[arg(long)]
        sim: bool,
        /// With --sim: how many of the grasps to simulate (the first ones; default all).
        #[arg(long, requires = "sim")]
        sim_grasps: Option<u64>,
        /// With --sim: random wrenches per grasp.
        #[arg(long, default_value_t = 16, requires = "sim")]
        wrenches: usize,
        /// With --sim: the load as a fraction of the fingers' force limit F,
        /// overriding [simulation] load_ratio (default 0.1).
        #[arg(
            long,
            value_name = "RATIO",
            requires = "sim",
            allow_negative_numbers = true
        )]
        load_ratio: Option<f64>,
        /// The output directory.
        #[arg(long, short, value_name = "DIR")]
        output: PathBuf,
        /// Continue the interrupted run in --output DIR (same command, same scenario
        /// file): completed grasps and half-angles are skipped, and the result is byte for
        /// byte that of an uninterrupted run.
        #[arg(long)]
        resume: bool,
        /// Replace the finished (or unfinished) run of this command in --output DIR;
        /// without it such a directory is refused (exit 2).
        #[arg(long, conflicts_with = "resume")]
        force: bool,
        /// When the run finishes, drop its journal's records (DIR/.trigrasp-run/records.jsonl,
        /// about 15 bytes a grasp and half-angle): the results stay, but the run can be
        /// neither resumed nor merged. Not with a shard (merge needs its journal).
        #[arg(long)]
        drop_journal: bool,
        /// Sharding (see `ShardArgs`).
        #[command(flatten)]
        shard: ShardArgs,
        /// Print the summary as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Combines the shards of one run into exactly the unsharded output.
    ///
    /// The shards are the output directories of one `validate`, `sweep` or `sample` run
    /// (`--shard K/N`); the result is exactly what the unsharded run writes: rows in global order,
    /// summaries and charts recomputed, disagreement files renumbered. Refuses (exit 2)
    /// shards of different runs, missing, duplicated or unfinished shards. Prints the
    /// summary as the unsharded run does; exit 1 when a validate [expect] gate fails.
    Merge {
        /// The shard output directories (any order).
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// The merged output directory (written atomically).
        #[arg(long, short, value_name = "DIR")]
        output: PathBuf,
        /// Replace the merged run already in --output DIR (without it such a directory
        /// is refused, exit 2).
        #[arg(long)]
        force: bool,
        /// Also write the merged run's journal (the shards' records interleaved), so that
        /// the merged directory is the unsharded run's, byte for byte, and can itself be
        /// resumed or merged. Without it a merged sweep or validate run has no records
        /// file: the shards keep theirs, and the journal is not duplicated.
        #[arg(long)]
        keep_journal: bool,
        /// Do not check the run's [expect] gate (exit 0 whatever it says).
        #[arg(long)]
        no_expect: bool,
        /// Print the summary as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Draws one grasp as the paper's Figs. 7 and 8 do (SVG): the object, the friction
    /// cones, the cones trimmed by disposition H, the double-cone lines, the region S, the
    /// certifying candidate point, and a caption with both verdicts and the measures.
    #[command(after_help = CONVENTION)]
    #[command(group(ArgGroup::new("source").required(true).args(["scenario", "input"])))]
    Render {
        /// The scenario file (TOML).
        scenario: Option<PathBuf>,
        /// Or a grasp CSV in `analyze` input format (no object is drawn).
        #[arg(long, value_name = "FILE", conflicts_with = "grasp")]
        input: Option<String>,
        /// With --input: the id of the row to draw.
        #[arg(long, requires = "input")]
        id: Option<String>,
        /// The id of one of the scenario's [[grasps]], or a sample index N (grasp N of
        /// `sample`). Default: the first explicit grasp, else sample grasp 0.
        #[arg(long, value_name = "N|ID")]
        grasp: Option<String>,
        /// The seed of sampled grasps (default: the scenario's [sampling] seed).
        #[arg(long, conflicts_with = "input")]
        seed: Option<u64>,
        /// The friction: --half-angle DEG or --mu MU, overriding the scenario's (or the
        /// row's).
        #[command(flatten)]
        half_angle: FrictionArgs,
        /// The SVG file to write (atomically).
        #[arg(long, short, value_name = "FILE.svg")]
        output: String,
        /// Also draw the grasp's independent contact regions (as `regions` finds them)
        /// on its edges; the grasp must be force closure.
        #[arg(long, conflicts_with = "input")]
        regions: bool,
    },
    /// Independent contact regions of a scenario's explicit grasps.
    #[command(long_about = REGIONS_ABOUT, after_help = CONVENTION)]
    Regions {
        /// The scenario file (TOML); it must have [[grasps]].
        scenario: PathBuf,
        /// The friction: --half-angle DEG or --mu MU, overriding the scenario's.
        #[command(flatten)]
        half_angle: FrictionArgs,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Write DIR/regions.json and one picture per grasp, DIR/<id>.svg (atomically).
        #[arg(long, short, value_name = "DIR")]
        output: Option<PathBuf>,
    },
}

const REGIONS_ABOUT: &str = "Independent contact regions of a scenario's explicit grasps.

For each [[grasps]] entry, three intervals, one on each contact's edge and containing its \
contact, such that every choice of one point per interval is force closure by the exact \
test. Certified, not sampled: on fixed edges every determinant the exact test signs is \
affine in the three contact positions, so a box of positions is proved by its corners \
(split into smaller boxes when needed). Maximal in this sense: first the largest uniform \
fraction of every edge around the contacts, then each interval's ends, one at a time, \
moved outward until the box can no longer be certified (to 2^-17 of the edge). Edges are \
0-based: edge i runs from vertex i to vertex i + 1. A grasp that is not force closure is \
reported with no regions. JSON: {\"grasps\": [{\"id\", \"wrench\", \"regions\": \
[{\"edge\", \"from\": [x, y], \"to\": [x, y]} x3], \"min_fraction\", \"uniform_fraction\"}]} \
(min_fraction: the shortest interval over its edge's length). Exit 2 for bad input, \
including a scenario without [[grasps]]; nothing is written then.";

const CALIBRATE_ABOUT: &str = "Breaking loads of force-closure grasps in the simulation \
against their bounded-force capacity.

For each of the first N force-closure grasps (exact test) of the scenario (its [[grasps]] if \
any, else sampled as `validate` draws them, ids their sample indices) and each of K \
directions (validate's random wrenches of that grasp: direction k is validate's trial k), \
the grasp is settled once and the load along the direction is bisected on its size: a \
load \"holds\" when its hold trial ends held or shifted (at rest, every finger in \
contact, within the slip tolerance; the fingers commanded forces that balance it within \
their limit F, the physics of the scenario's [simulation] table). The search tries 2c \
(c the per-finger bounded-force capacity along the direction), doubles it while it \
holds up to 8c (a direction holding at 8c is reported as breaking at 8c, flagged \
capped), then bisects the bracket 10 times: the breaking load (the middle of the final \
bracket) is within c/1024 of the threshold below 4c, c/512 up to 8c, in 11 to 13 \
trials. Grasps that do not settle and failed trials (sim_error) are recorded with their \
reason and left out of the statistics.

Writes DIR/calibration.csv (one row per grasp and direction, committed batch by batch in \
DIR/.trigrasp-run, resumable) and, when the run finishes, DIR/calibration.svg (breaking \
load against capacity, both over F, with the line y = x), each atomically. Prints the \
summary: the Spearman rank correlation, the ratio's median and quartiles, the pairs \
below 0.9 and above 1.1 capacities. Exit 2 for bad input, or when the scenario has no \
force-closure grasp; 130 / 143 when stopped by SIGINT / SIGTERM (the batch under way is \
committed).";

/// `trigrasp calibrate`'s flags.
#[derive(clap::Args)]
pub(crate) struct CalibrateArgs {
    /// The scenario file (TOML).
    pub(crate) scenario: PathBuf,
    /// How many force-closure grasps (the first ones).
    #[arg(long, default_value_t = 200)]
    pub(crate) grasps: u64,
    /// Directions per grasp (validate's first K random wrenches of each grasp).
    #[arg(long, default_value_t = 8)]
    pub(crate) directions: usize,
    /// The seed of the sampling and of the wrench streams (default: the scenario's
    /// [sampling] seed).
    #[arg(long)]
    pub(crate) seed: Option<u64>,
    /// Write calibration.csv and calibration.svg into this directory (committed in
    /// .trigrasp-run/manifest.json batch by batch).
    #[arg(long, short, value_name = "DIR")]
    pub(crate) output: Option<PathBuf>,
    /// Continue the interrupted run in --output DIR (same command, same scenario file):
    /// completed grasps are skipped, and the result is byte for byte that of an
    /// uninterrupted run.
    #[arg(long, requires = "output")]
    pub(crate) resume: bool,
    /// Replace the finished (or unfinished) run of this command in --output DIR;
    /// without it such a directory is refused (exit 2).
    #[arg(long, requires = "output", conflicts_with = "resume")]
    pub(crate) force: bool,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// `--shard K/N`, `--shard auto` and `--shards N`, shared by `sample`, `validate` and
/// `sweep`. Without them a run is never sharded, whatever the environment holds.
#[derive(clap::Args)]
pub(crate) struct ShardArgs {
    /// Run only shard K of N: the grasps whose global index is K mod N (each grasp is
    /// the same whatever N; `trigrasp merge` combines the shards). `auto` takes K and N
    /// from a Slurm job array (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT). Default: the
    /// whole run (the environment alone never shards a run).
    #[arg(long, value_name = "K/N|auto")]
    shard: Option<String>,
    /// The shard count N, with K from JOB_COMPLETION_INDEX (Kubernetes Indexed Jobs)
    /// or SLURM_ARRAY_TASK_ID.
    #[arg(long, value_name = "N")]
    shards: Option<u64>,
}

impl ShardArgs {
    /// The shard asked for by the flags (reading the environment only when they say
    /// so); `None` when none is.
    pub(crate) fn resolve(&self) -> Result<Option<trigrasp::output::ShardChoice>, Error> {
        trigrasp::output::Shard::resolve(self.shard.as_deref(), self.shards, |k| {
            std::env::var(k).ok()
        })
    }
}

/// `--half-angle DEG` or `--mu MU` (at most one), overriding a scenario's friction.
#[derive(clap::Args, Clone, Copy)]
pub(crate) struct FrictionArgs {
    /// Friction half-angle in degrees, 0 < DEG < 90 (mu = tan(DEG)), overriding the
    /// scenario's [friction]. Default: the scenario's.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub(crate) half_angle: Option<f64>,
    /// The friction as a coefficient mu = tan(half-angle) > 0 instead of --half-angle.
    #[arg(
        long,
        value_name = "MU",
        conflicts_with = "half_angle",
        allow_negative_numbers = true
    )]
    pub(crate) mu: Option<f64>,
}

impl FrictionArgs {
    /// Whether an override is given.
    pub(crate) fn given(&self) -> bool {
        self.half_angle.is_some() || self.mu.is_some()
    }
}
