//! Shading by a BSDF for the book's tracers (`raycast`, `whitted`, `area_lighting`):
//! direct light plus the secondary rays of delta lobes. The materials of issue 14
//! (`conductor`, `roughconductor`, `roughdielectric`, `plastic`) shade through this; a
//! path tracer uses [`crate::material::Material::bsdf`] directly.

use crate::bsdf::Bsdf;
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::light::Illuminate;
use crate::ray::Ray;
use crate::world::offset_ray_origin;

/// `L = Σ_lights (1/N) Σ_samples f(wo, wi) Li |n·wi| / pdf` over the lights' samples
/// (pbrt-v4 §13.2, the direct-lighting estimate; one sample per light, or an area
/// light's `samples` under `area_lighting`, as the book's materials), plus, for the
/// delta lobes, their weight `f |cos θi|` times the radiance of a traced secondary ray.
/// Lights behind the surface are kept: a transmitting lobe sees them through it, and
/// a reflecting one evaluates to 0 there.
pub(crate) fn shade_bsdf(bsdf: &Bsdf, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
    let wo = -ray.direction.normalize();
    let n = bsdf.frame.w;
    let p = hit.point();
    let flags = bsdf.flags();
    let mut radiance = Color::BLACK;
    if flags.has_non_specular() {
        for light in &tracer.world.lights {
            let count = tracer.light_samples(light);
            let weight = 1.0 / f64::from(count);
            for _ in 0..count {
                let u = tracer.light_u(light);
                let Some(s) = light.sample_li(p, n, u) else {
                    continue;
                };
                if !(s.pdf > 0.0) {
                    continue;
                }
                let f = bsdf.eval(wo, s.wi);
                if f.is_black() || s.radiance.is_black() {
                    continue;
                }
                if light.casts_shadows() && !tracer.visible(hit, s.wi, s.distance) {
                    continue;
                }
                radiance += f * s.radiance * (n.dot(s.wi).abs() / s.pdf * weight);
            }
        }
    }
    if flags.is_specular() && tracer.depth < tracer.integrator.max_depth() {
        // `uc = 0` picks the first lobe, the delta one, whenever it can be chosen; its
        // `f |cos θi|` is the lobe's weight whatever its selection probability.
        if let Some(s) = bsdf.sample(wo, 0.0, [0.5; 2]) {
            if s.flags.is_specular() {
                let w = s.f * n.dot(s.wi).abs();
                if !w.is_black() {
                    let secondary = Ray::new(offset_ray_origin(&hit.surface, s.wi), s.wi);
                    radiance += w * tracer.trace_secondary(&secondary);
                }
            }
        }
    }
    radiance
}
