//! `trigrasp render`: one grasp drawn as the paper's figures draw it (SVG).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::ArgGroup;
use trigrasp::output::io::{open_input, Output};
use trigrasp::{Error, Setting};

use crate::args::FrictionArgs;
use crate::overrides::{friction_or, load_scenario};
use crate::Outcome;

/// `trigrasp render`'s flags.
#[derive(clap::Args)]
#[command(group(ArgGroup::new("source").required(true).args(["scenario", "input"])))]
pub(crate) struct RenderArgs {
    /// The scenario file (TOML).
    pub(crate) scenario: Option<PathBuf>,
    /// Or a grasp CSV in `analyze` input format (no object is drawn).
    #[arg(long, value_name = "FILE", conflicts_with = "grasp")]
    pub(crate) input: Option<String>,
    /// With --input: the id of the row to draw.
    #[arg(long, requires = "input")]
    pub(crate) id: Option<String>,
    /// The id of one of the scenario's [[grasps]], or a sample index N (grasp N of
    /// `sample`). Default: the first explicit grasp, else sample grasp 0.
    #[arg(long, value_name = "N|ID")]
    pub(crate) grasp: Option<String>,
    /// The seed of sampled grasps (default: the scenario's [sampling] seed).
    #[arg(long, conflicts_with = "input")]
    pub(crate) seed: Option<u64>,
    /// The friction: --half-angle DEG or --mu MU, overriding the scenario's (or the
    /// row's).
    #[command(flatten)]
    pub(crate) half_angle: FrictionArgs,
    /// The SVG file to write (atomically).
    #[arg(long, short, value_name = "FILE.svg")]
    pub(crate) output: String,
    /// Also draw the grasp's independent contact regions (as `regions` finds them)
    /// on its edges; the grasp must be force closure.
    #[arg(long, conflicts_with = "input")]
    pub(crate) regions: bool,
}

/// Draws the grasp (of a scenario, or a row of a grasp CSV) into `--output`.
pub(crate) fn run(a: RenderArgs) -> anyhow::Result<Outcome> {
    let RenderArgs {
        scenario,
        input,
        id,
        grasp,
        seed,
        half_angle,
        output,
        regions,
    } = a;
    let output = output.as_str();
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
                setting: Setting::Id,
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
                setting: Setting::Scenario,
                problem: "give a scenario file or --input".into(),
            }
            .into())
        }
    };
    let svg = trigrasp::picture::render_svg(&picture, &trigrasp::picture::RenderConfig::default())?;
    let inputs: Vec<(Setting, &str)> = [
        (Setting::Scenario, scenario_name.as_deref()),
        (Setting::Input, input_name.as_deref()),
    ]
    .into_iter()
    .filter_map(|(o, p)| p.map(|p| (o, p)))
    .collect();
    trigrasp::output::io::refuse_output_over_input(output, Setting::Output, &inputs)?;
    // render writes SVG only: a `.png` name would hold SVG text under a raster name.
    let svg_name = std::path::Path::new(output)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if output != "-" && !svg_name {
        return Err(Error::Usage {
            setting: Setting::Output,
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
