//! The Hammersley point set (RTFGU §5.2.5; pbrt-v4 §8.6.1), scrambled per pixel.

use super::{Pcg32, Sampler};

/// The base-2 radical inverse Φ₂(i): the binary digits of `i` mirrored about the point,
/// `Φ₂(Σ dₖ 2ᵏ) = Σ dₖ 2⁻ᵏ⁻¹` (van der Corput). Exact: it is the 32-bit reversal of `i`
/// over 2³², which an f64 holds without rounding.
#[inline]
pub fn radical_inverse_2(i: u32) -> f64 {
    f64::from(i.reverse_bits()) * (1.0 / 4294967296.0)
}

/// The `i`-th of `n` Hammersley points, `(i/n, Φ₂(i))`.
#[inline]
pub fn hammersley(i: u32, n: u32) -> [f64; 2] {
    [f64::from(i) / f64::from(n), radical_inverse_2(i)]
}

/// The Hammersley set of `n` points, with the digits of y scrambled per pixel by an
/// XOR with random bits (Kollig and Keller, "Efficient Multidimensional Sampling", 2002;
/// pbrt-v4 §8.7.2): XOR permutes the elementary intervals among themselves, so the
/// stratification of the set is kept while neighbouring pixels no longer share one
/// pattern (RTFGU §5.3's shuffled sets).
#[derive(Clone, Copy, Debug, Default)]
pub struct Hammersley;

impl Sampler for Hammersley {
    fn pixel_samples(&self, rng: &mut Pcg32, out: &mut [[f64; 2]]) {
        let n = out.len() as u32;
        let scramble = rng.next_u32();
        for (i, s) in (0u32..).zip(out.iter_mut()) {
            let y = (i.reverse_bits() ^ scramble) as f64 * (1.0 / 4294967296.0);
            *s = [f64::from(i) / f64::from(n), y];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Φ_b(i) by its definition, digit by digit, in exact rationals (numerator over bᵏ).
    fn radical_inverse_by_digits(mut i: u64, b: u64) -> f64 {
        let (mut num, mut den) = (0u64, 1u64);
        while i > 0 {
            num = num * b + i % b;
            den *= b;
            i /= b;
        }
        num as f64 / den as f64
    }

    #[test]
    fn matches_the_radical_inverse_definition_exactly() {
        for i in (0..5000u32).chain([65535, 65536, 1 << 31, u32::MAX - 1]) {
            assert_eq!(
                radical_inverse_2(i),
                radical_inverse_by_digits(u64::from(i), 2)
            );
        }
        assert_eq!(radical_inverse_2(1), 0.5);
        assert_eq!(radical_inverse_2(6), 0.375); // 110₂ → 0.011₂
        for n in [2u32, 16, 100] {
            for i in 0..n {
                let want = [
                    i as f64 / n as f64,
                    radical_inverse_by_digits(u64::from(i), 2),
                ];
                assert_eq!(hammersley(i, n), want);
            }
        }
    }

    #[test]
    fn scrambling_keeps_the_elementary_intervals() {
        // n = 2^m Hammersley points are a (0, m, 2)-net: every 2^a × 2^(m−a) box holds one.
        let m = 6;
        let n = 1usize << m;
        let mut out = vec![[0.0; 2]; n];
        Hammersley.pixel_samples(&mut Pcg32::new(3, 8), &mut out);
        for a in 0..=m {
            let (cx, cy) = (1usize << a, 1usize << (m - a));
            let mut boxes = vec![0; n];
            for s in &out {
                boxes[(s[1] * cy as f64) as usize * cx + (s[0] * cx as f64) as usize] += 1;
            }
            assert!(boxes.iter().all(|&c| c == 1), "a = {a}: {boxes:?}");
        }
    }
}
