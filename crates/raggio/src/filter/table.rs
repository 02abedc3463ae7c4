//! Filter importance sampling with a tabulated density (pbrt-v4 §8.8.1's
//! `FilterSampler`, in one dimension since raggio's filters are separable).

/// Bins of the table over `[−r, r]`; even, so the centre is a bin boundary.
const BINS: usize = 64;

/// A piecewise-constant density `p` proportional to the mean of `|f₁|` over each of
/// `BINS` equal bins of `[−r, r]`, and its inverse CDF. Sampling `x ~ p` and weighing
/// the sample by `f₁(x)/p(x)` estimates `∫ f₁ g` without bias for any `g`; since `p`
/// follows `|f₁|` closely the weights are nearly constant (± 1 for filters with negative
/// lobes), which is what makes the pixel estimate less noisy than uniform sampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table {
    radius: f64,
    /// `cdf[i] = P(x < −r + i h)`, with `cdf[0] = 0`, `cdf[BINS/2] = ½`, `cdf[BINS] = 1`.
    cdf: [f64; BINS + 1],
    /// The density on bin `i`.
    pdf: [f64; BINS],
}

impl Table {
    /// The table of the even function `f` on `[−radius, radius]`.
    pub fn new(radius: f64, f: impl Fn(f64) -> f64) -> Table {
        let half = BINS / 2;
        let h = radius / half as f64;
        // The mean of |f| over each bin of [0, r] by a 16-point midpoint rule; mirrored,
        // so the table is exactly symmetric and the centre maps to 0 exactly.
        let mut mass = [0.0; BINS / 2];
        for (k, m) in mass.iter_mut().enumerate() {
            let lo = k as f64 * h;
            *m = (0..16)
                .map(|j| f(lo + (j as f64 + 0.5) * h / 16.0).abs())
                .sum::<f64>()
                / 16.0;
        }
        let mut total: f64 = mass.iter().sum();
        if !(total > 0.0 && total.is_finite()) {
            // A filter that vanishes or overflows numerically everywhere (the scene's
            // bounds keep this from happening): sample uniformly rather than divide by 0.
            mass = [1.0; BINS / 2];
            total = half as f64;
        }
        let mut cdf = [0.0; BINS + 1];
        let mut pdf = [0.0; BINS];
        cdf[half] = 0.5;
        let mut c = 0.0;
        for k in 0..half {
            c += mass[k];
            let cum = if k + 1 == half { 1.0 } else { c / total };
            cdf[half + k + 1] = 0.5 + 0.5 * cum;
            cdf[half - k - 1] = 0.5 - 0.5 * cum;
            // Each half holds probability ½ spread over half · h = r.
            let p = mass[k] / total * 0.5 / h;
            pdf[half + k] = p;
            pdf[half - k - 1] = p;
        }
        Table { radius, cdf, pdf }
    }

    fn bin_width(&self) -> f64 {
        2.0 * self.radius / BINS as f64
    }

    /// The `x` with CDF `u`, inside its bin linearly.
    #[inline]
    pub fn sample(&self, u: f64) -> f64 {
        // The last boundary ≤ u: binary search over the monotone CDF.
        let i = self.cdf.partition_point(|&c| c <= u).clamp(1, BINS) - 1;
        let h = self.bin_width();
        let width = self.cdf[i + 1] - self.cdf[i];
        let t = if width > 0.0 {
            (u - self.cdf[i]) / width
        } else {
            0.0
        };
        let lo = -self.radius + i as f64 * h;
        // The centre boundary is 0 exactly (−r + (BINS/2) h rounds to 0 only by luck).
        let lo = if i == BINS / 2 { 0.0 } else { lo };
        (lo + t * h).clamp(-self.radius, self.radius)
    }

    /// The density at `x` (zero outside `[−r, r]`).
    #[inline]
    pub fn pdf(&self, x: f64) -> f64 {
        if !(x.abs() <= self.radius) {
            return 0.0;
        }
        let i = ((x + self.radius) / self.bin_width()) as usize;
        self.pdf[i.min(BINS - 1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_a_density_and_its_samples_invert_the_cdf() {
        let t = Table::new(2.0, |x: f64| (2.0 - x.abs()).max(0.0) * (x * 3.0).cos());
        let h = 4.0 / BINS as f64;
        let integral: f64 = (0..BINS).map(|i| t.pdf[i] * h).sum();
        assert!((integral - 1.0).abs() < 1e-12, "{integral}");
        assert_eq!(t.sample(0.5), 0.0);
        assert_eq!(t.sample(0.0), -2.0);
        for k in 0..=1000 {
            let u = k as f64 / 1000.0 * (1.0 - 1e-12);
            let x = t.sample(u);
            // CDF(x) by summing the density up to x must give back u.
            let i = (((x + 2.0) / h) as usize).min(BINS - 1);
            let cdf = t.cdf[i] + (x - (-2.0 + i as f64 * h)) * t.pdf[i];
            assert!((cdf - u).abs() < 1e-9, "u {u}: x {x}, cdf {cdf}");
        }
    }
}
