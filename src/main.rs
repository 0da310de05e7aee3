//! The `trigrasp` command line.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{ArgGroup, Parser, Subcommand};
use trigrasp::io::{open_input, Output};
use trigrasp::{AgreeConfig, Error, Progress, Scenario};
use trigrasp_core::Friction;

const CONVENTION: &str =
    "Friction is given as the cone HALF-angle in degrees (mu = tan(half-angle)); \
the paper's \"friction cone of 20°\" is the apex angle, i.e. half-angle 10.";

#[derive(Parser)]
#[command(name = "trigrasp", version, about = "Three-finger force closure of planar polygons: \
the Li-Jin-Liu (ICRA 2003) test, cross-checked by an exact wrench-space test", after_help = CONVENTION)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Verdicts for every grasp of a CSV file (streamed, in input order, on all cores).
    ///
    /// Input columns (by name, header required, extra columns ignored):
    /// id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg and optionally
    /// ref_x,ref_y,torque_scale. Normals point into the object, any non-zero length.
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
    /// Random grasps on a scenario's polygon (uniform by arc length), both verdicts, and a
    /// summary. Exit code 1 when the scenario's [expect] gate fails.
    #[command(after_help = CONVENTION)]
    Sample {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// How many grasps (default: the scenario's [sampling] grasps).
        #[arg(long)]
        grasps: Option<u64>,
        /// The seed (default: the scenario's [sampling] seed).
        #[arg(long)]
        seed: Option<u64>,
        /// Friction half-angle in degrees, overriding the scenario's [friction].
        #[arg(long, value_name = "DEG")]
        half_angle: Option<f64>,
        /// Write the grasps with their verdicts to this CSV (`-` for standard output, in
        /// which case the summary goes to standard error).
        #[arg(long, short)]
        output: Option<String>,
        /// Print the summary as one JSON object.
        #[arg(long)]
        json: bool,
        /// Compute the two verdicts only (no margin, no measures): the fastest mode.
        #[arg(long)]
        verdicts_only: bool,
        /// Sharding; with a shard, --output names a directory: DIR/grasps.csv,
        /// DIR/summary.json and the run manifest, for `merge`.
        #[command(flatten)]
        shard: ShardArgs,
    },
    /// Verdicts and measures of a scenario's explicit [[grasps]]: a table, or CSV/JSON.
    #[command(after_help = CONVENTION)]
    Check {
        /// The scenario file (TOML), with [[grasps]].
        scenario: PathBuf,
        /// Friction half-angle in degrees, overriding the scenario's [friction].
        #[arg(long, value_name = "DEG")]
        half_angle: Option<f64>,
        /// Print CSV (the `analyze` input columns, verdicts and measures).
        #[arg(long, conflicts_with = "json")]
        csv: bool,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// A quick measurement of what each test and measure costs per grasp here, and of
    /// the simulation's throughput (a few seconds).
    Bench {
        /// Pre-generated trapezoid grasps to time each method on.
        #[arg(long, default_value_t = trigrasp::BenchConfig::default().grasps)]
        grasps: u64,
        /// The LP test runs on at most this many of them.
        #[arg(long, default_value_t = trigrasp::BenchConfig::default().lp_grasps)]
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
    /// Checks both methods against rapier2d: three kinematic finger balls press on the
    /// object, it settles, then each grasp is loaded by K random external wrenches (and,
    /// when it is not force closure by the exact test, one escape wrench). Uses the
    /// scenario's [[grasps]] if any, else samples as `sample` does; physics from its
    /// [simulation] table. Exit code 1 when the scenario's [expect] validate keys
    /// (max_disagreement_rate, max_wrench_disagreement_rate) fail.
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
        /// The seed of the sampling and of the wrench streams (default: the scenario's
        /// [sampling] seed).
        #[arg(long)]
        seed: Option<u64>,
        /// The load as a fraction of the mean settled normal force, overriding
        /// [simulation] load_ratio.
        #[arg(long, value_name = "RATIO")]
        load_ratio: Option<f64>,
        /// Write grasps.csv, trials.csv and disagreements/*.toml into this directory,
        /// batch by batch as grasps finish (committed in .trigrasp-run/manifest.json).
        #[arg(long, short, value_name = "DIR")]
        output: Option<PathBuf>,
        /// Continue the interrupted run in --output DIR (same command, same scenario
        /// file): completed grasps are skipped, and the result is byte for byte that of
        /// an uninterrupted run.
        #[arg(long, requires = "output")]
        resume: bool,
        /// Sharding (see `ShardArgs`).
        #[command(flatten)]
        shard: ShardArgs,
        /// Print the summary as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Force closure and the measures against friction: the same random grasps (as
    /// `sample` draws them) at every half-angle. Journals each grasp (and, with --sim,
    /// each simulated half-angle) in DIR/.trigrasp-run as it finishes, so that a killed
    /// run can be resumed; when the run finishes, writes DIR/sweep.csv (one row per
    /// half-angle), DIR/critical.csv (the distribution of the grasps' critical
    /// half-angles), DIR/fc_fraction.svg and DIR/measures.svg, and with --sim
    /// DIR/disagreement.svg, each atomically.
    #[command(after_help = CONVENTION)]
    Sweep {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// The half-angles, degrees: FROM:TO:STEP with 0 < FROM <= TO < 90 (e.g. 1:45:1).
        #[arg(long, value_name = "FROM:TO:STEP", allow_hyphen_values = true)]
        half_angles: String,
        /// Grasps per half-angle (default: the scenario's [sampling] grasps).
        #[arg(long)]
        grasps: Option<u64>,
        /// The seed (default: the scenario's [sampling] seed).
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
        /// With --sim: the load as a fraction of the mean settled normal force,
        /// overriding [simulation] load_ratio.
        #[arg(long, value_name = "RATIO", requires = "sim")]
        load_ratio: Option<f64>,
        /// The output directory.
        #[arg(long, short, value_name = "DIR")]
        output: PathBuf,
        /// Continue the interrupted run in --output DIR (same command, same scenario
        /// file): completed grasps and half-angles are skipped, and the result is byte for
        /// byte that of an uninterrupted run.
        #[arg(long)]
        resume: bool,
        /// Sharding (see `ShardArgs`).
        #[command(flatten)]
        shard: ShardArgs,
        /// Print the summary as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Combines the output directories of the shards of one `validate` or `sweep` run
    /// (`--shard K/N`) into exactly what the unsharded run writes: rows in global order,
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
        /// Friction half-angle in degrees, overriding the scenario's (or the row's).
        #[arg(long, value_name = "DEG")]
        half_angle: Option<f64>,
        /// The SVG file to write (atomically).
        #[arg(long, short, value_name = "FILE.svg")]
        output: String,
    },
}

/// Exit code of a run stopped by Ctrl-C (128 + SIGINT, the shell convention).
const EXIT_INTERRUPTED: u8 = 130;

/// `--shard K/N` and `--shards N`, shared by `sample`, `validate` and `sweep`.
#[derive(clap::Args)]
struct ShardArgs {
    /// Run only shard K of N: the grasps whose global index is K mod N (each grasp is
    /// the same whatever N; `trigrasp merge` combines the shards). Default: from
    /// SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT when set, else the whole run.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// The shard count N, with K from JOB_COMPLETION_INDEX (Kubernetes Indexed Jobs)
    /// or SLURM_ARRAY_TASK_ID.
    #[arg(long, value_name = "N", conflicts_with = "shard")]
    shards: Option<u64>,
}

impl ShardArgs {
    /// The shard asked for, from the flags or the environment; `None` when none is.
    fn resolve(&self) -> Result<Option<trigrasp::Shard>, Error> {
        trigrasp::Shard::resolve(self.shard.as_deref(), self.shards, |k| {
            std::env::var(k).ok()
        })
    }

    /// The shard asked for, or the whole run.
    fn or_whole(&self) -> Result<trigrasp::Shard, Error> {
        self.resolve().map(|s| s.unwrap_or(trigrasp::Shard::WHOLE))
    }
}

/// How a run ended.
enum Outcome {
    Ok,
    GateFailed,
    Interrupted,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // A panic inside a simulated trial is caught and recorded as sim_error; say nothing
    // about it here. Any other panic is reported as usual.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !trigrasp::sim::in_trial() {
            default_hook(info);
        }
    }));
    match run(cli) {
        Ok(Outcome::Ok) => ExitCode::SUCCESS,
        Ok(Outcome::GateFailed) => ExitCode::from(1),
        Ok(Outcome::Interrupted) => ExitCode::from(EXIT_INTERRUPTED),
        Err(e) => {
            // One line: the cause chain joined.
            let msg: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            eprintln!("error: {}", msg.join(": "));
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<Outcome> {
    match cli.command {
        Command::Analyze { input, output } => {
            let (reader, label) = open_input(&input)?;
            let mut out = Output::create(&output)?;
            let progress = Progress::new(None, "analyze");
            trigrasp::analyze(reader, &label, &mut out, &progress)?;
            progress.finish();
            out.commit()?;
            Ok(Outcome::Ok)
        }
        Command::Sample {
            scenario,
            grasps,
            seed,
            half_angle,
            output,
            json,
            verdicts_only,
            shard,
        } => {
            if let Some(shard) = shard.resolve()? {
                return run_sample_dir(
                    scenario,
                    grasps,
                    seed,
                    half_angle,
                    output,
                    json,
                    verdicts_only,
                    shard,
                );
            }
            let sc = Scenario::load(&scenario)?;
            let friction = friction_or(half_angle, sc.friction)?;
            let grasps = grasps.unwrap_or(sc.sampling.grasps);
            let seed = seed.unwrap_or(sc.sampling.seed);
            let mut out = output.as_deref().map(Output::create).transpose()?;
            let to_stdout = output.as_deref() == Some("-");
            let progress = Progress::new(Some(grasps), "sample");
            let mut summary = trigrasp::sample(
                &sc,
                friction,
                grasps,
                seed,
                verdicts_only,
                out.as_mut().map(|o| o as &mut dyn Write),
                &progress,
            )?;
            progress.finish();
            if let Some(o) = out {
                o.commit()?;
            }
            summary.expect = trigrasp::check_expect(&sc.expect, &summary);
            let text = if json {
                serde_json::to_string_pretty(&summary)? + "\n"
            } else {
                summary.to_text()
            };
            if to_stdout {
                eprint!("{text}");
            } else {
                print!("{text}");
            }
            Ok(match &summary.expect {
                Some(g) if !g.passed => {
                    eprintln!("error: the [expect] gate of {} failed", scenario.display());
                    Outcome::GateFailed
                }
                _ => Outcome::Ok,
            })
        }
        Command::Check {
            scenario,
            half_angle,
            csv,
            json,
        } => {
            let sc = Scenario::load(&scenario)?;
            let friction = friction_or(half_angle, sc.friction)?;
            let report = trigrasp::check(&sc, friction, &scenario.display().to_string())?;
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else if csv {
                let mut w = csv::Writer::from_writer(std::io::stdout().lock());
                w.write_record(trigrasp::CheckReport::csv_columns())?;
                for row in report.csv_rows() {
                    w.write_record(&row)?;
                }
                w.flush()?;
            } else {
                print!("{}", report.to_text());
            }
            Ok(Outcome::Ok)
        }
        Command::Bench {
            grasps,
            lp_grasps,
            json,
        } => {
            if grasps == 0 || grasps > 10_000_000 {
                return Err(Error::Usage {
                    option: "--grasps".into(),
                    problem: format!("must be in 1..=10000000, got {grasps}"),
                }
                .into());
            }
            let config = trigrasp::BenchConfig {
                grasps,
                lp_grasps,
                ..trigrasp::BenchConfig::default()
            };
            let report = trigrasp::bench(&config);
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print!("{}", report.to_text());
            }
            Ok(Outcome::Ok)
        }
        Command::Agree {
            grasps,
            seed,
            min_half_angle,
            max_half_angle,
            examples,
            keep,
            json,
        } => {
            for (option, d) in [
                ("--min-half-angle", min_half_angle),
                ("--max-half-angle", max_half_angle),
            ] {
                Friction::from_half_angle_deg(d).map_err(|e| Error::Usage {
                    option: option.into(),
                    problem: e.to_string(),
                })?;
            }
            if min_half_angle >= max_half_angle {
                return Err(Error::Usage {
                    option: "--min-half-angle".into(),
                    problem: "must be below --max-half-angle".into(),
                }
                .into());
            }
            let config = AgreeConfig {
                grasps,
                seed,
                min_half_angle_deg: min_half_angle,
                max_half_angle_deg: max_half_angle,
                examples: keep,
                ..AgreeConfig::default()
            };
            let mut out = examples.as_deref().map(Output::create).transpose()?;
            let progress = Progress::new(Some(4 * grasps), "agree");
            let report = trigrasp::agree(&config, &progress);
            progress.finish();
            if let Some(o) = out.as_mut() {
                write_examples(o, &report).context("writing the examples")?;
            }
            if let Some(o) = out {
                o.commit()?;
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print!("{}", report.to_text());
            }
            Ok(Outcome::Ok)
        }
        Command::Validate {
            scenario,
            grasps,
            wrenches,
            seed,
            load_ratio,
            output,
            resume,
            shard,
            json,
        } => run_validate(
            scenario,
            grasps,
            wrenches,
            seed,
            load_ratio,
            output,
            resume,
            shard.or_whole()?,
            json,
        ),
        Command::Merge { dirs, output, json } => {
            let merged = trigrasp::merge(&dirs, &output)?;
            match merged {
                trigrasp::Merged::Sample(s) => {
                    if json {
                        println!("{}", serde_json::to_string_pretty(&s)?);
                    } else {
                        print!("{}", s.to_text());
                    }
                    Ok(match &s.expect {
                        Some(g) if !g.passed => {
                            eprintln!("error: the [expect] gate of the merged run failed");
                            Outcome::GateFailed
                        }
                        _ => Outcome::Ok,
                    })
                }
                trigrasp::Merged::Sweep(r) => {
                    if json {
                        println!("{}", serde_json::to_string_pretty(&r)?);
                    } else {
                        print!("{}", r.to_text());
                    }
                    Ok(Outcome::Ok)
                }
                trigrasp::Merged::Validate(s) => {
                    if json {
                        println!("{}", serde_json::to_string_pretty(&s)?);
                    } else {
                        print!("{}", s.to_text());
                    }
                    Ok(match &s.expect {
                        Some(g) if !g.passed => {
                            eprintln!("error: the [expect] gate of the merged run failed");
                            Outcome::GateFailed
                        }
                        _ => Outcome::Ok,
                    })
                }
            }
        }
        Command::Sweep {
            scenario,
            half_angles,
            grasps,
            seed,
            sim,
            sim_grasps,
            wrenches,
            load_ratio,
            output,
            resume,
            shard,
            json,
        } => {
            let shard = shard.or_whole()?;
            let half_angles = trigrasp::HalfAngles::parse(&half_angles)?;
            let source = trigrasp::io::read_bounded(&scenario, trigrasp::MAX_SCENARIO_BYTES)?;
            let sc = Scenario::parse(&source, &scenario.display().to_string())?;
            let grasps = grasps.unwrap_or(sc.sampling.grasps);
            let sim = if sim {
                Some(trigrasp::SweepSim {
                    grasps: sim_grasps.unwrap_or(grasps).min(grasps),
                    wrenches: checked_wrenches(wrenches)?,
                    sim: sim_config(&sc, load_ratio)?,
                })
            } else {
                None
            };
            let config = trigrasp::SweepConfig {
                half_angles: half_angles.values().to_vec(),
                grasps,
                seed: seed.unwrap_or(sc.sampling.seed),
                sim,
                shard,
            };
            config.check()?;
            let identity = trigrasp::sweep_identity(source.as_bytes(), &config);
            let mut out =
                trigrasp::SweepOutput::open(&output, &identity, source.as_bytes(), mode(resume))?;
            record_command(&output, shard)?;
            let angles = config.half_angles.len() as u64;
            let shard_grasps = config.shard.len(grasps);
            let sim_total = config
                .sim
                .as_ref()
                .map_or(0, |s| config.shard.len(s.grasps) * angles);
            let stop = stop_on_ctrl_c()?;
            let progress = Progress::new(Some(shard_grasps + sim_total), "sweep");
            let result = trigrasp::sweep_with(&sc, &config, Some(&mut out), &progress, &stop);
            progress.finish();
            let report = match result {
                Err(Error::Interrupted { done, total }) => {
                    interrupted(done, total, resume, true);
                    return Ok(Outcome::Interrupted);
                }
                r => r?,
            };
            out.finish(&report, &trigrasp::PlotConfig::default())?;
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print!("{}", report.to_text());
            }
            Ok(Outcome::Ok)
        }
        Command::Render {
            scenario,
            input,
            id,
            grasp,
            seed,
            half_angle,
            output,
        } => run_render(scenario, input, id, grasp, seed, half_angle, &output),
    }
}

/// `Mode::Resume` with `--resume`, else `Mode::Fresh`.
fn mode(resume: bool) -> trigrasp::journal::Mode {
    if resume {
        trigrasp::journal::Mode::Resume
    } else {
        trigrasp::journal::Mode::Fresh
    }
}

/// A flag that Ctrl-C sets: the run stops after the unit under way, which is committed.
fn stop_on_ctrl_c() -> anyhow::Result<std::sync::Arc<std::sync::atomic::AtomicBool>> {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::SeqCst))
        .context("installing the Ctrl-C handler")?;
    Ok(stop)
}

/// Says what an interrupted run kept and how to continue it (the same command line with
/// `--resume`).
fn interrupted(done: u64, total: u64, resume: bool, kept: bool) {
    let mut again: Vec<String> = std::env::args().collect();
    if !resume {
        again.push("--resume".into());
    }
    if kept {
        eprintln!(
            "interrupted: {done} of {total} units of the run are committed; to continue, run\n  {}",
            again.join(" ")
        );
    } else {
        eprintln!(
            "interrupted after {done} of {total} units of the run (no --output: nothing kept)"
        );
    }
}

/// The scenario's physics with the `--load-ratio` override, validated.
fn sim_config(sc: &Scenario, load_ratio: Option<f64>) -> Result<trigrasp::SimConfig, Error> {
    let mut sim = sc.simulation.clone();
    if let Some(r) = load_ratio {
        sim.load_ratio = r;
        sim.validate().map_err(|e| Error::Usage {
            option: "--load-ratio".into(),
            problem: e.problem,
        })?;
    }
    Ok(sim)
}

/// `--wrenches`, at most 65536.
fn checked_wrenches(wrenches: usize) -> Result<usize, Error> {
    if wrenches > 1 << 16 {
        return Err(Error::Usage {
            option: "--wrenches".into(),
            problem: format!("at most 65536, got {wrenches}"),
        });
    }
    Ok(wrenches)
}

/// The `--half-angle` override, validated, or the scenario's friction.
fn friction_or(half_angle: Option<f64>, default: Friction) -> Result<Friction, Error> {
    match half_angle {
        Some(d) => Friction::from_half_angle_deg(d).map_err(|e| Error::Usage {
            option: "--half-angle".into(),
            problem: e.to_string(),
        }),
        None => Ok(default),
    }
}

/// `sample --shard K/N --output DIR`: the directory form (grasps.csv, summary.json, the
/// run manifest), written atomically. The [expect] gate is checked only for the whole
/// run (`--shard 0/1`); `merge` checks it for a sharded one.
#[allow(clippy::too_many_arguments)]
fn run_sample_dir(
    scenario: PathBuf,
    grasps: Option<u64>,
    seed: Option<u64>,
    half_angle: Option<f64>,
    output: Option<String>,
    json: bool,
    verdicts_only: bool,
    shard: trigrasp::Shard,
) -> anyhow::Result<Outcome> {
    let dir = match output.as_deref() {
        Some(d) if d != "-" => PathBuf::from(d),
        _ => {
            return Err(Error::Usage {
                option: "--shard".into(),
                problem: "a sharded sample needs --output DIR (a directory, for merge)".into(),
            }
            .into())
        }
    };
    let source = trigrasp::io::read_bounded(&scenario, trigrasp::MAX_SCENARIO_BYTES)?;
    let sc = Scenario::parse(&source, &scenario.display().to_string())?;
    let friction = friction_or(half_angle, sc.friction)?;
    let grasps = grasps.unwrap_or(sc.sampling.grasps);
    let seed = seed.unwrap_or(sc.sampling.seed);
    let identity = trigrasp::sample_identity(
        source.as_bytes(),
        grasps,
        seed,
        friction.half_angle_deg(),
        verdicts_only,
        shard,
    );
    let out = trigrasp::OutputDir::create(&dir, "sample")?;
    let csv_path = out.path(trigrasp::SAMPLE_CSV);
    let mut file = std::io::BufWriter::new(
        std::fs::File::create(&csv_path).with_context(|| format!("creating {}", dir.display()))?,
    );
    let progress = Progress::new(Some(shard.len(grasps)), "sample");
    let mut summary = trigrasp::sample_shard(
        &sc,
        friction,
        grasps,
        seed,
        verdicts_only,
        shard,
        Some(&mut file as &mut dyn Write),
        &progress,
    )?;
    progress.finish();
    file.flush()
        .with_context(|| format!("writing {}", dir.display()))?;
    drop(file);
    if shard.is_whole() {
        summary.expect = trigrasp::check_expect(&sc.expect, &summary);
    }
    let staging = out.path("");
    trigrasp::finish_sample_dir(
        &staging,
        &identity,
        source.as_bytes(),
        &summary,
        shard.len(grasps),
    )?;
    record_command(&staging, shard)?;
    out.commit(&[
        trigrasp::SAMPLE_CSV,
        trigrasp::SAMPLE_SUMMARY,
        trigrasp::journal::JOURNAL_DIR,
    ])?;
    if json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", summary.to_text());
    }
    Ok(match &summary.expect {
        Some(g) if !g.passed => {
            eprintln!("error: the [expect] gate of {} failed", scenario.display());
            Outcome::GateFailed
        }
        _ => Outcome::Ok,
    })
}

/// A sharded run records its command line and shard in DIR/.trigrasp-run/command.json
/// (the journal manifest holds the version, the scenario hash and every parameter).
fn record_command(dir: &std::path::Path, shard: trigrasp::Shard) -> anyhow::Result<()> {
    if shard.is_whole() {
        return Ok(());
    }
    let argv: Vec<String> = std::env::args().collect();
    let text = serde_json::to_string_pretty(&serde_json::json!({
        "argv": argv,
        "shard": shard.to_string(),
        "version": env!("CARGO_PKG_VERSION"),
    }))? + "\n";
    let path = dir
        .join(trigrasp::journal::JOURNAL_DIR)
        .join("command.json");
    trigrasp::journal::write_file_atomic(&path, text.as_bytes())?;
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn run_validate(
    scenario: PathBuf,
    grasps: Option<u64>,
    wrenches: usize,
    seed: Option<u64>,
    load_ratio: Option<f64>,
    output: Option<PathBuf>,
    resume: bool,
    shard: trigrasp::Shard,
    json: bool,
) -> anyhow::Result<Outcome> {
    let source = trigrasp::io::read_bounded(&scenario, trigrasp::MAX_SCENARIO_BYTES)?;
    let sc = Scenario::parse(&source, &scenario.display().to_string())?;
    let sim = sim_config(&sc, load_ratio)?;
    let wrenches = checked_wrenches(wrenches)?;
    let default_grasps = if sc.grasps.is_empty() {
        sc.sampling.grasps
    } else {
        sc.grasps.len() as u64
    };
    let config = trigrasp::ValidateConfig {
        grasps: grasps.unwrap_or(default_grasps),
        wrenches,
        seed: seed.unwrap_or(sc.sampling.seed),
        sim,
        shard,
    };
    let identity = trigrasp::validate_identity(source.as_bytes(), &config);
    let mut out = output
        .as_deref()
        .map(|dir| trigrasp::ValidateOutput::open(dir, &identity, source.as_bytes(), mode(resume)))
        .transpose()?;
    if let Some(dir) = output.as_deref() {
        record_command(dir, shard)?;
    }
    let total = config.shard.len(trigrasp::validate_total(&sc, &config));
    // Ctrl-C asks the run to stop after the batch under way, which is then committed.
    let stop = stop_on_ctrl_c()?;
    let progress = Progress::new(Some(total), "validate");
    let result = trigrasp::validate(&sc, &config, out.as_mut(), &progress, &stop);
    progress.finish();
    let mut summary = match result {
        Err(Error::Interrupted { done, total }) => {
            interrupted(done, total, resume, out.is_some());
            return Ok(Outcome::Interrupted);
        }
        r => r?,
    };
    if let Some(o) = out {
        o.finish(total)?;
    }
    // A shard of several is part of the run: its gate is checked by `merge`.
    if shard.is_whole() {
        summary.expect = trigrasp::check_validate_expect(&sc.expect, &summary);
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", summary.to_text());
    }
    Ok(match &summary.expect {
        Some(g) if !g.passed => {
            eprintln!("error: the [expect] gate of {} failed", scenario.display());
            Outcome::GateFailed
        }
        _ => Outcome::Ok,
    })
}

fn write_examples(out: &mut Output, report: &trigrasp::AgreeReport) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let mut header = trigrasp::GRASP_COLUMNS.to_vec();
    header.extend(["family", "paper", "wrench", "wrench_margin"]);
    w.write_record(&header)?;
    for f in &report.families {
        for e in &f.examples {
            let mut row = vec![format!("{}-{}", f.family.name(), e.index)];
            row.extend(trigrasp::grasp_fields(&e.grasp));
            row.extend([
                f.family.name().to_string(),
                e.evaluation.paper.to_string(),
                e.evaluation.wrench.to_string(),
                e.evaluation.wrench_margin.to_string(),
            ]);
            w.write_record(&row)?;
        }
    }
    w.flush()?;
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn run_render(
    scenario: Option<PathBuf>,
    input: Option<String>,
    id: Option<String>,
    grasp: Option<String>,
    seed: Option<u64>,
    half_angle: Option<f64>,
    output: &str,
) -> anyhow::Result<Outcome> {
    let picture = match (scenario, input) {
        (Some(path), _) => {
            let sc = Scenario::load(&path)?;
            let friction = friction_or(half_angle, sc.friction)?;
            let seed = seed.unwrap_or(sc.sampling.seed);
            let (id, g) = trigrasp::grasp_from_scenario(&sc, grasp.as_deref(), seed, friction)?;
            let title = format!("{}, grasp {id}", sc.name);
            trigrasp::GraspPicture::new(&title, &g, Some(&sc.polygon), &sc.torque)
        }
        (None, Some(file)) => {
            let id = id.ok_or_else(|| Error::Usage {
                option: "--id".into(),
                problem: "--input needs the --id of the row to draw".into(),
            })?;
            let (reader, label) = open_input(&file)?;
            let row = trigrasp::grasp_from_csv(reader, &label, &id)?;
            let friction = friction_or(half_angle, row.grasp.friction)?;
            let title = format!("{label}, row {id}");
            let g = row.grasp.with_friction(friction);
            trigrasp::GraspPicture::new(&title, &g, None, &row.torque)
        }
        (None, None) => {
            return Err(Error::Usage {
                option: "SCENARIO".into(),
                problem: "give a scenario file or --input".into(),
            }
            .into())
        }
    };
    let svg = trigrasp::render_svg(&picture, &trigrasp::RenderConfig::default())?;
    let mut out = Output::create(output)?;
    out.write_all(svg.as_bytes())
        .with_context(|| format!("writing {output}"))?;
    out.commit()?;
    Ok(Outcome::Ok)
}
