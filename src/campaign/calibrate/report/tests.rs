//! The summary's counts against the documented definitions, on pairs whose ratios sit on
//! either side of each threshold.

use super::*;

fn summary_of(pairs: Vec<PairEntry>) -> CalibrateSummary {
    let text = include_str!("../../../../scenarios/paper-trapezoid.toml");
    let scenario = Scenario::parse(text, "paper-trapezoid.toml").unwrap();
    let config = CalibrateConfig {
        grasps: 1,
        directions: pairs.len(),
        seed: 1,
        sim: SimConfig::default(),
    };
    let mut s = CalibrateSummary::new(&scenario, &config, 400.0, 1);
    s.add(GraspEntry {
        id: "g".to_string(),
        status: SettleStatus::Settled,
        pairs,
    });
    s.finish(1.0, 0);
    s
}

fn pair(flag: PairFlag, breaking_load: Option<f64>) -> PairEntry {
    PairEntry {
        flag,
        capacity: 1.0,
        breaking_load,
        trials: 1,
    }
}

#[test]
fn below_and_above_the_capacity_are_strict_at_nine_and_eleven_tenths() {
    // Ratios (capacity 1): two below 0.9, one at it, two between, one at 1.1, two above
    // (one of them capped); a pair without a capacity is not counted.
    let ok = |b: f64| pair(PairFlag::Ok, Some(b));
    let s = summary_of(vec![
        ok(0.5),
        ok(0.8999999),
        ok(0.9),
        ok(0.95),
        ok(1.09),
        ok(1.1),
        ok(1.1000001),
        pair(PairFlag::Capped, Some(8.0)),
        pair(PairFlag::NoCapacity, None),
    ]);
    assert_eq!(s.pairs, 8);
    assert_eq!(s.no_capacity_pairs, 1);
    assert_eq!(s.capped, 1);
    assert_eq!(s.below_capacity, 2);
    assert_eq!(s.above_capacity, 2);
    assert_eq!(s.below_capacity_fraction, 2.0 / 8.0);
    assert_eq!(s.above_capacity_fraction, 2.0 / 8.0);
}

#[test]
fn the_worst_five_ratios_are_listed_lowest_first() {
    let loads = [3.0, 0.7, 2.0, 0.6, 1.5, 0.9, 1.0, 0.8];
    let s = summary_of(loads.iter().map(|&b| pair(PairFlag::Ok, Some(b))).collect());
    let listed: Vec<(usize, f64)> = s.worst.iter().map(|w| (w.direction, w.ratio)).collect();
    assert_eq!(listed, [(3, 0.6), (1, 0.7), (7, 0.8), (5, 0.9), (6, 1.0)]);
    assert!(s
        .worst
        .iter()
        .all(|w| w.grasp == "g" && w.capacity_over_f == 1.0 / 400.0));
}
