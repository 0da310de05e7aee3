//! Reproducible per-grasp random numbers.

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The random stream of one grasp: ChaCha8 keyed by the campaign seed, on the stream
/// numbered by the grasp's global index.
///
/// Every grasp draws from its own stream, so results do not depend on the thread count,
/// the order of evaluation or how a campaign is split.
///
/// ```
/// use trigrasp::GraspRng;
/// let a = GraspRng::new(7, 3).uniform();
/// let b = GraspRng::new(7, 3).uniform();
/// assert_eq!(a, b);
/// assert!((0.0..1.0).contains(&a));
/// ```
#[derive(Clone, Debug)]
pub struct GraspRng(ChaCha8Rng);

impl GraspRng {
    /// The stream of grasp `index` in a campaign with seed `seed`.
    pub fn new(seed: u64, index: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index);
        Self(rng)
    }

    /// A uniform double in `[0, 1)`, with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform double in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A uniform index in `0..n` (`n > 0`), by rejection so it is unbiased.
    pub fn below(&mut self, n: u64) -> u64 {
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let x = self.0.next_u64();
            if x < zone {
                return x % n;
            }
        }
    }
}
