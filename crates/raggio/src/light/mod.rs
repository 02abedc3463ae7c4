//! Light sources (seed §1; RTFGU ch. 14).
//!
//! Ambient light is not a [`Light`] here: it has no direction, and the world keeps the
//! sum of all ambient lights as one radiance, `La`.

mod ambient_occlusion;
mod area;
mod directional;
mod environment;
mod point;

pub use ambient_occlusion::AmbientOcclusion;
pub use area::{AreaLight, Emitter};
pub use directional::Directional;
pub use environment::Environment;
pub use point::{Falloff, PointLight};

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

/// A light that illuminates points from a direction.
pub trait Illuminate {
    /// The light's contribution at `p`, or `None` when it cannot reach it (a point light
    /// placed exactly at `p`). `n` is the shading normal, facing the viewer: lights that
    /// sample the hemisphere (the environment) need it; the others ignore it. `u` is a uniform sample of the unit square, which lights
    /// with an extent use to pick a point on themselves; for those, `irradiance` is the
    /// Monte Carlo estimate (radiance · geometry term / pdf), so averaging samples gives
    /// the irradiance.
    fn sample_li(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LightSample>;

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
}

impl Illuminate for Light {
    #[inline]
    fn sample_li(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LightSample> {
        match self {
            Light::Point(l) => l.sample_li(p, n, u),
            Light::Directional(l) => l.sample_li(p, n, u),
            Light::Area(l) => l.sample_li(p, n, u),
            Light::Environment(l) => l.sample_li(p, n, u),
        }
    }

    #[inline]
    fn casts_shadows(&self) -> bool {
        match self {
            Light::Point(l) => l.casts_shadows(),
            Light::Directional(l) => l.casts_shadows(),
            Light::Area(l) => l.casts_shadows(),
            Light::Environment(l) => l.casts_shadows(),
        }
    }

    #[inline]
    fn is_delta(&self) -> bool {
        match self {
            Light::Point(_) | Light::Directional(_) => true,
            Light::Area(l) => l.is_delta(),
            Light::Environment(l) => l.is_delta(),
        }
    }

    #[inline]
    fn samples(&self) -> u32 {
        match self {
            Light::Point(_) | Light::Directional(_) => 1,
            Light::Area(l) => l.samples(),
            Light::Environment(l) => l.samples(),
        }
    }
}
