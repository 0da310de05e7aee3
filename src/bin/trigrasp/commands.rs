//! The commands whose bodies do not fit in the dispatch: sharded `sample`, `validate`,
//! `agree`'s examples and `render`.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use trigrasp::output::io::{open_input, Output};
use trigrasp::{output::Progress, Error};

use crate::helpers::*;
use crate::Outcome;

/// `sample --shard K/N --output DIR`: the directory form (grasps.csv, summary.json, the
/// run manifest), written atomically. The [expect] gate is checked only for the whole
/// run (`--shard 0/1`); `merge` checks it for a sharded one.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_sample_dir(
    scenario: PathBuf,
    grasps: Option<u64>,
    seed: Option<u64>,
    half_angle: crate::args::FrictionArgs,
    output: Option<String>,
    (json, no_expect): (bool, bool),
    verdicts_only: bool,
    shard: trigrasp::output::ShardChoice,
    mode: trigrasp::output::journal::Mode,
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
    let (sc, source) = load_scenario(&scenario)?;
    let friction = friction_or(half_angle, sc.friction)?;
    note_grasps_beside_explicit("sample", grasps, &sc);
    let grasps = checked_grasps(grasps.unwrap_or(sc.sampling.grasps))?;
    let seed = seed.unwrap_or(sc.sampling.seed);
    let choice = Some(shard);
    let shard = shard_of(&choice);
    trigrasp::campaign::sample::check_sample_grasps(shard.len(grasps), verdicts_only)?;
    let identity = trigrasp::campaign::sample::sample_identity(
        source.as_bytes(),
        grasps,
        seed,
        friction.half_angle_deg(),
        verdicts_only,
        shard,
    );
    let out = trigrasp::output::OutputDir::create(&dir, "sample", mode)?;
    announce_shard(&choice, grasps);
    let csv_path = out.path(trigrasp::campaign::sample::SAMPLE_CSV);
    let mut file = std::io::BufWriter::new(
        std::fs::File::create(&csv_path).with_context(|| format!("creating {}", dir.display()))?,
    );
    let progress = Progress::new(Some(shard.len(grasps)), "sample");
    let mut summary = trigrasp::campaign::sample::sample_shard(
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
    if shard.is_whole() && !no_expect {
        summary.expect = trigrasp::campaign::check_expect(&sc.expect, &summary);
        note_unchecked(&sc.expect, &SAMPLE_GATE_KEYS, "sample");
    }
    let staging = out.path("");
    trigrasp::campaign::sample::finish_sample_dir(
        &staging,
        &identity,
        source.as_bytes(),
        &summary,
        shard.len(grasps),
    )?;
    record_command(&staging, shard, mode)?;
    out.commit(&[
        trigrasp::campaign::sample::SAMPLE_CSV,
        trigrasp::campaign::sample::SAMPLE_SUMMARY,
        trigrasp::output::journal::JOURNAL_DIR,
    ])?;
    print_out(&report_text(&summary, |r| r.to_text(), json)?)?;
    Ok(gate_outcome(
        summary.expect.as_ref(),
        &scenario.display().to_string(),
    ))
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn run_validate(
    scenario: PathBuf,
    grasps: Option<u64>,
    (wrenches, friction): (usize, crate::args::FrictionArgs),
    seed: Option<u64>,
    load_ratio: Option<f64>,
    band: f64,
    slide: f64,
    convergence: bool,
    output: Option<PathBuf>,
    (resume, mode): (bool, trigrasp::output::journal::Mode),
    shard: Option<trigrasp::output::ShardChoice>,
    (json, no_expect, drop_journal): (bool, bool, bool),
) -> anyhow::Result<Outcome> {
    let (mut sc, source) = load_scenario(&scenario)?;
    sc.friction = friction_or(friction, sc.friction)?;
    if friction.given() && shard.as_ref().is_some_and(|c| !c.shard.is_whole()) {
        return Err(Error::Usage {
            option: if friction.mu.is_some() {
                "--mu"
            } else {
                "--half-angle"
            }
            .into(),
            problem: "not with a shard: merge takes the friction from the scenario file; \
                      put it in the scenario's [friction] instead"
                .into(),
        }
        .into());
    }
    let sim = sim_config(&sc, load_ratio)?;
    trigrasp::sim::check_simulated_polygon(&sc.polygon)?;
    if !(0.0..1.0).contains(&band) {
        return Err(Error::Usage {
            option: "--band".into(),
            problem: format!("must be in [0, 1), got {band}"),
        }
        .into());
    }
    if !(0.0..=0.1).contains(&slide) {
        return Err(Error::Usage {
            option: "--slide".into(),
            problem: format!("must be in [0, 0.1] (of the object's size), got {slide}"),
        }
        .into());
    }
    let wrenches = checked_wrenches(wrenches)?;
    note_grasps_beside_explicit("validate", grasps, &sc);
    let default_grasps = if sc.grasps.is_empty() {
        sc.sampling.grasps
    } else {
        sc.grasps.len() as u64
    };
    let choice = shard;
    let shard = shard_of(&choice);
    refuse_dropped_shard_journal(drop_journal, shard)?;
    let config = trigrasp::campaign::validate::ValidateConfig {
        grasps: checked_grasps(grasps.unwrap_or(default_grasps))?,
        wrenches,
        seed: seed.unwrap_or(sc.sampling.seed),
        sim,
        band,
        slide,
        shard,
    };
    let mut identity = trigrasp::campaign::validate::validate_identity(source.as_bytes(), &config);
    if friction.given() {
        // The override is a parameter of the run: a resume with another one is refused.
        identity.params["half_angle_deg_override"] = sc.friction.half_angle_deg().into();
    }
    // From here on a signal commits what is done and stops (nothing is lost by waiting
    // for the output to open).
    let stop = stop_on_signal();
    let mut out = output
        .as_deref()
        .map(|dir| {
            trigrasp::campaign::validate::ValidateOutput::open(
                dir,
                &identity,
                source.as_bytes(),
                mode,
            )
        })
        .transpose()?;
    if let (Some(o), true) = (out.as_mut(), drop_journal) {
        o.drop_journal_at_finish();
    }
    if let Some(dir) = output.as_deref() {
        record_command(dir, shard, mode)?;
    }
    announce_shard(
        &choice,
        trigrasp::campaign::validate::validate_total(&sc, &config),
    );
    let total = config
        .shard
        .len(trigrasp::campaign::validate::validate_total(&sc, &config));
    let progress = Progress::new(Some(total), "validate");
    let result =
        trigrasp::campaign::validate::validate(&sc, &config, out.as_mut(), &progress, &stop);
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
    if convergence {
        summary.convergence = Some(trigrasp::campaign::validate::convergence(&sc, &config));
    }
    // A shard of several is part of the run: its gate is checked by `merge`.
    if shard.is_whole() && !no_expect {
        summary.expect = trigrasp::campaign::validate::check_validate_expect(&sc.expect, &summary);
        note_unchecked(&sc.expect, &VALIDATE_GATE_KEYS, "validate");
    }
    print_out(&report_text(&summary, |r| r.to_text(), json)?)?;
    Ok(gate_outcome(
        summary.expect.as_ref(),
        &scenario.display().to_string(),
    ))
}

pub(crate) fn write_examples(
    out: &mut Output,
    report: &trigrasp::campaign::agree::AgreeReport,
) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    // The verdicts do not depend on a torque frame; the default one is written so that
    // the file, like every grasp CSV trigrasp writes, states it.
    let mut header = trigrasp::input::framed_grasp_columns();
    header.extend(["family", "paper", "wrench", "wrench_margin"]);
    let frame = trigrasp::input::frame_fields(&trigrasp_core::TorqueFrame::default());
    w.write_record(&header)?;
    for f in &report.families {
        for e in &f.examples {
            let mut row = vec![format!("{}-{}", f.family.name(), e.index)];
            row.extend(trigrasp::input::grasp_fields(&e.grasp));
            row.extend(frame.iter().cloned());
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
pub(crate) fn run_render(
    scenario: Option<PathBuf>,
    input: Option<String>,
    id: Option<String>,
    grasp: Option<String>,
    seed: Option<u64>,
    (half_angle, regions): (crate::args::FrictionArgs, bool),
    output: &str,
) -> anyhow::Result<Outcome> {
    let scenario_name = scenario
        .as_ref()
        .and_then(|p| p.to_str())
        .map(str::to_string);
    let input_name = input.clone();
    let (picture, title) = match (scenario, input) {
        (Some(path), _) => {
            let (sc, _) = load_scenario(&path)?;
            let friction = friction_or(half_angle, sc.friction)?;
            let seed = seed.unwrap_or(sc.sampling.seed);
            let (id, g) =
                trigrasp::picture::grasp_from_scenario(&sc, grasp.as_deref(), seed, friction)?;
            let title = format!("{}, grasp {id}", sc.name);
            let picture =
                trigrasp::picture::GraspPicture::new(&title, &g, Some(&sc.polygon), &sc.torque);
            let picture = if regions {
                picture.with_intervals(crate::regions::intervals_of(&sc, &g, &id)?)
            } else {
                picture
            };
            (picture, title)
        }
        (None, Some(file)) => {
            let id = id.ok_or_else(|| Error::Usage {
                option: "--id".into(),
                problem: "--input needs the --id of the row to draw".into(),
            })?;
            let (reader, label) = open_input(&file)?;
            let row = trigrasp::picture::grasp_from_csv(reader, &label, &id)?;
            let friction = friction_or(half_angle, row.grasp.friction)?;
            let title = format!("{label}, row {id}");
            let g = row.grasp.with_friction(friction);
            (
                trigrasp::picture::GraspPicture::new(&title, &g, None, &row.torque),
                title,
            )
        }
        (None, None) => {
            return Err(Error::Usage {
                option: "SCENARIO".into(),
                problem: "give a scenario file or --input".into(),
            }
            .into())
        }
    };
    let svg = trigrasp::picture::render_svg(&picture, &trigrasp::picture::RenderConfig::default())?;
    let inputs: Vec<(&str, &str)> = [
        ("SCENARIO", scenario_name.as_deref()),
        ("--input", input_name.as_deref()),
    ]
    .into_iter()
    .filter_map(|(o, p)| p.map(|p| (o, p)))
    .collect();
    trigrasp::output::io::refuse_output_over_input(output, "--output", &inputs)?;
    // render writes SVG only: a `.png` name would hold SVG text under a raster name.
    let svg_name = std::path::Path::new(output)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if output != "-" && !svg_name {
        return Err(Error::Usage {
            option: "--output".into(),
            problem: format!("{output}: render writes SVG only; give a name ending in .svg (or - for standard output)"),
        }
        .into());
    }
    let mut out = Output::create(output)?;
    out.write_all(svg.as_bytes())
        .with_context(|| format!("writing {output}"))?;
    out.commit()?;
    if output != "-" {
        eprintln!("wrote {output} ({title})");
    }
    Ok(Outcome::Ok)
}
