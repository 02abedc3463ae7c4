//! Multi-jittered sampling: jittered and n-rooks at once (Chiu, Shirley and Wang,
//! "Multi-Jittered Sampling", Graphics Gems IV, 1994; RTFGU §5.2.4).

use super::{grid, Pcg32, Sampler, ONE_MINUS};

/// `n = cols × rows` samples (see [`super::grid`]) with one sample in each cell of the
/// `cols × rows` grid **and** one in each column and each row of the fine `n × n` grid.
#[derive(Clone, Copy, Debug, Default)]
pub struct MultiJittered;

impl Sampler for MultiJittered {
    fn pixel_samples(&self, rng: &mut Pcg32, out: &mut [[f64; 2]]) {
        let n = out.len();
        let (cols, rows) = grid(n);
        // The canonical arrangement: the sample of coarse cell (i, j) sits in fine
        // column i·rows + j and fine row j·cols + i, so the fine columns and rows are each
        // used once. Store the fine indices first, as exact integers in the f64s.
        for j in 0..rows {
            for i in 0..cols {
                out[j * cols + i] = [(i * rows + j) as f64, (j * cols + i) as f64];
            }
        }
        // Shuffle the fine x index among the samples of each coarse column (they share
        // the coarse column, so the cells stay one per sample), and the fine y index
        // among those of each coarse row (Chiu–Shirley–Wang's shuffle; Kensler 2013 §2).
        for i in 0..cols {
            for j in (1..rows).rev() {
                let k = rng.bounded((j + 1) as u32) as usize;
                let (a, b) = (j * cols + i, k * cols + i);
                let t = out[a][0];
                out[a][0] = out[b][0];
                out[b][0] = t;
            }
        }
        for j in 0..rows {
            for i in (1..cols).rev() {
                let k = rng.bounded((i + 1) as u32) as usize;
                let (a, b) = (j * cols + i, j * cols + k);
                let t = out[a][1];
                out[a][1] = out[b][1];
                out[b][1] = t;
            }
        }
        // Jitter inside the fine cell.
        let nf = n as f64;
        for s in out.iter_mut() {
            let x = (s[0] + rng.next_f64()) / nf;
            let y = (s[1] + rng.next_f64()) / nf;
            *s = [x.min(ONE_MINUS), y.min(ONE_MINUS)];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_both_n_rooks_and_jittered() {
        for n in [4usize, 8, 9, 12, 16, 64, 7] {
            let (cols, rows) = grid(n);
            let mut out = vec![[0.0; 2]; n];
            let mut rng = Pcg32::new(11, n as u64);
            for _ in 0..20 {
                MultiJittered.pixel_samples(&mut rng, &mut out);
                let mut fine_x = vec![0; n];
                let mut fine_y = vec![0; n];
                let mut cells = vec![0; n];
                for s in &out {
                    assert!((0.0..1.0).contains(&s[0]) && (0.0..1.0).contains(&s[1]));
                    fine_x[(s[0] * n as f64) as usize] += 1;
                    fine_y[(s[1] * n as f64) as usize] += 1;
                    let (cx, cy) = ((s[0] * cols as f64) as usize, (s[1] * rows as f64) as usize);
                    cells[cy * cols + cx] += 1;
                }
                assert!(fine_x.iter().all(|&c| c == 1), "columns {fine_x:?}");
                assert!(fine_y.iter().all(|&c| c == 1), "rows {fine_y:?}");
                assert!(cells.iter().all(|&c| c == 1), "cells {cells:?}");
            }
        }
    }
}
