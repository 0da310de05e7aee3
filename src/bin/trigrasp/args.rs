//! The command line's grammar: commands, flags and their help.

use clap::{Parser, Subcommand};
use trigrasp::Error;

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
    Analyze(crate::analyze::AnalyzeArgs),
    /// Random grasps on a scenario's polygon, both verdicts, the measures and a summary.
    ///
    /// The grasps are uniform by arc length. Exit code 1 when the scenario's [expect]
    /// gate (fc_fraction, wrench_fc_fraction, max_disagreements) fails; its validate
    /// keys are not checked (said on standard error).
    #[command(after_help = CONVENTION)]
    Sample(crate::sample::SampleArgs),
    /// Verdicts and measures of a scenario's explicit [[grasps]]: a table, or CSV/JSON.
    ///
    /// A [[grasps]] entry with `expect = "force_closure"` (or "marginal", "none") makes
    /// check a CI gate: exit 1 when the exact (wrench) verdict differs. The scenario's
    /// [expect] table is sample's and validate's gate; check says on standard error that
    /// it does not check it.
    #[command(after_help = CONVENTION)]
    Check(crate::check::CheckArgs),
    /// A quick measurement of what each test and measure costs per grasp here, and of
    /// the simulation's throughput (a few seconds).
    #[command(after_help = CONVENTION)]
    Bench(crate::bench::BenchArgs),
    /// The agreement study: paper vs exact verdicts on the trapezoid, random convex and
    /// star-shaped polygons, free contacts, and two degenerate lattices.
    #[command(after_help = CONVENTION)]
    Agree(crate::agree::AgreeArgs),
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
    Validate(crate::validate::ValidateArgs),
    /// Breaking loads of force-closure grasps in the simulation against their
    /// bounded-force capacity.
    #[command(long_about = CALIBRATE_ABOUT, after_help = CONVENTION)]
    Calibrate(crate::calibrate::CalibrateArgs),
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
    Sweep(crate::sweep::SweepArgs),
    /// Combines the shards of one run into exactly the unsharded output.
    ///
    /// The shards are the output directories of one `validate`, `sweep` or `sample` run
    /// (`--shard K/N`); the result is exactly what the unsharded run writes: rows in global order,
    /// summaries and charts recomputed, disagreement files renumbered. Refuses (exit 2)
    /// shards of different runs, missing, duplicated or unfinished shards. Prints the
    /// summary as the unsharded run does; exit 1 when a validate [expect] gate fails.
    #[command(after_help = CONVENTION)]
    Merge(crate::merge::MergeArgs),
    /// Draws one grasp as the paper's Figs. 7 and 8 do (SVG): the object, the friction
    /// cones, the cones trimmed by disposition H, the double-cone lines, the region S, the
    /// certifying candidate point, and a caption with both verdicts and the measures.
    #[command(after_help = CONVENTION)]
    Render(crate::render::RenderArgs),
    /// Independent contact regions of a scenario's explicit grasps.
    #[command(long_about = REGIONS_ABOUT, after_help = CONVENTION)]
    Regions(crate::regions::RegionsArgs),
    /// The grasp of a scenario's polygon that maximises an objective, over every triple
    /// of edges.
    #[command(long_about = BEST_ABOUT, after_help = CONVENTION)]
    Best(crate::best::BestArgs),
}

const BEST_ABOUT: &str = "The grasp of a scenario's polygon that maximises an objective, over \
every triple of edges.

Objectives: epsilon (Ferrari-Canny epsilon at the scenario's friction, in its [measures] torque \
frame), critical (the smallest critical friction half-angle; ties broken by epsilon), region \
(the largest independent contact regions: their shortest interval over its edge; ties broken \
by epsilon), p_fc (the probability of force closure under --placement-sigma / \
--friction-sigma, every candidate perturbed by the same draws; ties broken by epsilon). Exhaustive over edge triples (with repetition, finger order ignored); within a \
triple, a GRID^3 grid of contact positions, then a pattern search (26 directions) from its \
best STARTS points to a step of TOLERANCE of each edge: a local optimum of each triple, not a proof of the global \
one. Deterministic. The certificate: the exact verdict, epsilon, the critical half-angle and \
the regions of the grasp found. Edges are 0-based: edge i runs from vertex i to vertex i + 1. \
JSON: {\"objective\", \"grasp\": {\"contacts\": [[x, y] x3], \"edges\", \"parameters\"}, \
\"value\", \"wrench\", \"epsilon\", \"critical_half_angle_deg\", \"regions\", \"min_fraction\", \
\"p_fc\", \"p_fc_se\", \"triples\", \"evaluations\", \"seconds\"} (grasp and value null when no grasp is found). \
Exit 2 for bad input.";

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
force-closure grasp; 130 / 143 when stopped by SIGINT / SIGTERM (the grasps finished are \
committed; those under way are calibrated again on --resume).";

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

/// `--placement-sigma`, `--friction-sigma` and `--robust-samples`: the noise of `p_fc`,
/// shared by `analyze`, `sample` and `check` (docs/spec.md §7).
#[derive(clap::Args, Clone, Copy)]
pub(crate) struct RobustArgs {
    /// Placement error: each contact moves along the boundary by an arc length uniform on
    /// [-√3·SIGMA·ρ, √3·SIGMA·ρ] (standard deviation SIGMA·ρ, ρ the object's size: the
    /// largest centroid–vertex distance), crossing vertices onto the next edge. Adds the
    /// columns p_fc, p_fc_se, p_fc_samples. 0 ≤ SIGMA ≤ 1000. Default: no p_fc.
    #[arg(long, value_name = "SIGMA", allow_negative_numbers = true)]
    pub(crate) placement_sigma: Option<f64>,
    /// Friction error: the half-angle moves by a uniform error of standard deviation DEG
    /// degrees (on [-√3·DEG, √3·DEG], clamped to [0.001°, 89.999°]). Adds the p_fc
    /// columns. 0 ≤ DEG ≤ 90. Default: no p_fc.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub(crate) friction_sigma: Option<f64>,
    /// Perturbed grasps per grasp where p_fc is sampled (1 to 1048576; p_fc_se is
    /// sqrt(p(1-p)/N)). Seeded by the run's seed and the grasp's index. Default: 256.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub(crate) robust_samples: Option<u32>,
}

impl RobustArgs {
    /// The validated noise (`None` when no σ is given).
    pub(crate) fn config(&self) -> Result<Option<trigrasp::evaluate::RobustnessConfig>, Error> {
        trigrasp::evaluate::RobustnessConfig::from_flags(
            self.placement_sigma,
            self.friction_sigma,
            self.robust_samples,
        )
    }
}
