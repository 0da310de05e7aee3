//! The `trigrasp` command line.

mod args;
mod calibrate;
mod commands;
mod helpers;
mod regions;
mod sim_help;

use std::process::ExitCode;

use std::io::Write;

use anyhow::Context;
use trigrasp::output::io::{open_input, refuse_output_over_input, Output};
use trigrasp::{campaign::agree::AgreeConfig, output::Progress, Error};
use trigrasp_core::Friction;

use args::*;
use commands::*;
use helpers::*;
use regions::run_regions;

/// How a run ended.
pub(crate) enum Outcome {
    Ok,
    GateFailed,
    Interrupted,
}

fn main() -> ExitCode {
    if let Err(e) = install_signal_handlers() {
        eprintln!("error: {}", one_line(&e));
        return ExitCode::from(2);
    }
    let cli = sim_help::parse_cli();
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
        Ok(Outcome::Interrupted) => ExitCode::from(interrupted_exit_code()),
        // The reader went away (`trigrasp … | head`): what it read is all it wanted.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<Outcome> {
    match cli.command {
        Command::Analyze { input, output } => {
            refuse_output_over_input(&output, "--output", &[("--input", &input)])?;
            let (reader, label) = open_input(&input)?;
            let mut out = Output::create(&output)?;
            let progress = Progress::new(None, "analyze");
            trigrasp::evaluate::analyze(reader, &label, &mut out, &progress)?;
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
            no_expect,
            force,
            shard,
        } => {
            if let Some(shard) = shard.resolve()? {
                return run_sample_dir(
                    scenario,
                    grasps,
                    seed,
                    half_angle,
                    output,
                    (json, no_expect),
                    verdicts_only,
                    shard,
                    mode(false, force),
                );
            }
            let (sc, _) = load_scenario(&scenario)?;
            let friction = friction_or(half_angle, sc.friction)?;
            note_grasps_beside_explicit("sample", grasps, &sc);
            let grasps = checked_grasps(grasps.unwrap_or(sc.sampling.grasps))?;
            let seed = seed.unwrap_or(sc.sampling.seed);
            trigrasp::campaign::sample::check_sample_grasps(grasps, verdicts_only)?;
            if let (Some(o), Some(sc)) = (output.as_deref(), scenario.to_str()) {
                refuse_output_over_input(o, "--output", &[("SCENARIO", sc)])?;
            }
            let mut out = output.as_deref().map(Output::create).transpose()?;
            let to_stdout = output.as_deref() == Some("-");
            let progress = Progress::new(Some(grasps), "sample");
            let mut summary = trigrasp::campaign::sample::sample(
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
            if !no_expect {
                summary.expect = trigrasp::campaign::check_expect(&sc.expect, &summary);
                note_unchecked(&sc.expect, &SAMPLE_GATE_KEYS, "sample");
            }
            let text = report_text(&summary, |s| s.to_text(), json)?;
            if to_stdout {
                eprint!("{text}");
            } else {
                print_out(&text)?;
            }
            Ok(gate_outcome(
                summary.expect.as_ref(),
                &scenario.display().to_string(),
            ))
        }
        Command::Check {
            scenario,
            half_angle,
            csv,
            json,
            no_expect,
        } => {
            let (sc, _) = load_scenario(&scenario)?;
            let friction = friction_or(half_angle, sc.friction)?;
            let mut report =
                trigrasp::evaluate::check(&sc, friction, &scenario.display().to_string())?;
            if no_expect {
                report.expect = None;
            } else {
                note_unchecked(&sc.expect, &[], "check");
            }
            if json {
                print_out(&(serde_json::to_string_pretty(&report)? + "\n"))?;
            } else if csv {
                let mut w = csv::Writer::from_writer(Vec::new());
                w.write_record(trigrasp::evaluate::CheckReport::csv_columns())?;
                for row in report.csv_rows() {
                    w.write_record(&row)?;
                }
                print_out(&String::from_utf8(w.into_inner()?)?)?;
            } else {
                print_out(&report.to_text())?;
            }
            Ok(match &report.expect {
                Some(g) if !g.passed => {
                    eprintln!(
                        "error: the expected verdicts of {} failed (--no-expect turns them off)",
                        scenario.display()
                    );
                    Outcome::GateFailed
                }
                _ => Outcome::Ok,
            })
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
            let config = trigrasp::campaign::bench::BenchConfig {
                grasps,
                lp_grasps,
                ..trigrasp::campaign::bench::BenchConfig::default()
            };
            let report = trigrasp::campaign::bench::bench(&config);
            print_out(&report_text(&report, |r| r.to_text(), json)?)?;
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
            let mut out = examples
                .as_deref()
                .map(|e| Output::create_for(e, "--examples"))
                .transpose()?;
            let progress = Progress::new(Some(4 * grasps), "agree");
            let report = trigrasp::campaign::agree::agree(&config, &progress);
            progress.finish();
            if let Some(o) = out.as_mut() {
                write_examples(o, &report).context("writing the examples")?;
            }
            if let Some(o) = out {
                o.commit()?;
            }
            print_out(&report_text(&report, |r| r.to_text(), json)?)?;
            Ok(Outcome::Ok)
        }
        Command::Validate {
            scenario,
            grasps,
            wrenches,
            seed,
            half_angle,
            load_ratio,
            band,
            slide,
            convergence,
            no_expect,
            output,
            resume,
            force,
            drop_journal,
            shard,
            json,
        } => run_validate(
            scenario,
            grasps,
            (wrenches, half_angle),
            seed,
            load_ratio,
            band,
            slide,
            convergence,
            output,
            (resume, mode(resume, force)),
            shard.resolve()?,
            (json, no_expect, drop_journal),
        ),
        Command::Calibrate(args) => calibrate::run_calibrate(args),
        Command::Merge {
            dirs,
            output,
            force,
            keep_journal,
            no_expect,
            json,
        } => {
            let merged = trigrasp::output::merge(&dirs, &output, mode(false, force), keep_journal)?;
            match merged {
                trigrasp::output::Merged::Sample(mut s) => {
                    if no_expect {
                        s.expect = None;
                    }
                    print_out(&report_text(&s, |r| r.to_text(), json)?)?;
                    Ok(gate_outcome(s.expect.as_ref(), "the merged run"))
                }
                trigrasp::output::Merged::Sweep(r) => {
                    print_out(&report_text(&r, |r| r.to_text(), json)?)?;
                    Ok(Outcome::Ok)
                }
                trigrasp::output::Merged::Validate(mut s) => {
                    if no_expect {
                        s.expect = None;
                    }
                    print_out(&report_text(&s, |r| r.to_text(), json)?)?;
                    Ok(gate_outcome(s.expect.as_ref(), "the merged run"))
                }
            }
        }
        Command::Sweep {
            scenario,
            half_angles,
            mu,
            grasps,
            explicit,
            seed,
            sim,
            sim_grasps,
            wrenches,
            load_ratio,
            output,
            resume,
            force,
            drop_journal,
            shard,
            json,
        } => {
            let shard = shard.resolve()?;
            let half_angles = match (half_angles, mu) {
                (Some(spec), _) => {
                    let h = trigrasp::campaign::sweep::HalfAngles::parse(&spec)?;
                    warn_small_half_angle("--half-angles", h.values()[0]);
                    h
                }
                (None, Some(spec)) => trigrasp::campaign::sweep::HalfAngles::parse_mu(&spec)?,
                (None, None) => {
                    return Err(Error::Usage {
                        option: "--half-angles".into(),
                        problem: "give --half-angles or --mu".into(),
                    }
                    .into())
                }
            };
            let (sc, source) = load_scenario(&scenario)?;
            let grasps = if explicit {
                explicit_count(&sc, grasps)?
            } else {
                grasps.unwrap_or(sc.sampling.grasps)
            };
            let choice = shard;
            let shard = shard_of(&choice);
            refuse_dropped_shard_journal(drop_journal, shard)?;
            let sim = if sim {
                Some(trigrasp::campaign::sweep::SweepSim {
                    grasps: sim_grasps.unwrap_or(grasps).min(grasps),
                    wrenches: checked_wrenches(wrenches)?,
                    sim: sim_config(&sc, load_ratio)?,
                })
            } else {
                None
            };
            let config = trigrasp::campaign::sweep::SweepConfig {
                half_angles: half_angles.values().to_vec(),
                grasps,
                seed: seed.unwrap_or(sc.sampling.seed),
                explicit,
                sim,
                shard,
            };
            config.check()?;
            if config.sim.is_some() {
                trigrasp::sim::check_simulated_polygon(&sc.polygon)?;
            }
            let identity = trigrasp::campaign::sweep::sweep_identity(source.as_bytes(), &config);
            let stop = stop_on_signal();
            let mut out = trigrasp::campaign::sweep::SweepOutput::open(
                &output,
                &identity,
                source.as_bytes(),
                mode(resume, force),
            )?;
            record_command(&output, shard, mode(resume, force))?;
            if drop_journal {
                out.drop_journal_at_finish();
            }
            announce_shard(&choice, grasps);
            note_unchecked(&sc.expect, &[], "sweep");
            if !sc.grasps.is_empty() && !explicit {
                eprintln!(
                    "note: sweep runs random grasps (as sample draws them), with --sim too; \
                     the scenario's {} explicit [[grasps]] are not swept (--explicit sweeps \
                     them)",
                    sc.grasps.len()
                );
            }
            let angles = config.half_angles.len() as u64;
            let shard_grasps = config.shard.len(grasps);
            let sim_total = config
                .sim
                .as_ref()
                .map_or(0, |s| config.shard.len(s.grasps) * angles);
            let progress = Progress::new(Some(shard_grasps + sim_total), "sweep");
            let result = trigrasp::campaign::sweep::sweep_with(
                &sc,
                &config,
                Some(&mut out),
                &progress,
                &stop,
            );
            progress.finish();
            let report = match result {
                Err(Error::Interrupted { done, total }) => {
                    interrupted(done, total, resume, true);
                    return Ok(Outcome::Interrupted);
                }
                r => r?,
            };
            out.finish(&report, &trigrasp::picture::PlotConfig::default())?;
            print_out(&report_text(&report, |r| r.to_text(), json)?)?;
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
            regions,
        } => run_render(
            scenario,
            input,
            id,
            grasp,
            seed,
            (half_angle, regions),
            &output,
        ),
        Command::Regions {
            scenario,
            half_angle,
            json,
            output,
        } => run_regions(scenario, half_angle, json, output),
    }
}
