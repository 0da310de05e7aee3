//! Seeded input generation: mutations of seed inputs and hostile numbers.

use trigrasp::grasps::GraspRng;

/// Tokens that break parsers and numerics, inserted by [`Mutator::text`].
const TOKENS: [&str; 24] = [
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e309",
    "-1e309",
    "1e150",
    "1e-150",
    "5e-324",
    "-0",
    "2.2250738585072014e-308",
    "\0",
    "\"",
    ",",
    "\n",
    "\r\n",
    "[",
    "]",
    "=",
    "{",
    "}",
    "\u{feff}",
    "\u{fffd}",
    "99999999999999999999999999999999999999",
];

/// Doubles that stress the numerics, drawn by [`Mutator::float`].
const FLOATS: [f64; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    1e150,
    -1e150,
    1e-150,
    5e-324,
    -5e-324,
    f64::MIN_POSITIVE,
    f64::MAX,
    f64::EPSILON,
    1.0 + f64::EPSILON,
    1e100,
    1e-100,
    0.5,
];

/// A seeded source of fuzz inputs.
pub struct Mutator {
    rng: GraspRng,
}

impl Mutator {
    /// The stream for iteration `iteration` of a run with `seed`.
    pub fn new(seed: u64, iteration: u64) -> Self {
        Self {
            rng: GraspRng::new(seed, iteration),
        }
    }

    /// A uniform index below `n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        self.rng.below(n as u64) as usize
    }

    /// A uniform double in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        self.rng.uniform()
    }

    /// A double: a hostile value, a random bit pattern, or a small ordinary number.
    pub fn float(&mut self) -> f64 {
        match self.below(8) {
            0 | 1 => FLOATS[self.below(FLOATS.len())],
            2 => f64::from_bits(self.rng.below(u64::MAX)),
            3 => (self.below(21) as f64 - 10.0) / 2.0,
            _ => self.rng.range(-10.0, 10.0),
        }
    }

    /// `seed` changed by 1 to 8 random mutations.
    pub fn text(&mut self, seed: &[u8], others: &[&[u8]]) -> Vec<u8> {
        let mut s = seed.to_vec();
        for _ in 0..1 + self.below(8) {
            let at = if s.is_empty() {
                0
            } else {
                self.below(s.len() + 1)
            };
            match self.below(7) {
                0 if !s.is_empty() => {
                    let i = at.min(s.len() - 1);
                    s[i] ^= 1 << self.below(8);
                }
                1 => {
                    let t = TOKENS[self.below(TOKENS.len())].as_bytes();
                    s.splice(at..at, t.iter().copied());
                }
                2 if !s.is_empty() => {
                    let end = (at + self.below(32)).min(s.len());
                    s.drain(at.min(end)..end);
                }
                3 if !s.is_empty() => {
                    let end = (at + self.below(64)).min(s.len());
                    let piece = s[at.min(end)..end].to_vec();
                    s.splice(at..at, piece);
                }
                4 if !others.is_empty() => {
                    let o = others[self.below(others.len())];
                    let a = self.below(o.len().max(1));
                    let end = (a + self.below(200)).min(o.len());
                    s.splice(at..at, o[a.min(end)..end].iter().copied());
                }
                5 => {
                    let b = self.below(256) as u8;
                    s.insert(at, b);
                }
                _ => {
                    // A number in the text replaced by a hostile one.
                    let f = format!("{:?}", self.float());
                    s.splice(at..at, f.bytes());
                }
            }
        }
        s
    }
}
