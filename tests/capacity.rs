//! The bounded-force capacity against an independent linear program
//! ([`trigrasp::evaluate::lp_capacity`]): the same value wherever the LP's tolerance can resolve it,
//! zero exactly where the LP finds nothing, on 20,000+ (grasp, direction) pairs per model.

use nalgebra::{Matrix3, Point2, Vector2, Vector3};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trigrasp::evaluate::{lp_capacity, LP_TOLERANCE};
use trigrasp::grasps::random_grasp;
use trigrasp_core::paper_trapezoid;
use trigrasp_core::{
    escape_wrench, primitive_wrenches, wrench_test, Contact, ForceLimit, Friction, Grasp,
    TorqueFrame, Verdict, WrenchCapacity,
};

/// Grasps per family (trapezoid, free) and model.
const GRASPS: u64 = 1_250;
/// Random directions per grasp: 2 × 1,250 × 8 = 20,000 pairs per model.
const DIRECTIONS: usize = 8;

/// The agreement required of a positive capacity: relative `AGREEMENT`, or absolute
/// `LP_RESOLUTION` of the capacity scale `bound / cos a`, whichever is looser.
///
/// Why: microlp checks its equalities `Σ λ ŵ + s·û = 0` to [`LP_TOLERANCE`] (1e-7)
/// absolute, with multipliers up to `bound / cos a`, so its optimum can sit a few 1e-8 of
/// that scale beyond the true one, whatever the size of the capacity (measured: up to
/// 3.5e-8 on a capacity of 0.006, 5.6e-6 relative). `WrenchCapacity::along` is never
/// below the exact value by more than 1e-12 relative, so where they differ the LP is the
/// one that overshoots. 1e-6 relative (ten LP tolerances) and 1e-6 of the scale absolute
/// are each far below any wrong facet's error.
const AGREEMENT: f64 = 1e-6;
/// See [`AGREEMENT`].
const LP_RESOLUTION: f64 = 10.0 * LP_TOLERANCE;

/// Directions (inside the cone) within this sine of one of its face planes are "near
/// the boundary": the LP may exit there through a grazing facet, where its tolerance
/// moves the optimum by up to the tolerance over the sine; only the exact side is
/// asserted there.
const NEAR_BOUNDARY: f64 = 1e-5;

/// Outside the cone the LP's optimum must be explained by its tolerance: it may call
/// `s·d` resisted when `s·d` is within its equality tolerance of the cone, that is when
/// `s · dist(d, cone) ≲ LP_TOLERANCE · (multipliers up to bound / cos a)`. The bound,
/// relative to that scale, leaves a factor 10.
const LP_EXPLAINED: f64 = 10.0 * LP_TOLERANCE;

/// The relative agreement required between the capacity and the face enumeration
/// ([`enumerated`]): both are exact up to rounding (the enumeration's 3×3 solves lose
/// up to the matrices' condition number times ε, which the 1e-12 parameter slack can
/// turn into a face just outside the range); 1e-9 is far above both, far below any
/// wrong facet.
const ENUMERATION_AGREEMENT: f64 = 1e-9;

/// The enumeration's value (over `bound / cos a`) that still means 0 outside the cone:
/// its slack lets a face within 1e-12 of the ray count.
const ENUMERATION_SLACK: f64 = 1e-9;

/// The LP optimum below which the LP means 0, relative to the capacity scale
/// `bound / cos a`: ten LP tolerances. Above it, a zero capacity must be explained by the
/// LP's tolerance ([`LP_EXPLAINED`]).
const LP_ZERO: f64 = 10.0 * LP_TOLERANCE;

struct Rand(ChaCha8Rng);

impl Rand {
    fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    fn unit3(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    }
}

fn friction(deg: f64) -> Friction {
    Friction::from_half_angle_deg(deg).unwrap()
}

/// The grasps: trapezoid grasps about its centroid (1:1) at several half-angles, and free
/// grasps (random points in the unit square, random unit normals, half-angle 2°–60°)
/// about a random reference with a random scale.
fn cases(rng: &mut Rand) -> Vec<(Grasp, TorqueFrame)> {
    let t = paper_trapezoid();
    let centroid = TorqueFrame::new(t.centroid(), 1.0).unwrap();
    let mut out = Vec::new();
    for i in 0..GRASPS {
        let deg = [5.0, 10.0, 20.0, 40.0][i as usize % 4];
        out.push((random_grasp(&t, friction(deg), 21, i), centroid));
    }
    for _ in 0..GRASPS {
        let c = [(); 3].map(|_| {
            let a = rng.range(0.0, std::f64::consts::TAU);
            let p = Point2::new(rng.uniform(), rng.uniform());
            Contact::new(p, Vector2::new(a.cos(), a.sin())).unwrap()
        });
        let g = Grasp::new(c, friction(rng.range(2.0, 60.0)));
        let o = Point2::new(rng.range(-0.5, 1.5), rng.range(-0.5, 1.5));
        out.push((g, TorqueFrame::new(o, rng.range(0.5, 2.0)).unwrap()));
    }
    out
}

/// The outward unit normals of the cone's face planes through two primitive wrenches
/// (in floating point, with a loose tolerance so that no face is missed); none for force
/// closure.
fn face_normals(w: &[Vector3<f64>; 6]) -> Vec<Vector3<f64>> {
    let mut out = Vec::new();
    for a in 0..6 {
        for b in a + 1..6 {
            let n = w[a].cross(&w[b]);
            if n.norm() < 1e-12 {
                continue;
            }
            let n = n / n.norm();
            let s: Vec<f64> = w.iter().map(|x| n.dot(x) / x.norm()).collect();
            if s.iter().all(|&v| v <= 1e-9) {
                out.push(n);
            }
            if s.iter().all(|&v| v >= -1e-9) {
                out.push(-n);
            }
        }
    }
    out
}

/// A third, exact-in-structure opinion: the capacity by enumerating the faces where the
/// ray can leave the wrench space, with plain 3×3 solves (no support functions, no
/// tolerances but a 1e-12 slack on the face parameters).
///
/// ```text
/// P/bound = Σ_i T_i  (per finger),  T_i = conv(0, ŵ_i1, ŵ_i2);  or conv(0, ŵ)  (total)
/// the exit point s*·d lies on a facet, a sum of faces of total dimension 2:
///   total:       s·d = λ_a ŵ_a + λ_b ŵ_b + λ_c ŵ_c,  λ ≥ 0,  Σλ = 1  → s = 1/Σ(M⁻¹d)
///   per finger:  one triangle and two vertices, or two edges and a vertex:
///                s·d = Σ (vertex_i + t_i·edge_i),  t in the face's range
/// capacity = bound · max s over the feasible solutions (0 when there is none)
/// ```
fn enumerated(w: &[Vector3<f64>; 6], per_finger: bool, d: Vector3<f64>) -> f64 {
    const SLACK: f64 = 1e-12;
    // Nearly singular systems (three wrenches nearly coplanar with 0, as the collinear
    // contacts with parallel normals of a trapezoid edge make them exactly) are skipped:
    // their solves amplify rounding past the slack. The exit point then also lies on a
    // well-conditioned combination (a triangle of the flat facet's outer vertices).
    const SINGULAR: f64 = 1e-9;
    let solve = |cols: [Vector3<f64>; 3], rhs: Vector3<f64>| {
        let m = Matrix3::from_columns(&cols);
        let size: f64 = cols.iter().map(|c| c.norm()).product();
        (m.determinant().abs() > SINGULAR * size)
            .then(|| m.try_inverse())
            .flatten()
            .map(|m| m * rhs)
    };
    let mut best: f64 = 0.0;
    if !per_finger {
        for a in 0..6 {
            for b in a + 1..6 {
                for c in b + 1..6 {
                    if let Some(l) = solve([w[a], w[b], w[c]], d) {
                        if l.iter().all(|&x| x >= -SLACK) && l.sum() > 0.0 {
                            best = best.max(1.0 / l.sum());
                        }
                    }
                }
            }
        }
        return best;
    }
    // Faces of T_i: (base point, spanning directions, the parameter constraints).
    #[derive(Clone, Copy)]
    enum Face {
        Vertex(Vector3<f64>),
        Edge(Vector3<f64>, Vector3<f64>),
        Triangle(Vector3<f64>, Vector3<f64>),
    }
    let faces = |i: usize| {
        let (p, q) = (w[2 * i], w[2 * i + 1]);
        let z = Vector3::zeros();
        [
            Face::Vertex(z),
            Face::Vertex(p),
            Face::Vertex(q),
            Face::Edge(z, p),
            Face::Edge(z, q),
            Face::Edge(p, q - p),
            Face::Triangle(p, q),
        ]
    };
    let dim = |f: &Face| match f {
        Face::Vertex(_) => 0,
        Face::Edge(..) => 1,
        Face::Triangle(..) => 2,
    };
    for f0 in faces(0) {
        for f1 in faces(1) {
            for f2 in faces(2) {
                let fs = [f0, f1, f2];
                if fs.iter().map(dim).sum::<usize>() != 2 {
                    continue;
                }
                // s·d − Σ t·dir = Σ base.
                let (mut cols, mut base, mut n) = ([d; 3], Vector3::zeros(), 1);
                for f in fs {
                    match f {
                        Face::Vertex(v) => base += v,
                        Face::Edge(p, g) => {
                            base += p;
                            cols[n] = -g;
                            n += 1;
                        }
                        Face::Triangle(p, q) => {
                            cols[n] = -p;
                            cols[n + 1] = -q;
                            n += 2;
                        }
                    }
                }
                let Some(x) = solve(cols, base) else { continue };
                // The parameters in range: an edge's t in [0, 1], a triangle's (t1, t2) ≥ 0
                // with t1 + t2 ≤ 1.
                let mut k = 1;
                let mut ok = x[0] >= -SLACK;
                for f in fs {
                    match f {
                        Face::Vertex(_) => {}
                        Face::Edge(..) => {
                            ok &= x[k] >= -SLACK && x[k] <= 1.0 + SLACK;
                            k += 1;
                        }
                        Face::Triangle(..) => {
                            ok &= x[k] >= -SLACK && x[k + 1] >= -SLACK;
                            ok &= x[k] + x[k + 1] <= 1.0 + SLACK;
                            k += 2;
                        }
                    }
                }
                if ok {
                    best = best.max(x[0]);
                }
            }
        }
    }
    best
}

#[derive(Default, Debug)]
struct Tally {
    pairs: usize,
    positive: usize,
    zero: usize,
    near_boundary: usize,
    boundary_generators: usize,
    max_relative: f64,
    /// The largest |core − LP| over `bound / cos a`.
    max_absolute: f64,
    /// Positive pairs agreeing only to the absolute resolution, not to `AGREEMENT`.
    beyond_relative: usize,
    /// The largest relative difference from the face enumeration.
    max_relative_enumeration: f64,
    /// Positive pairs where the LP is off beyond its tolerance (the enumeration agreeing
    /// with the capacity).
    lp_failures: usize,
    /// Their largest relative difference.
    max_lp_failure: f64,
    /// Zero capacities where the LP is above `LP_ZERO` (by its tolerance, near the cone).
    lp_tolerance_outside: usize,
    /// The largest `LP optimum × distance from the cone` (over `bound / cos a`) there.
    max_explained: f64,
    /// The largest LP optimum (over `bound / cos a`) where the capacity is 0.
    max_lp_at_zero: f64,
    /// The smallest capacity (over `bound / cos a`) where it is positive.
    min_positive: f64,
}

fn check(limit_of: impl Fn(f64) -> ForceLimit, name: &str) -> Tally {
    let mut rng = Rand(ChaCha8Rng::seed_from_u64(77));
    let mut tally = Tally {
        min_positive: f64::INFINITY,
        ..Tally::default()
    };
    for (g, frame) in cases(&mut rng) {
        let bound = rng.range(0.5, 5.0);
        let limit = limit_of(bound);
        let scale = bound / g.friction.sin_cos().1;
        let cap = WrenchCapacity::new(&g, &frame, limit).unwrap();
        let w = primitive_wrenches(&g, frame.reference, frame.scale);
        let faces = face_normals(&w);
        let w_hat = w.map(|x| x / g.friction.sin_cos().1);
        let per_finger = matches!(limit, ForceLimit::PerFinger { .. });
        let compare = |direction: Vector3<f64>, boundary: bool, tally: &mut Tally| {
            let core = cap.along(direction);
            let lp = lp_capacity(&g, &frame, limit, direction).expect("the LP solves");
            tally.pairs += 1;
            let d = -direction / direction.norm();
            // A lower bound on d's distance from the cone when positive (the cone is inside
            // every face's half-space), and d's least distance from a face plane.
            let outside = faces
                .iter()
                .map(|n| n.dot(&d))
                .fold(f64::NEG_INFINITY, f64::max);
            let margin = faces
                .iter()
                .map(|n| n.dot(&d).abs())
                .fold(f64::INFINITY, f64::min);
            // ŵ has unit normal components: the enumeration is per unit of the bound.
            let exact = bound * enumerated(&w_hat, per_finger, d);
            let near = margin < NEAR_BOUNDARY && !boundary;
            if core == 0.0 {
                tally.zero += 1;
                tally.max_lp_at_zero = tally.max_lp_at_zero.max(lp / scale);
                assert!(
                    exact <= ENUMERATION_SLACK * scale || near,
                    "{name}: core 0, enumeration {exact} along {direction:?}: {g:?} {frame:?}"
                );
                if lp > LP_ZERO * scale {
                    // Positive by the LP's tolerance only: d is near the cone.
                    tally.lp_tolerance_outside += 1;
                    tally.max_explained = tally.max_explained.max(lp * outside / scale);
                    assert!(
                        lp * outside <= LP_EXPLAINED * scale,
                        "{name}: core 0, LP {lp} at distance {outside:e} along {direction:?}: {g:?} {frame:?}"
                    );
                }
            } else if near {
                tally.near_boundary += 1;
            } else {
                tally.positive += 1;
                tally.min_positive = tally.min_positive.min(core / scale);
                let rel_exact = (core - exact).abs() / core;
                tally.max_relative_enumeration = tally.max_relative_enumeration.max(rel_exact);
                assert!(
                    rel_exact <= ENUMERATION_AGREEMENT,
                    "{name}: core {core}, enumeration {exact}, LP {lp} along {direction:?}: {g:?} {frame:?}"
                );
                let diff = (core - lp).abs();
                let rel = diff / lp.abs().max(core);
                if diff <= AGREEMENT * core + LP_RESOLUTION * scale {
                    tally.max_relative = tally.max_relative.max(rel);
                    tally.max_absolute = tally.max_absolute.max(diff / scale);
                    tally.beyond_relative += (rel > AGREEMENT) as usize;
                } else {
                    // The LP stopped short or overshot beyond its tolerance while the
                    // enumeration agrees with the capacity to 1e-9: an LP failure (seen on
                    // nearly parallel cone edges, small half-angles), counted and bounded.
                    tally.lp_failures += 1;
                    tally.max_lp_failure = tally.max_lp_failure.max(rel);
                }
            }
        };
        for _ in 0..DIRECTIONS {
            compare(rng.unit3(), false, &mut tally);
        }
        // Directions exactly on the cone's boundary when the grasp is not force closure:
        // each primitive wrench is an extreme ray or inside; resisted, with a positive
        // capacity that the LP (continuous on the closed cone) sees too.
        if wrench_test(&g).verdict != Verdict::ForceClosure {
            for x in w {
                compare(-x, true, &mut tally);
                tally.boundary_generators += 1;
            }
            if let Some(e) = escape_wrench(&g, frame.reference, frame.scale) {
                assert_eq!(cap.along(e), 0.0);
            }
        }
    }
    eprintln!("{name}: {tally:?}");
    assert!(tally.pairs - tally.boundary_generators >= 20_000);
    assert!(tally.zero > 1_000 && tally.positive > 10_000, "{tally:?}");
    assert!(tally.near_boundary < tally.pairs / 100, "{tally:?}");
    assert!(tally.lp_failures <= tally.pairs / 1_000, "{tally:?}");
    assert!(tally.max_lp_failure < 1e-3, "{tally:?}");
    tally
}

#[test]
fn total_normal_capacity_agrees_with_the_lp() {
    check(|budget| ForceLimit::TotalNormal { budget }, "total normal");
}

#[test]
fn per_finger_capacity_agrees_with_the_lp() {
    check(|limit| ForceLimit::PerFinger { limit }, "per finger");
}

#[test]
fn force_limits_serialise_tagged_by_model() {
    let total = ForceLimit::TotalNormal { budget: 2.5 };
    let per = ForceLimit::PerFinger { limit: 4.0 };
    let text = serde_json::to_string(&total).unwrap();
    assert_eq!(text, r#"{"model":"total_normal","budget":2.5}"#);
    assert_eq!(
        serde_json::to_string(&per).unwrap(),
        r#"{"model":"per_finger","limit":4.0}"#
    );
    for l in [total, per] {
        let back: ForceLimit = serde_json::from_str(&serde_json::to_string(&l).unwrap()).unwrap();
        assert_eq!(back, l);
    }
    let back: ForceLimit = toml::from_str("model = \"per_finger\"\nlimit = 3.0").unwrap();
    assert_eq!(back, ForceLimit::PerFinger { limit: 3.0 });
}
