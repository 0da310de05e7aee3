//! `trigrasp regions` and the intervals `render --regions` draws.

use std::path::PathBuf;

use nalgebra::Point2;
use trigrasp::{input::Scenario, Error, Setting};
use trigrasp_core::Grasp;

use crate::args::FrictionArgs;
use crate::overrides::friction_or;
use crate::print::{print_out, report_text};
use crate::Outcome;

/// `trigrasp regions`'s flags.
#[derive(clap::Args)]
pub(crate) struct RegionsArgs {
    /// The scenario file (TOML); it must have [[grasps]].
    pub(crate) scenario: PathBuf,
    /// The friction: --half-angle DEG or --mu MU, overriding the scenario's.
    #[command(flatten)]
    pub(crate) half_angle: FrictionArgs,
    /// Print one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
    /// Write DIR/regions.json and one picture per grasp, DIR/<id>.svg (atomically).
    #[arg(long, short, value_name = "DIR")]
    pub(crate) output: Option<PathBuf>,
}

/// The regions' intervals of one grasp as segments, or a usage error naming the grasp
/// when it has none.
pub(crate) fn intervals_of(
    sc: &Scenario,
    grasp: &Grasp,
    id: &str,
) -> anyhow::Result<Vec<(Point2<f64>, Point2<f64>)>> {
    let found =
        trigrasp::evaluate::grasp_regions(&sc.polygon, grasp).map_err(|e| Error::Usage {
            setting: Setting::Regions,
            problem: format!("grasp {id}: {e}"),
        })?;
    let (edges, r) = found.ok_or_else(|| Error::Usage {
        setting: Setting::Regions,
        problem: format!("grasp {id} is not force closure, so it has no independent regions"),
    })?;
    Ok(trigrasp::evaluate::edge_intervals(&sc.polygon, edges, &r)
        .iter()
        .map(|i| (Point2::from(i.from), Point2::from(i.to)))
        .collect())
}

/// Finds the regions, writes `--output DIR` (regions.json, one picture per grasp) and
/// prints the report.
pub(crate) fn run(a: RegionsArgs) -> anyhow::Result<Outcome> {
    let RegionsArgs {
        scenario,
        half_angle,
        json,
        output,
    } = a;
    let sc = Scenario::load(&scenario)?;
    let friction = friction_or(half_angle, sc.friction)?;
    let file = scenario.display().to_string();
    let report = trigrasp::evaluate::regions(&sc, friction, &file)?;
    if let Some(dir) = output {
        // Like a file output, a regions directory is replaced as `>` would (another
        // command's run there is still refused).
        let out = trigrasp::output::OutputDir::create(
            &dir,
            "regions",
            trigrasp::output::journal::Mode::Force,
        )?;
        let mut names = vec!["regions.json".to_string()];
        out.write(
            "regions.json",
            (serde_json::to_string_pretty(&report)? + "\n").as_bytes(),
        )?;
        for (g, explicit) in report.grasps.iter().zip(&sc.grasps) {
            if g.regions.is_empty() {
                continue;
            }
            let grasp = Grasp::new(explicit.contacts, friction);
            let title = format!("{}, grasp {} with its independent regions", sc.name, g.id);
            let picture =
                trigrasp::picture::GraspPicture::new(&title, &grasp, Some(&sc.polygon), &sc.torque)
                    .with_intervals(
                        g.regions
                            .iter()
                            .map(|i| (Point2::from(i.from), Point2::from(i.to)))
                            .collect(),
                    );
            let svg = trigrasp::picture::render_svg(
                &picture,
                &trigrasp::picture::RenderConfig::default(),
            )?;
            let name = format!("{}.svg", file_safe(&g.id));
            out.write(&name, svg.as_bytes())?;
            names.push(name);
        }
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        out.commit(&names)?;
    }
    print_out(&report_text(&report, |r| r.to_text(), json)?)?;
    Ok(Outcome::Ok)
}

/// A grasp id as a file name: anything but letters, digits, `-` and `_` becomes `_`.
fn file_safe(id: &str) -> String {
    id.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}
