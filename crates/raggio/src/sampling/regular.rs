//! The regular pattern: sub-pixel centres on a grid (RTFGU §4.1).

use super::{grid, Pcg32, Sampler};

/// Samples at the centres of a `columns × rows` grid of cells (see [`super::grid`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Regular;

impl Sampler for Regular {
    fn pixel_samples(&self, _: &mut Pcg32, out: &mut [[f64; 2]]) {
        let (cols, rows) = grid(out.len());
        for (i, s) in out.iter_mut().enumerate() {
            let (cx, cy) = (i % cols, i / cols);
            *s = [
                (cx as f64 + 0.5) / cols as f64,
                (cy as f64 + 0.5) / rows as f64,
            ];
        }
    }
}
