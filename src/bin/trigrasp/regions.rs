//! `trigrasp regions` and the intervals `render --regions` draws.

use std::path::PathBuf;

use nalgebra::Point2;
use trigrasp::{input::Scenario, Error};
use trigrasp_core::Grasp;

use crate::helpers::{friction_or, print_out, report_text};
use crate::Outcome;

/// The regions' intervals of one grasp as segments, or a usage error naming the grasp
/// when it has none.
pub(crate) fn intervals_of(
    sc: &Scenario,
    grasp: &Grasp,
    id: &str,
) -> anyhow::Result<Vec<(Point2<f64>, Point2<f64>)>> {
    let found =
        trigrasp::evaluate::grasp_regions(&sc.polygon, grasp).map_err(|e| Error::Usage {
            option: "--regions".into(),
            problem: format!("grasp {id}: {e}"),
        })?;
    let (edges, r) = found.ok_or_else(|| Error::Usage {
        option: "--regions".into(),
        problem: format!("grasp {id} is not force closure, so it has no independent regions"),
    })?;
    Ok(trigrasp::evaluate::edge_intervals(&sc.polygon, edges, &r)
        .iter()
        .map(|i| (Point2::from(i.from), Point2::from(i.to)))
        .collect())
}

/// `trigrasp regions SCENARIO [--half-angle DEG] [--json] [--output DIR]`.
pub(crate) fn run_regions(
    scenario: PathBuf,
    half_angle: crate::args::FrictionArgs,
    json: bool,
    output: Option<PathBuf>,
) -> anyhow::Result<Outcome> {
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
