//! The direct-lighting loop every lit material shares (RTFGU §14.5, eq. 14.10):
//! `Σ_lights f(wo, wi) · E · cos θ · V`.

use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::light::Illuminate;
use crate::math::Vec3;

/// The radiance reflected towards the viewer from the direct lights: for each light, one
/// sample `wi` (delta lights ignore the sample, so none is drawn for them), skipped when
/// the light is behind the surface (`n·wi ≤ 0`) or a shadow ray finds it blocked, else
/// `f(wi) · E · (n·wi)`.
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
        let u = if light.is_delta() {
            [0.5; 2]
        } else {
            tracer.next_2d()
        };
        let Some(sample) = light.sample_li(p, u) else {
            continue;
        };
        let cos = n.dot(sample.wi);
        if cos <= 0.0 {
            continue;
        }
        if light.casts_shadows() && !tracer.visible(&hit.surface, sample.wi, sample.distance) {
            continue;
        }
        radiance += f(sample.wi) * sample.irradiance * cos;
    }
    radiance
}
