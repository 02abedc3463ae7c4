//! The truncated Gaussian filter (pbrt-v4 §8.8.3).

use super::{table_weight, Reconstruct, Table};

/// `f₁(x) = (g(x) − g(r)) / N` on `[−r, r]` with `g(x) = exp(−x² / 2σ²)`: the Gaussian
/// lowered by its value at the radius so it reaches zero there without a step, and
/// `N = ∫₋ᵣʳ (g − g(r))` so it integrates to 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gaussian {
    radius: f64,
    /// `1 / 2σ²`.
    alpha: f64,
    /// `g(r)`.
    floor: f64,
    /// `1 / N`.
    scale: f64,
    /// The sampling density.
    table: Table,
}

impl Gaussian {
    /// A Gaussian of standard deviation `sigma` truncated at `radius` (both in pixels,
    /// both `> 0`).
    pub fn new(radius: f64, sigma: f64) -> Gaussian {
        let alpha = 1.0 / (2.0 * sigma * sigma);
        let floor = (-alpha * radius * radius).exp();
        // N by composite Simpson on [0, r] (doubled): the integrand is smooth there, so
        // 2048 panels are accurate to ~1e-15 relative. Done once, at scene load.
        let n = 2048;
        let h = radius / f64::from(n);
        let g = |x: f64| (-alpha * x * x).exp() - floor;
        let mut s = g(0.0) + g(radius);
        for i in 1..n {
            s += g(f64::from(i) * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        let half = s * h / 3.0;
        let scale = 1.0 / (2.0 * half);
        let table = Table::new(radius, |x| ((-alpha * x * x).exp() - floor).max(0.0));
        Gaussian {
            radius,
            alpha,
            floor,
            scale,
            table,
        }
    }

    /// The standard deviation σ.
    pub fn sigma(&self) -> f64 {
        (0.5 / self.alpha).sqrt()
    }
}

impl Reconstruct for Gaussian {
    fn radius(&self) -> f64 {
        self.radius
    }

    #[inline]
    fn eval_1d(&self, x: f64) -> f64 {
        if x.abs() > self.radius {
            return 0.0;
        }
        ((-self.alpha * x * x).exp() - self.floor).max(0.0) * self.scale
    }

    #[inline]
    fn sample(&self, u: [f64; 2]) -> [f64; 2] {
        [self.table.sample(u[0]), self.table.sample(u[1])]
    }

    fn equal_weights(&self) -> bool {
        false
    }

    #[inline]
    fn weight(&self, p: [f64; 2]) -> f64 {
        table_weight(self, &self.table, p[0]) * table_weight(self, &self.table, p[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalisation_matches_erf() {
        // With r → ∞ the floor vanishes and f₁ is the normal density: f₁(0) = 1/(σ√2π).
        let g = Gaussian::new(12.0, 1.0);
        let want = 1.0 / (2.0 * std::f64::consts::PI).sqrt();
        assert!((g.eval_1d(0.0) - want).abs() < 1e-12, "{}", g.eval_1d(0.0));
        assert!((g.sigma() - 1.0).abs() < 1e-15);
        // One σ out the density is e^(−½) of the peak.
        assert!((g.eval_1d(1.0) / g.eval_1d(0.0) - (-0.5f64).exp()).abs() < 1e-12);
    }
}
