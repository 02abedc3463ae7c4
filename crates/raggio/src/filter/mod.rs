//! Reconstruction filters: how a pixel's samples are combined into its value
//! (RTFGU §4.1's box filter; pbrt-v4 §8.8).
//!
//! Every filter here is separable, `f(x, y) = f₁(x) f₁(y)`, with support `[−r, r]²`
//! around the pixel centre (`r` in pixels) and is normalised so that `∫∫ f = 1`.
//!
//! Tiles stay independent: a pixel is computed from its own samples only, never by
//! splatting samples into neighbours. As in pbrt-v4 (§8.8.1, "filter importance
//! sampling"), the pixel's samples are spread over the filter's support instead of the
//! pixel, and its value is the weighted mean `Σ wᵢ Lᵢ / Σ wᵢ`:
//!
//! - box and tent are sampled exactly in proportion to `f`, so every weight is 1 and the
//!   value is the plain mean;
//! - Gaussian and Mitchell–Netravali are sampled from a tabulated density `p ≈ |f|`
//!   ([`Table`]) with weight `wᵢ = f(pᵢ)/p(pᵢ)`, nearly constant (and negative in
//!   Mitchell's lobes). Dividing by `Σ wᵢ` rather than by the sample count (pbrt-v4's
//!   `RGBFilm`) keeps a constant region exactly constant.

mod box_filter;
mod gaussian;
mod mitchell;
mod table;
mod tent;

pub use box_filter::BoxFilter;
pub use gaussian::Gaussian;
pub use mitchell::Mitchell;
pub use table::Table;
pub use tent::Tent;

/// A reconstruction filter.
pub trait Reconstruct {
    /// The radius `r` of the square support `[−r, r]²`, in pixels.
    fn radius(&self) -> f64;

    /// The one-dimensional factor `f₁(x)` of the filter, normalised to `∫ f₁ = 1`;
    /// zero outside `[−r, r]`.
    fn eval_1d(&self, x: f64) -> f64;

    /// `f(x, y) = f₁(x) f₁(y)` at `(x, y)` pixels from the pixel centre.
    #[inline]
    fn eval(&self, x: f64, y: f64) -> f64 {
        self.eval_1d(x) * self.eval_1d(y)
    }

    /// Maps a sample of the unit square to a point of the support, in pixels from the
    /// centre. `(0.5, 0.5)` maps to the centre exactly.
    fn sample(&self, u: [f64; 2]) -> [f64; 2];

    /// Whether [`Reconstruct::sample`] is proportional to the filter, so every sample
    /// weighs the same; otherwise a sample at `p` weighs [`Reconstruct::weight`].
    fn equal_weights(&self) -> bool;

    /// The weight `f(p)/pdf(p)` of a sample at `p` drawn by [`Reconstruct::sample`].
    #[inline]
    fn weight(&self, _p: [f64; 2]) -> f64 {
        1.0
    }
}

/// The filters raggio knows, chosen with `filter = "…"` in `[image]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Filter {
    /// The box: the mean over a square (the default, radius ½: the pixel itself).
    Box(BoxFilter),
    /// The tent (triangle): linear falloff to zero at the radius.
    Tent(Tent),
    /// A Gaussian shifted down to reach zero at the radius (pbrt-v4 §8.8.3).
    Gaussian(Gaussian),
    /// The Mitchell–Netravali cubic (1988; pbrt-v4 §8.8.4).
    Mitchell(Mitchell),
}

impl Default for Filter {
    fn default() -> Filter {
        Filter::Box(BoxFilter::PIXEL)
    }
}

impl Filter {
    /// The name used in scene files.
    pub fn name(&self) -> &'static str {
        match self {
            Filter::Box(_) => "box",
            Filter::Tent(_) => "tent",
            Filter::Gaussian(_) => "gaussian",
            Filter::Mitchell(_) => "mitchell",
        }
    }

    /// Whether this is the box over exactly the pixel, whose samples need no mapping:
    /// the seed's behaviour, bit for bit.
    #[inline]
    pub fn is_pixel_box(&self) -> bool {
        matches!(self, Filter::Box(b) if b.radius() == 0.5)
    }
}

impl Reconstruct for Filter {
    #[inline]
    fn radius(&self) -> f64 {
        match self {
            Filter::Box(f) => f.radius(),
            Filter::Tent(f) => f.radius(),
            Filter::Gaussian(f) => f.radius(),
            Filter::Mitchell(f) => f.radius(),
        }
    }

    #[inline]
    fn eval_1d(&self, x: f64) -> f64 {
        match self {
            Filter::Box(f) => f.eval_1d(x),
            Filter::Tent(f) => f.eval_1d(x),
            Filter::Gaussian(f) => f.eval_1d(x),
            Filter::Mitchell(f) => f.eval_1d(x),
        }
    }

    #[inline]
    fn sample(&self, u: [f64; 2]) -> [f64; 2] {
        match self {
            Filter::Box(f) => f.sample(u),
            Filter::Tent(f) => f.sample(u),
            Filter::Gaussian(f) => f.sample(u),
            Filter::Mitchell(f) => f.sample(u),
        }
    }

    #[inline]
    fn equal_weights(&self) -> bool {
        match self {
            Filter::Box(f) => f.equal_weights(),
            Filter::Tent(f) => f.equal_weights(),
            Filter::Gaussian(f) => f.equal_weights(),
            Filter::Mitchell(f) => f.equal_weights(),
        }
    }

    #[inline]
    fn weight(&self, p: [f64; 2]) -> f64 {
        match self {
            Filter::Box(f) => f.weight(p),
            Filter::Tent(f) => f.weight(p),
            Filter::Gaussian(f) => f.weight(p),
            Filter::Mitchell(f) => f.weight(p),
        }
    }
}

/// `(2u − 1) r`: the unit interval stretched over `[−r, r]`, with ½ going to 0 exactly.
#[inline]
pub(crate) fn stretch(u: f64, r: f64) -> f64 {
    (2.0 * u - 1.0) * r
}

/// The weight `f₁(x)/p(x)` of a tabulated sample on one axis.
#[inline]
pub(crate) fn table_weight(f: &impl Reconstruct, table: &Table, x: f64) -> f64 {
    let p = table.pdf(x);
    if p > 0.0 {
        f.eval_1d(x) / p
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Pcg32;

    fn all() -> Vec<Filter> {
        vec![
            Filter::default(),
            Filter::Box(BoxFilter::new(1.25)),
            Filter::Tent(Tent::new(1.0)),
            Filter::Tent(Tent::new(2.5)),
            Filter::Gaussian(Gaussian::new(1.5, 0.5)),
            Filter::Gaussian(Gaussian::new(2.0, 1.0)),
            Filter::Mitchell(Mitchell::new(2.0, 1.0 / 3.0, 1.0 / 3.0)),
            Filter::Mitchell(Mitchell::new(1.5, 0.0, 0.5)),
            Filter::Mitchell(Mitchell::new(3.0, 1.0, 0.0)),
        ]
    }

    /// ∫ f₁ over [−r, r] by the midpoint rule on n cells; f₁ is piecewise smooth with
    /// kinks only at 0 and ±r/2 (Mitchell) and ±r, all cell boundaries for even n
    /// divisible by 4, so the rule converges as h².
    fn integral_1d(f: &Filter, n: usize) -> f64 {
        let r = f.radius();
        let h = 2.0 * r / n as f64;
        (0..n)
            .map(|i| f.eval_1d(-r + (i as f64 + 0.5) * h))
            .sum::<f64>()
            * h
    }

    #[test]
    fn every_filter_integrates_to_one() {
        for f in all() {
            let i1 = integral_1d(&f, 40_000);
            assert!((i1 - 1.0).abs() < 1e-8, "{f:?}: ∫f₁ = {i1}");
            // Separable, so the 2D integral is its square; check the 2D eval directly on
            // a coarser grid too.
            let r = f.radius();
            let n = 400;
            let h = 2.0 * r / n as f64;
            let mut i2 = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let x = -r + (i as f64 + 0.5) * h;
                    let y = -r + (j as f64 + 0.5) * h;
                    i2 += f.eval(x, y) * h * h;
                }
            }
            assert!((i2 - 1.0).abs() < 1e-4, "{f:?}: ∫∫f = {i2}");
        }
    }

    #[test]
    fn filters_are_symmetric_with_the_stated_support() {
        let mut rng = Pcg32::new(4, 4);
        for f in all() {
            let r = f.radius();
            for _ in 0..1000 {
                let x = (2.0 * rng.next_f64() - 1.0) * 1.5 * r;
                let y = (2.0 * rng.next_f64() - 1.0) * 1.5 * r;
                assert_eq!(f.eval_1d(x), f.eval_1d(-x), "{f:?} at {x}");
                assert_eq!(f.eval(x, y), f.eval(y, x), "{f:?}");
                assert_eq!(f.eval(x, y), f.eval(-x, -y), "{f:?}");
                if x.abs() > r {
                    assert_eq!(f.eval_1d(x), 0.0, "{f:?} outside at {x}");
                }
            }
            assert_eq!(f.eval_1d(r * (1.0 + 1e-12)), 0.0, "{f:?}");
            assert_eq!(f.eval_1d(-r * (1.0 + 1e-12)), 0.0, "{f:?}");
            // Non-zero just inside the support (Mitchell: where its lobe is not a root).
            assert!(f.eval_1d(0.0) > 0.0, "{f:?}");
        }
    }

    #[test]
    fn samples_stay_in_the_support_and_the_centre_is_kept() {
        let mut rng = Pcg32::new(8, 1);
        for f in all() {
            assert_eq!(f.sample([0.5, 0.5]), [0.0, 0.0], "{f:?}");
            let r = f.radius();
            for _ in 0..1000 {
                let p = f.sample([rng.next_f64(), rng.next_f64()]);
                assert!(p[0].abs() <= r && p[1].abs() <= r, "{f:?}: {p:?}");
            }
        }
    }

    #[test]
    fn equal_weight_filters_are_sampled_in_proportion_to_the_filter() {
        // The histogram of sample positions along x must follow f₁: compare the
        // fraction of samples in each of 8 bins with ∫_bin f₁ (midpoint rule), within 5σ
        // of a binomial count.
        let mut rng = Pcg32::new(6, 6);
        for f in all().into_iter().filter(|f| f.equal_weights()) {
            let r = f.radius();
            let (bins, n) = (8usize, 200_000usize);
            let mut count = vec![0usize; bins];
            for _ in 0..n {
                let p = f.sample([rng.next_f64(), rng.next_f64()]);
                let b = (((p[0] + r) / (2.0 * r)) * bins as f64) as usize;
                count[b.min(bins - 1)] += 1;
            }
            let w = 2.0 * r / bins as f64;
            for (b, &c) in count.iter().enumerate() {
                let lo = -r + b as f64 * w;
                let m = 1000;
                let prob: f64 = (0..m)
                    .map(|k| f.eval_1d(lo + (k as f64 + 0.5) * w / m as f64))
                    .sum::<f64>()
                    * w
                    / m as f64;
                let expect = prob * n as f64;
                let sigma = (n as f64 * prob * (1.0 - prob)).sqrt();
                assert!(
                    (c as f64 - expect).abs() < 5.0 * sigma + 1.0,
                    "{f:?} bin {b}: {c} vs {expect}"
                );
            }
        }
    }

    #[test]
    fn weighted_samples_estimate_integrals_against_the_filter() {
        // E[w g(p)] = ∫∫ f g for any g: here g = 1 (total weight 1), g = x² + y²
        // (twice the second moment m₂ = ∫ x² f₁, by the midpoint rule) and g = x⁴ y,
        // odd (0). Within 5 standard errors of the sample mean.
        let mut rng = Pcg32::new(10, 3);
        for f in all() {
            let r = f.radius();
            let m = 100_000;
            let h = 2.0 * r / m as f64;
            let m2: f64 = (0..m)
                .map(|i| {
                    let x = -r + (i as f64 + 0.5) * h;
                    x * x * f.eval_1d(x)
                })
                .sum::<f64>()
                * h;
            type G = fn(f64, f64) -> f64;
            let tests: [(G, f64); 3] = [
                (|_, _| 1.0, 1.0),
                (|x, y| x * x + y * y, 2.0 * m2),
                (|x, y| x.powi(4) * y, 0.0),
            ];
            for (g, want) in tests {
                let n = 100_000;
                let (mut s, mut s2) = (0.0, 0.0);
                for _ in 0..n {
                    let p = f.sample([rng.next_f64(), rng.next_f64()]);
                    let v = f.weight(p) * g(p[0], p[1]);
                    s += v;
                    s2 += v * v;
                }
                let mean = s / n as f64;
                let se = ((s2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt();
                assert!(
                    (mean - want).abs() <= 5.0 * se + 1e-9,
                    "{f:?}: {mean} vs {want} (se {se})"
                );
            }
        }
    }

    #[test]
    fn tabulated_weights_stay_near_one_in_magnitude() {
        // The point of importance sampling: |w| = |f|/p is close to its ideal value
        // (∫|f₁|)² for most samples (it strays only in bins where f falls to a root),
        // never f(p) · area as with uniform samples. (∫|f₁| > 1 with negative lobes.)
        let mut rng = Pcg32::new(2, 7);
        for f in all().into_iter().filter(|f| !f.equal_weights()) {
            let r = f.radius();
            let m = 100_000;
            let h = 2.0 * r / m as f64;
            let abs_1d: f64 = (0..m)
                .map(|i| f.eval_1d(-r + (i as f64 + 0.5) * h).abs())
                .sum::<f64>()
                * h;
            let ideal = abs_1d * abs_1d;
            let n = 10_000;
            let mut near = 0;
            for _ in 0..n {
                let p = f.sample([rng.next_f64(), rng.next_f64()]);
                let w = f.weight(p).abs() / ideal;
                assert!(w < 4.5, "{} at {p:?}: {w}", f.name());
                near += usize::from((0.8..1.25).contains(&w));
            }
            assert!(near > n * 9 / 10, "{}: {near} of {n} near 1", f.name());
        }
    }
}
