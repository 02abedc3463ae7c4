//! The environment light: radiance arriving from infinitely far away in every direction
//! (RTFGU §18.10; pbrt-v4 §12.5), constant or from a latitude-longitude image.

use super::{Illuminate, LiSample, LightSample};
use crate::color::Color;
use crate::math::{Onb, Point3, Vec3};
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
}

impl Environment {
    /// The radiance arriving from (travelling against) the unit direction `dir`: the
    /// map's `u = ½ + atan2(x, −z) / 2π` (so the centre column is seen looking down
    /// −z, the default camera's view) and `v = ½ + asin(y) / π` (top row = +y).
    pub fn radiance(&self, dir: Vec3) -> Color {
        let l = self.color * self.intensity;
        match &self.image {
            None => l,
            Some(img) => {
                let u = 0.5 + dir.x.atan2(-dir.z) / (2.0 * PI);
                let v = 0.5 + dir.y.clamp(-1.0, 1.0).asin() / PI;
                img.lookup(u, v) * l
            }
        }
    }
}

impl Illuminate for Environment {
    /// A direction uniform over the sphere, pdf `1/4π`.
    fn sample_li(&self, _p: Point3, _n: Vec3, u: [f64; 2]) -> Option<LiSample> {
        let wi = uniform_sphere(u);
        Some(LiSample {
            radiance: self.radiance(wi),
            wi,
            distance: f64::INFINITY,
            pdf: 1.0 / (4.0 * PI),
            delta: false,
        })
    }

    #[inline]
    fn pdf_li(&self, _: Point3, _: Vec3, _: Point3, _: Vec3) -> f64 {
        1.0 / (4.0 * PI)
    }

    /// `Φ = 4π · π r² · L` for a constant environment (pbrt-v4
    /// `UniformInfiniteLight::Phi`), with `L` its colour times its intensity.
    fn power(&self, scene_radius: f64) -> f64 {
        4.0 * PI * PI * scene_radius * scene_radius * (self.color * self.intensity).average()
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
        let env = Environment {
            color: Color::WHITE,
            intensity: 1.0,
            image: Some(Arc::new(ImageMap::from_texels(4, 2, texels).unwrap())),
            samples: 1,
        };
        assert_eq!(env.radiance(Vec3::Y).g, 10.0);
        assert_eq!(env.radiance(-Vec3::Y).g, 0.0);
        // Looking down −z: u = ½, between columns 1 and 2.
        assert!((env.radiance(-Vec3::Z).r - 1.5).abs() < 1e-12);
    }

    #[test]
    fn cosine_samples_stay_above_the_normal() {
        let env = Environment {
            color: Color::WHITE,
            intensity: 1.0,
            image: None,
            samples: 1,
        };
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
