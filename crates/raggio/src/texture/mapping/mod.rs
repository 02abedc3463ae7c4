//! Texture mappings: from a surface point to image coordinates `(u, v) ∈ [0, 1]²`
//! (RTFGU ch. 29), `v = 0` at the bottom of the image.

mod cylindrical;
mod planar;
mod spherical;

pub use cylindrical::cylindrical;
pub use planar::planar;
pub use spherical::spherical;

use crate::hit::SurfacePoint;
use crate::math::Point3;

/// How an image is laid onto a surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mapping {
    /// The shape's own surface parameters [`SurfacePoint::uv`] (a sphere's latitude and
    /// longitude; `(0, 0)` on shapes that define none, such as planes).
    Uv,
    /// Longitude and latitude of the texture-space point seen from the origin (§29.4).
    Spherical,
    /// Longitude about the y axis and height along it (§29.5).
    Cylindrical,
    /// The xz coordinates, repeating (§29.6).
    Planar,
}

impl Mapping {
    /// The image coordinates of `surface`, whose position in texture space is `p`.
    #[inline]
    pub fn uv(self, p: Point3, surface: &SurfacePoint) -> [f64; 2] {
        match self {
            Mapping::Uv => surface.uv,
            Mapping::Spherical => spherical(p),
            Mapping::Cylindrical => cylindrical(p),
            Mapping::Planar => planar(p),
        }
    }
}

/// The longitude `u ∈ [0, 1]` of `p` about the +y axis: `u = ½ + atan2(x, z)/2π`, so
/// `u = ½` on the +z axis, `¾` on +x, and the seam (`u = 0 = 1`) on −z. This is the
/// convention of the sphere's own `uv` (`geometry/sphere.rs`), so `uv` and `spherical`
/// agree on a sphere centred on the texture origin.
#[inline]
pub(crate) fn longitude(p: Point3) -> f64 {
    0.5 + p.x.atan2(p.z) * (0.5 / std::f64::consts::PI)
}
