//! The path tracer (pbrt-v4 §13.4, `PathIntegrator`; Mitsuba 3's `path`): unidirectional
//! paths from the camera, with next-event estimation at every vertex and BSDF sampling,
//! combined by multiple importance sampling, and Russian roulette.
//!
//! Depths count bounces, as pbrt-v4's `maxdepth`: a camera ray's hit is vertex 1, the
//! BSDF sample taken there is bounce 1. `max_depth = 0` shows only what the camera sees
//! emit; `max_depth = 1` adds direct lighting (the light sample at vertex 1 and the
//! emission found by its BSDF sample); each further unit adds one bounce of indirect
//! light. Mitsuba 3's `max_depth` counts path vertices instead, so Mitsuba's is
//! raggio's + 1 (its 2 is direct lighting; its −1, unbounded, is a large raggio
//! `max_depth`). `rr_depth` has Mitsuba's meaning and number: Russian roulette may end
//! a path after its `rr_depth`-th bounce; pbrt-v4 starts it after its second bounce
//! (`depth > 1`), which is `rr_depth = 2` here.

use super::Tracer;
use crate::bsdf::{Bsdf, BsdfFlags};
use crate::color::Color;
use crate::hit::Hit;
use crate::light::{Illuminate, Light};
use crate::material::Material;
use crate::math::{Point3, Vec3};
use crate::ray::{Ray, RayKind};
use crate::texture::Evaluate;
use crate::world::{offset_ray_origin, NearestHit, World};

/// The stratified dimensions a path vertex draws ([`Tracer::stratified`]): the light
/// sample's choice and point, the BSDF sample's lobe and direction, Russian roulette.
const DIMENSIONS_PER_VERTEX: u32 = 5;

/// The power heuristic with β = 2 for one sample of each of two strategies whose pdfs
/// (times their sample counts) are `a` and `b`: `a² / (a² + b²)` (Veach's thesis
/// §9.2.4; pbrt-v4 §2.2.3, `PowerHeuristic`, which also gives 1 when `a²` overflows).
#[inline]
pub(crate) fn power_heuristic(a: f64, b: f64) -> f64 {
    let (a2, b2) = (a * a, b * b);
    if a2.is_infinite() {
        return 1.0;
    }
    if a2 + b2 > 0.0 {
        a2 / (a2 + b2)
    } else {
        0.0
    }
}

/// The radiance the surface of `hit` (of material `material`) sends towards `wo` of
/// itself: what it emits ([`World::emitted`]), plus a `flat` material's colour, which
/// is unlit, so it is shown as a surface glowing with that colour.
#[inline]
pub(crate) fn self_radiance(world: &World, material: &Material, hit: &Hit, wo: Vec3) -> Color {
    let e = world.emitted(hit, wo);
    match material {
        Material::Flat(m) => e + m.color.eval(&hit.surface),
        _ => e,
    }
}

/// The solid-angle pdf with which next-event estimation at `p` (the light sampler's
/// choice, then [`Illuminate::sample_li`]) finds the point `q` (geometric normal `nq`)
/// of the emitting object `object` in the unit direction `wi`: 0 for an object that is
/// no light (only BSDF sampling finds it).
#[inline]
pub(crate) fn light_pdf_of_object(
    world: &World,
    object: usize,
    p: Point3,
    wi: Vec3,
    q: Point3,
    nq: Vec3,
) -> f64 {
    match world.light_of_object(object) {
        None => 0.0,
        Some(i) => world.light_sampler().pmf(i) * world.lights[i].pdf_li(p, wi, q, nq),
    }
}

/// The index of the environment light among [`World::lights`], if there is one.
#[inline]
pub(crate) fn environment_light(world: &World) -> Option<usize> {
    world
        .lights
        .iter()
        .position(|l| matches!(l, Light::Environment(_)))
}

/// The radiance along a ray that leaves the scene in the unit direction `wi`, and the
/// solid-angle pdf with which next-event estimation from `p` samples that direction (0
/// where no light is sampled), or `None` when nothing arrives: with an environment
/// light, its radiance; without one the background, which is not light: it shows only
/// where `through_delta` (the camera ray itself, or a chain of delta bounces: mirrors,
/// glass) and lights nothing.
#[inline]
pub(crate) fn escaped(
    world: &World,
    ray: &Ray,
    wi: Vec3,
    p: Point3,
    through_delta: bool,
) -> Option<(Color, f64)> {
    if world.environment.is_none() {
        return through_delta.then_some((world.background, 0.0));
    }
    let le = world.miss(ray);
    let pdf = match environment_light(world) {
        Some(i) => world.light_sampler().pmf(i) * world.lights[i].pdf_li(p, wi, p, wi),
        None => 0.0,
    };
    Some((le, pdf))
}

/// One sample of next-event estimation at `hit` (pbrt-v4 §13.4, `SampleLd`): a light
/// drawn by the power-proportional light sampler, a point on it by
/// [`Illuminate::sample_li`], one shadow ray. Returns the unweighted estimate
/// `f · |cos θ| · Li / p_light` and the MIS weight's two pdfs: `p_light` (the pmf times
/// the solid-angle pdf) and the BSDF's pdf of that direction; `None` when the sample
/// carries nothing. For a delta light `p_light` is its pmf and the BSDF's pdf is
/// reported as 0, so the power heuristic gives it the whole weight.
#[inline]
pub(crate) fn light_sample(
    tracer: &mut Tracer<'_>,
    hit: &Hit,
    bsdf: &Bsdf,
    wo: Vec3,
) -> Option<(Color, f64, f64)> {
    let world = tracer.world;
    // Three numbers per sample, always drawn, so that a pixel's stream does not depend
    // on which light was chosen.
    let u_light = tracer.sample_1d();
    let u = tracer.sample_2d();
    let (i, pmf) = world.light_sampler().sample(u_light)?;
    let light = &world.lights[i];
    let n = bsdf.frame.w;
    let ls = light.sample_li(hit.point(), n, u)?;
    if !(ls.pdf > 0.0) || ls.radiance.is_black() {
        return None;
    }
    let f = bsdf.eval(wo, ls.wi) * ls.wi.dot(n).abs();
    if f.is_black() {
        return None;
    }
    if light.casts_shadows() && !tracer.visible(hit, ls.wi, ls.distance) {
        return None;
    }
    let p_light = pmf * ls.pdf;
    let p_bsdf = if ls.delta { 0.0 } else { bsdf.pdf(wo, ls.wi) };
    Some((f * ls.radiance / p_light, p_light, p_bsdf))
}

/// The radiance along the camera ray `ray`, whose nearest hit is `nearest` (found by
/// the tracer or by the renderer's batch), by path tracing to `max_depth` bounces with
/// Russian roulette from bounce `rr_depth` on (pbrt-v4 §13.4 `PathIntegrator::Li`).
///
/// Emission found by a BSDF sample is weighted by the power heuristic against the light
/// sample that could have found it, unless the bounce was through a delta lobe (no
/// light sample could) or the emitter is no light; a light sample's weight is the
/// converse, and delta lights keep their whole sample. Russian roulette is pbrt-v4's:
/// with `m` the largest channel of the throughput times `etaScale` (the product of the
/// squared relative indices of refraction of the transmissions so far, which undoes
/// the radiance scaling of refraction, pbrt-v4 §14.1.2), a path with `m < 1` ends with
/// probability `1 − m`, and survivors are divided by `m`.
pub(super) fn radiance(
    tracer: &mut Tracer<'_>,
    camera_ray: &Ray,
    nearest: Option<NearestHit>,
    max_depth: u32,
    rr_depth: u32,
) -> Color {
    let world = tracer.world;
    let mut l = Color::BLACK;
    let mut beta = Color::WHITE;
    let mut ray = *camera_ray;
    let mut nearest = nearest;
    let mut bounces = 0u32;
    let mut eta_scale = 1.0;
    // The last vertex and the pdf of the BSDF sample that left it, for the MIS weight
    // of emission found next; `None` for the camera and after a delta bounce, where
    // only BSDF sampling can find emitters (their weight is 1).
    let mut prev: Option<(Point3, f64)> = None;
    // Whether every bounce so far went through a delta lobe (the background shows).
    let mut through_delta = true;
    loop {
        let wi = ray.direction.normalize();
        let Some((t, object, part)) = nearest else {
            let p = prev.map_or(ray.origin, |(p, _)| p);
            if let Some((le, p_light)) = escaped(world, &ray, wi, p, through_delta) {
                let w = prev.map_or(1.0, |(_, p_bsdf)| power_heuristic(p_bsdf, p_light));
                l += beta * le * w;
            }
            break;
        };
        let hit = world.hit_at(&ray, t, object, part);
        let wo = -wi;
        let material = &world.materials[hit.material];
        let le = self_radiance(world, material, &hit, wo);
        if !le.is_black() {
            let w = match prev {
                None => 1.0,
                Some((p, p_bsdf)) => {
                    let p_light = light_pdf_of_object(
                        world,
                        object,
                        p,
                        wi,
                        hit.point(),
                        hit.geometric_normal(),
                    );
                    power_heuristic(p_bsdf, p_light)
                }
            };
            l += beta * le * w;
        }
        if bounces == max_depth {
            break;
        }
        // A material without a BSDF reflects nothing (flat, emissive; until they are
        // BSDFs, the book's other materials too).
        let Some(bsdf) = material.bsdf(&hit, wo) else {
            break;
        };
        bounces += 1;
        // Each vertex draws from dimensions of its own (light 1D + 2D, BSDF 1D + 2D,
        // roulette), whether or not it takes a light sample, so that the stratified
        // dimensions of a pixel's samples stay aligned vertex by vertex.
        tracer.set_dimension((bounces - 1).saturating_mul(DIMENSIONS_PER_VERTEX));
        let flags = bsdf.flags();
        if flags.has_non_specular() {
            if let Some((c, p_light, p_bsdf)) = light_sample(tracer, &hit, &bsdf, wo) {
                l += beta * c * power_heuristic(p_light, p_bsdf);
            }
        }
        tracer.set_dimension((bounces - 1).saturating_mul(DIMENSIONS_PER_VERTEX) + 2);
        let uc = tracer.sample_1d();
        let u = tracer.sample_2d();
        let Some(s) = bsdf.sample(wo, uc, u) else {
            break;
        };
        if !(s.pdf > 0.0) {
            break;
        }
        beta = beta * s.weight(s.wi.dot(bsdf.frame.w));
        if beta.is_black() || !beta.max_channel().is_finite() {
            break;
        }
        let delta = s.flags.is_specular();
        through_delta &= delta;
        prev = (!delta).then_some((hit.point(), s.pdf));
        if s.flags.contains(BsdfFlags::TRANSMISSION) {
            eta_scale *= s.eta * s.eta;
        }
        if bounces >= rr_depth {
            let m = beta.max_channel() * eta_scale;
            if m < 1.0 {
                let q = (1.0 - m).max(0.0);
                if tracer.sample_1d() < q {
                    break;
                }
                beta = beta / (1.0 - q);
            }
        }
        ray = Ray::new(offset_ray_origin(&hit.surface, s.wi), s.wi);
        tracer.stats.count(RayKind::Secondary);
        nearest = world.nearest_t(&ray, f64::INFINITY);
    }
    l
}
