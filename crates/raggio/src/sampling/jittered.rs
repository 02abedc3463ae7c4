//! The jittered (stratified) pattern: one random sample per cell (RTFGU §5.2.2).

use super::{grid, Pcg32, Sampler, ONE_MINUS};

/// One uniform sample in each cell of a `columns × rows` grid (see [`super::grid`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Jittered;

impl Sampler for Jittered {
    fn pixel_samples(&self, rng: &mut Pcg32, out: &mut [[f64; 2]]) {
        let (cols, rows) = grid(out.len());
        let (sx, sy) = (1.0 / cols as f64, 1.0 / rows as f64);
        // Row by row (cols × rows = len): the cell of sample i is (i mod cols, i div
        // cols), without an integer division per sample.
        for (cy, row) in out.chunks_exact_mut(cols).enumerate() {
            for (cx, s) in row.iter_mut().enumerate() {
                let x = (cx as f64 + rng.next_f64()) * sx;
                let y = (cy as f64 + rng.next_f64()) * sy;
                // (k + u)/n with u < 1 can round up to 1.0 only for huge n; keep [0, 1).
                *s = [x.min(ONE_MINUS), y.min(ONE_MINUS)];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_sample_per_stratum() {
        let mut out = vec![[0.0; 2]; 12];
        let mut rng = Pcg32::new(9, 9);
        Jittered.pixel_samples(&mut rng, &mut out);
        let (cols, rows) = grid(12);
        let mut seen = vec![0; 12];
        for s in &out {
            let cell = (s[1] * rows as f64) as usize * cols + (s[0] * cols as f64) as usize;
            seen[cell] += 1;
        }
        assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
    }
}
