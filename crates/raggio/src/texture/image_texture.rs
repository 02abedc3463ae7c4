//! Image textures: an [`ImageMap`] laid onto a surface by a [`Mapping`] (RTFGU ch. 29).

use super::mapping::Mapping;
use super::space::TextureSpace;
use super::ImageMap;
use crate::color::Color;
use crate::hit::SurfacePoint;
use std::sync::Arc;

/// An image looked up (bilinearly) at the mapped `(u, v)` of the surface point.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageTexture {
    /// The texels, shared by every material that uses the same file.
    pub image: Arc<ImageMap>,
    /// From the surface point to `(u, v)`.
    pub mapping: Mapping,
    /// Where the spherical, cylindrical and planar mappings are centred and how large
    /// they are (unused by the `uv` mapping).
    pub space: TextureSpace,
}

impl ImageTexture {
    /// The colour at a surface point.
    #[inline]
    pub fn eval(&self, surface: &SurfacePoint) -> Color {
        let [u, v] = match self.mapping {
            Mapping::Uv => surface.uv,
            m => m.uv(self.space.point(surface), surface),
        };
        self.image.lookup(u, v)
    }
}
