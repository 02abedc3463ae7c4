//! The Mitchell–Netravali filter (D. P. Mitchell and A. N. Netravali, "Reconstruction
//! Filters in Computer Graphics", SIGGRAPH 1988; pbrt-v4 §8.8.4).

use super::{table_weight, Reconstruct, Table};

/// The cubic `k(x)` of Mitchell and Netravali on `[−2, 2]`, with the paper's 1/6:
///
/// ```text
/// 6 k(x) = (12 − 9B − 6C)|x|³ + (−18 + 12B + 6C)|x|² + (6 − 2B)            |x| < 1
/// 6 k(x) = (−B − 6C)|x|³ + (6B + 30C)|x|² + (−12B − 48C)|x| + (8B + 24C)   1 ≤ |x| < 2
/// ```
///
/// scaled to the radius: `f₁(x) = (2/r) k(2x/r)`, which integrates to 1 for every B, C.
/// The default `B = C = ⅓` is the paper's recommendation (on the line `B + 2C = 1`).
/// Its negative lobes sharpen edges (and may ring).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mitchell {
    radius: f64,
    b: f64,
    c: f64,
    /// The sampling density, proportional to `|f₁|`.
    table: Table,
}

impl Mitchell {
    /// The filter of `radius` pixels (`> 0`) with parameters `b` and `c`.
    pub fn new(radius: f64, b: f64, c: f64) -> Mitchell {
        let mut m = Mitchell {
            radius,
            b,
            c,
            table: Table::new(radius, |_| 1.0),
        };
        m.table = Table::new(radius, |x| m.eval_1d(x));
        m
    }

    /// The parameters `(B, C)`.
    pub fn bc(&self) -> (f64, f64) {
        (self.b, self.c)
    }

    /// The unscaled cubic `k(x)` on `[−2, 2]`.
    #[inline]
    pub fn k(&self, x: f64) -> f64 {
        let (b, c) = (self.b, self.c);
        let x = x.abs();
        if x < 1.0 {
            ((12.0 - 9.0 * b - 6.0 * c) * x * x * x
                + (-18.0 + 12.0 * b + 6.0 * c) * x * x
                + (6.0 - 2.0 * b))
                / 6.0
        } else if x < 2.0 {
            ((-b - 6.0 * c) * x * x * x
                + (6.0 * b + 30.0 * c) * x * x
                + (-12.0 * b - 48.0 * c) * x
                + (8.0 * b + 24.0 * c))
                / 6.0
        } else {
            0.0
        }
    }
}

impl Reconstruct for Mitchell {
    fn radius(&self) -> f64 {
        self.radius
    }

    #[inline]
    fn eval_1d(&self, x: f64) -> f64 {
        if x.abs() > self.radius {
            return 0.0;
        }
        2.0 / self.radius * self.k(2.0 * x / self.radius)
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
    fn known_values() {
        for (b, c) in [(1.0 / 3.0, 1.0 / 3.0), (0.0, 0.5), (1.0, 0.0), (0.2, 0.7)] {
            let m = Mitchell::new(2.0, b, c);
            // k(0) = (6 − 2B)/6, k(±1) = B/6, k(±2) = 0 (the paper's conditions).
            assert!((m.k(0.0) - (6.0 - 2.0 * b) / 6.0).abs() < 1e-15);
            assert!((m.k(1.0) - b / 6.0).abs() < 1e-13);
            assert!(
                (m.k(1.0 - 1e-12) - b / 6.0).abs() < 1e-10,
                "continuous at 1"
            );
            assert!(m.k(2.0 - 1e-12).abs() < 1e-10, "continuous at 2");
            assert_eq!(m.k(2.0), 0.0);
            // Radius 2 is the paper's own scale: f₁ = k.
            assert_eq!(m.eval_1d(0.7), m.k(0.7));
            // The values at the integers sum to 1, for every B and C: k(0) + 2k(1) = 1, so
            // a constant image stays constant when resampled at the integers.
            assert!((m.k(0.0) + 2.0 * m.k(1.0) - 1.0).abs() < 1e-13);
        }
        // B = C = ⅓: f(0) = 16/18, and the negative lobe around |x| = 1.5.
        let m = Mitchell::new(2.0, 1.0 / 3.0, 1.0 / 3.0);
        assert!((m.k(0.0) - 8.0 / 9.0).abs() < 1e-15);
        assert!(m.k(1.5) < 0.0);
    }
}
