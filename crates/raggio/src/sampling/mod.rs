//! Sample patterns inside a pixel (RTFGU ch. 4–5) and the random numbers behind them.

pub mod distribution;
mod hammersley;
mod jittered;
pub mod mapping;
mod multi_jittered;
mod n_rooks;
mod random;
mod regular;
mod rng;
pub mod strata;

pub use hammersley::{hammersley, radical_inverse_2, Hammersley};
pub use jittered::Jittered;
pub use multi_jittered::MultiJittered;
pub use n_rooks::NRooks;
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
    /// One sample per row and per column of the `n × n` grid (RTFGU §5.2.3).
    NRooks,
    /// Jittered and n-rooks at once (Chiu–Shirley–Wang; RTFGU §5.2.4).
    MultiJittered,
    /// The Hammersley set, scrambled per pixel (RTFGU §5.2.5).
    Hammersley,
}

impl SamplerKind {
    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Regular => "regular",
            SamplerKind::Random => "random",
            SamplerKind::Jittered => "jittered",
            SamplerKind::NRooks => "n_rooks",
            SamplerKind::MultiJittered => "multi_jittered",
            SamplerKind::Hammersley => "hammersley",
        }
    }

    /// Every sampler, in the order the scene format lists them.
    pub const ALL: [SamplerKind; 6] = [
        SamplerKind::Jittered,
        SamplerKind::Regular,
        SamplerKind::Random,
        SamplerKind::NRooks,
        SamplerKind::MultiJittered,
        SamplerKind::Hammersley,
    ];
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
            SamplerKind::NRooks => NRooks.pixel_samples(rng, out),
            SamplerKind::MultiJittered => MultiJittered.pixel_samples(rng, out),
            SamplerKind::Hammersley => Hammersley.pixel_samples(rng, out),
        }
    }
}

/// The largest f64 below 1: `(k + u)/n` with `u < 1` can round up to 1.0, which the
/// patterns clamp to this to stay in `[0, 1)`.
pub(crate) const ONE_MINUS: f64 = 1.0 - f64::EPSILON / 2.0;

/// Permutes coordinate `axis` of `out` uniformly at random among the samples
/// (Fisher–Yates), leaving the other coordinate in place.
pub(crate) fn shuffle_axis(rng: &mut Pcg32, out: &mut [[f64; 2]], axis: usize) {
    for i in (1..out.len()).rev() {
        let j = rng.bounded((i + 1) as u32) as usize;
        let t = out[i][axis];
        out[i][axis] = out[j][axis];
        out[j][axis] = t;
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
        for kind in SamplerKind::ALL {
            let mut out = [[0.0; 2]; 1];
            kind.pixel_samples(&mut Pcg32::new(7, 0), &mut out);
            assert_eq!(out, [[0.5, 0.5]]);
        }
    }

    #[test]
    fn samples_stay_in_the_unit_square() {
        for kind in SamplerKind::ALL {
            let mut out = vec![[0.0; 2]; 64];
            let mut rng = Pcg32::new(1, 2);
            for _ in 0..100 {
                kind.pixel_samples(&mut rng, &mut out);
                assert!(out.iter().flatten().all(|&v| (0.0..1.0).contains(&v)));
            }
        }
    }

    /// The canonical form of a pattern's structure: for each sample, which cell of the
    /// `cols × rows` grid and which row and column of the fine `n × n` grid it is in,
    /// sorted, so two patterns with the same multiset of strata compare equal.
    fn strata(out: &[[f64; 2]]) -> (Vec<(usize, usize)>, Vec<usize>, Vec<usize>) {
        let n = out.len();
        let (cols, rows) = grid(n);
        let mut cells: Vec<_> = out
            .iter()
            .map(|s| ((s[0] * cols as f64) as usize, (s[1] * rows as f64) as usize))
            .collect();
        let mut fx: Vec<_> = out.iter().map(|s| (s[0] * n as f64) as usize).collect();
        let mut fy: Vec<_> = out.iter().map(|s| (s[1] * n as f64) as usize).collect();
        cells.sort_unstable();
        fx.sort_unstable();
        fy.sort_unstable();
        (cells, fx, fy)
    }

    #[test]
    fn neighbouring_pixels_get_different_patterns_of_the_same_structure() {
        // RTFGU §5.3: shuffled patterns, so neighbours do not repeat one another. Pixels
        // 41 and 42 of seed 0 draw from their own streams, as render_tile seeds them.
        for kind in [
            SamplerKind::NRooks,
            SamplerKind::MultiJittered,
            SamplerKind::Hammersley,
            SamplerKind::Jittered,
        ] {
            let n = 16;
            let mut a = vec![[0.0; 2]; n];
            let mut b = vec![[0.0; 2]; n];
            kind.pixel_samples(&mut Pcg32::new(0, 41), &mut a);
            kind.pixel_samples(&mut Pcg32::new(0, 42), &mut b);
            assert_ne!(a, b, "{kind:?}");
            // Not just re-jittered inside the same cells: the pairing of x and y strata
            // differs (the fine cells, sorted, of the pattern's samples).
            let fine = |p: &[[f64; 2]]| {
                let mut v: Vec<_> = p
                    .iter()
                    .map(|s| ((s[0] * n as f64) as usize, (s[1] * n as f64) as usize))
                    .collect();
                v.sort_unstable();
                v
            };
            if kind != SamplerKind::Jittered {
                assert_ne!(fine(&a), fine(&b), "{kind:?}");
            }
            let (sa, sb) = (strata(&a), strata(&b));
            // n-rooks keeps the fine rows and columns, jittered the cells, the others both.
            if kind != SamplerKind::NRooks {
                assert_eq!(sa.0, sb.0, "{kind:?} cells");
            }
            if kind != SamplerKind::Jittered {
                assert_eq!((&sa.1, &sa.2), (&sb.1, &sb.2), "{kind:?} rows and columns");
                assert_eq!(sa.1, (0..n).collect::<Vec<_>>(), "{kind:?}");
            }
            // And the same pixel's stream gives the same pattern again (determinism).
            let mut c = vec![[0.0; 2]; n];
            kind.pixel_samples(&mut Pcg32::new(0, 41), &mut c);
            assert_eq!(a, c, "{kind:?}");
        }
    }
}
