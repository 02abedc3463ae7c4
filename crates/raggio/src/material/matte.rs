//! The matte material: ambient plus Lambertian diffuse (RTFGU ch. 14).

use super::brdf::Lambertian;
use super::direct::direct_lighting;
use super::Shade;
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::ray::Ray;
use crate::texture::{Evaluate, Texture};

/// A Lambertian surface: `L = ka·cd·La + Σ kd·cd/π · E · cos θ` over the lights that
/// see the point.
///
/// `E` is the light's irradiance at normal incidence (`intensity·color`, divided by
/// the squared distance for a point light with inverse-square falloff) and θ the angle
/// between the normal and the direction to the light. With `kd = 1` this is Mitsuba 3's
/// `diffuse` BSDF with `reflectance = cd` (ρ/π · E cos θ); `ka` scales the world's
/// ambient radiance `La`, which is black unless the scene has an `ambient` light.
///
/// Its BSDF is [`crate::bsdf::LambertianBxdf`] with `R = kd·cd`. The ambient term has
/// no BSDF meaning (it is the book's stand-in for indirect light) and stays here.
/// Shading keeps `cd · (kd/π)`, the book's rounding, which the SIMD packets of matte
/// surfaces (`integrator/lit_packets.rs`) reproduce bit for bit.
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
        let cd = self.color.eval(&hit.surface);
        // La: constant, or occlusion-weighted (RTFGU ch. 17); with ka = 0 the term is
        // zero, so the occlusion rays are skipped.
        let ambient = if self.ka > 0.0 {
            Lambertian { kd: self.ka }.rho(cd) * tracer.ambient(&hit.surface, n)
        } else {
            Color::BLACK
        };
        // kd·cd/π rounds so that E = π, kd = cd = cos θ = 1 still gives exactly 1.
        let f = Lambertian { kd: self.kd }.f(cd);
        ambient + direct_lighting(hit, n, tracer, |_| f)
    }
}
