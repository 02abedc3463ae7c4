//! The direct-lighting loop every lit material shares (RTFGU §14.5, eq. 14.10):
//! `Σ_lights f(wo, wi) · Li · cos θ / pdf · V`, over the lights' [`Illuminate::sample_li`]
//! (pbrt-v4 §13.2's estimator of one light sample, with the book's one shadow sample per
//! delta light and `samples` per area light).
//!
//! For a delta light `pdf = 1` and `Li` is the book's irradiance `E` (`I/d²`, or `E` of a
//! directional light), so the term is the book's `f · E · cos θ`, computed in the same
//! order. The environment keeps the book's sampling, a cosine-weighted direction about
//! the normal with the estimate `π L / cos θ` ([`Illuminate::sample_irradiance`]): its
//! `sample_li` draws from the whole sphere, which would change every image it lights.

use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::light::{Illuminate, LiSample, Light, LightSample};
use crate::math::{Point3, Vec3};

/// The radiance reflected towards the viewer from the direct lights: for each light, the
/// average over its shadow samples `wi` (one for delta lights, which ignore the sample,
/// so none is drawn for them), a sample skipped when the light is behind the surface
/// (`n·wi ≤ 0`) or a shadow ray finds it blocked, else `f(wi) · E · (n·wi)`. The
/// environment light samples the hemisphere about `n`, so `n` is passed to it.
///
/// `n` is the shading normal, already turned to face the viewer; `f` is the BRDF as a
/// function of `wi` (the material closes over `wo`, `n` and its evaluated colours), so
/// the loop is monomorphised per material and allocates nothing.
#[inline]
pub fn direct_lighting(
    hit: &Hit,
    n: Vec3,
    tracer: &mut Tracer<'_>,
    mut f: impl FnMut(Vec3) -> Color,
) -> Color {
    let p = hit.point();
    let mut radiance = Color::BLACK;
    for light in &tracer.world.lights {
        // Delta lights take their one sample here, inline; the lights that are sampled
        // go through `sampled_light`, out of line, so that their loop invariants are not
        // hoisted into every shading point of a scene lit by point lights alone (a
        // tenth of the lit seed scene's instructions were such invariants).
        let sample = match light {
            Light::Point(l) => l.sample_li(p, n, [0.5; 2]).map(estimate),
            Light::Directional(l) => l.sample_li(p, n, [0.5; 2]).map(estimate),
            _ => {
                sampled_light(hit, n, tracer, &mut f, light, &mut radiance);
                continue;
            }
        };
        if let Some(c) = contribution(hit, n, tracer, &mut f, light, sample) {
            radiance += c;
        }
    }
    radiance
}

/// A light sample as the direction, the distance and the estimate `Li / pdf` of the
/// irradiance at normal incidence (`Li` itself for a delta light, whose pdf is 1: a
/// division by 1 is exact).
#[inline(always)]
fn estimate(s: LiSample) -> LightSample {
    LightSample {
        wi: s.wi,
        distance: s.distance,
        irradiance: s.radiance / s.pdf,
    }
}

/// One sample of `light` at `p`: [`Illuminate::sample_li`] as an [`estimate`], except
/// for the environment, which keeps the book's cosine-weighted sampling about `n`.
#[inline(always)]
fn incident(light: &Light, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LightSample> {
    match light {
        Light::Environment(l) => l.sample_irradiance(p, n, u),
        _ => light.sample_li(p, n, u).map(estimate),
    }
}

/// One light sample's `f · (Li / pdf) · cos θ`, or `None` when the light is behind the
/// surface or a shadow ray finds it blocked.
#[inline(always)]
fn contribution(
    hit: &Hit,
    n: Vec3,
    tracer: &mut Tracer<'_>,
    f: &mut impl FnMut(Vec3) -> Color,
    light: &Light,
    sample: Option<LightSample>,
) -> Option<Color> {
    let (sample, cos) = facing(n, sample)?;
    if light.casts_shadows() && !tracer.visible(hit, sample.wi, sample.distance) {
        return None;
    }
    Some(f(sample.wi) * sample.irradiance * cos)
}

/// A light sample in front of the surface, with its `cos θ = n·wi`; `None` for no
/// sample or one behind the surface (`n·wi ≤ 0`), which contributes nothing.
#[inline(always)]
fn facing(n: Vec3, sample: Option<LightSample>) -> Option<(LightSample, f64)> {
    let sample = sample?;
    let cos = n.dot(sample.wi);
    (cos > 0.0).then_some((sample, cos))
}

/// The most shadow rays of one light that [`sampled_light`] tests in one batch.
const SHADOW_BATCH: usize = 8;

/// [`direct_lighting`] for one light that is not a delta light: adds the average over
/// its shadow samples to `radiance`, in the order of the samples. The samples are drawn
/// and their shadow rays tested in batches of up to [`SHADOW_BATCH`]
/// ([`Tracer::visible_many`]: rays from one point towards one light are coherent): no
/// random number is drawn during a visibility test, so drawing a batch's samples first
/// changes nothing, and each sample's term is added in order, as when this loop tested
/// one ray at a time.
#[inline(never)]
fn sampled_light(
    hit: &Hit,
    n: Vec3,
    tracer: &mut Tracer<'_>,
    f: &mut impl FnMut(Vec3) -> Color,
    light: &Light,
    radiance: &mut Color,
) {
    let p = hit.point();
    let count = tracer.light_samples(light);
    let weight = 1.0 / f64::from(count);
    let shadows = light.casts_shadows();
    let mut left = count as usize;
    while left > 0 {
        let m = left.min(SHADOW_BATCH);
        left -= m;
        // The samples in front of the surface, with their cos θ, and the shadow rays
        // of those that cast shadows.
        let mut lit = [None; SHADOW_BATCH];
        let (mut wi, mut distance) = ([Vec3::ZERO; SHADOW_BATCH], [0.0; SHADOW_BATCH]);
        let mut rays = 0;
        for slot in &mut lit[..m] {
            let u = tracer.light_u(light);
            let Some((sample, cos)) = facing(n, incident(light, p, n, u)) else {
                continue;
            };
            *slot = Some((sample, cos));
            if shadows {
                (wi[rays], distance[rays]) = (sample.wi, sample.distance);
                rays += 1;
            }
        }
        let mut visible = [true; SHADOW_BATCH];
        tracer.visible_many(hit, &wi[..rays], &distance[..rays], &mut visible[..rays]);
        let mut ray = 0;
        for (sample, cos) in lit[..m].iter().flatten() {
            if shadows {
                ray += 1;
                if !visible[ray - 1] {
                    continue;
                }
            }
            let c = f(sample.wi) * sample.irradiance * *cos;
            *radiance += if count == 1 { c } else { c * weight };
        }
    }
}
