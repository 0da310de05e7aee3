//! The margin of [`super::wrench_test`], its 15 planes computed side by side.
//!
//! Each plane's arithmetic is the one written out below, operation for operation (the
//! same products, sums, square roots and quotients in the same order), so every plane
//! gives the same bits as when the planes were taken one at a time (a zero may change
//! its sign, which [`super::wrench_test`] never shows: it signs every zero by the
//! verdict). Laid out as arrays over the planes and compiled for AVX2 and AVX-512 as the
//! batch paths are, the planes run eight (or four) at a time, where a quotient or a
//! square root costs a fraction of its scalar time.
//!
//! ```text
//! n = w_a × w_b = (a_y b_z − a_z b_y,  a_z b_x − a_x b_z,  a_x b_y − a_y b_x)
//! |n| = √((n_x² + n_y²) + n_z²),   sine = |n| · (1/|w_a|) · (1/|w_b|)
//! u = (n_x/|n|, n_y/|n|, n_z/|n|)
//! v_c = ((u_x c_x + u_y c_y) + u_z c_z) · (1/|w_c|)      for the four c ∉ {a, b}
//! plane margin = min(max_c v_c, −min_c v_c);  left out if sine is NaN or ≤ the bound
//! margin = min over the planes kept (+∞ if none is)
//! ```

use nalgebra::Vector3;

use super::{MARGIN_PLANE_MIN_SINE, PAIRS};
use crate::batch_body::{compiled_copies, Body};

/// The planes, padded to 16 lanes with a copy of the first pair (its lane is never kept).
const LANES: usize = 16;

const fn lane_pairs() -> ([usize; LANES], [usize; LANES]) {
    let (mut a, mut b) = ([0; LANES], [0; LANES]);
    let mut p = 0;
    while p < LANES {
        let (x, y) = PAIRS[if p < PAIRS.len() { p } else { 0 }];
        a[p] = x;
        b[p] = y;
        p += 1;
    }
    (a, b)
}

const LANE_A: [usize; LANES] = lane_pairs().0;
const LANE_B: [usize; LANES] = lane_pairs().1;

/// The smallest plane margin of the six wrenches `w` (unsigned: the caller gives it the
/// verdict's sign); `+∞` when every pair is within [`MARGIN_PLANE_MIN_SINE`] of parallel.
/// Runs the fastest compiled copy the CPU has.
pub(super) fn min_plane_margin(w: &[Vector3<f64>; 6]) -> f64 {
    min_plane_margin_in(Body::best(), w)
}

compiled_copies!(min_plane_margin_in, (w: &[Vector3<f64>; 6]) -> f64, margin_body);

/// The body of [`min_plane_margin`], inlined into each compiled copy.
#[inline(always)]
fn margin_body(w: &[Vector3<f64>; 6]) -> f64 {
    // Plain loops, not `map`: each is inlined into the compiled copy.
    let (mut x, mut y, mut z, mut inv) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
    for c in 0..6 {
        let v = w[c];
        (x[c], y[c], z[c]) = (v.x, v.y, v.z);
        inv[c] = 1.0 / ((v.x * v.x + v.y * v.y) + v.z * v.z).sqrt();
    }
    let lane = |of: &[f64; 6], at: &[usize; LANES]| {
        let mut l = [0.0; LANES];
        for p in 0..LANES {
            l[p] = of[at[p]];
        }
        l
    };
    let (ax, ay, az) = (lane(&x, &LANE_A), lane(&y, &LANE_A), lane(&z, &LANE_A));
    let (bx, by, bz) = (lane(&x, &LANE_B), lane(&y, &LANE_B), lane(&z, &LANE_B));
    let (inv_a, inv_b) = (lane(&inv, &LANE_A), lane(&inv, &LANE_B));

    let (mut ux, mut uy, mut uz) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
    let mut kept = [false; LANES];
    for p in 0..LANES {
        let nx = ay[p] * bz[p] - az[p] * by[p];
        let ny = az[p] * bx[p] - ax[p] * bz[p];
        let nz = ax[p] * by[p] - ay[p] * bx[p];
        let len = ((nx * nx + ny * ny) + nz * nz).sqrt();
        let sine = len * inv_a[p] * inv_b[p];
        kept[p] = p < PAIRS.len() && sine > MARGIN_PLANE_MIN_SINE;
        ux[p] = nx / len;
        uy[p] = ny / len;
        uz[p] = nz / len;
    }

    let (mut hi, mut lo) = ([f64::NEG_INFINITY; LANES], [f64::INFINITY; LANES]);
    for c in 0..6 {
        for p in 0..LANES {
            let v = ((ux[p] * x[c] + uy[p] * y[c]) + uz[p] * z[c]) * inv[c];
            let other = c != LANE_A[p] && c != LANE_B[p];
            hi[p] = if other { hi[p].max(v) } else { hi[p] };
            lo[p] = if other { lo[p].min(v) } else { lo[p] };
        }
    }

    let mut m = [f64::INFINITY; LANES];
    for p in 0..LANES {
        let plane = hi[p].min(-lo[p]);
        m[p] = if kept[p] { plane } else { f64::INFINITY };
    }
    // The minimum by halves (no value is NaN, so the order changes at most a zero's sign).
    let mut width = LANES / 2;
    while width > 0 {
        for p in 0..width {
            m[p] = m[p].min(m[p + width]);
        }
        width /= 2;
    }
    m[0]
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point2, Vector2, Vector3};

    use super::super::{frame_wrenches, signed_like, MARGIN_PLANE_MIN_SINE, PAIRS};
    use super::{min_plane_margin, min_plane_margin_in};
    use crate::batch_body::Body;
    use crate::{paper_trapezoid, wrench_test, Contact, Friction, Grasp};

    /// The margin as it was computed before the planes were laid side by side, one
    /// plane at a time with nalgebra's own products: the oracle.
    fn one_plane_at_a_time(w: &[Vector3<f64>; 6]) -> f64 {
        let inv = w.map(|x| 1.0 / x.norm());
        let plane = |a: usize, b: usize| {
            let n = w[a].cross(&w[b]);
            let len = n.norm();
            let sine = len * inv[a] * inv[b];
            if sine.is_nan() || sine <= MARGIN_PLANE_MIN_SINE {
                return None;
            }
            let u = n / len;
            let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
            for (c, wc) in w.iter().enumerate() {
                if c != a && c != b {
                    let v = u.dot(wc) * inv[c];
                    hi = hi.max(v);
                    lo = lo.min(v);
                }
            }
            Some(hi.min(-lo))
        };
        PAIRS
            .iter()
            .filter_map(|&(a, b)| plane(a, b))
            .fold(f64::INFINITY, f64::min)
    }

    /// Trapezoid grasps (two contacts on one edge, often), lattice grasps with axis and
    /// diagonal normals (exact zeros and parallel wrenches), grasps with two contacts at
    /// one point, free grasps far from the origin, at half-angles from 1e-15° to 89.9°.
    fn grasps(n: usize) -> Vec<Grasp> {
        let mut r = crate::predicate::tests::unit_stream(19);
        let t = paper_trapezoid();
        let angles = [1e-15, 1e-6, 0.5, 10.0, 30.0, 45.0, 60.0, 89.9];
        let normals = [
            (1.0, 0.0),
            (0.0, 1.0),
            (-1.0, 0.0),
            (0.0, -1.0),
            (1.0, 1.0),
            (-1.0, 1.0),
        ];
        (0..n)
            .map(|k| {
                let f = Friction::from_half_angle_deg(if k % 3 == 0 {
                    angles[(r() * 8.0) as usize]
                } else {
                    0.01 + 89.9 * r()
                })
                .unwrap();
                let mut c = [(); 3].map(|_| match k % 4 {
                    0 | 1 => loop {
                        if let Ok(c) = t.contact_at_arc(r() * t.perimeter()) {
                            break c;
                        }
                    },
                    2 => {
                        let (nx, ny) = normals[(r() * 6.0) as usize];
                        let p = Point2::new((r() * 7.0).floor() - 3.0, (r() * 7.0).floor() - 3.0);
                        Contact::new(p, Vector2::new(nx, ny)).unwrap()
                    }
                    _ => {
                        let a = r() * std::f64::consts::TAU;
                        let p = Point2::new(1e6 + r(), -3e5 + r());
                        Contact::new(p, Vector2::new(a.cos(), a.sin())).unwrap()
                    }
                });
                if k % 7 == 0 {
                    c[2] = Contact::new(c[0].point, c[2].normal).unwrap();
                }
                Grasp::new(c, f)
            })
            .collect()
    }

    #[test]
    fn the_planes_side_by_side_give_the_one_at_a_time_bits() {
        let gs = grasps(60_000);
        let mut finite = 0;
        for (k, g) in gs.iter().enumerate() {
            let w = frame_wrenches(g);
            let slow = one_plane_at_a_time(&w);
            for copy in Body::ALL {
                let fast = min_plane_margin_in(copy, &w);
                // A zero may come out with either sign (the order of a vector max of ±0).
                let same = fast.to_bits() == slow.to_bits() || (fast == 0.0 && slow == 0.0);
                assert!(same, "grasp {k}, {copy:?}: {fast:e} against {slow:e}");
            }
            let fast = min_plane_margin(&w);
            // `wrench_test` gives every zero the verdict's sign.
            let out = wrench_test(g);
            assert_eq!(
                out.margin.to_bits(),
                signed_like(slow, out.verdict).to_bits(),
                "grasp {k}"
            );
            finite += usize::from(fast.is_finite());
        }
        // The set reaches both kinds: grasps with planes, and grasps without any.
        assert!(
            finite > 50_000 && finite < gs.len(),
            "{finite} finite margins"
        );
    }

    #[test]
    fn wrenches_on_one_line_keep_no_plane() {
        let c = |x: f64| Contact::new(Point2::new(x, 0.0), Vector2::new(0.0, 1.0)).unwrap();
        let ray = Friction::from_half_angle_deg(1e-15).unwrap();
        let w = frame_wrenches(&Grasp::new([c(0.0), c(0.0), c(0.0)], ray));
        assert_eq!(min_plane_margin(&w), f64::INFINITY);
        assert_eq!(one_plane_at_a_time(&w), f64::INFINITY);
    }
}
