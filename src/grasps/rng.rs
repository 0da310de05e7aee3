//! Reproducible per-grasp random numbers.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The ChaCha8 key of a campaign: the 32-byte seed `rand_chacha`'s
/// `ChaCha8Rng::seed_from_u64(seed)` uses, as eight little-endian words.
///
/// Derive it once and make many [`GraspRng`]s from it ([`GraspRng::with_key`]): the
/// derivation costs as much as drawing a grasp.
///
/// ```
/// use trigrasp::{grasps::GraspRng, grasps::StreamKey};
/// let key = StreamKey::new(7);
/// // Stream 3 of seed 7 starts with this draw in [0, 1), whichever way it is made.
/// assert_eq!(GraspRng::with_key(&key, 3).uniform(), 0.18154186395125538);
/// assert_eq!(GraspRng::new(7, 3).uniform(), 0.18154186395125538);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StreamKey([u32; 8]);

impl StreamKey {
    /// The key of campaign seed `seed`.
    pub fn new(seed: u64) -> Self {
        let bytes = ChaCha8Rng::seed_from_u64(seed).get_seed();
        Self(std::array::from_fn(|i| {
            u32::from_le_bytes([
                bytes[4 * i],
                bytes[4 * i + 1],
                bytes[4 * i + 2],
                bytes[4 * i + 3],
            ])
        }))
    }

    /// The key of another family of streams of the same campaign, told apart by `tag`
    /// (xor-ed into the key's last word): stream `i` of it is independent of stream `i`
    /// of the campaign key, as ChaCha's streams under different keys are. `p_fc`'s
    /// perturbations ([`crate::evaluate::ROBUST_STREAM_TAG`]) draw from one, so that they
    /// never reuse the words a grasp was drawn from.
    ///
    /// ```
    /// use trigrasp::{grasps::GraspRng, grasps::StreamKey};
    /// let key = StreamKey::new(7);
    /// assert_ne!(key.family(1), key);
    /// assert_ne!(GraspRng::with_key(&key.family(1), 3).uniform(), GraspRng::with_key(&key, 3).uniform());
    /// assert_eq!(key.family(0), key);
    /// ```
    pub fn family(self, tag: u32) -> Self {
        let mut words = self.0;
        words[7] ^= tag;
        Self(words)
    }
}

/// The random stream of one grasp: ChaCha8 keyed by the campaign seed, on the stream
/// numbered by the grasp's global index.
///
/// Every grasp draws from its own stream, so results do not depend on the thread count,
/// the order of evaluation or how a campaign is split.
///
/// The words are exactly those of `rand_chacha`'s `ChaCha8Rng` seeded with
/// `seed_from_u64(seed)` on stream `index` (a test compares them), computed one 64-byte
/// block at a time: a grasp needs three or four 64-bit draws, and `rand_chacha` computes
/// four blocks at once.
///
/// ```text
/// block n of stream s:  ChaCha8(constants, key, counter = n, nonce = s)
/// draw k:  word 2k + (word 2k+1 << 32), words in block order
/// ```
///
/// ```
/// use trigrasp::grasps::GraspRng;
/// let mut rng = GraspRng::new(7, 3); // stream 3 of seed 7
/// assert_eq!(rng.uniform(), 0.18154186395125538); // its first draw, on every machine
/// let next = rng.uniform();
/// assert!((0.0..1.0).contains(&next) && next != 0.18154186395125538);
/// ```
#[derive(Clone, Debug)]
pub struct GraspRng {
    /// The block function's input: constants, key, block counter, stream.
    input: [u32; 16],
    /// The current block's output.
    block: [u32; 16],
    /// The next unread word of `block`.
    pos: usize,
}

/// "expand 32-byte k", ChaCha's constants.
const SIGMA: [u32; 4] = [0x6170_7865, 0x3320_646e, 0x7962_2d32, 0x6b20_6574];

impl GraspRng {
    /// The stream of grasp `index` in a campaign with seed `seed`.
    pub fn new(seed: u64, index: u64) -> Self {
        Self::with_key(&StreamKey::new(seed), index)
    }

    /// The stream of grasp `index` in the campaign of `key`.
    pub fn with_key(key: &StreamKey, index: u64) -> Self {
        let mut input = [0u32; 16];
        input[..4].copy_from_slice(&SIGMA);
        input[4..12].copy_from_slice(&key.0);
        // Words 12, 13: the block counter (0); 14, 15: the stream.
        input[14] = index as u32;
        input[15] = (index >> 32) as u32;
        let block = chacha8(&input);
        Self {
            input,
            block,
            pos: 0,
        }
    }

    /// The next 64 random bits.
    fn next_u64(&mut self) -> u64 {
        if self.pos == 16 {
            let counter =
                (u64::from(self.input[13]) << 32 | u64::from(self.input[12])).wrapping_add(1);
            self.input[12] = counter as u32;
            self.input[13] = (counter >> 32) as u32;
            self.block = chacha8(&self.input);
            self.pos = 0;
        }
        let (lo, hi) = (self.block[self.pos], self.block[self.pos + 1]);
        self.pos += 2;
        u64::from(hi) << 32 | u64::from(lo)
    }

    /// A uniform double in `[0, 1)`, with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform double in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A uniform index in `0..n` (`n > 0`), by rejection so it is unbiased.
    pub fn below(&mut self, n: u64) -> u64 {
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let x = self.next_u64();
            if x < zone {
                return x % n;
            }
        }
    }
}

/// The ChaCha block function with 8 rounds (4 double rounds), plus the input.
fn chacha8(input: &[u32; 16]) -> [u32; 16] {
    let mut x = *input;
    let quarter = |x: &mut [u32; 16], a: usize, b: usize, c: usize, d: usize| {
        x[a] = x[a].wrapping_add(x[b]);
        x[d] = (x[d] ^ x[a]).rotate_left(16);
        x[c] = x[c].wrapping_add(x[d]);
        x[b] = (x[b] ^ x[c]).rotate_left(12);
        x[a] = x[a].wrapping_add(x[b]);
        x[d] = (x[d] ^ x[a]).rotate_left(8);
        x[c] = x[c].wrapping_add(x[d]);
        x[b] = (x[b] ^ x[c]).rotate_left(7);
    };
    for _ in 0..4 {
        quarter(&mut x, 0, 4, 8, 12);
        quarter(&mut x, 1, 5, 9, 13);
        quarter(&mut x, 2, 6, 10, 14);
        quarter(&mut x, 3, 7, 11, 15);
        quarter(&mut x, 0, 5, 10, 15);
        quarter(&mut x, 1, 6, 11, 12);
        quarter(&mut x, 2, 7, 8, 13);
        quarter(&mut x, 3, 4, 9, 14);
    }
    for (o, i) in x.iter_mut().zip(input) {
        *o = o.wrapping_add(*i);
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::Rng;

    /// The stream is `rand_chacha`'s, word for word, across block boundaries: every
    /// figure drawn with the earlier `ChaCha8Rng`-backed streams is unchanged.
    #[test]
    fn the_streams_are_rand_chachas_chacha8() {
        for seed in [0, 1, 7, 42, u64::MAX, 1 << 63] {
            let key = StreamKey::new(seed);
            for index in (0..300).chain([1 << 32, (1 << 40) + 5, u64::MAX - 1, u64::MAX]) {
                let mut reference = ChaCha8Rng::seed_from_u64(seed);
                reference.set_stream(index);
                let mut ours = GraspRng::with_key(&key, index);
                for draw in 0..70 {
                    assert_eq!(
                        ours.next_u64(),
                        reference.next_u64(),
                        "seed {seed} stream {index} draw {draw}"
                    );
                }
            }
        }
    }
}
