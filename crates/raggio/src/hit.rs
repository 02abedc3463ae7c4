//! The hit record (the seed's `ShadeRec`).

use crate::math::{Point3, Vec3};

/// Where a ray meets a surface, as a [`crate::geometry::Shape`] reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The hit point.
    pub point: Point3,
    /// The outward unit *geometric* normal of the surface at the point (not flipped
    /// towards the ray): what ray offsets and shadow-ray origins use (pbrt-v4 §6.8.6).
    pub normal: Vec3,
    /// The unit shading normal materials see: interpolated vertex normals on a smooth
    /// mesh (Phong shading), on the same side as `normal`; equal to `normal` for every
    /// other shape (pbrt-v4 §3.10.1, shading geometry).
    pub shading_normal: Vec3,
    /// A per-axis bound on the absolute floating-point error of `point`, used to start
    /// secondary and shadow rays safely off the surface (pbrt-v4 §6.8.6).
    pub error: Vec3,
    /// Surface parameters `(u, v)` in `[0, 1]²` where the shape defines them (texture
    /// mapping, RTFGU ch. 29); `(0, 0)` otherwise.
    pub uv: [f64; 2],
    /// The hit point in the shape's own (object) space: equal to `point` for shapes
    /// that are not instanced, the untransformed point for instances, so that solid
    /// textures move with the object (RTFGU §30.2).
    pub local: Point3,
}

impl SurfacePoint {
    /// A surface point whose shading normal is its geometric normal (every shape but
    /// smooth meshes).
    #[inline]
    pub fn new(point: Point3, normal: Vec3, error: Vec3, uv: [f64; 2], local: Point3) -> Self {
        SurfacePoint {
            point,
            normal,
            error,
            uv,
            local,
            shading_normal: normal,
        }
    }
}

/// Everything shading needs about the nearest hit: the seed's `ShadeRec`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// The ray parameter of the hit.
    pub t: f64,
    /// The hit point and the surface's outward normal there.
    pub surface: SurfacePoint,
    /// Index of the object hit in the world's object list.
    pub object: usize,
    /// Index of the hit object's material in the world's material list.
    pub material: usize,
}

impl Hit {
    /// The hit point.
    #[inline]
    pub fn point(&self) -> Point3 {
        self.surface.point
    }

    /// The outward shading normal (the geometric one except on smooth meshes): the
    /// normal materials shade with.
    // Deliberately not `surface.normal`: materials shade with the shading normal, and
    // keep calling `normal()` for it (the geometric one is `geometric_normal`).
    #[allow(clippy::misnamed_getters)]
    #[inline]
    pub fn normal(&self) -> Vec3 {
        self.surface.shading_normal
    }

    /// The outward geometric normal of the true surface.
    #[inline]
    pub fn geometric_normal(&self) -> Vec3 {
        self.surface.normal
    }

    /// The shading normal flipped, if needed, to the side the incoming ray `direction`
    /// comes from, so that both sides of a plane, and the inside of a sphere, shade
    /// alike. The side is decided by the geometric normal, which is the true surface's
    /// (the shading normal lies on its side by construction).
    #[inline]
    pub fn facing_normal(&self, direction: Vec3) -> Vec3 {
        let n = self.surface.shading_normal;
        if self.surface.normal.dot(direction) > 0.0 {
            -n
        } else {
            n
        }
    }
}
