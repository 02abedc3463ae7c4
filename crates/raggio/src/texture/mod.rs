//! Textures: colours that vary over a surface (RTFGU ch. 29–31).

mod image;

pub use image::ImageMap;

use crate::color::Color;
use crate::hit::SurfacePoint;

/// A colour as a function of the surface point.
pub trait Evaluate: Send + Sync {
    /// The colour at `surface`.
    fn eval(&self, surface: &SurfacePoint) -> Color;
}

/// The textures raggio knows, dispatched statically.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// The same colour everywhere.
    Constant(Color),
}

impl Texture {
    /// The colour when it is the same everywhere, so callers can skip the evaluation.
    #[inline]
    pub fn constant(&self) -> Option<Color> {
        match self {
            Texture::Constant(c) => Some(*c),
        }
    }
}

impl Evaluate for Texture {
    #[inline]
    fn eval(&self, surface: &SurfacePoint) -> Color {
        let _ = surface;
        match self {
            Texture::Constant(c) => *c,
        }
    }
}

impl From<Color> for Texture {
    fn from(c: Color) -> Texture {
        Texture::Constant(c)
    }
}
