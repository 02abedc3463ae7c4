//! The box filter (RTFGU §4.1; pbrt-v4 §8.8.1): the plain mean over a square.

use super::{stretch, Reconstruct};

/// `f₁(x) = 1/(2r)` on `[−r, r]`. With `r = ½` the support is the pixel itself and the
/// value the mean of the pixel's samples: the seed's behaviour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxFilter {
    radius: f64,
}

impl BoxFilter {
    /// The box over exactly one pixel.
    pub const PIXEL: BoxFilter = BoxFilter { radius: 0.5 };

    /// A box of `radius` pixels (`radius > 0`).
    pub fn new(radius: f64) -> BoxFilter {
        BoxFilter { radius }
    }
}

impl Reconstruct for BoxFilter {
    fn radius(&self) -> f64 {
        self.radius
    }

    #[inline]
    fn eval_1d(&self, x: f64) -> f64 {
        if x.abs() <= self.radius {
            0.5 / self.radius
        } else {
            0.0
        }
    }

    #[inline]
    fn sample(&self, u: [f64; 2]) -> [f64; 2] {
        [stretch(u[0], self.radius), stretch(u[1], self.radius)]
    }

    fn equal_weights(&self) -> bool {
        true
    }
}
