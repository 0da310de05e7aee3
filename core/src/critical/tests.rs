//! The fast path's routing and guess against the reference: the tests of what the fast
//! path chooses, where a wrong choice costs only time (each path answers with the
//! reference's answer or not at all, which `core/tests/critical_fast.rs` checks bit for
//! bit), so that a slowdown by a wrong choice does not pass unseen.

use nalgebra::{Point2, Vector2};

use super::candidate::{cluster_probe, clusters, cubics, guess, may_close_from_zero, Guess};
use super::{critical_half_angle_deg_reference, from_cuts, ISOLATION_DEG};
use crate::{paper_trapezoid, Contact, Friction, Grasp};

/// The first `n` of `critical_cycles`' trapezoid grasps at 10° (its xorshift stream,
/// which BENCHMARKS.md calls the bench's grasps).
fn bench_grasps(n: usize) -> Vec<Grasp> {
    let t = paper_trapezoid();
    let f = Friction::from_half_angle_deg(10.0).unwrap();
    let mut s = 1u64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let c = [(); 3].map(|_| loop {
                if let Ok(c) = t.contact_at_arc(next() * t.perimeter()) {
                    break c;
                }
            });
            Grasp::new(c, f)
        })
        .collect()
}

/// Whether the guess starts within `1e-9°` of `critical` (its neighbourhood holds a root
/// there), so that the fast path can answer.
fn guess_starts_at(g: &Grasp, critical: f64) -> bool {
    match guess(&cubics(g), ISOLATION_DEG) {
        Guess::At {
            near, len, clear, ..
        } => {
            clear
                && near[..len]
                    .iter()
                    .any(|&(_, tau)| (tau.atan().to_degrees() - critical).abs() <= 1e-9)
        }
        _ => false,
    }
}

#[test]
fn clusters_join_ties_a_unit_in_the_last_place_apart() {
    let up = |x: f64| f64::from_bits(x.to_bits() + 1);
    let roots = [
        0.5,
        up(0.5),
        up(up(0.5)),
        0.5 + 1e-9,
        2.0,
        2.0 * (1.0 + 5e-11),
        3.0,
    ];
    let mut firsts = [0; 60];
    assert_eq!(clusters(&roots, &mut firsts), &[0, 3, 4, 6]);
    let firsts = [0, 3, 4, 6];
    // Between clusters, from the last root of one to the first of the next.
    assert_eq!(cluster_probe(&roots, &firsts, 0), 0.25);
    assert_eq!(
        cluster_probe(&roots, &firsts, 1),
        up(up(0.5)) + (0.5 + 1e-9 - up(up(0.5))) / 2.0
    );
    assert_eq!(
        cluster_probe(&roots, &firsts, 3),
        roots[5] + (3.0 - roots[5]) / 2.0
    );
    assert_eq!(cluster_probe(&roots, &firsts, 4), 7.0);
    assert_eq!(cluster_probe(&[], &[], 0), 1.0);
}

/// With every root its own cluster, the probes are those of the intervals between
/// consecutive roots, written out here as the search took them before clusters.
#[test]
fn distinct_roots_are_probed_between_neighbours() {
    let mut next = crate::predicate::tests::stream(0x2545_f491_4f6c_dd1d);
    for _ in 0..2_000 {
        let n = ((next() + 1.0) * 6.0) as usize;
        let mut roots: Vec<f64> = (0..n).map(|_| 10f64.powf(3.0 * next())).collect();
        roots.sort_by(f64::total_cmp);
        roots.dedup_by(|a, b| *a <= *b * (1.0 + 1e-6));
        let mut firsts = [0; 60];
        let firsts = clusters(&roots, &mut firsts).to_vec();
        assert_eq!(firsts, (0..roots.len()).collect::<Vec<_>>());
        for k in 0..=roots.len() {
            let expected = match (k.checked_sub(1).map(|j| roots[j]), roots.get(k)) {
                (None, None) => 1.0,
                (None, Some(&hi)) => hi / 2.0,
                (Some(lo), None) => 2.0 * lo + 1.0,
                (Some(lo), Some(&hi)) => lo + (hi - lo) / 2.0,
            };
            assert_eq!(cluster_probe(&roots, &firsts, k), expected);
        }
    }
}

/// A regression test: on this trapezoid grasp two cubics share a root at 21.76° to a
/// unit in the last place, and the guess, probing the interval between them at the root
/// itself, started there instead of at the critical angle, 14.34° (the grasp then went
/// to the reference; 227 of `critical_cycles`' 20,000 did).
#[test]
fn a_tie_of_roots_a_unit_apart_does_not_hide_the_start() {
    let c = |x, y, nx, ny| Contact::new(Point2::new(x, y), Vector2::new(nx, ny)).unwrap();
    let g = Grasp::new(
        [
            c(
                5.285184933667853,
                1.2380960129029943,
                -0.8660254037844387,
                -0.5,
            ),
            c(3.4590969243768654, 0.0, -0.0, 1.0),
            c(2.4222293337141494, 2.598076211353316, -0.0, -1.0),
        ],
        Friction::from_half_angle_deg(10.0).unwrap(),
    );
    let critical = critical_half_angle_deg_reference(&g);
    assert_eq!(critical, 14.342287453122932);
    assert!(guess_starts_at(&g, critical));
}

/// On `critical_cycles`' grasps the guess starts at the reference's answer for all but a few of
/// those with a critical angle in (0°, 90°) (none of 3,429 when this was written, 42
/// without the clusters), and every grasp that closes from 0° (210) is routed to that
/// question first:
/// it has two opposed normals (the routing's argument) and, on the trapezoid, dependent
/// normal wrenches.
#[test]
fn the_guess_and_the_routing_meet_the_references_answers_on_the_trapezoid() {
    let (mut finite, mut missed, mut from_zero) = (0, 0, 0);
    for g in bench_grasps(4_000) {
        let critical = critical_half_angle_deg_reference(&g);
        if critical == 0.0 {
            from_zero += 1;
            let n = g.contacts.map(|c| c.normal);
            assert!((0..3).any(|i| n[i].dot(&n[(i + 1) % 3]) < 0.0), "{g:?}");
            assert!(may_close_from_zero(&g, &cubics(&g)), "{g:?}");
        } else if critical.is_finite() {
            finite += 1;
            if !guess_starts_at(&g, critical) {
                missed += 1;
            }
        }
    }
    assert!(from_zero > 100 && finite > 2_000, "{from_zero} {finite}");
    assert!(missed * 400 <= finite, "{missed} of {finite}");
}

/// `from_cuts` answers with the reference's answer or not at all, also from cuts that are
/// not the grasp's (the deferred probe below the cuts, and the last step's, reject them).
#[test]
fn from_cuts_answers_the_reference_or_nothing_from_wrong_cuts() {
    let mut answered = 0;
    for g in bench_grasps(600) {
        let critical = critical_half_angle_deg_reference(&g);
        if !(critical > 1.0 && critical < 80.0) {
            continue;
        }
        for shift in [-1.0, -1e-3, -1e-6, 1e-6, 1e-3, 1.0] {
            let wrong = [critical + shift];
            assert_eq!(from_cuts(&g, &wrong), None, "{g:?} {shift}");
            let pair = [critical + shift.min(0.0) * 2.0, critical + shift.abs()];
            if let Some(a) = from_cuts(&g, &pair) {
                assert_eq!(a, critical, "{g:?} {pair:?}");
            }
        }
        // The cut itself, as the reference rounds it, is answered.
        if from_cuts(&g, &[critical]).is_some_and(|a| a == critical) {
            answered += 1;
        }
    }
    assert!(answered > 100, "{answered}");
}

/// [`cubics`], each triple's form decided when compiled, against the loop it replaced
/// (kept here as the oracle), bit for bit, on trapezoid, lattice and free grasps.
#[test]
fn cubics_are_the_loops_coefficients() {
    use crate::grasp_frame;
    use crate::predicate::TRIPLES;
    use nalgebra::Vector3;
    fn by_loop(grasp: &Grasp) -> [[f64; 4]; 20] {
        let (o, l) = grasp_frame(grasp);
        let mut n = [Vector3::zeros(); 3];
        let mut t = [Vector3::zeros(); 3];
        for (i, c) in grasp.contacts.iter().enumerate() {
            let (nv, r) = (c.normal, (c.point - o) / l);
            let tv = Vector2::new(-nv.y, nv.x);
            n[i] = Vector3::new(nv.x, nv.y, r.perp(&nv));
            t[i] = Vector3::new(tv.x, tv.y, r.perp(&tv));
        }
        let d = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>| a.dot(&b.cross(&c));
        let (d0, a0, a1, a2) = (
            d(n[0], n[1], n[2]),
            d(t[0], n[1], n[2]),
            d(n[0], t[1], n[2]),
            d(n[0], n[1], t[2]),
        );
        let (b01, b02, b12, c3) = (
            d(t[0], t[1], n[2]),
            d(t[0], n[1], t[2]),
            d(n[0], t[1], t[2]),
            d(t[0], t[1], t[2]),
        );
        let m = [0, 1, 2].map(|i| 2.0 * n[i].cross(&t[i]));
        let sigma = |w: usize| if w.is_multiple_of(2) { -1.0 } else { 1.0 };
        let mut c = [[0.0; 4]; 20];
        for (c, &(p, q, r)) in c.iter_mut().zip(&TRIPLES) {
            let (fp, fq, fr) = (p / 2, q / 2, r / 2);
            *c = if fp == fq {
                [0.0, m[fp].dot(&n[fr]), sigma(r) * m[fp].dot(&t[fr]), 0.0]
            } else if fq == fr {
                [0.0, m[fq].dot(&n[fp]), sigma(p) * m[fq].dot(&t[fp]), 0.0]
            } else {
                let (s0, s1, s2) = (sigma(p), sigma(q), sigma(r));
                [
                    d0,
                    s0 * a0 + s1 * a1 + s2 * a2,
                    s0 * s1 * b01 + s0 * s2 * b02 + s1 * s2 * b12,
                    s0 * s1 * s2 * c3,
                ]
            };
        }
        c
    }
    let mut next = crate::predicate::tests::stream(0x9e37_79b9_7f4a_7c15);
    let mut grasps = bench_grasps(2_000);
    for k in 0..4_000 {
        let c = [(); 3].map(|_| {
            let (p, a) = if k % 2 == 0 {
                let p = Point2::new((next() * 3.0).round(), (next() * 3.0).round());
                (
                    p,
                    ((next() + 1.0) * 4.0).floor() * std::f64::consts::FRAC_PI_4,
                )
            } else {
                (Point2::new(next() * 1e3, next()), next() * 4.0)
            };
            Contact::new(p, Vector2::new(a.cos(), a.sin())).unwrap()
        });
        grasps.push(Grasp::new(c, Friction::from_half_angle_deg(10.0).unwrap()));
    }
    for g in &grasps {
        let (a, b) = (cubics(g), by_loop(g));
        for k in 0..20 {
            for j in 0..4 {
                assert_eq!(a[k][j].to_bits(), b[k][j].to_bits(), "{g:?} {k} {j}");
            }
        }
    }
}
