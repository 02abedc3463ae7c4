//! Mappings of unit-square samples onto other domains (RTFGU ch. 6–7; pbrt-v4 §A.5).

use crate::math::Vec3;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Shirley and Chiu's concentric map of `[0, 1)²` onto the unit disk ("A Low Distortion
/// Map Between Disk and Square", 1997; RTFGU §6.2): it keeps strata compact, unlike the
/// polar map `(√u, 2πv)`.
#[inline]
pub fn concentric_disk(u: [f64; 2]) -> (f64, f64) {
    let a = 2.0 * u[0] - 1.0;
    let b = 2.0 * u[1] - 1.0;
    if a == 0.0 && b == 0.0 {
        return (0.0, 0.0);
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, FRAC_PI_4 * (b / a))
    } else {
        (b, FRAC_PI_2 - FRAC_PI_4 * (a / b))
    };
    (r * phi.cos(), r * phi.sin())
}

/// A direction on the hemisphere around +z with density `(e + 1)/(2π) · cos^e θ`
/// (RTFGU §7.3): `e = 0` is uniform, `e = 1` cosine-weighted (Lambertian), large `e`
/// concentrates samples about the pole (glossy lobes).
#[inline]
pub fn hemisphere_cosine_power(u: [f64; 2], e: f64) -> Vec3 {
    let cos_theta = (1.0 - u[1]).powf(1.0 / (e + 1.0));
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * u[0];
    Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

/// The density of [`hemisphere_cosine_power`] at a direction with `cos θ`.
#[inline]
pub fn hemisphere_cosine_power_pdf(cos_theta: f64, e: f64) -> f64 {
    if cos_theta <= 0.0 {
        0.0
    } else {
        (e + 1.0) / (2.0 * PI) * cos_theta.powf(e)
    }
}

/// A uniformly distributed direction on the unit sphere (density 1/4π).
#[inline]
pub fn uniform_sphere(u: [f64; 2]) -> Vec3 {
    let z = 1.0 - 2.0 * u[0];
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u[1];
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Barycentric coordinates `(b0, b1, b2)` uniform over a triangle's area, from
/// `u ∈ [0, 1)²`: pbrt-v4's `SampleUniformTriangle` (§A.5.4; Heitz, "A Low-Distortion
/// Map Between Triangle and Square", 2019), which keeps strata compact.
#[inline]
pub fn sample_uniform_triangle(u: [f64; 2]) -> [f64; 3] {
    let (b0, b1) = if u[0] < u[1] {
        let b0 = u[0] / 2.0;
        (b0, u[1] - b0)
    } else {
        let b1 = u[1] / 2.0;
        (u[0] - b1, b1)
    };
    [b0, b1, 1.0 - b0 - b1]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Pcg32;

    #[test]
    fn uniform_triangle_samples_are_uniform_in_the_triangle() {
        // Barycentrics in the simplex, and the mean of each is 1/3 (the centroid), with
        // the uniform density's variance 1/18 per coordinate: 5 standard errors.
        let mut rng = Pcg32::new(8, 1);
        let n = 100_000;
        let mut sum = [0.0; 3];
        for _ in 0..n {
            let b = sample_uniform_triangle([rng.next_f64(), rng.next_f64()]);
            assert!(b.iter().all(|&x| (0.0..=1.0).contains(&x)));
            assert!((b[0] + b[1] + b[2] - 1.0).abs() < 1e-15);
            for k in 0..3 {
                sum[k] += b[k];
            }
        }
        let se = (1.0 / 18.0 / f64::from(n)).sqrt();
        for s in sum {
            assert!((s / f64::from(n) - 1.0 / 3.0).abs() < 5.0 * se, "{s}");
        }
    }

    #[test]
    fn concentric_disk_stays_in_the_disk_and_keeps_the_centre() {
        assert_eq!(concentric_disk([0.5, 0.5]), (0.0, 0.0));
        let (x, y) = concentric_disk([1.0, 0.5]);
        assert!((x - 1.0).abs() < 1e-15 && y.abs() < 1e-15);
        let mut rng = Pcg32::new(1, 1);
        for _ in 0..10_000 {
            let (x, y) = concentric_disk([rng.next_f64(), rng.next_f64()]);
            assert!(x * x + y * y <= 1.0 + 1e-12);
        }
    }

    #[test]
    fn hemisphere_samples_are_unit_and_upward() {
        let mut rng = Pcg32::new(2, 2);
        for e in [0.0, 1.0, 10.0, 1000.0] {
            for _ in 0..1000 {
                let d = hemisphere_cosine_power([rng.next_f64(), rng.next_f64()], e);
                assert!((d.length() - 1.0).abs() < 1e-12 && d.z >= 0.0);
            }
        }
    }

    #[test]
    fn uniform_sphere_has_zero_mean() {
        let mut rng = Pcg32::new(3, 3);
        let n = 100_000;
        let mut sum = Vec3::ZERO;
        for _ in 0..n {
            sum += uniform_sphere([rng.next_f64(), rng.next_f64()]);
        }
        // Each component has variance 1/3; 5σ of the mean.
        assert!(
            (sum / f64::from(n)).abs().max_component() < 5.0 * (1.0 / 3.0f64 / f64::from(n)).sqrt()
        );
    }

    /// The Monte Carlo estimate of `∫ g(cos θ) dω` over the hemisphere from `n`
    /// cosine-power samples, and its standard error (from the sample variance).
    fn estimate(e: f64, n: u32, g: impl Fn(f64) -> f64) -> (f64, f64) {
        let mut rng = Pcg32::new(12, e.to_bits());
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let d = hemisphere_cosine_power([rng.next_f64(), rng.next_f64()], e);
            // The density written out here, independently of the module's pdf.
            let pdf = (e + 1.0) / (2.0 * PI) * d.z.powf(e);
            assert!((hemisphere_cosine_power_pdf(d.z, e) - pdf).abs() <= 1e-12 * pdf);
            let v = g(d.z) / pdf;
            sum += v;
            sum2 += v * v;
        }
        let n = f64::from(n);
        let mean = sum / n;
        let var = (sum2 / n - mean * mean).max(0.0);
        (mean, (var / n).sqrt())
    }

    #[test]
    fn hemisphere_samples_integrate_cosines() {
        // ∫ cos θ dω = π and ∫ cos² θ dω = 2π/3 over the hemisphere (RTFGU §13.6). With
        // e = 1 the estimator of the first is cos θ / (cos θ/π) = π for every sample: the
        // cosine-weighted estimator has no variance, which is why matte surfaces use it.
        // (Exponents above 1 would give cos θ / pdf an infinite variance: no test.)
        let n = 200_000;
        for e in [0.0, 0.5, 1.0] {
            for (g, want) in [
                (&(|c: f64| c) as &dyn Fn(f64) -> f64, PI),
                (&|c: f64| c * c, 2.0 * PI / 3.0),
            ] {
                let (mean, se) = estimate(e, n, g);
                assert!(
                    (mean - want).abs() <= 4.0 * se + 1e-12,
                    "e = {e}: {mean} vs {want} (standard error {se})"
                );
                // The bound must be informative: a few per cent at most.
                assert!(se < 0.02 * want, "e = {e}: standard error {se}");
            }
            if e == 1.0 {
                let (mean, se) = estimate(e, 1000, |c| c);
                assert!((mean - PI).abs() < 1e-12 && se < 1e-6, "{mean} {se}");
            }
        }
    }
}
