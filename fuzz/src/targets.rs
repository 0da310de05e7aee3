//! The four targets, each one input at a time under `catch_unwind`.

use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::{analytic_case, polygon_case, Mutator};

/// A fuzz target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// The CSV reader of `analyze`.
    Csv,
    /// The TOML scenario reader.
    Scenario,
    /// Polygon validation.
    Polygon,
    /// Both force-closure tests and the measures.
    Analytic,
}

impl Target {
    /// All targets.
    pub const ALL: [Target; 4] = [
        Target::Csv,
        Target::Scenario,
        Target::Polygon,
        Target::Analytic,
    ];

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Target::Csv => "csv",
            Target::Scenario => "scenario",
            Target::Polygon => "polygon",
            Target::Analytic => "analytic",
        }
    }
}

/// What one input gave.
#[derive(Clone, Debug, PartialEq)]
pub enum Finding {
    /// Nothing wrong.
    None,
    /// Not a failure, but worth counting (paper and wrench verdicts differ).
    Recorded(String),
    /// A failure: a panic or a broken invariant.
    Failure(String),
}

const SCENARIOS: [&str; 5] = [
    include_str!("../../scenarios/paper-trapezoid.toml"),
    include_str!("../../scenarios/paper-fig8a.toml"),
    include_str!("../../scenarios/l-shape.toml"),
    include_str!("../../scenarios/hexagon.toml"),
    include_str!("../../scenarios/trapezoid-validate.toml"),
];

const CSV: &str =
    "id,x1,y1,nx1,ny1,x2,y2,nx2,ny2,x3,y3,nx3,ny3,half_angle_deg,ref_x,ref_y,torque_scale\n\
a,1.5,0,0,1,4.5,0,0,1,3,2.598076211353316,0,-1,10,3,1.1547,1\n\
b,1,0,0,1,2,0,0,1,3,0,0,1,10,,,\n\
\"c,1\",0.5,0,0.1,1,1,0.5,-1,0,0.5,1,0,-1,45,0,0,2\n";

/// Runs iteration `iteration` of `target` in a run with `seed`.
pub fn run_target(target: Target, seed: u64, iteration: u64) -> Finding {
    let mut m = Mutator::new(seed, iteration);
    let r = catch_unwind(AssertUnwindSafe(|| match target {
        Target::Csv => {
            let input = m.text(CSV.as_bytes(), &[CSV.as_bytes()]);
            let progress = trigrasp::output::Progress::new(None, "fuzz");
            let mut out = Vec::new();
            let _ = trigrasp::evaluate::analyze(&input[..], "<fuzz>", &mut out, &progress);
            Ok(None)
        }
        Target::Scenario => {
            let seeds: Vec<&[u8]> = SCENARIOS.iter().map(|s| s.as_bytes()).collect();
            let pick = m.below(seeds.len());
            let input = m.text(seeds[pick], &seeds);
            if let Ok(text) = std::str::from_utf8(&input) {
                let _ = trigrasp::input::Scenario::parse(text, "<fuzz>");
            }
            Ok(None)
        }
        Target::Polygon => polygon_case(&mut m).map(|()| None),
        Target::Analytic => analytic_case(&mut m),
    }));
    match r {
        Ok(Ok(None)) => Finding::None,
        Ok(Ok(Some(s))) => Finding::Recorded(s),
        Ok(Err(s)) => Finding::Failure(s),
        Err(p) => {
            let msg = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Finding::Failure(format!("panic: {msg}"))
        }
    }
}
