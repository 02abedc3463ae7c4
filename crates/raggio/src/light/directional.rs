//! The directional light (RTFGU §14.3; pbrt-v4 §12.4; Mitsuba's `directional`).

use super::{Illuminate, LiSample, LightSample};
use crate::color::Color;
use crate::math::{Point3, Vec3};

/// A light infinitely far away: parallel rays, no falloff.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Directional {
    /// The unit direction in which the light travels (as in pbrt and Mitsuba; the book
    /// stores the opposite, the direction towards the light).
    pub direction: Vec3,
    /// The light's colour.
    pub color: Color,
    /// Its scale: the irradiance on a surface facing it, per unit colour.
    pub intensity: f64,
    /// Whether shadow rays are cast towards it.
    pub shadows: bool,
}

impl Illuminate for Directional {
    /// The delta light's irradiance `E` from its one direction, pdf 1 (pbrt-v4 §12.4).
    #[inline]
    fn sample_li(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LiSample> {
        self.sample_irradiance(p, n, u).map(LiSample::delta)
    }

    #[inline]
    fn pdf_li(&self, _: Point3, _: Vec3, _: Point3, _: Vec3) -> f64 {
        0.0
    }

    /// `Φ = π r² E` through a disk of the scene's radius (pbrt-v4
    /// `DistantLight::Phi`).
    fn power(&self, scene_radius: f64) -> f64 {
        std::f64::consts::PI * scene_radius * scene_radius * (self.color * self.intensity).average()
    }

    #[inline]
    fn sample_irradiance(&self, _: Point3, _: Vec3, _: [f64; 2]) -> Option<LightSample> {
        Some(LightSample {
            wi: -self.direction,
            distance: f64::INFINITY,
            irradiance: self.color * self.intensity,
        })
    }

    #[inline]
    fn casts_shadows(&self) -> bool {
        self.shadows
    }
}
