//! `p_fc` (issue #17 item 2): agreement with an independent brute-force estimator, the
//! exactness shortcut and σ = 0, on the library (the CLI: `tests/robustness_cli.rs`).

mod common;

use common::scenario;
use nalgebra::Point2;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trigrasp::evaluate::{grasp_regions, RobustEvaluator, RobustnessConfig};
use trigrasp::grasps::random_grasp;
use trigrasp::sim::characteristic_length;
use trigrasp_core::{
    paper_trapezoid, wrench_verdict, Contact, Friction, Grasp, Polygon, Verdict,
    MAX_PERTURBED_HALF_ANGLE_DEG, MIN_PERTURBED_HALF_ANGLE_DEG,
};

/// The independent estimator: arc lengths and `Polygon::point_at_arc` (not the library's
/// edge walk), `rand_chacha` directly with its own seed, many more samples.
struct BruteForce<'a> {
    polygon: &'a Polygon,
    /// The half-widths of the placement (length) and friction (degrees) uniforms.
    w: f64,
    w_a: f64,
    rng: ChaCha8Rng,
}

impl BruteForce<'_> {
    /// The arc length of a boundary point: the start of its nearest edge plus the
    /// distance along it.
    fn arc_of(&self, p: Point2<f64>) -> f64 {
        let mut start = 0.0;
        let (mut best, mut best_d) = (0.0, f64::INFINITY);
        for i in 0..self.polygon.len() {
            let (a, b) = self.polygon.edge(i);
            let len = (b - a).norm();
            let t = ((p - a).dot(&(b - a)) / (len * len)).clamp(0.0, 1.0);
            let d = (p - (a + (b - a) * t)).norm();
            if d < best_d {
                (best, best_d) = (start + t * len, d);
            }
            start += len;
        }
        best
    }

    fn uniform(&mut self) -> f64 {
        (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The fraction of `m` perturbed grasps that are force closure.
    fn p_fc(&mut self, g: &Grasp, m: u32) -> f64 {
        let per = self.polygon.perimeter();
        let arcs = g.contacts.map(|c| self.arc_of(c.point));
        let mut hits = 0u32;
        for _ in 0..m {
            let mut q = *g;
            for (i, c) in q.contacts.iter_mut().enumerate() {
                let delta = self.w * (2.0 * self.uniform() - 1.0);
                let (edge, point) = self
                    .polygon
                    .point_at_arc((arcs[i] + delta).rem_euclid(per) % per)
                    .unwrap();
                *c = Contact {
                    point,
                    normal: self.polygon.inward_normal(edge),
                };
            }
            let a = (g.friction.half_angle_deg() + self.w_a * (2.0 * self.uniform() - 1.0))
                .clamp(MIN_PERTURBED_HALF_ANGLE_DEG, MAX_PERTURBED_HALF_ANGLE_DEG);
            q.friction = Friction::from_half_angle_deg(a).unwrap();
            hits += u32::from(wrench_verdict(&q) == Verdict::ForceClosure);
        }
        f64::from(hits) / f64::from(m)
    }
}

fn brute_force(polygon: &Polygon, c: RobustnessConfig, seed: u64) -> BruteForce<'_> {
    let root3 = 3f64.sqrt();
    BruteForce {
        polygon,
        w: root3 * c.placement_sigma * characteristic_length(polygon),
        w_a: root3 * c.friction_sigma_deg,
        rng: ChaCha8Rng::seed_from_u64(seed),
    }
}

/// The library's `p_fc` (N = 256) against the brute-force estimate (M = 2048, another
/// stream) on 1,000 random trapezoid grasps, placement σ = 0.05 and half-angle σ = 2°.
///
/// Statistics: per grasp, `z = (p − q) / √(p̄(1 − p̄)(1/N + 1/M))` with `p̄` the pooled
/// estimate; under the null hypothesis about 0.27% of grasps with `0 < p̄ < 1` have
/// `|z| > 3` (a little more for small `p̄`, where the binomial's tail is heavier), so at
/// most 1% is allowed. Where `p̄ ∈ {0, 1}` both agree exactly. Aggregated, the mean of
/// `p − q` over the grasps must be within 3 of its standard error. Certified grasps (`p`
/// exact, no samples) must have `q = 1` exactly.
#[test]
fn p_fc_agrees_with_brute_force_sampling_of_the_exact_test() {
    let t = paper_trapezoid();
    let f = Friction::from_half_angle_deg(20.0).unwrap();
    let c = RobustnessConfig {
        placement_sigma: 0.05,
        friction_sigma_deg: 2.0,
        samples: 256,
    };
    let lib = RobustEvaluator::new(&t, c, 11);
    let mut bf = brute_force(&t, c, 0xb007);
    let (n, m) = (256.0, 2048u32);
    let (mut outside, mut informative, mut exact, mut fractional) = (0, 0, 0, 0);
    let (mut sum_diff, mut sum_var) = (0.0, 0.0);
    for i in 0..1000 {
        let g = random_grasp(&t, f, 5, i);
        let p = lib.evaluate(&g, i).unwrap();
        let q = bf.p_fc(&g, m);
        if p.samples == 0 {
            exact += 1;
            assert_eq!((p.p_fc, q), (1.0, 1.0), "grasp {i}: certified, yet q = {q}");
            continue;
        }
        let pooled = (p.p_fc * n + q * f64::from(m)) / (n + f64::from(m));
        let var = pooled * (1.0 - pooled) * (1.0 / n + 1.0 / f64::from(m));
        sum_diff += p.p_fc - q;
        sum_var += var;
        if var == 0.0 {
            assert_eq!(p.p_fc, q, "grasp {i}");
            continue;
        }
        informative += 1;
        fractional += usize::from(p.p_fc > 0.0 && p.p_fc < 1.0);
        if (p.p_fc - q).abs() > 3.0 * var.sqrt() {
            outside += 1;
        }
    }
    let z = sum_diff / sum_var.sqrt();
    eprintln!(
        "1000 grasps: {exact} exact, {informative} with 0 < p̄ < 1 ({fractional} with 0 < p < 1), \
         {outside} outside 3 SE; aggregate z = {z:.3}"
    );
    assert!(
        informative >= 100,
        "too few informative grasps: {informative}"
    );
    assert!(
        outside * 100 <= informative,
        "{outside} of {informative} outside 3 SE"
    );
    assert!(z.abs() < 3.0, "aggregate z = {z}");
}

/// Where the noise's support lies inside the grasp's independent contact regions, p_fc is
/// 1 exactly (no sampling), and 2,000 brute-force samples are all force closure.
#[test]
fn p_fc_is_one_where_the_support_lies_in_the_regions() {
    let t = paper_trapezoid();
    let f = Friction::from_half_angle_deg(20.0).unwrap();
    let rho = characteristic_length(&t);
    let mut tested = 0;
    for i in 0..400 {
        let g = random_grasp(&t, f, 9, i);
        let Some((edges, r)) = grasp_regions(&t, &g).unwrap() else {
            continue;
        };
        // The largest arc-length half-width whose support stays in every interval, 90% of it.
        let w = (0..3)
            .map(|k| {
                let (a, b) = t.edge(edges[k]);
                let len = (b - a).norm();
                let [lo, hi] = r.intervals[k];
                (r.contacts[k] - lo).min(hi - r.contacts[k]) * len
            })
            .fold(f64::INFINITY, f64::min)
            * 0.9;
        if w <= 0.0 {
            continue;
        }
        let c = RobustnessConfig {
            placement_sigma: w / (3f64.sqrt() * rho),
            friction_sigma_deg: 0.0,
            samples: 256,
        };
        let p = RobustEvaluator::new(&t, c, 1).evaluate(&g, i).unwrap();
        assert_eq!((p.p_fc, p.se, p.samples), (1.0, 0.0, 0), "grasp {i}");
        let q = brute_force(&t, c, i).p_fc(&g, 2000);
        assert_eq!(q, 1.0, "grasp {i}: brute force {q}");
        tested += 1;
    }
    assert!(tested >= 20, "only {tested} grasps with regions");
}

/// Friction noise alone on a grasp that is force closure at the support's lowest
/// half-angle: exact 1 (monotonicity in friction), and brute force agrees.
#[test]
fn friction_noise_above_the_critical_angle_is_exactly_one() {
    let sc = trigrasp::input::Scenario::load(&scenario("paper-fig8a")).unwrap();
    let g = Grasp::new(sc.grasps[0].contacts, sc.friction);
    // Fig. 8(a) at 10°: critical angle 0, so any half-angle above 0 is force closure.
    let c = RobustnessConfig {
        placement_sigma: 0.0,
        friction_sigma_deg: 3.0,
        samples: 64,
    };
    let p = RobustEvaluator::new(&sc.polygon, c, 1)
        .evaluate(&g, 0)
        .unwrap();
    assert_eq!((p.p_fc, p.samples), (1.0, 0));
    assert_eq!(brute_force(&sc.polygon, c, 3).p_fc(&g, 1000), 1.0);
}

/// σ = 0 (both given as 0): p_fc is 0 or 1, the exact verdict, on 1,000 grasps.
#[test]
fn zero_sigma_gives_the_verdict() {
    let t = paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).unwrap();
    let c = RobustnessConfig::from_flags(Some(0.0), Some(0.0), None)
        .unwrap()
        .unwrap();
    let lib = RobustEvaluator::new(&t, c, 1);
    let mut fc = 0;
    for i in 0..1000 {
        let g = random_grasp(&t, f, 2, i);
        let p = lib.evaluate(&g, i).unwrap();
        let verdict = wrench_verdict(&g) == Verdict::ForceClosure;
        fc += usize::from(verdict);
        assert_eq!(p.p_fc, if verdict { 1.0 } else { 0.0 }, "grasp {i}");
        assert_eq!((p.se, p.samples), (0.0, 0));
    }
    assert!(fc > 50, "{fc}");
}
