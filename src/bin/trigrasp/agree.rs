//! `trigrasp agree`: the agreement study, and the disagreeing grasps it keeps.

use anyhow::Context;
use trigrasp::campaign::agree::{agree, AgreeConfig, AgreeReport};
use trigrasp::grasps::Family;
use trigrasp::output::io::Output;
use trigrasp::output::Progress;
use trigrasp::{Error, Setting};
use trigrasp_core::Friction;

use crate::print::{print_out, report_text};
use crate::Outcome;

/// `trigrasp agree`'s flags.
#[derive(clap::Args)]
pub(crate) struct AgreeArgs {
    /// Grasps per family.
    #[arg(long, default_value_t = AgreeConfig::default().grasps)]
    pub(crate) grasps: u64,
    /// The seed.
    #[arg(long, default_value_t = AgreeConfig::default().seed)]
    pub(crate) seed: u64,
    /// Smallest half-angle drawn, degrees (the lattice families take 10, 30, 45 or 60
    /// within [min, max], or min when none lies there).
    #[arg(long, default_value_t = AgreeConfig::default().min_half_angle_deg)]
    pub(crate) min_half_angle: f64,
    /// Largest half-angle drawn, degrees.
    #[arg(long, default_value_t = AgreeConfig::default().max_half_angle_deg)]
    pub(crate) max_half_angle: f64,
    /// Write the kept disagreeing grasps to this CSV, in `analyze` input format.
    #[arg(long, value_name = "FILE")]
    pub(crate) examples: Option<String>,
    /// How many disagreeing grasps to keep per family and kind (lowest indices).
    #[arg(long, default_value_t = AgreeConfig::default().examples)]
    pub(crate) keep: usize,
    /// Print the report as one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Runs the study, writes the kept examples (`--examples`) and prints the report.
pub(crate) fn run(a: AgreeArgs) -> anyhow::Result<Outcome> {
    let AgreeArgs {
        grasps,
        seed,
        min_half_angle,
        max_half_angle,
        examples,
        keep,
        json,
    } = a;
    for (setting, d) in [
        (Setting::MinHalfAngle, min_half_angle),
        (Setting::MaxHalfAngle, max_half_angle),
    ] {
        Friction::from_half_angle_deg(d).map_err(|e| Error::Usage {
            setting,
            problem: e.to_string(),
        })?;
    }
    if min_half_angle >= max_half_angle {
        return Err(Error::Usage {
            setting: Setting::MinHalfAngle,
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
        .map(|e| Output::create_for(e, Setting::Examples))
        .transpose()?;
    let progress = Progress::new(Some(Family::ALL.len() as u64 * grasps), "agree");
    let report = agree(&config, &progress);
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

/// The kept disagreeing grasps as a grasp CSV (`analyze`'s input columns with the torque
/// frame), with their family and both verdicts.
fn write_examples(out: &mut Output, report: &AgreeReport) -> anyhow::Result<()> {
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
