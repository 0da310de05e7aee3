//! Which grasp to draw: one of a scenario's, or one row of a grasp CSV.

use std::io::Read;

use trigrasp_core::{Friction, Grasp};

use crate::input::bounded::{record_error, record_line};
use crate::input::csvrow::GraspCsv;
use crate::{grasps::random_grasp, input::GraspRow, input::Scenario, Error, Setting};

/// A scenario's grasp: the explicit grasp with id `which`; else, when `which` is a
/// number N, grasp N of the scenario's random sample (what `sample` writes with id N,
/// from `seed`); with no `which`, the first explicit grasp, else sample grasp 0. Returns
/// the id and the grasp with `friction`.
///
/// ```
/// let sc = trigrasp::input::Scenario::load(std::path::Path::new("scenarios/paper-fig8a.toml"))?;
/// let (id, _) = trigrasp::picture::grasp_from_scenario(&sc, None, 1, sc.friction)?;
/// assert_eq!(id, "fig8a");
/// let (id, _) = trigrasp::picture::grasp_from_scenario(&sc, Some("17"), 1, sc.friction)?;
/// assert_eq!(id, "17");
/// assert!(trigrasp::picture::grasp_from_scenario(&sc, Some("nope"), 1, sc.friction).is_err());
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn grasp_from_scenario(
    scenario: &Scenario,
    which: Option<&str>,
    seed: u64,
    friction: Friction,
) -> Result<(String, Grasp), Error> {
    let explicit =
        |g: &crate::input::ExplicitGrasp| (g.id.clone(), Grasp::new(g.contacts, friction));
    let sampled = |n: u64| {
        (
            n.to_string(),
            random_grasp(&scenario.polygon, friction, seed, n),
        )
    };
    match which {
        None => Ok(scenario.grasps.first().map_or_else(|| sampled(0), explicit)),
        Some(w) => {
            if let Some(g) = scenario.grasps.iter().find(|g| g.id == w) {
                return Ok(explicit(g));
            }
            w.parse::<u64>().map(sampled).map_err(|_| Error::Usage {
                setting: Setting::Grasp,
                problem: format!(
                    "{w:?} is neither the id of one of the scenario's [[grasps]] nor a sample index"
                ),
            })
        }
    }
}

/// The row with id `id` of a grasp CSV in `analyze`'s input format (only that row is
/// parsed; the file is read until it is found).
///
/// ```
/// let csv = "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg\n\
///            a,1.5,0,0,1,4.5,0,0,1,3,2.598,0,-1,10\n";
/// let row = trigrasp::picture::grasp_from_csv(csv.as_bytes(), "in.csv", "a")?;
/// assert_eq!(row.grasp.contacts[2].normal.y, -1.0);
/// assert!(trigrasp::picture::grasp_from_csv(csv.as_bytes(), "in.csv", "b").is_err());
/// # Ok::<(), trigrasp::Error>(())
/// ```
pub fn grasp_from_csv(input: impl Read, file: &str, id: &str) -> Result<GraspRow, Error> {
    let GraspCsv {
        mut reader,
        header,
        columns,
    } = GraspCsv::open(input, file)?;
    let id_column = header.iter().position(|h| h.trim() == "id").unwrap_or(0);
    let mut record = csv::StringRecord::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(record_error(file, &e, &mut reader, 0)),
        }
        if record.get(id_column).map(str::trim) == Some(id) {
            let line = record.position().map_or(0, |p| record_line(&mut reader, p));
            return columns.parse(&record, file, line);
        }
    }
    Err(Error::Usage {
        setting: Setting::Id,
        problem: format!("{file} has no row with id {id:?}"),
    })
}

#[cfg(test)]
mod tests {
    use super::grasp_from_csv;

    /// The chosen row's errors name its line as an editor shows it, in a CRLF file with
    /// a blank line (the CSV parser's own position is one line early there).
    #[test]
    fn a_bad_row_is_named_by_its_line_in_a_crlf_file() {
        let header = "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg";
        let row = "1.5,0,0,1,4.5,0,0,1,3,2.598,0,-1,abc";
        for end in ["\n", "\r\n", "\r"] {
            let csv = format!("{header}{end}a,{row}{end}{end}b,{row}{end}");
            let e = grasp_from_csv(csv.as_bytes(), "in.csv", "b").unwrap_err();
            assert!(e.to_string().starts_with("in.csv:4: "), "{end:?}: {e}");
            let e = grasp_from_csv(csv.as_bytes(), "in.csv", "a").unwrap_err();
            assert!(e.to_string().starts_with("in.csv:2: "), "{end:?}: {e}");
        }
    }
}
