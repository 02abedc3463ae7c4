//! Direct lighting by multiple importance sampling (Mitsuba 3's `direct`,
//! `src/integrators/direct.cpp`): at the camera ray's hit, `emitter_samples` light
//! samples and `bsdf_samples` BSDF samples, each weighted by the power heuristic over
//! the two strategies' pdfs scaled by their share of the samples (Veach's thesis
//! §9.2.4, the multi-sample model).

use super::path::{escaped, light_pdf_of_object, light_sample, power_heuristic, self_radiance};
use super::Tracer;
use crate::color::Color;
use crate::ray::{Ray, RayKind};
use crate::world::{offset_ray_origin, NearestHit};

/// The radiance along the camera ray `ray` with nearest hit `nearest`: what the camera
/// sees emit, plus the direct lighting of the surface it hits.
///
/// With `n_l = emitter_samples`, `n_b = bsdf_samples` and `c_l = n_l / (n_l + n_b)`,
/// `c_b = n_b / (n_l + n_b)`, a light sample `i` contributes
/// `w_l · f |cos θ| Li / p_l / n_l` with `w_l = (c_l p_l)² / ((c_l p_l)² + (c_b p_b)²)`,
/// and a BSDF sample `j` that finds emitted radiance `Le` contributes
/// `w_b · f |cos θ| Le / p_b / n_b` with the converse weight; a delta light or a delta
/// lobe has only one strategy and weight 1. A BSDF sample that leaves the scene sees
/// the environment light as in [`super::path`] (the background only after a delta lobe).
pub(super) fn radiance(
    tracer: &mut Tracer<'_>,
    ray: &Ray,
    nearest: Option<NearestHit>,
    emitter_samples: u32,
    bsdf_samples: u32,
) -> Color {
    let world = tracer.world;
    let wi = ray.direction.normalize();
    let Some((t, object, part)) = nearest else {
        return escaped(world, ray, wi, ray.origin, true).map_or(Color::BLACK, |(le, _)| le);
    };
    let hit = world.hit_at(ray, t, object, part);
    let wo = -wi;
    let material = &world.materials[hit.material];
    let mut l = self_radiance(world, material, &hit, wo);
    let Some(bsdf) = material.bsdf(&hit, wo) else {
        return l;
    };
    let total = f64::from(emitter_samples) + f64::from(bsdf_samples);
    let (c_light, c_bsdf) = (
        f64::from(emitter_samples) / total,
        f64::from(bsdf_samples) / total,
    );
    if bsdf.flags().has_non_specular() {
        for _ in 0..emitter_samples {
            if let Some((c, p_light, p_bsdf)) = light_sample(tracer, &hit, &bsdf, wo) {
                let w = power_heuristic(c_light * p_light, c_bsdf * p_bsdf);
                l += c * (w / f64::from(emitter_samples));
            }
        }
    }
    let p = hit.point();
    // The BSDF samples' stratified dimensions follow the light samples' two each,
    // drawn or not.
    tracer.set_dimension(emitter_samples.saturating_mul(2));
    for _ in 0..bsdf_samples {
        let uc = tracer.sample_1d();
        let u = tracer.sample_2d();
        let Some(s) = bsdf.sample(wo, uc, u) else {
            continue;
        };
        if !(s.pdf > 0.0) {
            continue;
        }
        let weight = s.weight(s.wi.dot(bsdf.frame.w));
        if weight.is_black() {
            continue;
        }
        let delta = s.flags.is_specular();
        let next = Ray::new(offset_ray_origin(&hit.surface, s.wi), s.wi);
        tracer.stats.count(RayKind::Secondary);
        let (le, p_light) = match world.nearest_t(&next, f64::INFINITY) {
            None => match escaped(world, &next, s.wi, p, delta) {
                Some(found) => found,
                None => continue,
            },
            Some((t, object, part)) => {
                let h = world.hit_at(&next, t, object, part);
                let le = self_radiance(world, &world.materials[h.material], &h, -s.wi);
                if le.is_black() {
                    continue;
                }
                let p_light =
                    light_pdf_of_object(world, object, p, s.wi, h.point(), h.geometric_normal());
                (le, p_light)
            }
        };
        let w = if delta {
            1.0
        } else {
            power_heuristic(c_bsdf * s.pdf, c_light * p_light)
        };
        l += weight * le * (w / f64::from(bsdf_samples));
    }
    l
}
