//! The output directory of `validate`: `grasps.csv`, `trials.csv` and
//! `disagreements/*.toml`, all appearing at once when the run finishes.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use super::{GraspRecord, ValidateConfig};
use crate::{Error, OutputDir, Scenario};

/// Writes the output directory: everything goes to a temporary directory beside the
/// target ([`OutputDir`]), moved into place by [`ValidateOutput::commit`]; dropped
/// without a commit, it leaves nothing behind.
pub struct ValidateOutput {
    dir: OutputDir,
    grasps: csv::Writer<BufWriter<File>>,
    trials: csv::Writer<BufWriter<File>>,
    disagreements: u64,
}

impl ValidateOutput {
    /// Opens the output directory `dir` (created if absent; an existing one keeps its
    /// other files, and its `grasps.csv`, `trials.csv` and `disagreements/` are
    /// replaced at commit).
    pub fn create(dir: &Path) -> Result<Self, Error> {
        let dir = OutputDir::create(dir, "validate")?;
        let open = |name: &str| -> Result<csv::Writer<BufWriter<File>>, Error> {
            let p = dir.path(name);
            let f = File::create(&p).map_err(|e| Error::io(dir.target().join(name), e))?;
            Ok(csv::Writer::from_writer(BufWriter::with_capacity(
                1 << 16,
                f,
            )))
        };
        let mut out = Self {
            grasps: open("grasps.csv")?,
            trials: open("trials.csv")?,
            dir,
            disagreements: 0,
        };
        let header = super::grasp_csv_columns();
        out.grasps
            .write_record(&header)
            .map_err(|e| Error::io(out.dir.target(), e.into()))?;
        out.trials
            .write_record(super::TRIAL_COLUMNS)
            .map_err(|e| Error::io(out.dir.target(), e.into()))?;
        out.dir.create_dir("disagreements")?;
        Ok(out)
    }

    pub(super) fn grasp_row(&mut self, row: &[String]) -> Result<(), Error> {
        self.grasps
            .write_record(row)
            .map_err(|e| Error::io(self.dir.target().join("grasps.csv"), e.into()))
    }

    pub(super) fn trial_row(&mut self, row: &[String]) -> Result<(), Error> {
        self.trials
            .write_record(row)
            .map_err(|e| Error::io(self.dir.target().join("trials.csv"), e.into()))
    }

    /// Writes the replayable scenario of a disagreeing grasp and, beside it, its picture
    /// (`NNNNNN-id.toml` and `NNNNNN-id.svg`).
    pub(super) fn add_disagreement(
        &mut self,
        r: &GraspRecord,
        scenario: &Scenario,
        config: &ValidateConfig,
    ) -> Result<(), Error> {
        let name = disagreement_file_name(self.disagreements, &r.id);
        let toml = format!("disagreements/{name}");
        self.dir
            .write(&toml, disagreement_scenario(r, scenario, config).as_bytes())?;
        let svg = format!("disagreements/{}", name.replace(".toml", ".svg"));
        let picture = disagreement_picture(r, scenario)?;
        self.dir.write(&svg, picture.as_bytes())?;
        self.disagreements += 1;
        Ok(())
    }

    /// How many disagreement files were written.
    pub fn disagreement_count(&self) -> u64 {
        self.disagreements
    }

    /// Flushes everything and moves it into the target directory.
    pub fn commit(self) -> Result<(), Error> {
        let Self {
            dir,
            grasps,
            trials,
            ..
        } = self;
        for w in [grasps, trials] {
            let f = w
                .into_inner()
                .map_err(|e| Error::io(dir.target(), std::io::Error::other(e.to_string())))?
                .into_inner()
                .map_err(|e| Error::io(dir.target(), e.into_error()))?;
            f.sync_all().map_err(|e| Error::io(dir.target(), e))?;
        }
        dir.commit(&["grasps.csv", "trials.csv", "disagreements"])
    }
}

/// The picture of a disagreeing grasp, as `trigrasp render` draws it.
fn disagreement_picture(r: &GraspRecord, scenario: &Scenario) -> Result<String, Error> {
    let title = format!(
        "{}, grasp {}: {} disagree with the simulation ({})",
        scenario.name,
        r.id,
        r.disagreement(),
        r.outcome().as_str()
    );
    let picture =
        crate::GraspPicture::new(&title, &r.grasp, Some(&scenario.polygon), &scenario.torque);
    crate::render_svg(&picture, &crate::RenderConfig::default())
}

/// The file name of the `n`-th disagreement: `NNNNNN-<id>.toml`, the id reduced to
/// `[A-Za-z0-9_-]` (anything else becomes `_`) and at most 64 characters, so that the
/// file always stays inside `disagreements/` and names never collide.
///
/// ```
/// assert_eq!(trigrasp::disagreement_file_name(3, "../etc/passwd"), "000003-___etc_passwd.toml");
/// ```
pub fn disagreement_file_name(n: u64, id: &str) -> String {
    let clean: String = id
        .chars()
        .take(64)
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{n:06}-{clean}.toml")
}

/// A replayable scenario for one disagreeing grasp: the object, friction, seed, the
/// physics and the grasp itself, headed by comments saying what disagreed and how to
/// replay it (`trigrasp validate FILE --wrenches K` gives the same wrenches: they depend
/// on the seed and the grasp id only).
pub fn disagreement_scenario(
    r: &GraspRecord,
    scenario: &Scenario,
    config: &ValidateConfig,
) -> String {
    let mut s = String::new();
    s += &format!(
        "# Disagreement found by `trigrasp validate` on scenario {:?}, grasp {:?}.\n",
        scenario.name, r.id
    );
    s += &format!(
        "# paper: {}, wrench: {}, margin {}; simulation: {}; disagreeing: {}.\n",
        r.evaluation.paper,
        r.evaluation.wrench,
        r.margin,
        r.outcome().as_str(),
        r.disagreement()
    );
    for (k, (w, (o, m))) in r.wrenches.iter().zip(&r.sim.trials).enumerate() {
        if w.resistible != o.held() {
            s += &format!(
                "# trial {k} ({}): direction ({}, {}, {}) predicted {} but {} (displacement {}, rotation {}).\n",
                w.kind.as_str(),
                w.dir.x,
                w.dir.y,
                w.dir.z,
                if w.resistible { "resistible" } else { "unresistible" },
                o.as_str(),
                m.displacement,
                m.rotation
            );
        }
    }
    s += &format!(
        "# Replay: trigrasp validate THIS_FILE --wrenches {}\n",
        config.wrenches
    );
    s += &format!(
        "name = {}\n",
        toml_str(&format!("{}-{}", scenario.name, r.id))
    );
    s += "\n[object]\nvertices = [";
    let v: Vec<String> = scenario
        .polygon
        .vertices()
        .iter()
        .map(|p| format!("[{:?}, {:?}]", p.x, p.y))
        .collect();
    s += &v.join(", ");
    s += "]\n\n[friction]\n";
    s += &format!(
        "half_angle_deg = {:?}\n",
        scenario.friction.half_angle_deg()
    );
    s += &format!("\n[sampling]\nseed = {}\n", config.seed);
    s += "\n[simulation]\n";
    s += &toml::to_string(&config.sim).unwrap_or_default();
    s += "\n[[grasps]]\n";
    s += &format!("id = {}\n", toml_str(&r.id));
    let c: Vec<String> = r
        .grasp
        .contacts
        .iter()
        .map(|c| format!("[{:?}, {:?}]", c.point.x, c.point.y))
        .collect();
    s += &format!("contacts = [{}]\n", c.join(", "));
    s
}

/// A TOML basic string.
fn toml_str(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out += "\\\"",
            '\\' => out += "\\\\",
            c if c.is_control() => out += &format!("\\u{:04X}", c as u32),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
