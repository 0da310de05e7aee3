//! The guess without a root search of all 20 cubics: the cheap roots first, then only
//! the cubics that can have a root where the grasp starts to close.

use super::candidate::{
    cheap_root, closes, cluster_probe, clusters, first_closing, is_cheap, roots_within,
    stationary_points, Columns, Guess, MAX_NEAR, TAU_LIMIT,
};

/// [`super::candidate::guess`]'s answer for a grasp that starts to close at a root, found
/// from the roots that matter, or `None` when this shortcut cannot tell (then the
/// search of all roots runs).
///
/// ```text
/// q_1 < … < q_m   the distinct roots −c1/c2 of the 12 cubics τ·(c1 + c2·τ) (a division each)
/// samples         q_1/2, the middles (q_i + q_{i+1})/2, 2·q_m + 1
/// [A, B]          consecutive samples with closes(A) false, closes(B) true (binary
///                 search; A = 0 when the first sample closes)
/// roots in [A, B] the q_i there, and those of the 8 full cubics that change sign on
///                 [A, B] or have a stationary point in it (the only ones that can have
///                 a root there; both tests on [A, B] widened by `NOISE`)
/// then            the full search's steps on them: the first closing interval between
///                 consecutive roots, and every root within 2·isolation of its start
///                 (gathered afresh over both where that reaches beyond [A, B])
/// ```
///
/// The rounded signs are constant between consecutive roots, so a sample stands for the
/// interval holding it and the binary search over the samples ends where the full one
/// over all intervals would (the guess assumes, as the full one does, that force
/// closure is monotone in τ; the exact probes check it). `None` where no cheap root
/// exists, the last sample does not close, no root lies in `[A, B]`, or the first
/// interval (from 0) closes: whether that is `FromZero` is the full search's to say,
/// because where exact zeros make the rounded signs non-monotone its binary search may
/// end elsewhere. The tests check that the neighbourhood holds every root the full
/// search finds within reach of the start.
pub(super) fn guess_bracketed(c: &[[f64; 4]; 20], cols: &Columns, isolation: f64) -> Option<Guess> {
    bracketed(c, cols, isolation).map(|(g, _)| g)
}

/// [`guess_bracketed`] with the guessed start, degrees.
fn bracketed(c: &[[f64; 4]; 20], cols: &Columns, isolation: f64) -> Option<(Guess, f64)> {
    // The cheap roots, with their triples.
    let mut cheap = [(0.0, 0usize); 20];
    let mut m = 0;
    for (t, c) in c.iter().enumerate() {
        if let Some(r) = cheap_root(c) {
            cheap[m] = (r, t);
            m += 1;
        }
    }
    let cheap = &mut cheap[..m];
    cheap.sort_unstable_by_key(|a| a.0.to_bits());
    let mut q = [0.0; 20];
    let mut distinct = 0;
    for &(r, _) in cheap.iter() {
        if distinct == 0 || r > q[distinct - 1] {
            q[distinct] = r;
            distinct += 1;
        }
    }
    if distinct == 0 {
        return None;
    }
    let q = &q[..distinct];
    let mut firsts = [0; 60];
    let firsts = clusters(q, &mut firsts);
    let sample = |i: usize| cluster_probe(q, firsts, i);
    // The first sample that closes.
    let lo = first_closing(cols, 0..firsts.len() + 1, sample);
    if lo > firsts.len() {
        return None;
    }
    // The transition lies in [a, b]; from 0 when the first sample already closes.
    let (a, b) = if lo == 0 {
        (0.0, sample(0))
    } else {
        (sample(lo - 1), sample(lo))
    };
    let mut roots = [(0.0, 0usize); 60];
    let n = roots_in(c, cheap, a, b, &mut roots);
    let roots = &mut roots[..n];
    roots.sort_unstable_by_key(|a| a.0.to_bits());
    // Interval 0, from 0 to the first root, closing: the full search decides whether it
    // says FromZero (its binary search over all intervals may end elsewhere where the
    // rounded signs are not monotone: the exact zeros of parallel forces).
    if roots.is_empty() || a == 0.0 && closes(cols, roots[0].0 / 2.0) {
        return None;
    }
    // Interval k runs from cluster k − 1 to cluster k ([`clusters`]); interval 0 holds a
    // (open), the last holds b (closed): the first closing one among the others.
    let mut taus = [0.0; 60];
    for (t, r) in taus.iter_mut().zip(roots.iter()) {
        *t = r.0;
    }
    let taus = &taus[..n];
    let mut starts = [0; 60];
    let starts = clusters(taus, &mut starts);
    let lo = first_closing(cols, 1..starts.len(), |k| cluster_probe(taus, starts, k));
    let deg = |tau: f64| tau.atan().to_degrees();
    let (at, reach) = (deg(taus[starts[lo - 1]]), 2.0 * isolation);
    let (mut near, mut degs, mut len) = ([(0, 0.0); MAX_NEAR], [0.0; MAX_NEAR], 0);
    let mut clear = at > reach;
    let mut take = |tau: f64, t: usize| {
        let d = deg(tau);
        if at - d > reach || d - at > reach {
            return;
        }
        if len == MAX_NEAR {
            clear = false;
        } else {
            (near[len], degs[len]) = ((t, tau), d);
            len += 1;
        }
    };
    // Where the neighbourhood reaches beyond [a, b], its roots are gathered afresh over
    // both: one root search per cubic, so no root is found twice.
    let tau_of = |d: f64| {
        if d <= 0.0 {
            0.0
        } else if d >= 90.0 {
            TAU_LIMIT
        } else {
            d.to_radians().tan().min(TAU_LIMIT)
        }
    };
    let below = a > 0.0 && at - deg(a) <= reach;
    let above = deg(b) - at <= reach;
    if below || above {
        let from = if below {
            tau_of(at - reach) * (1.0 - WIDEN)
        } else {
            a
        };
        let to = if above {
            (tau_of(at + reach) * (1.0 + WIDEN)).min(TAU_LIMIT)
        } else {
            b
        };
        let mut all = [(0.0, 0usize); 60];
        let k = roots_in(c, cheap, from.min(a), to.max(b), &mut all);
        for &(tau, t) in &all[..k] {
            take(tau, t);
        }
    } else {
        for &(tau, t) in roots.iter() {
            take(tau, t);
        }
    }
    let guess = Guess::At {
        near,
        deg: degs,
        len,
        clear,
    };
    Some((guess, at))
}

/// The roots in `[from, to]`, as `(τ, triple)` into `out`: the cheap ones there, and
/// those of every full cubic that may have one there; returns how many.
fn roots_in(
    c: &[[f64; 4]; 20],
    cheap: &[(f64, usize)],
    from: f64,
    to: f64,
    out: &mut [(f64, usize); 60],
) -> usize {
    let mut n = 0;
    for &(r, t) in cheap {
        if from <= r && r <= to {
            out[n] = (r, t);
            n += 1;
        }
    }
    // Near its root a cubic's rounded value is noise: a root within units in the last
    // place of `from` or `to` may show no sign change there. Widened by `NOISE`, the
    // ends are clear of it, and the root is bracketed from clean signs.
    let (wide_from, wide_to) = (from * (1.0 - NOISE), (to * (1.0 + NOISE)).min(TAU_LIMIT));
    for (t, c) in c.iter().enumerate() {
        if is_cheap(c) || !may_have_a_root_within(c, wide_from, wide_to) {
            continue;
        }
        let mut r = [0.0; 3];
        let k = roots_within(c, wide_from, wide_to, &mut r);
        for &x in &r[..k] {
            if from <= x && x <= to {
                out[n] = (x, t);
                n += 1;
            }
        }
    }
    n
}

/// The relative widening of a range for the stationary points in it, and of the start's
/// neighbourhood when it is turned into a range of τ: far more than their rounding.
const WIDEN: f64 = 1e-9;

/// The relative widening of a range for its cubics' sign tests: far more than the
/// noise of a rounded cubic near a simple root (about `1e-15` relative).
const NOISE: f64 = 1e-6;

/// Whether the cubic `c` can have a sign-changing root in `[a, b]` (`0 < a < b`): its
/// rounded values at the ends differ in sign or one is zero, or a stationary point lies
/// in the interval (two roots, or a tangency, between ends of one sign). Otherwise it is
/// monotone on `[a, b]` with ends of one strict sign, and [`roots_within`], which
/// brackets each root by sign changes between stationary points, finds none there. (The
/// search would skip such a cubic by itself, but this test is cheaper: without it the
/// critical angle takes 4% more instructions.)
fn may_have_a_root_within(c: &[f64; 4], a: f64, b: f64) -> bool {
    let p = |t: f64| ((c[3] * t + c[2]) * t + c[1]) * t + c[0];
    let (pa, pb) = (p(a), p(b));
    if !(pa < 0.0 && pb < 0.0 || pa > 0.0 && pb > 0.0) {
        return true;
    }
    // The stationary points as the root search computes them (NaN where there are none,
    // which is not inside).
    let inside = |x: f64| x >= a * (1.0 - WIDEN) && x <= b * (1.0 + WIDEN);
    let (s1, s2) = stationary_points(c);
    inside(s1) || inside(s2)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point2, Vector2};

    use super::*;
    use crate::critical::candidate::{cubic_roots, cubics, guess_from_all};
    use crate::critical::ISOLATION_DEG;
    use crate::{paper_trapezoid, Contact, Friction, Grasp, Polygon};

    /// The shortcut against the search of all roots, on trapezoid, free, lattice and
    /// regular-polygon grasps at their ties: every root of the 20 cubics (as the full
    /// search finds them) within `2 · ISOLATION_DEG` of the guessed start is in the
    /// shortcut's neighbourhood, and nothing else (each triple's root the same to `1e-6`
    /// relative: found on narrower brackets, and a near-double root of a degenerate
    /// grasp is only good to about `√ε`); where the full search picks the same start,
    /// the same answer; and the shortcut answers for most grasps.
    #[test]
    fn the_bracketed_guess_finds_the_full_searchs_roots() {
        let mut u = crate::predicate::tests::unit_stream(0x6a09_e667_f3bc_c909);
        let trapezoid = paper_trapezoid();
        let regular: Vec<(usize, Polygon)> = [3, 4, 5, 6, 8]
            .map(|n| {
                let v = (0..n)
                    .map(|k| {
                        let t = std::f64::consts::TAU * k as f64 / n as f64;
                        Point2::new(t.cos(), t.sin())
                    })
                    .collect();
                (n, Polygon::new(v).unwrap())
            })
            .into();
        let (mut answered, mut same_start, total) = (0, 0, 200_000);
        let reach = 2.0 * ISOLATION_DEG;
        let deg = |t: f64| t.atan().to_degrees();
        for i in 0..total {
            let on = |p: &Polygon, u: &mut dyn FnMut() -> f64| {
                [(); 3].map(|_| loop {
                    if let Ok(c) = p.contact_at_arc(u() * p.perimeter()) {
                        break c;
                    }
                })
            };
            let (contacts, half) = match i % 4 {
                0 => (on(&trapezoid, &mut u), 1.0 + 59.0 * u()),
                1 => {
                    let (n, p) = &regular[(i / 4) % regular.len()];
                    let step = 90.0 / *n as f64;
                    let k = 1.0 + (u() * (2 * n - 1) as f64).floor();
                    (on(p, &mut u), (step * k).min(89.0))
                }
                2 => {
                    let c = [(); 3].map(|_| {
                        let a = u() * std::f64::consts::TAU;
                        let p = Point2::new(u(), u());
                        Contact::new(p, Vector2::new(a.cos(), a.sin())).unwrap()
                    });
                    (c, 1.0 + 79.0 * u())
                }
                _ => {
                    // Lattice points, normals along the axes and diagonals.
                    let c = [(); 3].map(|_| {
                        let a = (u() * 8.0).floor() * std::f64::consts::FRAC_PI_4;
                        let p = Point2::new((u() * 4.0).floor(), (u() * 4.0).floor());
                        Contact::new(p, Vector2::new(a.cos().round(), a.sin().round())).unwrap()
                    });
                    (c, 1.0 + 79.0 * u())
                }
            };
            let g = Grasp::new(contacts, Friction::from_half_angle_deg(half).unwrap());
            let c = cubics(&g);
            let cols = Columns::of(&c);
            let full = guess_from_all(&c, &cols, ISOLATION_DEG);
            let Some((short, at)) = bracketed(&c, &cols, ISOLATION_DEG) else {
                continue;
            };
            answered += 1;
            let Guess::At {
                near, len, clear, ..
            } = short
            else {
                panic!("{g:?}: {short:?}");
            };
            // Every root the full search has, within reach of the start.
            let mut expected = Vec::new();
            for (t, c) in c.iter().enumerate() {
                let mut r = [0.0; 3];
                let k = cubic_roots(c, &mut r);
                for &x in &r[..k] {
                    if (deg(x) - at).abs() <= reach {
                        expected.push((t, x));
                    }
                }
            }
            let sorted = |mut v: Vec<(usize, f64)>| {
                v.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
                v
            };
            let (s, e) = (sorted(near[..len].to_vec()), sorted(expected));
            if e.len() > MAX_NEAR {
                assert!(!clear, "{g:?}");
            } else if clear {
                // (A guess that is not clear sends the grasp to the reference: its roots
                // near 0° are noise, and need not agree.)
                assert_eq!(s.len(), e.len(), "{g:?}: {s:?} vs {e:?}");
                for (a, b) in s.iter().zip(&e) {
                    assert_eq!(a.0, b.0, "{g:?}: {s:?} vs {e:?}");
                    assert!((a.1 - b.1).abs() <= 1e-6 * b.1, "{g:?}: {s:?} vs {e:?}");
                }
            }
            if let Guess::At {
                near: f,
                len: fl,
                clear: fc,
                ..
            } = full
            {
                // The same start: the full search's neighbourhood holds it (to the roots'
                // agreement, about 1e-9° at worst).
                if f[..fl].iter().any(|r| (deg(r.1) - at).abs() <= 1e-9) {
                    same_start += 1;
                    assert_eq!((len, clear), (fl, fc), "{g:?}");
                }
            }
        }
        assert!(answered > total * 7 / 10, "{answered} of {total}");
        assert!(same_start > answered * 9 / 10, "{same_start} of {answered}");
    }
}
