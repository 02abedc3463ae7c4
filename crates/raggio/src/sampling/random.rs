//! The random pattern: independent uniform samples (RTFGU §5.2).

use super::{Pcg32, Sampler};

/// Independent uniform samples over the pixel.
#[derive(Clone, Copy, Debug, Default)]
pub struct Random;

impl Sampler for Random {
    fn pixel_samples(&self, rng: &mut Pcg32, out: &mut [[f64; 2]]) {
        for s in out.iter_mut() {
            *s = [rng.next_f64(), rng.next_f64()];
        }
    }
}
