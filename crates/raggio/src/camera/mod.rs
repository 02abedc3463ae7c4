//! Cameras and the view plane (seed §4).

mod orthographic;
mod view_plane;

pub use orthographic::Orthographic;
pub use view_plane::ViewPlane;

use crate::ray::Ray;

/// A camera turns a point of the view plane into a primary ray.
pub trait Camera: Send + Sync {
    /// The primary ray through the view-plane point `(x, y)`, in world units relative to
    /// the centre of the view plane, +x right and +y up (see [`ViewPlane::point`]).
    fn generate_ray(&self, x: f64, y: f64) -> Ray;
}

/// The cameras raggio knows, dispatched statically.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyCamera {
    /// Parallel rays (seed §4).
    Orthographic(Orthographic),
}

impl Camera for AnyCamera {
    #[inline]
    fn generate_ray(&self, x: f64, y: f64) -> Ray {
        match self {
            AnyCamera::Orthographic(c) => c.generate_ray(x, y),
        }
    }
}
