//! Piecewise-constant distributions for importance sampling: pbrt-v4 §A.5
//! (`PiecewiseConstant1D`, `PiecewiseConstant2D`), over `[0, 1)` and `[0, 1)²`.

/// A piecewise-constant density on `[0, 1)` proportional to `|f|` on `n` equal
/// intervals (pbrt-v4 §A.5.1). A function that is zero everywhere (or not finite) is
/// sampled uniformly, as pbrt-v4 does, so that sampling never fails.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Distribution1D {
    /// `|f|` per interval (made uniform when it integrates to zero).
    func: Vec<f64>,
    /// The running integral, normalised: `cdf[0] = 0`, `cdf[n] = 1`.
    cdf: Vec<f64>,
    /// `∫₀¹ |f|`, before any making uniform (0 for a zero function).
    integral: f64,
}

impl Distribution1D {
    /// The distribution of `|f|`; `None` for an empty `f`.
    pub fn new(f: &[f64]) -> Option<Distribution1D> {
        if f.is_empty() {
            return None;
        }
        let n = f.len() as f64;
        let mut func: Vec<f64> = f
            .iter()
            .map(|v| if v.is_finite() { v.abs() } else { 0.0 })
            .collect();
        let mut cdf = Vec::with_capacity(func.len() + 1);
        cdf.push(0.0);
        let mut sum = 0.0;
        for v in &func {
            sum += v / n;
            cdf.push(sum);
        }
        let integral = sum;
        if !(integral > 0.0 && integral.is_finite()) {
            func.iter_mut().for_each(|v| *v = 1.0);
            for (i, c) in cdf.iter_mut().enumerate() {
                *c = i as f64 / n;
            }
        } else {
            cdf.iter_mut().for_each(|c| *c /= integral);
        }
        if let Some(last) = cdf.last_mut() {
            *last = 1.0;
        }
        Some(Distribution1D {
            func,
            cdf,
            integral,
        })
    }

    /// The number of intervals.
    #[inline]
    pub fn len(&self) -> usize {
        self.func.len()
    }

    /// Whether there are no intervals (only for the default value).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.func.is_empty()
    }

    /// `∫₀¹ |f|` (0 for a zero function, which is then sampled uniformly).
    #[inline]
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The integral the density is normalised by: [`Distribution1D::integral`], or 1
    /// when the function was zero and made uniform.
    #[inline]
    fn norm(&self) -> f64 {
        if self.integral > 0.0 && self.integral.is_finite() {
            self.integral
        } else {
            1.0
        }
    }

    /// The interval holding `u ∈ [0, 1)`: the last `i` with `cdf[i] ≤ u`, skipping
    /// intervals of zero probability.
    #[inline]
    fn find(&self, u: f64) -> usize {
        let i = self.cdf.partition_point(|&c| c <= u);
        i.saturating_sub(1).min(self.func.len() - 1)
    }

    /// A point `x ∈ [0, 1)` with density `|f(x)| / ∫|f|`, from `u ∈ [0, 1)`: the
    /// inverse of the piecewise-linear CDF (pbrt-v4 `PiecewiseConstant1D::Sample`).
    /// Returns `(x, pdf, interval)`.
    pub fn sample_continuous(&self, u: f64) -> (f64, f64, usize) {
        let i = self.find(u);
        let (c0, c1) = (self.cdf[i], self.cdf[i + 1]);
        let du = if c1 > c0 { (u - c0) / (c1 - c0) } else { 0.0 };
        let n = self.func.len() as f64;
        let x = ((i as f64 + du.clamp(0.0, 1.0)) / n).min(1.0 - f64::EPSILON / 2.0);
        (x, self.func[i] / self.norm(), i)
    }

    /// An interval `i` with probability `pmf(i)`, that probability, and `u` remapped
    /// to `[0, 1)` within the interval (for reuse as a fresh uniform sample).
    pub fn sample_discrete(&self, u: f64) -> (usize, f64, f64) {
        let i = self.find(u);
        let (c0, c1) = (self.cdf[i], self.cdf[i + 1]);
        let remapped = if c1 > c0 {
            ((u - c0) / (c1 - c0)).clamp(0.0, 1.0 - f64::EPSILON / 2.0)
        } else {
            0.0
        };
        (i, c1 - c0, remapped)
    }

    /// The density of [`Distribution1D::sample_continuous`] at `x ∈ [0, 1]`.
    pub fn pdf(&self, x: f64) -> f64 {
        if !(0.0..=1.0).contains(&x) {
            return 0.0;
        }
        let n = self.func.len();
        let i = ((x * n as f64) as usize).min(n - 1);
        self.func[i] / self.norm()
    }

    /// The probability of interval `i` under [`Distribution1D::sample_discrete`].
    pub fn pmf(&self, i: usize) -> f64 {
        match (self.cdf.get(i), self.cdf.get(i + 1)) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }
}

/// A piecewise-constant density on `[0, 1)²` proportional to `|f(u, v)|` on an
/// `nu × nv` grid, sampled as the marginal in `v` and then the conditional in `u`
/// (pbrt-v4 §A.5.2, `PiecewiseConstant2D`). `f` is stored row by row: `f[v·nu + u]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Distribution2D {
    /// One conditional distribution in `u` per row `v`.
    conditional: Vec<Distribution1D>,
    /// The distribution of the rows' integrals.
    marginal: Distribution1D,
}

impl Distribution2D {
    /// The distribution of `|f|` on an `nu × nv` grid; `None` unless `f` has
    /// `nu · nv > 0` values.
    pub fn new(f: &[f64], nu: usize, nv: usize) -> Option<Distribution2D> {
        if nu == 0 || nv == 0 || f.len() != nu.checked_mul(nv)? {
            return None;
        }
        let conditional: Vec<Distribution1D> = f
            .chunks_exact(nu)
            .map(Distribution1D::new)
            .collect::<Option<_>>()?;
        let rows: Vec<f64> = conditional.iter().map(Distribution1D::integral).collect();
        let marginal = Distribution1D::new(&rows)?;
        Some(Distribution2D {
            conditional,
            marginal,
        })
    }

    /// `∫∫ |f|` over the unit square.
    #[inline]
    pub fn integral(&self) -> f64 {
        self.marginal.integral()
    }

    /// A point `(u, v)` with density `|f| / ∫∫|f|`, and that density.
    pub fn sample(&self, u: [f64; 2]) -> ([f64; 2], f64) {
        let (v, pdf_v, row) = self.marginal.sample_continuous(u[1]);
        let (x, pdf_u, _) = self.conditional[row].sample_continuous(u[0]);
        ([x, v], pdf_v * pdf_u)
    }

    /// The density of [`Distribution2D::sample`] at `(u, v)`.
    pub fn pdf(&self, uv: [f64; 2]) -> f64 {
        if !(0.0..=1.0).contains(&uv[0]) || !(0.0..=1.0).contains(&uv[1]) {
            return 0.0;
        }
        let nv = self.conditional.len();
        let row = ((uv[1] * nv as f64) as usize).min(nv - 1);
        self.marginal.pdf(uv[1]) * self.conditional[row].pdf(uv[0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Pcg32;

    #[test]
    fn one_dimensional_sampling_inverts_the_cdf() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0, 4.0]).unwrap();
        assert_eq!(d.integral(), 2.0);
        // cdf = 0, 1/8, 1/8, 1/2, 1.
        let (x, pdf, i) = d.sample_continuous(0.0625);
        assert_eq!((i, pdf), (0, 0.5));
        assert!((x - 0.125).abs() < 1e-15);
        let (x, pdf, i) = d.sample_continuous(0.75);
        assert_eq!((i, pdf), (3, 2.0));
        assert!((x - 0.875).abs() < 1e-15);
        // The empty interval is never drawn, even at its cdf value.
        assert_eq!(d.sample_continuous(0.125).2, 2);
        assert_eq!(d.pdf(0.3), 0.0);
        assert_eq!(d.pdf(0.6), 1.5);
        let (i, pmf, remapped) = d.sample_discrete(0.8);
        assert_eq!((i, pmf), (3, 0.5));
        assert!((remapped - 0.6).abs() < 1e-15);
        assert_eq!(d.pmf(2), 0.375);
        // A zero function is uniform.
        let z = Distribution1D::new(&[0.0, 0.0]).unwrap();
        assert_eq!(z.pdf(0.7), 1.0);
        assert_eq!(z.sample_continuous(0.7).0, 0.7);
        assert!(Distribution1D::new(&[]).is_none());
    }

    /// A small image-like function with zeros, a peak and a smooth part.
    fn grid() -> (Vec<f64>, usize, usize) {
        let (nu, nv) = (7, 5);
        let f = (0..nu * nv)
            .map(|k| {
                let (i, j) = (k % nu, k / nu);
                if i == 2 {
                    0.0
                } else {
                    1.0 + (i * j) as f64 + if (i, j) == (5, 1) { 40.0 } else { 0.0 }
                }
            })
            .collect();
        (f, nu, nv)
    }

    #[test]
    fn sampled_pdf_equals_pdf_and_integrates_to_one() {
        let (f, nu, nv) = grid();
        let d = Distribution2D::new(&f, nu, nv).unwrap();
        let total: f64 = f.iter().sum::<f64>() / (nu * nv) as f64;
        assert!((d.integral() - total).abs() < 1e-12);
        let mut rng = Pcg32::new(5, 9);
        for _ in 0..10_000 {
            let (uv, pdf) = d.sample([rng.next_f64(), rng.next_f64()]);
            assert!(pdf > 0.0);
            assert!((d.pdf(uv) - pdf).abs() <= 1e-12 * pdf, "{uv:?}");
            // The density is f / ∫f at the sample.
            let (i, j) = (
                ((uv[0] * nu as f64) as usize).min(nu - 1),
                ((uv[1] * nv as f64) as usize).min(nv - 1),
            );
            assert!((pdf - f[j * nu + i] / total).abs() < 1e-12 * pdf);
        }
        // ∫∫ pdf = 1, by the midpoint rule on a grid finer than the cells.
        let m = 70;
        let s: f64 = (0..m * m)
            .map(|k| {
                d.pdf([
                    ((k % m) as f64 + 0.5) / m as f64,
                    ((k / m) as f64 + 0.5) / m as f64,
                ])
            })
            .sum::<f64>()
            / (m * m) as f64;
        assert!((s - 1.0).abs() < 1e-12, "{s}");
    }

    /// Pearson's χ² test of the cell counts of 100 000 samples against the cells'
    /// probabilities `f / Σf`. With 29 degrees of freedom (30 cells of non-zero
    /// probability, less one), the 99.9th percentile of χ² is 58.3, so a correct sampler
    /// fails with probability 10⁻³ for a random seed; the seed is fixed.
    #[test]
    fn chi_square_of_cell_counts() {
        let (f, nu, nv) = grid();
        let d = Distribution2D::new(&f, nu, nv).unwrap();
        let n = 100_000;
        let mut counts = vec![0u32; nu * nv];
        let mut rng = Pcg32::new(21, 3);
        for _ in 0..n {
            let (uv, _) = d.sample([rng.next_f64(), rng.next_f64()]);
            let (i, j) = (
                ((uv[0] * nu as f64) as usize).min(nu - 1),
                ((uv[1] * nv as f64) as usize).min(nv - 1),
            );
            counts[j * nu + i] += 1;
        }
        let sum: f64 = f.iter().sum();
        let mut chi2 = 0.0;
        let mut dof = 0;
        for (c, fv) in counts.iter().zip(&f) {
            let expected = f64::from(n) * fv / sum;
            if expected == 0.0 {
                assert_eq!(*c, 0, "a cell of zero probability was sampled");
                continue;
            }
            chi2 += (f64::from(*c) - expected).powi(2) / expected;
            dof += 1;
        }
        assert_eq!(dof - 1, 29);
        assert!(chi2 < 58.3, "χ² = {chi2}");
    }
}
