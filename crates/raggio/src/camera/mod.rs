//! Cameras and the view plane (seed §4).

mod orthographic;
mod view_plane;

pub use orthographic::Orthographic;
pub use view_plane::ViewPlane;

use crate::ray::Ray;

/// One camera sample: which pixel, where inside it, and where on the lens.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSample {
    /// The pixel's column in the film.
    pub col: u32,
    /// The pixel's row in the film (row 0 at the top).
    pub row: u32,
    /// The offset inside the pixel, in `[0, 1)²` (`(0.5, 0.5)` is the centre); a wider
    /// reconstruction filter than the pixel's box spreads it over `0.5 ± radius`.
    pub offset: [f64; 2],
    /// A uniform sample of the unit square for cameras with a lens.
    pub lens: [f64; 2],
}

/// A camera turns a pixel sample into a primary ray (RTFGU ch. 8–12).
pub trait Camera: Send + Sync {
    /// The primary ray for `sample` on the view plane `vp`, or `None` when the sample
    /// sees nothing (outside a fisheye's field of view, or the gap of a stereo pair):
    /// the pixel then gets the background colour.
    fn generate_ray(&self, vp: &ViewPlane, sample: &CameraSample) -> Option<Ray>;

    /// The size of the film this camera fills for view plane `vp`: the view plane's
    /// own size, except for cameras that put several views side by side.
    fn film_size(&self, vp: &ViewPlane) -> (u32, u32) {
        (vp.width, vp.height)
    }

    /// Whether the camera uses the lens sample (so callers can skip drawing one).
    fn uses_lens(&self) -> bool {
        false
    }
}

/// The cameras raggio knows, dispatched statically.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyCamera {
    /// Parallel rays (seed §4).
    Orthographic(Orthographic),
}

impl Camera for AnyCamera {
    #[inline]
    fn generate_ray(&self, vp: &ViewPlane, sample: &CameraSample) -> Option<Ray> {
        match self {
            AnyCamera::Orthographic(c) => c.generate_ray(vp, sample),
        }
    }

    fn film_size(&self, vp: &ViewPlane) -> (u32, u32) {
        match self {
            AnyCamera::Orthographic(c) => c.film_size(vp),
        }
    }

    fn uses_lens(&self) -> bool {
        match self {
            AnyCamera::Orthographic(c) => c.uses_lens(),
        }
    }
}
