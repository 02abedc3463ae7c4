//! Light sources (seed §1; RTFGU ch. 14).
//!
//! Ambient light is not a [`Light`] here: it has no direction, and the world keeps the
//! sum of all ambient lights as one radiance, `La`.

mod ambient_occlusion;
mod area;
mod directional;
mod environment;
mod point;
mod sampler;
mod shape;
mod spot;

pub use ambient_occlusion::AmbientOcclusion;
pub use area::{AreaLight, Emitter};
pub use directional::Directional;
pub use environment::Environment;
pub use point::{Falloff, PointLight};
pub use sampler::PowerLightSampler;
pub use shape::{AreaSurface, Patch, ShapeLight, ShapeSampler};
pub use spot::SpotLight;

use crate::color::Color;
use crate::math::{Point3, Vec3};

/// What a light delivers to one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Unit direction from the point towards the light.
    pub wi: Vec3,
    /// Distance to the light along `wi` (infinite for a directional light).
    pub distance: f64,
    /// Irradiance at normal incidence: `E` in `E cos θ`.
    pub irradiance: Color,
}

/// One sample of the radiance a light sends to a point (pbrt-v4's `SampledLight` +
/// `LightLiSample`; Mitsuba's `DirectionSample3f` with the emitter's weight).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiSample {
    /// The incident radiance `Li` arriving at the point along `-wi` (for a delta light:
    /// the radiance-like quantity `I / d²` or `E`, whose delta pdf is 1).
    pub radiance: Color,
    /// Unit direction from the point towards the light.
    pub wi: Vec3,
    /// Distance to the light along `wi` (infinite for lights at infinity).
    pub distance: f64,
    /// The pdf of `wi` in solid angle, or 1 for a delta light (`delta`).
    pub pdf: f64,
    /// Whether the light is a delta light (point, spot, directional): BSDF sampling
    /// cannot hit it, so multiple importance sampling gives it the whole weight.
    pub delta: bool,
}

impl LiSample {
    /// The sample of a delta light (point, spot, directional) from its irradiance
    /// sample: the radiance-like `I / d²` or `E` with the delta pdf 1.
    #[inline]
    pub fn delta(s: LightSample) -> LiSample {
        LiSample {
            radiance: s.irradiance,
            wi: s.wi,
            distance: s.distance,
            pdf: 1.0,
            delta: true,
        }
    }
}

/// A light that illuminates points from a direction.
pub trait Illuminate {
    /// A sample of the radiance arriving at `p` from the light, `u` a uniform sample of
    /// the unit square, `n` the shading normal at `p` (lights may ignore it); `None`
    /// when the sample carries no light (behind a one-sided emitter, `p` inside it, a
    /// zero pdf). The pdf is in solid angle at `p` (pbrt-v4 §12.2, `SampleLi`).
    fn sample_li(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LiSample>;

    /// The solid-angle pdf with which [`Illuminate::sample_li`] at `p` draws the
    /// direction `wi`, whose ray reaches the light at `q` with geometric normal `nq`
    /// (ignored by lights at infinity); 0 for delta lights (pbrt-v4's `PDF_Li`).
    fn pdf_li(&self, p: Point3, wi: Vec3, q: Point3, nq: Vec3) -> f64;

    /// The light's total emitted power, averaged over the colour channels, for choosing
    /// lights in proportion to it (pbrt-v4 §12.6.3, `PowerLightSampler`). Lights at
    /// infinity count the power they deliver to a disk of the scene's bounding-sphere
    /// radius `scene_radius` (pbrt-v4's `Phi` for infinite lights).
    fn power(&self, scene_radius: f64) -> f64;

    /// The light's contribution at `p`, or `None` when it cannot reach it (a point light
    /// placed exactly at `p`). `n` is the shading normal, facing the viewer: lights that
    /// sample the hemisphere (the environment) need it; the others ignore it. `u` is a uniform sample of the unit square, which lights
    /// with an extent use to pick a point on themselves; for those, `irradiance` is the
    /// Monte Carlo estimate (radiance · geometry term / pdf), so averaging samples gives
    /// the irradiance.
    fn sample_irradiance(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LightSample>;

    /// Whether the light's visibility is tested with shadow rays.
    fn casts_shadows(&self) -> bool;

    /// Whether the light is a single point or direction (a delta light), which ignores
    /// the sample `u`: callers then need not draw one.
    fn is_delta(&self) -> bool {
        true
    }

    /// Shadow samples per shading point: 1 for delta lights, the scene's `samples` for
    /// lights with an extent. Callers average the samples' contributions.
    fn samples(&self) -> u32 {
        1
    }
}

/// The direct lights raggio knows, dispatched statically.
#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// A point light.
    Point(PointLight),
    /// A directional light.
    Directional(Directional),
    /// An emitting rectangle, disk or sphere.
    Area(AreaLight),
    /// Light from every direction at infinity.
    Environment(Environment),
    /// An object with `emission`: its surface emits.
    Shape(ShapeLight),
    /// A spot light.
    Spot(SpotLight),
}

impl Illuminate for Light {
    #[inline]
    fn sample_li(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LiSample> {
        match self {
            Light::Point(l) => l.sample_li(p, n, u),
            Light::Directional(l) => l.sample_li(p, n, u),
            Light::Area(l) => l.sample_li(p, n, u),
            Light::Environment(l) => l.sample_li(p, n, u),
            Light::Shape(l) => l.sample_li(p, n, u),
            Light::Spot(l) => l.sample_li(p, n, u),
        }
    }

    #[inline]
    fn pdf_li(&self, p: Point3, wi: Vec3, q: Point3, nq: Vec3) -> f64 {
        match self {
            Light::Point(l) => l.pdf_li(p, wi, q, nq),
            Light::Directional(l) => l.pdf_li(p, wi, q, nq),
            Light::Area(l) => l.pdf_li(p, wi, q, nq),
            Light::Environment(l) => l.pdf_li(p, wi, q, nq),
            Light::Shape(l) => l.pdf_li(p, wi, q, nq),
            Light::Spot(l) => l.pdf_li(p, wi, q, nq),
        }
    }

    fn power(&self, scene_radius: f64) -> f64 {
        match self {
            Light::Point(l) => l.power(scene_radius),
            Light::Directional(l) => l.power(scene_radius),
            Light::Area(l) => l.power(scene_radius),
            Light::Environment(l) => l.power(scene_radius),
            Light::Shape(l) => l.power(scene_radius),
            Light::Spot(l) => l.power(scene_radius),
        }
    }

    #[inline]
    fn sample_irradiance(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LightSample> {
        match self {
            Light::Point(l) => l.sample_irradiance(p, n, u),
            Light::Directional(l) => l.sample_irradiance(p, n, u),
            Light::Area(l) => l.sample_irradiance(p, n, u),
            Light::Environment(l) => l.sample_irradiance(p, n, u),
            Light::Shape(l) => l.sample_irradiance(p, n, u),
            Light::Spot(l) => l.sample_irradiance(p, n, u),
        }
    }

    #[inline]
    fn casts_shadows(&self) -> bool {
        match self {
            Light::Point(l) => l.casts_shadows(),
            Light::Directional(l) => l.casts_shadows(),
            Light::Area(l) => l.casts_shadows(),
            Light::Environment(l) => l.casts_shadows(),
            Light::Shape(l) => l.casts_shadows(),
            Light::Spot(l) => l.casts_shadows(),
        }
    }

    #[inline]
    fn is_delta(&self) -> bool {
        match self {
            Light::Point(_) | Light::Directional(_) | Light::Spot(_) => true,
            Light::Area(l) => l.is_delta(),
            Light::Environment(l) => l.is_delta(),
            Light::Shape(l) => l.is_delta(),
        }
    }

    #[inline]
    fn samples(&self) -> u32 {
        match self {
            Light::Point(_) | Light::Directional(_) | Light::Spot(_) => 1,
            Light::Area(l) => l.samples(),
            Light::Environment(l) => l.samples(),
            Light::Shape(l) => l.samples(),
        }
    }
}
