//! The n-rooks (Latin hypercube) pattern: one sample in each row and each column of an
//! `n × n` grid (Shirley 1991; RTFGU §5.2.3).

use super::{shuffle_axis, Pcg32, Sampler, ONE_MINUS};

/// `n` samples, one per column and one per row of the `n × n` grid of the pixel: good
/// 1D projections (thin horizontal and vertical features), though the 2D distribution
/// can be poor.
#[derive(Clone, Copy, Debug, Default)]
pub struct NRooks;

impl Sampler for NRooks {
    fn pixel_samples(&self, rng: &mut Pcg32, out: &mut [[f64; 2]]) {
        let n = out.len() as f64;
        // Jitter along the diagonal: sample k in cell (k, k)…
        for (k, s) in out.iter_mut().enumerate() {
            let x = (k as f64 + rng.next_f64()) / n;
            let y = (k as f64 + rng.next_f64()) / n;
            *s = [x.min(ONE_MINUS), y.min(ONE_MINUS)];
        }
        // …then permute the x coordinates among the samples: every column and every row
        // still holds exactly one sample (RTFGU §5.2.3). The permutation comes from this
        // pixel's own stream, so neighbouring pixels get different patterns (§5.3).
        shuffle_axis(rng, out, 0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_sample_per_row_and_column() {
        for n in [2usize, 3, 5, 16, 64] {
            let mut out = vec![[0.0; 2]; n];
            let mut rng = Pcg32::new(5, n as u64);
            for _ in 0..20 {
                NRooks.pixel_samples(&mut rng, &mut out);
                let mut cols = vec![0; n];
                let mut rows = vec![0; n];
                for s in &out {
                    cols[(s[0] * n as f64) as usize] += 1;
                    rows[(s[1] * n as f64) as usize] += 1;
                }
                assert!(cols.iter().all(|&c| c == 1), "{cols:?}");
                assert!(rows.iter().all(|&c| c == 1), "{rows:?}");
            }
        }
    }
}
