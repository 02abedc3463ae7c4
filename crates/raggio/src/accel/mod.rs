//! Acceleration structures: finding the nearest of many primitives along a ray in
//! logarithmic rather than linear time.
//!
//! [`Bvh`] is the builder: a binary bounding volume hierarchy over anything with a
//! bounding box (pbrt-v4 §7.3), made by the binned SAH from boxes and centroids alone.
//! [`MeshAccel`] collapses it into what rays traverse: an eight-wide BVH with `f32`
//! SIMD-friendly box tests over one mesh's triangles, or over a whole scene's triangles
//! and other bounded shapes ([`MeshAccel::build_scene`], the world's accelerator, whose
//! instances carry their shared BLAS: the two-level scheme of pbrt-v4 §7.1.4; see
//! `docs/bvh.md`). Unbounded shapes (planes) stay outside and are tested separately.

mod bvh;
mod mesh_accel;
#[cfg(target_arch = "x86_64")]
mod tri_avx;
#[cfg(target_arch = "x86_64")]
mod tri_packet;
pub mod wide;
#[cfg(target_arch = "x86_64")]
mod wide_avx;

pub use bvh::{Bvh, Node, RayBox, MAX_DEPTH, MAX_LEAF_SIZE, MIN_LEAF_SIZE};
#[cfg(test)]
pub(crate) use mesh_accel::SETUPS;
pub use mesh_accel::{Customs, MeshAccel, MeshPart, NoCustoms, CUSTOM_HIT, LEAF_MAX};

use crate::math::{Aabb, Point3};

/// Something a [`Bvh`] can be built over: it has a bounding box and a representative
/// point, the centroid, that the SAH partitions by.
pub trait Primitive {
    /// A box enclosing the primitive. It must not be NaN; infinite coordinates are
    /// allowed (the primitive is then always tested once the ray reaches its leaf).
    fn bounds(&self) -> Aabb;

    /// The point the build sorts the primitive by; the box centre by default.
    #[inline]
    fn centroid(&self) -> Point3 {
        self.bounds().center()
    }

    /// [`Primitive::bounds`] and [`Primitive::centroid`] together, for primitives
    /// that can share the work (a triangle's corners are read once for both).
    #[inline]
    fn bounds_and_centroid(&self) -> (Aabb, Point3) {
        (self.bounds(), self.centroid())
    }
}

impl Primitive for Aabb {
    #[inline]
    fn bounds(&self) -> Aabb {
        *self
    }
}
