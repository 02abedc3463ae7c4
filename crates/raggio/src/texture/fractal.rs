//! Sums of noise over octaves: fractional Brownian motion and turbulence (RTFGU §31.4–31.5;
//! Perlin, "An Image Synthesizer", SIGGRAPH 1985).

use super::noise::LatticeNoise;
use crate::math::Point3;

/// `octaves` copies of a lattice noise, each `lacunarity` times finer and `gain` times
/// weaker than the one before.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fractal {
    /// The base noise.
    pub noise: LatticeNoise,
    /// The number of octaves, `≥ 1`.
    pub octaves: u32,
    /// The frequency ratio of successive octaves, `> 0` (usually 2).
    pub lacunarity: f64,
    /// The amplitude ratio of successive octaves, `≥ 0` (usually ½).
    pub gain: f64,
}

impl Fractal {
    /// `Σ_{i<octaves} gainⁱ · f(lacunarityⁱ · p)` for a per-octave `f`.
    #[inline]
    fn sum(&self, p: Point3, f: impl Fn(f64) -> f64) -> f64 {
        let (mut total, mut amplitude, mut frequency) = (0.0, 1.0, 1.0);
        for _ in 0..self.octaves {
            total += amplitude * f(self.noise.eval(p * frequency));
            amplitude *= self.gain;
            frequency *= self.lacunarity;
        }
        total
    }

    /// Fractional Brownian motion `Σ gainⁱ n(lacunarityⁱ p)`; one octave is the noise itself.
    #[inline]
    pub fn fbm(&self, p: Point3) -> f64 {
        self.sum(p, |n| n)
    }

    /// Turbulence `Σ gainⁱ |n(lacunarityⁱ p)|`, which has creases where the noise crosses 0.
    #[inline]
    pub fn turbulence(&self, p: Point3) -> f64 {
        self.sum(p, f64::abs)
    }

    /// `Σ_{i<octaves} gainⁱ`: [`Self::fbm`] and [`Self::turbulence`] divided by it have the
    /// range of one octave, which is how the textures normalise them.
    pub fn weight(&self) -> f64 {
        (0..self.octaves)
            .fold((0.0, 1.0), |(s, a), _| (s + a, a * self.gain))
            .0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    fn fractal(noise: LatticeNoise, octaves: u32) -> Fractal {
        Fractal {
            noise,
            octaves,
            lacunarity: 2.0,
            gain: 0.5,
        }
    }

    #[test]
    fn one_octave_is_the_base_noise() {
        for noise in [LatticeNoise::Perlin, LatticeNoise::Value] {
            let f = fractal(noise, 1);
            for p in [Vec3::new(0.3, 1.7, -2.2), Vec3::new(10.1, -4.4, 0.9)] {
                assert_eq!(f.fbm(p), noise.eval(p));
                assert_eq!(f.turbulence(p), noise.eval(p).abs());
            }
            assert_eq!(f.weight(), 1.0);
        }
    }

    #[test]
    fn octaves_add_finer_weaker_copies() {
        let p = Vec3::new(0.3, 1.7, -2.2);
        let n = LatticeNoise::Perlin;
        let f = fractal(n, 3);
        let expect = n.eval(p) + 0.5 * n.eval(p * 2.0) + 0.25 * n.eval(p * 4.0);
        assert!((f.fbm(p) - expect).abs() < 1e-15);
        assert_eq!(f.weight(), 1.75);
    }

    #[test]
    fn sums_stay_within_the_weighted_bound() {
        let f = fractal(LatticeNoise::Value, 6);
        let mut rng = crate::sampling::Pcg32::new(1, 2);
        for _ in 0..5_000 {
            let p = Vec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 50.0;
            assert!(f.fbm(p).abs() <= f.weight());
            let t = f.turbulence(p);
            assert!((0.0..=f.weight()).contains(&t));
        }
    }
}
