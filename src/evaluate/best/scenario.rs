//! The best grasp as a scenario file (`best --scenario-out`): the scenario's object,
//! friction, torque frame, seed and physics with the best grasp as its only `[[grasps]]`,
//! so that `calibrate`, `validate` or `check` run it.

use super::BestReport;
use crate::input::Scenario;

impl BestReport {
    /// The scenario file of the best grasp: `scenario`'s object, `[measures]` frame,
    /// `[sampling]` seed and `[simulation]` with the report's friction and the grasp as
    /// `[[grasps]]` with id `best-<objective>`; `None` when no grasp was found. Its
    /// `[expect]` gates are not copied (they were written for other grasps).
    ///
    /// ```
    /// let sc = trigrasp::input::Scenario::load(std::path::Path::new("scenarios/paper-trapezoid.toml"))?;
    /// let config = trigrasp::evaluate::BestConfig { grid: 3, starts: 1, ..Default::default() };
    /// let r = trigrasp::evaluate::best(&sc, sc.friction, &config, &trigrasp::output::Progress::hidden())?;
    /// let text = r.scenario_toml(&sc).unwrap();
    /// let back = trigrasp::input::Scenario::parse(&text, "best.toml")?;
    /// assert_eq!(back.grasps[0].id, "best-epsilon");
    /// assert_eq!(back.polygon.vertices(), sc.polygon.vertices());
    /// let g = r.grasp.unwrap();
    /// assert_eq!(back.grasps[0].contacts.map(|c| [c.point.x, c.point.y]), g.contacts);
    /// # Ok::<(), trigrasp::Error>(())
    /// ```
    pub fn scenario_toml(&self, scenario: &Scenario) -> Option<String> {
        let g = self.grasp.as_ref()?;
        let string = |s: &str| toml::Value::String(s.to_string()).to_string();
        let point = |p: [f64; 2]| format!("[{:?}, {:?}]", p[0], p[1]);
        let vertices: Vec<String> = scenario
            .polygon
            .vertices()
            .iter()
            .map(|v| point([v.x, v.y]))
            .collect();
        let id = format!("best-{}", self.objective.name());
        let torque = &scenario.torque;
        let mut s = format!(
            "# The {} grasp of scenario {:?} found by `trigrasp best --objective {}` at {}°.\n",
            self.objective.name(),
            scenario.name,
            self.objective.name(),
            self.half_angle_deg
        );
        s += &format!("name = {}\n", string(&format!("{}-{id}", scenario.name)));
        s += &format!("\n[object]\nvertices = [{}]\n", vertices.join(", "));
        s += &format!("\n[friction]\nhalf_angle_deg = {:?}\n", self.half_angle_deg);
        s += &format!(
            "\n[measures]\ntorque_reference = {}\ntorque_scale = {:?}\n",
            point([torque.reference.x, torque.reference.y]),
            torque.scale
        );
        s += &format!("\n[sampling]\nseed = {}\n", scenario.sampling.seed);
        s += "\n[simulation]\n";
        s += &toml::to_string(&scenario.simulation).unwrap_or_default();
        s += &format!("\n[[grasps]]\nid = {}\n", string(&id));
        let contacts: Vec<String> = g.contacts.iter().map(|&c| point(c)).collect();
        s += &format!("contacts = [{}]\n", contacts.join(", "));
        Some(s)
    }
}
