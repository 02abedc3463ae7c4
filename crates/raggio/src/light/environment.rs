//! The environment light: radiance arriving from infinitely far away in every direction
//! (RTFGU §18.10; pbrt-v4 §12.5), constant or from a latitude-longitude image.

use super::{Illuminate, LiSample, LightSample};
use crate::color::Color;
use crate::math::{Onb, Point3, Vec3};
use crate::sampling::distribution::Distribution2D;
use crate::sampling::mapping::{hemisphere_cosine_power, uniform_sphere};
use crate::texture::ImageMap;
use std::f64::consts::PI;
use std::sync::Arc;

/// Radiance `intensity · color`, times the image's texel in that direction if there is
/// an image. Rays that leave the scene see it instead of the background.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The colour (multiplies the image).
    pub color: Color,
    /// Its scale.
    pub intensity: f64,
    /// An equirectangular (latitude-longitude) map, shared so copies stay cheap.
    pub image: Option<Arc<ImageMap>>,
    /// Shadow samples per shading point (≥ 1).
    pub samples: u32,
    /// The distribution [`Illuminate::sample_li`] draws the image's directions from,
    /// derived from `image` by [`Environment::new`]; `None` without an image (then
    /// directions are uniform over the sphere).
    pub distribution: Option<Arc<Distribution2D>>,
}

impl Environment {
    /// An environment light, with the sampling distribution of its image.
    pub fn new(
        color: Color,
        intensity: f64,
        image: Option<Arc<ImageMap>>,
        samples: u32,
    ) -> Environment {
        let distribution = image.as_deref().and_then(distribution).map(Arc::new);
        Environment {
            color,
            intensity,
            image,
            samples,
            distribution,
        }
    }

    /// The map coordinates `(u, v)` of the direction `dir` (see
    /// [`Environment::radiance`]).
    #[inline]
    fn uv(dir: Vec3) -> [f64; 2] {
        [
            0.5 + dir.x.atan2(-dir.z) / (2.0 * PI),
            0.5 + dir.y.clamp(-1.0, 1.0).asin() / PI,
        ]
    }

    /// The unit direction of the map coordinates `(u, v)` and its `sin θ`, θ the angle
    /// from +y: the inverse of [`Environment::uv`], `θ = π (1 − v)`, `φ = 2π (u − ½)`.
    #[inline]
    fn direction(uv: [f64; 2]) -> (Vec3, f64) {
        let theta = PI * (1.0 - uv[1]);
        let phi = 2.0 * PI * (uv[0] - 0.5);
        let (st, ct) = theta.sin_cos();
        (Vec3::new(st * phi.sin(), ct, -st * phi.cos()), st)
    }

    /// The radiance arriving from (travelling against) the unit direction `dir`: the
    /// map's `u = ½ + atan2(x, −z) / 2π` (so the centre column is seen looking down
    /// −z, the default camera's view) and `v = ½ + asin(y) / π` (top row = +y).
    pub fn radiance(&self, dir: Vec3) -> Color {
        let l = self.color * self.intensity;
        match &self.image {
            None => l,
            Some(img) => {
                let [u, v] = Environment::uv(dir);
                img.lookup(u, v) * l
            }
        }
    }
}

/// The sampling density of an equirectangular map over its `(u, v)` square, one cell a
/// texel, `v` up (pbrt-v3 §14.2.4 `InfiniteAreaLight`; pbrt-v4 §12.5.2 samples its
/// equal-area map with the same `PiecewiseConstant2D`): each cell's value times the
/// `sin θ` of its row, so that the density in solid angle, `p(u, v) / (2π² sin θ)`,
/// follows the radiance. A cell's value is the larger of its texel's channel mean and
/// the mean of the 3 × 3 texels about it: the bilinear lookup of a cell blends its
/// neighbours, so a cell next to a bright texel must not have zero density (the
/// estimator would then miss light).
fn distribution(img: &ImageMap) -> Option<Distribution2D> {
    let (w, h) = (img.width(), img.height());
    let mean = |x: u32, y: u32| img.texel(x, y).average().max(0.0);
    let mut f = Vec::with_capacity(w as usize * h as usize);
    // Row k of the distribution (v increasing) is image row h − 1 − k (row 0 is the top).
    for k in 0..h {
        let y = h - 1 - k;
        let sin_theta = (PI * (f64::from(k) + 0.5) / f64::from(h)).sin();
        for x in 0..w {
            let mut sum = 0.0;
            for dy in [-1i64, 0, 1] {
                let yy = (i64::from(y) + dy).clamp(0, i64::from(h) - 1) as u32;
                for dx in [w - 1, 0, 1] {
                    sum += mean((x + dx) % w, yy);
                }
            }
            f.push(mean(x, y).max(sum / 9.0) * sin_theta);
        }
    }
    Distribution2D::new(&f, w as usize, h as usize)
}

impl Illuminate for Environment {
    /// With an image, a direction from the map's distribution (pbrt-v4 §12.5.2): a
    /// point `(u, v)` with density `p(u, v)`, whose direction has the solid-angle
    /// density `p(u, v) / (2π² sin θ)` (the equirectangular Jacobian
    /// `dω = 2π² sin θ du dv`). Without one, a direction uniform over the sphere, pdf
    /// `1/4π`.
    fn sample_li(&self, _p: Point3, _n: Vec3, u: [f64; 2]) -> Option<LiSample> {
        let (wi, pdf) = match &self.distribution {
            None => (uniform_sphere(u), 1.0 / (4.0 * PI)),
            Some(d) => {
                let (uv, pdf_uv) = d.sample(u);
                let (wi, sin_theta) = Environment::direction(uv);
                if !(sin_theta > 0.0 && pdf_uv > 0.0) {
                    return None;
                }
                (wi, pdf_uv / (2.0 * PI * PI * sin_theta))
            }
        };
        Some(LiSample {
            radiance: self.radiance(wi),
            wi,
            distance: f64::INFINITY,
            pdf,
            delta: false,
        })
    }

    #[inline]
    fn pdf_li(&self, _: Point3, wi: Vec3, _: Point3, _: Vec3) -> f64 {
        match &self.distribution {
            None => 1.0 / (4.0 * PI),
            Some(d) => {
                let sin_theta = (1.0 - wi.y * wi.y).max(0.0).sqrt();
                if !(sin_theta > 0.0) {
                    return 0.0;
                }
                d.pdf(Environment::uv(wi)) / (2.0 * PI * PI * sin_theta)
            }
        }
    }

    /// `Φ = 4π · π r² · L̄`, `L̄` the radiance averaged over the sphere (pbrt-v4
    /// `UniformInfiniteLight::Phi` and `ImageInfiniteLight::Phi`): for the map, the
    /// texels weighted by the solid angle of their cells, `(2π / w)(cos θ₀ − cos θ₁)`
    /// for a row between the polar angles θ₀ and θ₁.
    fn power(&self, scene_radius: f64) -> f64 {
        let l = (self.color * self.intensity).average();
        let mean = match &self.image {
            None => l,
            Some(img) => {
                let (w, h) = (img.width(), img.height());
                let mut sum = 0.0;
                for y in 0..h {
                    let theta = |k: u32| PI * f64::from(k) / f64::from(h);
                    let row = theta(y).cos() - theta(y + 1).cos();
                    let mut texels = 0.0;
                    for x in 0..w {
                        texels += (img.texel(x, y) * self.color).average();
                    }
                    sum += texels * row;
                }
                sum * (2.0 * PI / f64::from(w)) / (4.0 * PI) * self.intensity
            }
        };
        4.0 * PI * PI * scene_radius * scene_radius * mean
    }

    /// A cosine-weighted direction about the shading normal `n` (RTFGU §18.10), pdf
    /// `cos θ / π`, so the estimate is `L / pdf = π L / cos θ`, and a Lambertian
    /// surface's `ρ/π · E cos θ` becomes `ρ L` — one sample per direction, exactly.
    fn sample_irradiance(&self, _p: Point3, n: Vec3, u: [f64; 2]) -> Option<LightSample> {
        let local = hemisphere_cosine_power(u, 1.0);
        if !(local.z > 0.0) {
            return None;
        }
        let wi = Onb::from_w(n).to_world(local);
        Some(LightSample {
            wi,
            distance: f64::INFINITY,
            irradiance: self.radiance(wi) * (PI / local.z),
        })
    }

    #[inline]
    fn casts_shadows(&self) -> bool {
        true
    }

    #[inline]
    fn is_delta(&self) -> bool {
        false
    }

    #[inline]
    fn samples(&self) -> u32 {
        self.samples
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lat_long_lookup_orientation() {
        // 4×2 map: top row bright (sky), bottom dark; columns distinguish azimuths.
        let mut texels = Vec::new();
        for row in 0..2 {
            for col in 0..4 {
                texels.push([col as f32, if row == 0 { 10.0 } else { 0.0 }, 0.0]);
            }
        }
        let env = Environment::new(
            Color::WHITE,
            1.0,
            Some(Arc::new(ImageMap::from_texels(4, 2, texels).unwrap())),
            1,
        );
        assert_eq!(env.radiance(Vec3::Y).g, 10.0);
        assert_eq!(env.radiance(-Vec3::Y).g, 0.0);
        // Looking down −z: u = ½, between columns 1 and 2.
        assert!((env.radiance(-Vec3::Z).r - 1.5).abs() < 1e-12);
    }

    /// A 16 × 8 map with a bright sun, a sky gradient and a black column.
    fn sky() -> Environment {
        let (w, h) = (16u32, 8u32);
        let mut texels = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let sky = 0.2 + 0.1 * f64::from(h - y) + 0.05 * f64::from(x);
                let v = match (x, y) {
                    (5, 2) => 200.0,
                    (11, _) => 0.0,
                    _ => sky,
                } as f32;
                texels.push([v, 0.5 * v, 0.25 * v + 0.1]);
            }
        }
        Environment::new(
            Color::new(1.0, 0.8, 0.6),
            1.5,
            Some(Arc::new(ImageMap::from_texels(w, h, texels).unwrap())),
            1,
        )
    }

    #[test]
    fn map_directions_round_trip() {
        let mut rng = crate::sampling::Pcg32::new(2, 2);
        for _ in 0..1000 {
            let uv = [rng.next_f64(), rng.next_f64()];
            let (d, sin_theta) = Environment::direction(uv);
            assert!((d.length() - 1.0).abs() < 1e-12);
            assert!((sin_theta - (1.0 - d.y * d.y).sqrt()).abs() < 1e-9);
            let back = Environment::uv(d);
            assert!((back[0] - uv[0]).abs() < 1e-9 && (back[1] - uv[1]).abs() < 1e-9);
        }
    }

    #[test]
    fn sampled_pdf_equals_pdf_li() {
        let env = sky();
        let mut rng = crate::sampling::Pcg32::new(6, 1);
        for _ in 0..10_000 {
            let Some(s) = env.sample_li(Vec3::ZERO, Vec3::Y, [rng.next_f64(), rng.next_f64()])
            else {
                continue;
            };
            let pdf = env.pdf_li(Vec3::ZERO, s.wi, Vec3::ZERO, Vec3::ZERO);
            assert!((pdf - s.pdf).abs() <= 1e-6 * s.pdf, "{pdf} vs {}", s.pdf);
            assert_eq!(s.radiance, env.radiance(s.wi));
        }
        // pdf_li integrates to 1 over the sphere (uniform directions, 4π E[pdf]).
        let n = 400_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let wi = uniform_sphere([rng.next_f64(), rng.next_f64()]);
            let v = 4.0 * PI * env.pdf_li(Vec3::ZERO, wi, Vec3::ZERO, Vec3::ZERO);
            sum += v;
            sum2 += v * v;
        }
        let m = sum / f64::from(n);
        let se = ((sum2 / f64::from(n) - m * m) / f64::from(n)).sqrt();
        assert!((m - 1.0).abs() < 5.0 * se, "{m} ± {se}");
    }

    /// The mean and standard error of `E = ∫ L cos⁺ dω` about `n` from `count`
    /// directions drawn by `draw` (returning the direction and its pdf).
    fn irradiance(
        env: &Environment,
        n: Vec3,
        count: u32,
        seed: u64,
        draw: impl Fn([f64; 2]) -> Option<(Vec3, f64)>,
    ) -> (f64, f64) {
        let mut rng = crate::sampling::Pcg32::new(seed, 1);
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..count {
            let e = draw([rng.next_f64(), rng.next_f64()]).map_or(0.0, |(wi, pdf)| {
                env.radiance(wi).average() * wi.dot(n).max(0.0) / pdf
            });
            sum += e;
            sum2 += e * e;
        }
        let m = sum / f64::from(count);
        (
            m,
            ((sum2 / f64::from(count) - m * m) / f64::from(count)).sqrt(),
        )
    }

    #[test]
    fn importance_sampled_irradiance_equals_uniform_sampled_irradiance() {
        let env = sky();
        for n in [Vec3::Y, Vec3::new(0.3, 0.2, -1.0).normalize(), -Vec3::Y] {
            let is = irradiance(&env, n, 100_000, 3, |u| {
                env.sample_li(Vec3::ZERO, n, u).map(|s| (s.wi, s.pdf))
            });
            let uni = irradiance(&env, n, 400_000, 4, |u| {
                Some((uniform_sphere(u), 0.25 / PI))
            });
            let se = (is.1 * is.1 + uni.1 * uni.1).sqrt();
            // 5 combined standard errors (a failure chance below 10⁻⁶).
            assert!((is.0 - uni.0).abs() < 5.0 * se, "{n:?}: {is:?} vs {uni:?}");
            // Facing the sun, importance sampling is the more precise with a quarter of
            // the samples.
            if n == Vec3::Y {
                assert!(is.1 < uni.1, "{n:?}: {is:?} vs {uni:?}");
            }
        }
    }

    #[test]
    fn power_is_that_of_the_mean_radiance() {
        // A constant map of value 2 has the power of a constant environment of 2.
        let img = ImageMap::from_texels(8, 4, vec![[2.0; 3]; 32]).unwrap();
        let map = Environment::new(Color::WHITE, 1.5, Some(Arc::new(img)), 1);
        let constant = Environment::new(Color::splat(2.0), 1.5, None, 1);
        let rel = map.power(2.0) / constant.power(2.0);
        assert!((rel - 1.0).abs() < 1e-12, "{rel}");
        // Constant environments keep uniform sphere sampling.
        assert_eq!(
            constant.pdf_li(Vec3::ZERO, Vec3::Y, Vec3::ZERO, Vec3::ZERO),
            0.25 / PI
        );
    }

    #[test]
    fn cosine_samples_stay_above_the_normal() {
        let env = Environment::new(Color::WHITE, 1.0, None, 1);
        let n = Vec3::new(1.0, -2.0, 0.5).normalize();
        let mut rng = crate::sampling::Pcg32::new(3, 4);
        for _ in 0..1000 {
            let s = env
                .sample_irradiance(Vec3::ZERO, n, [rng.next_f64(), rng.next_f64()])
                .unwrap();
            let cos = s.wi.dot(n);
            assert!(cos > 0.0);
            // L · π / cos: relative agreement with the sampled cosine.
            assert!((s.irradiance.r * cos / PI - 1.0).abs() < 1e-9);
        }
    }
}
