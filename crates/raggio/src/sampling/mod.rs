//! Sample patterns inside a pixel (RTFGU ch. 4–5) and the random numbers behind them.

mod jittered;
pub mod mapping;
mod random;
mod regular;
mod rng;

pub use jittered::Jittered;
pub use random::Random;
pub use regular::Regular;
pub use rng::Pcg32;

/// A pattern of sample offsets in the unit square `[0, 1)²` of one pixel.
pub trait Sampler: Send + Sync {
    /// Fills `out` with this pixel's sample offsets, drawing any randomness from `rng`.
    fn pixel_samples(&self, rng: &mut Pcg32, out: &mut [[f64; 2]]);
}

/// The samplers raggio knows, chosen with `sampler = "…"` in `[image]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SamplerKind {
    /// A regular grid of sub-pixel centres.
    Regular,
    /// Independent uniform samples.
    Random,
    /// One uniform sample in each cell of a grid (stratified; the default).
    Jittered,
}

impl SamplerKind {
    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Regular => "regular",
            SamplerKind::Random => "random",
            SamplerKind::Jittered => "jittered",
        }
    }
}

impl Sampler for SamplerKind {
    #[inline]
    fn pixel_samples(&self, rng: &mut Pcg32, out: &mut [[f64; 2]]) {
        // One sample is the pixel centre, exactly, whatever the pattern (seed §1).
        if out.len() == 1 {
            out[0] = [0.5, 0.5];
            return;
        }
        match self {
            SamplerKind::Regular => Regular.pixel_samples(rng, out),
            SamplerKind::Random => Random.pixel_samples(rng, out),
            SamplerKind::Jittered => Jittered.pixel_samples(rng, out),
        }
    }
}

/// The strata grid `(columns, rows)` for `n` samples: the factorisation of `n` closest
/// to a square, with at most as many columns as rows (16 → 4×4, 8 → 2×4, 7 → 1×7).
pub fn grid(n: usize) -> (usize, usize) {
    let mut cols = (n as f64).sqrt() as usize;
    while cols > 1 && !n.is_multiple_of(cols) {
        cols -= 1;
    }
    let cols = cols.max(1);
    (cols, n / cols)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids() {
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(16), (4, 4));
        assert_eq!(grid(8), (2, 4));
        assert_eq!(grid(7), (1, 7));
        assert_eq!(grid(12), (3, 4));
        for n in 1..200 {
            let (c, r) = grid(n);
            assert_eq!(c * r, n);
        }
    }

    #[test]
    fn one_sample_is_the_centre_for_every_pattern() {
        for kind in [
            SamplerKind::Regular,
            SamplerKind::Random,
            SamplerKind::Jittered,
        ] {
            let mut out = [[0.0; 2]; 1];
            kind.pixel_samples(&mut Pcg32::new(7, 0), &mut out);
            assert_eq!(out, [[0.5, 0.5]]);
        }
    }

    #[test]
    fn samples_stay_in_the_unit_square() {
        for kind in [
            SamplerKind::Regular,
            SamplerKind::Random,
            SamplerKind::Jittered,
        ] {
            let mut out = vec![[0.0; 2]; 64];
            let mut rng = Pcg32::new(1, 2);
            for _ in 0..100 {
                kind.pixel_samples(&mut rng, &mut out);
                assert!(out.iter().flatten().all(|&v| (0.0..1.0).contains(&v)));
            }
        }
    }
}
