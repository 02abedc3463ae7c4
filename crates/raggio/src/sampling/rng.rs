//! PCG32, a small, fast, statistically good generator (M. E. O'Neill, "PCG: A Family of
//! Simple Fast Space-Efficient Statistically Good Algorithms for Random Number
//! Generation", 2014; the same generator pbrt-v4 uses).

/// The PCG32 generator (XSH-RR output on a 64-bit LCG).
#[derive(Clone, Debug)]
pub struct Pcg32 {
    state: u64,
    inc: u64,
}

const MULTIPLIER: u64 = 6364136223846793005;

impl Pcg32 {
    /// A generator on `stream` started from `seed`. Different streams give independent
    /// sequences: raggio uses the pixel index as the stream, so each pixel's samples
    /// depend only on the seed and the pixel, not on the thread or tile order.
    pub fn new(seed: u64, stream: u64) -> Pcg32 {
        let mut rng = Pcg32 {
            state: 0,
            inc: (stream << 1) | 1,
        };
        rng.next_u32();
        rng.state = rng.state.wrapping_add(seed);
        rng.next_u32();
        rng
    }

    /// The next 32 uniformly distributed bits.
    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(MULTIPLIER).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// A uniform integer in `[0, bound)` (`bound ≥ 1`), without the bias of `% bound`:
    /// Lemire's multiply-and-reject ("Fast Random Integer Generation in an Interval",
    /// 2019).
    #[inline]
    pub fn bounded(&mut self, bound: u32) -> u32 {
        debug_assert!(bound > 0);
        let mut m = u64::from(self.next_u32()) * u64::from(bound);
        if (m as u32) < bound {
            let threshold = bound.wrapping_neg() % bound;
            while (m as u32) < threshold {
                m = u64::from(self.next_u32()) * u64::from(bound);
            }
        }
        (m >> 32) as u32
    }

    /// A uniform number in `[0, 1)`.
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        f64::from(self.next_u32()) * (1.0 / 4294967296.0)
    }

    /// A hash of the generator's state, which it does not advance: a key for what
    /// must differ from stream to stream without drawing from it
    /// ([`super::strata::Strata`]).
    pub fn fingerprint(&self) -> u64 {
        super::strata::mix64(self.state ^ super::strata::mix64(self.inc))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_reference_implementation() {
        // pcg32-demo's first outputs for seed 42, stream 54 (pcg-c-basic).
        let mut rng = Pcg32::new(42, 54);
        let got: Vec<u32> = (0..6).map(|_| rng.next_u32()).collect();
        assert_eq!(
            got,
            [0xa15c02b7, 0x7b47f409, 0xba1d3330, 0x83d2f293, 0xbfa4784b, 0xcbed606e]
        );
    }

    #[test]
    fn bounded_stays_below_and_hits_every_value() {
        let mut rng = Pcg32::new(1, 9);
        for bound in [1u32, 2, 3, 7, 100] {
            let mut seen = vec![0u32; bound as usize];
            for _ in 0..(200 * bound) {
                seen[rng.bounded(bound) as usize] += 1;
            }
            // Each value expects 200 hits; a missing or doubled one would be far off.
            assert!(seen.iter().all(|&c| (100..300).contains(&c)), "{seen:?}");
        }
    }

    #[test]
    fn uniform_mean() {
        let mut rng = Pcg32::new(3, 4);
        let n = 100_000;
        let mean: f64 = (0..n).map(|_| rng.next_f64()).sum::<f64>() / f64::from(n);
        // σ of the mean is 1/√(12n) ≈ 0.0009; 5σ.
        assert!((mean - 0.5).abs() < 0.0046, "mean {mean}");
    }
}
