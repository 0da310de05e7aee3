//! Exact arithmetic on floating-point expansions (Shewchuk, "Adaptive Precision
//! Floating-Point Arithmetic and Fast Robust Geometric Predicates", 1997).
//!
//! An **expansion** is a short list of doubles whose exact (real) sum is the value it stands
//! for. The functions here keep expansions *non-overlapping* and sorted by increasing
//! magnitude, with zeros eliminated, so that the last component has the sign of the
//! value (and the empty list is exactly zero).
//!
//! ```text
//! two_sum(a, b)      = (s, e):  a + b = s + e exactly,  s = fl(a + b)
//! two_product(a, b)  = (p, e):  a · b = p + e exactly,  p = fl(a · b)   (by FMA)
//! ```
//!
//! Exactness holds as long as no product overflows and no product's rounding error falls
//! into the subnormal range (products of magnitude at least about `2^-969`); the crate's
//! coordinate range ([`crate::MAX_COORDINATE`], [`crate::MIN_EXTENT`]) keeps every
//! product of its predicates there, for unit directions whose components are not tiny
//! against each other (see [`crate::check_grasp_range`]). These are the *cold* paths of
//! the predicates: each one first runs a floating-point filter with a proved error bound
//! and computes an expansion only when the filter cannot decide.

use super::Sign;

/// An exact value: non-overlapping components, increasing magnitude, no zeros, on the
/// stack (the analytic paths allocate nothing), with room for `N` components.
///
/// Every expansion the kernel forms has a length bounded by its construction (zero
/// elimination only shortens), and the capacities are those bounds, checked when the
/// code is compiled: [`sum`] and [`multiply`] refuse (a `const` assertion) an output
/// capacity below `A + B` and `2AB`. A product is 2 components, a difference
/// of products 4, a torque times a cross product `2·4·4 = 32`, a wrench determinant
/// `3·32 = 96`, a minor of two wrench coordinates `2·(2·4·4) = 64`, the orientation of a
/// shadow triangle `3·64 = 192`, and the paper's determinant of three edge lines (a cross
/// product of two force rows of 2 `2·(2·2·2) = 16`, times a torque of 4, `2·16·4 = 128`,
/// three of them `384`, see `paper_signs`). Only in-place accumulation ([`Expansion::add`]
/// in a loop) is bounded by the caller's count, which each caller states.
#[derive(Clone, Copy)]
pub(crate) struct Expansion<const N: usize> {
    len: usize,
    c: [f64; N],
}

impl<const N: usize> std::fmt::Debug for Expansion<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.components()).finish()
    }
}

impl<const N: usize> Expansion<N> {
    /// Exactly zero.
    pub(crate) const fn zero() -> Self {
        Self {
            len: 0,
            c: [0.0; N],
        }
    }

    /// The double `x`, exactly.
    pub(crate) fn of(x: f64) -> Self {
        let mut e = Self::zero();
        e.push(x);
        e
    }

    /// The components, smallest first.
    pub(crate) fn components(&self) -> &[f64] {
        &self.c[..self.len]
    }

    /// Whether the value is exactly zero.
    pub(crate) fn is_zero(&self) -> bool {
        self.len == 0
    }

    /// Appends a component larger than every other one (zeros are dropped).
    fn push(&mut self, x: f64) {
        if x != 0.0 {
            self.c[self.len] = x;
            self.len += 1;
        }
    }

    /// Expansion-Sum in place: `self + f` (`f`'s components grown in one by one). The
    /// result must fit: at most `N` components (the caller's bound).
    pub(crate) fn add<const B: usize>(&mut self, f: &Expansion<B>) {
        for &x in f.components() {
            self.grow(x);
        }
    }

    /// Grow-Expansion in place: `self + b`. At step `i` at most `i` outputs have been
    /// written, so writing over the components already read is safe.
    fn grow(&mut self, b: f64) {
        let mut q = b;
        let mut k = 0;
        for i in 0..self.len {
            let (s, err) = two_sum(q, self.c[i]);
            if err != 0.0 {
                self.c[k] = err;
                k += 1;
            }
            q = s;
        }
        self.len = k;
        self.push(q);
    }

    /// The same value with room for `M ≥ N` components.
    fn widen<const M: usize>(&self) -> Expansion<M> {
        const { assert!(M >= N, "an expansion cannot shrink") };
        let mut out = Expansion::<M>::zero();
        out.c[..self.len].copy_from_slice(self.components());
        out.len = self.len;
        out
    }

    /// `self · 2^k` exactly, for a power of two `p = 2^k` that moves no component out
    /// of the normal doubles (the caller's range); the length is unchanged, since every
    /// product is exact.
    pub(crate) fn scaled_by_power_of_two(&self, p: f64) -> Self {
        let mut out = *self;
        for x in &mut out.c[..out.len] {
            *x *= p;
        }
        out
    }
}

/// Knuth's TwoSum: `a + b = s + e` exactly with `s = fl(a + b)`.
#[inline]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bv = s - a;
    let av = s - bv;
    (s, (a - av) + (b - bv))
}

/// `a · b = p + e` exactly with `p = fl(a · b)`: the error is the fused multiply-add
/// `a·b − p`, rounded once (and exactly representable when nothing underflows).
#[inline]
pub(crate) fn two_product(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// The exact product `a · b`.
pub(crate) fn product(a: f64, b: f64) -> Expansion<2> {
    let (p, e) = two_product(a, b);
    let mut out = Expansion::zero();
    out.push(e);
    out.grow(p);
    out
}

/// The exact `a·b − c·d`.
pub(crate) fn product_difference(a: f64, b: f64, c: f64, d: f64) -> Expansion<4> {
    sum(&product(a, b), &product(-c, d))
}

/// `e + f` exactly (Expansion-Sum: `f`'s components grown into `e` one by one), with
/// room for `C ≥ A + B` components.
pub(crate) fn sum<const A: usize, const B: usize, const C: usize>(
    e: &Expansion<A>,
    f: &Expansion<B>,
) -> Expansion<C> {
    const { assert!(C >= A + B, "a sum needs A + B components") };
    let mut out = e.widen::<C>();
    out.add(f);
    out
}

/// `−e` exactly.
pub(crate) fn negate<const A: usize>(e: &Expansion<A>) -> Expansion<A> {
    let mut out = *e;
    for x in &mut out.c[..out.len] {
        *x = -*x;
    }
    out
}

/// Shewchuk's Scale-Expansion with zero elimination: `e · b` exactly, into `out` (its old
/// value overwritten; its room `C ≥ 2A` is the caller's assertion), so that a loop
/// reuses one buffer.
fn scale_into<const A: usize, const C: usize>(e: &Expansion<A>, b: f64, out: &mut Expansion<C>) {
    out.len = 0;
    let Some((&first, rest)) = e.components().split_first() else {
        return;
    };
    let (mut q, low) = two_product(first, b);
    out.push(low);
    for &x in rest {
        let (p, pe) = two_product(x, b);
        let (s, se) = two_sum(q, pe);
        out.push(se);
        let (t, te) = two_sum(p, s);
        out.push(te);
        q = t;
    }
    out.push(q);
}

/// `e · f` exactly: the sum of `e` scaled by each component of `f` (each at most `2A`
/// components, `B` of them), with room for `C ≥ 2AB` components.
pub(crate) fn multiply<const A: usize, const B: usize, const C: usize>(
    e: &Expansion<A>,
    f: &Expansion<B>,
) -> Expansion<C> {
    const { assert!(C >= 2 * A * B, "a product needs 2AB components") };
    let mut out = Expansion::zero();
    // One buffer for every partial product (at most 2A ≤ C components each).
    let mut part = Expansion::<C>::zero();
    for &x in f.components() {
        scale_into(e, x, &mut part);
        out.add(&part);
    }
    out
}

/// The sign of an expansion's value: that of its largest (last) component.
pub(crate) fn sign<const A: usize>(e: &Expansion<A>) -> Sign {
    match e.components().last() {
        None => Sign::Zero,
        Some(&x) if x > 0.0 => Sign::Positive,
        Some(_) => Sign::Negative,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value of a small expansion as an i128 multiple of `2^-k` (the test's oracle).
    fn as_int<const N: usize>(e: &Expansion<N>, k: i32) -> i128 {
        e.components()
            .iter()
            .map(|&x| {
                let v = x * 2f64.powi(k);
                assert_eq!(v.fract(), 0.0, "{x:e} is not a multiple of 2^-{k}");
                v as i128
            })
            .sum()
    }

    #[test]
    fn products_and_sums_are_exact_against_integers() {
        let mut next = crate::predicate::tests::stream(0x005e_ed0f_e7a5);
        // Integers below 2^30 scaled by 2^-15: products of two are multiples of 2^-30
        // (60 bits: rounded in doubles), of four multiples of 2^-60 below 2^60, so i128
        // holds every value exactly.
        let int = |x: f64| (x * 2f64.powi(30)).trunc() * 2f64.powi(-15);
        let big = |x: f64| (x * 2f64.powi(15)) as i128;
        let mut rounded = 0;
        for _ in 0..20_000 {
            let (a, b, c, d) = (int(next()), int(next()), int(next()), int(next()));
            let e = product_difference(a, b, c, d);
            let want = big(a) * big(b) - big(c) * big(d);
            assert_eq!(as_int(&e, 30), want);
            rounded += usize::from((a * b - c * d) * 2f64.powi(30) != want as f64);
            let m = multiply::<4, 2, 16>(&e, &product(a, c));
            assert_eq!(as_int(&m, 60), want * big(a) * big(c));
            assert_eq!(sign(&m), Sign::of((want * big(a) * big(c)) as f64));
            let mut g = m;
            g.grow(-1.5);
            assert_eq!(as_int(&g, 60), want * big(a) * big(c) - (3i128 << 59));
            for w in g.components().windows(2) {
                assert!(w[0].abs() < w[1].abs(), "not increasing: {g:?}");
            }
        }
        assert!(rounded > 5_000, "{rounded}");
        // Scaling by powers of two keeps the value exact and the length.
        let e = product_difference(3.0 + 2f64.powi(-40), 5.0, 7.0, 1.0 / 3.0);
        for k in [-60, -1, 0, 3, 200] {
            let p = 2f64.powi(k);
            let s = e.scaled_by_power_of_two(p);
            assert_eq!(s.components().len(), e.components().len());
            for (x, y) in s.components().iter().zip(e.components()) {
                assert_eq!(*x, y * p);
            }
            assert_eq!(sign(&e.scaled_by_power_of_two(-p)), Sign::Negative);
        }
        assert!(product_difference(3.0, 5.0, 5.0, 3.0).is_zero());
        assert_eq!(sign(&negate(&product(2.0, 3.0))), Sign::Negative);
    }
}
