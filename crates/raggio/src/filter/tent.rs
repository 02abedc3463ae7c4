//! The tent (triangle) filter (pbrt-v4 §8.8.2).

use super::Reconstruct;

/// `f₁(x) = max(0, r − |x|) / r²`: weights fall linearly to zero at the radius. With
/// `r = 1` it is linear interpolation between pixel centres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tent {
    radius: f64,
}

impl Tent {
    /// A tent of `radius` pixels (`radius > 0`).
    pub fn new(radius: f64) -> Tent {
        Tent { radius }
    }

    /// Inverts the tent's CDF `F(x) = ½ (1 + x/r)²` for `x ≤ 0` and
    /// `1 − ½ (1 − x/r)²` for `x ≥ 0`, so that `x` has density `f₁` (pbrt-v4 §A.4.1).
    #[inline]
    fn sample_1d(&self, u: f64) -> f64 {
        let r = self.radius;
        if u < 0.5 {
            r * ((2.0 * u).sqrt() - 1.0)
        } else {
            r * (1.0 - (2.0 - 2.0 * u).sqrt())
        }
    }
}

impl Reconstruct for Tent {
    fn radius(&self) -> f64 {
        self.radius
    }

    #[inline]
    fn eval_1d(&self, x: f64) -> f64 {
        (self.radius - x.abs()).max(0.0) / (self.radius * self.radius)
    }

    #[inline]
    fn sample(&self, u: [f64; 2]) -> [f64; 2] {
        [self.sample_1d(u[0]), self.sample_1d(u[1])]
    }

    fn equal_weights(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        let t = Tent::new(2.0);
        assert_eq!(t.eval_1d(0.0), 0.5);
        assert_eq!(t.eval_1d(1.0), 0.25);
        assert_eq!(t.eval_1d(2.0), 0.0);
        // The CDF's quartiles: F(−r(1 − 1/√2)) = ¼.
        assert!((t.sample_1d(0.25) + 2.0 * (1.0 - 0.5f64.sqrt())).abs() < 1e-15);
        assert_eq!(t.sample_1d(0.0), -2.0);
    }
}
