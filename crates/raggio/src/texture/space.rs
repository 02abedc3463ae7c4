//! The texture's own coordinate frame: where a solid texture or a mapping is centred and
//! how large it is, so one texture can be moved and resized without changing the object.

use crate::hit::SurfacePoint;
use crate::math::{Point3, Vec3};

/// The map from object space to texture space, `p' = (p − center) / scale` (component-wise),
/// applied to [`SurfacePoint::local`] so that textures move with instanced objects
/// (RTFGU §30.2: solid textures are evaluated at the untransformed hit point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureSpace {
    /// The object-space point that becomes the texture-space origin.
    pub center: Point3,
    /// The object-space size of one texture-space unit along each axis (all `> 0`).
    pub scale: Vec3,
}

impl Default for TextureSpace {
    /// The identity: texture space is object space.
    fn default() -> TextureSpace {
        TextureSpace {
            center: Vec3::ZERO,
            scale: Vec3::splat(1.0),
        }
    }
}

impl TextureSpace {
    /// `p` in texture space.
    #[inline]
    pub fn apply(&self, p: Point3) -> Point3 {
        let d = p - self.center;
        Vec3::new(d.x / self.scale.x, d.y / self.scale.y, d.z / self.scale.z)
    }

    /// The surface point's object-space position in texture space.
    #[inline]
    pub fn point(&self, surface: &SurfacePoint) -> Point3 {
        self.apply(surface.local)
    }
}

/// `t` clamped to `[0, 1]`, with NaN (from a non-finite point) mapped to 0, so that a
/// blend factor always gives a colour instead of propagating NaN.
#[inline]
pub(crate) fn unit(t: f64) -> f64 {
    if t >= 0.0 {
        t.min(1.0)
    } else {
        0.0
    }
}

/// Linear interpolation `a + t (b − a)` between two colours, `t ∈ [0, 1]`.
#[inline]
pub(crate) fn mix(a: crate::color::Color, b: crate::color::Color, t: f64) -> crate::color::Color {
    a * (1.0 - t) + b * t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_and_scale() {
        let s = TextureSpace {
            center: Vec3::new(1.0, 2.0, 3.0),
            scale: Vec3::new(2.0, 4.0, 0.5),
        };
        assert_eq!(s.apply(Vec3::new(3.0, 6.0, 4.0)), Vec3::new(1.0, 1.0, 2.0));
        assert_eq!(
            TextureSpace::default().apply(Vec3::new(-1.5, 0.0, 7.0)),
            Vec3::new(-1.5, 0.0, 7.0)
        );
    }
}
