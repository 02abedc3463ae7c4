//! The direct-lighting loop every lit material shares (RTFGU §14.5, eq. 14.10):
//! `Σ_lights f(wo, wi) · E · cos θ · V`.

use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::light::Illuminate;
use crate::math::Vec3;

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
    let world = tracer.world;
    let mut radiance = Color::BLACK;
    for light in &world.lights {
        // Delta lights take one sample and draw no random numbers; lights with an
        // extent take their `samples`, averaged (area lights only under `area_lighting`;
        // see `Tracer::light_samples`). One sample keeps its exact value.
        let count = tracer.light_samples(light);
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
            if light.casts_shadows() && !tracer.visible(hit, sample.wi, sample.distance) {
                continue;
            }
            let c = f(sample.wi) * sample.irradiance * cos;
            radiance += if count == 1 { c } else { c * weight };
        }
    }
    radiance
}
