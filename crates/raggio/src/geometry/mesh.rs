//! A triangle mesh as a shape: shared vertex arrays ([`TriangleMesh`]) and their
//! bottom-level acceleration structure, intersected with the watertight test of Woop,
//! Benthin and Wald (2013, [`crate::mesh::watertight`]).
//!
//! The accelerator, an eight-wide BVH with self-contained leaves ([`MeshAccel`]), is
//! reached only through [`Mesh::nearest`] and [`Mesh::any`], and built on first use:
//! a mesh placed directly in a world is part of the world's one accelerator instead
//! (`world.rs`), and only instanced meshes need their own (the BLAS).

use super::{Part, Shape};
use crate::accel::MeshAccel;
use crate::hit::SurfacePoint;
use crate::math::Aabb;
use crate::mesh::{RayTri, TriHit, TriangleMesh};
use crate::ray::Ray;
use std::sync::{Arc, OnceLock};

/// A triangle mesh with its BLAS. Shared between objects and instances through an
/// `Arc<Mesh>` (`Geometry::Mesh`), so one file is loaded and one hierarchy built once.
#[derive(Clone, Debug)]
pub struct Mesh {
    triangles: Arc<TriangleMesh>,
    /// Built on first use ([`Mesh::blas`]), shared by the copies of [`Mesh::with_smooth`].
    blas: Arc<OnceLock<MeshAccel>>,
    bounds: Option<Aabb>,
    smooth: bool,
}

/// Two meshes are equal when their triangles and settings are: the hierarchy is
/// derived from the triangles (and may not be built yet).
impl PartialEq for Mesh {
    fn eq(&self, other: &Mesh) -> bool {
        self.triangles == other.triangles
            && self.bounds == other.bounds
            && self.smooth == other.smooth
    }
}

impl Mesh {
    /// The mesh shape over `triangles`. `smooth` interpolates the vertex normals for
    /// shading when the mesh has them; otherwise every triangle shades with its
    /// geometric normal. The hierarchy is built on first use ([`Mesh::blas`]).
    pub fn new(triangles: Arc<TriangleMesh>, smooth: bool) -> Mesh {
        let blas = Arc::new(OnceLock::new());
        let bounds = triangles.bounds();
        Mesh {
            triangles,
            blas,
            bounds,
            smooth,
        }
    }

    /// The same triangles and hierarchy (shared, not rebuilt) with another `smooth`
    /// setting.
    pub fn with_smooth(&self, smooth: bool) -> Mesh {
        Mesh {
            smooth,
            triangles: self.triangles.clone(),
            blas: self.blas.clone(),
            bounds: self.bounds,
        }
    }

    /// The triangles.
    pub fn triangles(&self) -> &Arc<TriangleMesh> {
        &self.triangles
    }

    /// Whether vertex normals are interpolated for shading (they are only when the mesh
    /// has them and the object did not say `smooth = false`).
    pub fn smooth(&self) -> bool {
        self.smooth && self.triangles.normals().is_some()
    }

    /// Whether `self` and `other` share one hierarchy (instances and repeated files do).
    pub fn shares_blas_with(&self, other: &Mesh) -> bool {
        Arc::ptr_eq(&self.blas, &other.blas)
    }

    /// The hierarchy over the triangles, built now if it is not yet (on the current
    /// rayon pool; the same tree for any number of threads).
    pub fn blas(&self) -> &MeshAccel {
        self.blas.get_or_init(|| MeshAccel::build(&self.triangles))
    }

    /// Whether the hierarchy has been built.
    pub fn has_blas(&self) -> bool {
        self.blas.get().is_some()
    }

    /// Heap bytes of the triangles and, once built, the hierarchy.
    pub fn memory_bytes(&self) -> usize {
        self.triangles.memory_bytes() + self.blas.get().map_or(0, MeshAccel::memory_bytes)
    }

    /// The nearest hit in `[t_min, t_max]`: its `t` and the triangle's index.
    #[inline]
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, u32)> {
        self.blas()
            .nearest(ray, t_min, t_max)
            .map(|(t, tri, _)| (t, tri))
    }

    /// Whether any triangle is hit in `[t_min, t_max]` (the shadow-ray query).
    #[inline]
    pub fn any(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.blas().any(ray, t_min, t_max)
    }

    /// The surface at parameter `t` of `ray` on the triangle of `part`, which a search
    /// ([`Mesh::nearest`], the world's) reported: point and error bound from the
    /// barycentrics (pbrt-v4 §6.8.4), uv interpolated from the vertex uvs, the shading
    /// normal interpolated from the vertex normals when smooth. The part's barycentrics
    /// are used when the search kept them; otherwise the triangle is tested again.
    pub fn surface_on(&self, ray: &Ray, t: f64, part: Part) -> SurfacePoint {
        let m = &*self.triangles;
        let tri = part.index.min(m.triangle_count().saturating_sub(1) as u32);
        let [a, b, c] = m.vertices(tri as usize);
        let hit = match part.barycentrics {
            Some(b) if tri == part.index => TriHit { t, b },
            // The same test on the same triangle and ray repeats the barycentrics of
            // the hit bit for bit; the interval is open so that it cannot fail on `t`
            // itself.
            _ => RayTri::new(ray)
                .and_then(|rt| rt.intersect(a, b, c, f64::NEG_INFINITY, f64::INFINITY))
                .unwrap_or(TriHit {
                    t,
                    b: [1.0 / 3.0; 3],
                }),
        };
        let mut s = m.surface_at(ray, tri, &hit).surface;
        if !self.smooth {
            // Flat: the winding's normal, for both shading and offsets.
            let n = (b - a).cross(c - a).normalize();
            s.normal = n;
            s.shading_normal = n;
        }
        s
    }
}

impl Shape for Mesh {
    fn bounds(&self) -> Option<Aabb> {
        self.bounds
    }

    #[inline]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        self.nearest(ray, t_min, t_max).map(|(t, _)| t)
    }

    #[inline]
    fn occludes(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.any(ray, t_min, t_max)
    }

    /// Without the triangle index: the triangle is found again by a search at exactly
    /// `t` (the world uses [`Mesh::surface_on`] with the index it already has).
    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let tri = self.nearest(ray, t, t).map_or(0, |(_, tri)| tri);
        self.surface_on(ray, t, Part::of(tri))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use crate::mesh::grid::grid;
    use crate::ray::EPSILON;

    fn unit_grid(smooth: bool) -> Mesh {
        Mesh::new(Arc::new(grid(4, 4).unwrap()), smooth)
    }

    #[test]
    fn hits_the_grid_where_a_plane_would() {
        let m = unit_grid(true);
        assert_eq!(
            m.bounds(),
            Some(Aabb::new(Vec3::ZERO, Vec3::new(1.0, 1.0, 0.0)))
        );
        // Straight down at (0.3, 0.7) from z = 2: t = 2, the point on z = 0.
        let r = Ray::new(Vec3::new(0.3, 0.7, 2.0), Vec3::new(0.0, 0.0, -1.0));
        let (t, tri) = m.nearest(&r, EPSILON, f64::INFINITY).unwrap();
        assert_eq!(t, 2.0);
        let s = m.surface_on(&r, t, Part::of(tri));
        assert!((s.point - Vec3::new(0.3, 0.7, 0.0)).length() < 1e-15);
        assert_eq!(s.normal, Vec3::Z);
        // The grid's uv is (x, y).
        assert!((s.uv[0] - 0.3).abs() < 1e-7 && (s.uv[1] - 0.7).abs() < 1e-7);
        // The triangle reported contains the point.
        let [a, b, c] = m.triangles().vertices(tri as usize);
        let bb = Aabb::new(a, a).include(b).include(c);
        assert!(bb.min.x <= 0.3 && 0.3 <= bb.max.x && bb.min.y <= 0.7 && 0.7 <= bb.max.y);
        assert_eq!(m.surface_at(&r, t), s);
        // Outside, and beyond t_max: misses.
        let r2 = Ray::new(Vec3::new(1.3, 0.7, 2.0), Vec3::new(0.0, 0.0, -1.0));
        assert!(m.nearest(&r2, EPSILON, f64::INFINITY).is_none());
        assert!(!m.any(&r, EPSILON, 1.5));
        assert!(m.any(&r, EPSILON, 2.5));
    }
}
