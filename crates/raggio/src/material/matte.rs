//! The matte material: ambient plus Lambertian diffuse (RTFGU ch. 14).

use super::Shade;
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::light::Illuminate;
use crate::ray::Ray;
use crate::texture::{Evaluate, Texture};
use std::f64::consts::PI;

/// A Lambertian surface: `L = ka·cd·La + Σ kd·cd/π · E · cos θ` over the lights that
/// see the point.
///
/// `E` is the light's irradiance at normal incidence (`intensity·color`, divided by
/// the squared distance for a point light with inverse-square falloff) and θ the angle
/// between the normal and the direction to the light. With `kd = 1` this is Mitsuba 3's
/// `diffuse` BSDF with `reflectance = cd` (ρ/π · E cos θ); `ka` scales the world's
/// ambient radiance `La`, which is black unless the scene has an `ambient` light.
#[derive(Clone, Debug, PartialEq)]
pub struct Matte {
    /// The diffuse colour `cd`.
    pub color: Texture,
    /// The ambient reflection coefficient `ka`.
    pub ka: f64,
    /// The diffuse reflection coefficient `kd`.
    pub kd: f64,
}

impl Shade for Matte {
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        // Both sides of a surface are matte: shade with the normal facing the viewer.
        let n = hit.facing_normal(ray.direction);
        let p = hit.point();
        let cd = self.color.eval(&hit.surface);
        let world = tracer.world;
        // With ka = 0 the ambient term is zero: skip it, and the occlusion rays with it.
        let mut radiance = if self.ka > 0.0 {
            cd * tracer.ambient(&hit.surface, n) * self.ka
        } else {
            Color::BLACK
        };
        for light in &world.lights {
            let count = tracer.light_samples(light);
            // Average several shadow samples; one sample keeps its exact value.
            let weight = 1.0 / f64::from(count);
            for _ in 0..count {
                let u = tracer.light_u(light);
                let Some(sample) = light.sample_li(p, n, u) else {
                    continue;
                };
                let cos = n.dot(sample.wi);
                if cos <= 0.0 {
                    continue;
                }
                if light.casts_shadows()
                    && !tracer.visible(&hit.surface, sample.wi, sample.distance)
                {
                    continue;
                }
                // Divide by π last, so that E = π, kd = cd = cos θ = 1 gives exactly 1.
                let c = cd * sample.irradiance * (self.kd * cos) / PI;
                radiance += if count == 1 { c } else { c * weight };
            }
        }
        radiance
    }
}
