//! Cameras and the view plane (seed §4).

mod fisheye;
mod frame;
mod orthographic;
mod pinhole;
mod spherical;
mod stereo;
mod thin_lens;
mod view_plane;

pub use fisheye::Fisheye;
pub use frame::Frame;
pub use orthographic::Orthographic;
pub use pinhole::{Pinhole, Projection};
pub use spherical::Spherical;
pub use stereo::{Eye, Stereo, Viewing};
pub use thin_lens::ThinLens;
pub use view_plane::ViewPlane;

use crate::math::lanes::{Lanes, MAX_LANES};
use crate::math::Vec3;
use crate::ray::{Ray, RayLanes};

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

    /// The rays of the first [`Lanes::N`] samples of pixel `(col, row)` at `offsets`,
    /// with the lens at its centre, as [`Camera::generate_ray`] makes them one by one
    /// (bit for bit), or `None` when any of them sees nothing. Cameras whose rays are
    /// cheap to make in SIMD lanes (orthographic) override it.
    #[inline(always)]
    fn generate_lanes<V: Lanes>(
        &self,
        vp: &ViewPlane,
        col: u32,
        row: u32,
        offsets: &[[f64; 2]],
    ) -> Option<RayLanes<V>> {
        let mut rays = [Ray::new(Vec3::ZERO, Vec3::ZERO); MAX_LANES];
        for (ray, &offset) in rays.iter_mut().zip(&offsets[..V::N]) {
            let sample = CameraSample {
                col,
                row,
                offset,
                lens: [0.5; 2],
            };
            *ray = self.generate_ray(vp, &sample)?;
        }
        Some(RayLanes::new(&rays))
    }
}

/// The cameras raggio knows, dispatched statically.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyCamera {
    /// Parallel rays (seed §4).
    Orthographic(Orthographic),
    /// Perspective through a point (RTFGU ch. 9).
    Pinhole(Pinhole),
    /// Perspective through a lens, with depth of field (RTFGU ch. 10).
    ThinLens(ThinLens),
    /// Equidistant fisheye (RTFGU §11.2).
    Fisheye(Fisheye),
    /// Spherical panorama (RTFGU §11.3).
    Spherical(Spherical),
    /// Two perspective eyes side by side (RTFGU ch. 12).
    Stereo(Stereo),
}

/// Evaluates `$e` with `$c` bound to the camera inside whichever variant `$self` is.
macro_rules! each {
    ($self:expr, $c:ident => $e:expr) => {
        match $self {
            AnyCamera::Orthographic($c) => $e,
            AnyCamera::Pinhole($c) => $e,
            AnyCamera::ThinLens($c) => $e,
            AnyCamera::Fisheye($c) => $e,
            AnyCamera::Spherical($c) => $e,
            AnyCamera::Stereo($c) => $e,
        }
    };
}

impl Camera for AnyCamera {
    #[inline]
    fn generate_ray(&self, vp: &ViewPlane, sample: &CameraSample) -> Option<Ray> {
        each!(self, c => c.generate_ray(vp, sample))
    }

    fn film_size(&self, vp: &ViewPlane) -> (u32, u32) {
        each!(self, c => c.film_size(vp))
    }

    fn uses_lens(&self) -> bool {
        each!(self, c => c.uses_lens())
    }
}
