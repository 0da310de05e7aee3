//! `trigrasp-fuzz TARGET [--minutes M | --iterations N] [--seed S]`: runs one target
//! (csv, scenario, polygon, analytic, or all) and reports what it found.
//!
//! ```text
//! cargo run --release -p trigrasp-fuzz -- analytic --minutes 10
//! ```
//!
//! Exit code 0 when nothing failed, 1 when something did (each failure is printed with
//! its iteration number: `--seed S --iterations` from there reproduces it), 2 for bad
//! usage.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use trigrasp_fuzz::{run_target, Finding, Target};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut targets = Vec::new();
    let mut minutes = None;
    let mut iterations = None;
    let mut seed = 1u64;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| -> Option<f64> {
            let v = it.next().and_then(|v| v.parse().ok());
            if v.is_none() {
                eprintln!("error: {name} needs a number");
            }
            v
        };
        match a.as_str() {
            "--minutes" => minutes = value("--minutes"),
            "--iterations" => iterations = value("--iterations").map(|v| v as u64),
            "--seed" => seed = value("--seed").map_or(1, |v| v as u64),
            "all" => targets.extend(Target::ALL),
            t => match Target::ALL.iter().find(|x| x.name() == t) {
                Some(x) => targets.push(*x),
                None => {
                    eprintln!(
                        "error: unknown target {t:?} (csv, scenario, polygon, analytic, all)"
                    );
                    return ExitCode::from(2);
                }
            },
        }
    }
    if targets.is_empty() {
        eprintln!("usage: trigrasp-fuzz TARGET [--minutes M | --iterations N] [--seed S]");
        return ExitCode::from(2);
    }
    std::panic::set_hook(Box::new(|_| {}));
    let mut failed = false;
    for t in targets {
        let budget = Duration::from_secs_f64(minutes.unwrap_or(1.0) * 60.0);
        let start = Instant::now();
        let (mut n, mut recorded, mut failures) = (0u64, 0u64, 0u64);
        let mut first_recorded = None;
        while iterations.map_or(start.elapsed() < budget, |max| n < max) {
            match run_target(t, seed, n) {
                Finding::None => {}
                Finding::Recorded(s) => {
                    recorded += 1;
                    first_recorded.get_or_insert((n, s));
                }
                Finding::Failure(s) => {
                    failures += 1;
                    if failures <= 20 {
                        println!("FAIL {} seed {seed} iteration {n}: {s}", t.name());
                    }
                }
            }
            n += 1;
        }
        println!(
            "{}: {n} inputs in {:.1} s, {failures} failures, {recorded} recorded paper/wrench disagreements",
            t.name(),
            start.elapsed().as_secs_f64()
        );
        if let Some((i, s)) = first_recorded {
            println!("  first recorded (iteration {i}): {s}");
        }
        failed |= failures > 0;
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
