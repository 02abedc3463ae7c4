//! The directional light (RTFGU §14.3; pbrt-v4 §12.4; Mitsuba's `directional`).

use super::{Illuminate, LightSample};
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
    #[inline]
    fn sample_li(&self, _: Point3, _: Vec3, _: [f64; 2]) -> Option<LightSample> {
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
