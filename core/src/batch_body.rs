//! The compiled copies of the batch paths: each body is compiled for the baseline
//! x86-64 (SSE2), AVX2 and AVX-512, and the fastest copy the CPU can run is chosen at
//! run time. Every copy performs the same IEEE operations in the same order (Rust never
//! fuses a multiply and an add on its own), so their results are identical.

/// The compiled copies of a batch body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Body {
    /// Baseline x86-64 (SSE2) or any other target.
    Portable,
    /// Four doubles per instruction.
    Avx2,
    /// Eight doubles per instruction, mask registers for the selects.
    Avx512,
}

impl Body {
    /// Every copy, from the slowest.
    pub(crate) const ALL: [Body; 3] = [Body::Portable, Body::Avx2, Body::Avx512];

    /// The fastest copy this CPU can run.
    pub(crate) fn best() -> Body {
        let best = Body::ALL.into_iter().rev().find(|b| b.supported());
        best.unwrap_or(Body::Portable)
    }

    /// Whether this CPU can run the copy.
    pub(crate) fn supported(self) -> bool {
        match self {
            Body::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Body::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Body::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
}

/// Defines `fn $run(copy: Body, input: $input, out: &mut [Verdict])`, which runs the
/// body `$body` (an `#[inline(always)]` function of the same signature without `copy`)
/// compiled for `copy`: the AVX2 and AVX-512 copies are functions of the module that
/// expands it, beside the body, as if written there; a copy the CPU cannot run falls
/// back to the portable one. The second form takes any signature:
/// `compiled_copies!($run, (a: A, b: B) -> R, $body)` defines
/// `fn $run(copy: Body, a: A, b: B) -> R`.
macro_rules! compiled_copies {
    ($run:ident, ($($arg:ident: $ty:ty),*) -> $ret:ty, $body:path) => {
        fn $run(copy: $crate::batch_body::Body, $($arg: $ty),*) -> $ret {
            /// The body compiled for AVX2 (four doubles per instruction).
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2")]
            fn avx2($($arg: $ty),*) -> $ret {
                $body($($arg),*)
            }
            /// The body compiled for AVX-512 (eight doubles per instruction, mask
            /// registers for the selects).
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx512f")]
            fn avx512($($arg: $ty),*) -> $ret {
                $body($($arg),*)
            }
            use $crate::batch_body::Body;
            match copy {
                #[cfg(target_arch = "x86_64")]
                #[allow(unsafe_code)]
                // SAFETY: the CPU has the copy's target feature (`supported`), the one
                // requirement of calling a `#[target_feature]` function.
                Body::Avx2 | Body::Avx512 if copy.supported() => unsafe {
                    if copy == Body::Avx512 {
                        avx512($($arg),*)
                    } else {
                        avx2($($arg),*)
                    }
                },
                _ => $body($($arg),*),
            }
        }
    };
    ($run:ident, $input:ty, $body:path) => {
        $crate::batch_body::compiled_copies!(
            $run,
            (input: $input, out: &mut [$crate::Verdict]) -> (),
            $body
        );
    };
}
pub(crate) use compiled_copies;

#[cfg(test)]
pub(crate) mod tests {
    use crate::{paper_trapezoid, Contact, Friction, Grasp};
    use nalgebra::{Point2, Vector2};

    /// 100,000 grasps for the compiled copies' tests: even ones on the paper's trapezoid
    /// at 10°, odd ones free in the unit square at a half-angle uniform in `degrees`.
    pub(crate) fn grasps(seed: u64, (lo, hi): (f64, f64)) -> Vec<Grasp> {
        let mut next = crate::predicate::tests::unit_stream(seed);
        let t = paper_trapezoid();
        (0..100_000)
            .map(|n| {
                let deg = if n % 2 == 0 {
                    10.0
                } else {
                    lo + (hi - lo) * next()
                };
                let c = [(); 3].map(|_| {
                    if n % 2 == 0 {
                        loop {
                            if let Ok(c) = t.contact_at_arc(next() * t.perimeter()) {
                                break c;
                            }
                        }
                    } else {
                        let a = next() * std::f64::consts::TAU;
                        let p = Point2::new(next(), next());
                        Contact::new(p, Vector2::new(a.cos(), a.sin())).unwrap()
                    }
                });
                Grasp::new(c, Friction::from_half_angle_deg(deg).unwrap())
            })
            .collect()
    }
}
