//! The point light (RTFGU ch. 14; pbrt-v4 §12.1).

use super::{Illuminate, LightSample};
use crate::color::Color;
use crate::math::{Point3, Vec3};

/// How a point light's irradiance falls off with distance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Falloff {
    /// Physically based: `E = I / d²` (pbrt, Mitsuba). The default.
    InverseSquare,
    /// The book's model (RTFGU §14.4): `E = I`, independent of distance.
    None,
}

/// A light at one point, radiating `intensity · color` in every direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Where the light is.
    pub position: Point3,
    /// The light's colour.
    pub color: Color,
    /// Its scale (the book's `ls`; radiant intensity in W/sr with inverse-square falloff).
    pub intensity: f64,
    /// How irradiance falls off with distance.
    pub falloff: Falloff,
    /// Whether shadow rays are cast towards it.
    pub shadows: bool,
}

impl Illuminate for PointLight {
    #[inline]
    fn sample_li(&self, p: Point3, _: Vec3, _: [f64; 2]) -> Option<LightSample> {
        let to_light = self.position - p;
        let d2 = to_light.length_squared();
        let distance = d2.sqrt();
        if !(distance > 0.0) {
            return None;
        }
        let radiance = self.color * self.intensity;
        // Reciprocals taken once: two divisions per shading point instead of six.
        let irradiance = match self.falloff {
            Falloff::InverseSquare => radiance * (1.0 / d2),
            Falloff::None => radiance,
        };
        Some(LightSample {
            wi: to_light * (1.0 / distance),
            distance,
            irradiance,
        })
    }

    #[inline]
    fn casts_shadows(&self) -> bool {
        self.shadows
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn inverse_square() {
        let l = PointLight {
            position: Vec3::new(0.0, 4.0, 0.0),
            color: Color::WHITE,
            intensity: 32.0,
            falloff: Falloff::InverseSquare,
            shadows: true,
        };
        let s = l.sample_li(Vec3::ZERO, Vec3::Y, [0.5; 2]).unwrap();
        assert_eq!(s.wi, Vec3::Y);
        assert_eq!(s.distance, 4.0);
        assert_eq!(s.irradiance, Color::new(2.0, 2.0, 2.0));
        let flat = PointLight {
            falloff: Falloff::None,
            ..l
        };
        assert_eq!(
            flat.sample_li(Vec3::ZERO, Vec3::Y, [0.5; 2])
                .unwrap()
                .irradiance,
            Color::splat(32.0)
        );
        assert_eq!(l.sample_li(l.position, Vec3::Y, [0.5; 2]), None);
    }
}
