//! The world: objects with their materials, lights and the background (seed §1, §6).

use crate::color::Color;
use crate::geometry::{Geometry, Shape};
use crate::hit::{Hit, SurfacePoint};
use crate::light::{AmbientOcclusion, Environment, Light};
use crate::material::Material;
use crate::math::{Point3, Vec3};
use crate::ray::{Ray, RayKind, RayStats, EPSILON};

/// One object of the scene: a shape and the index of its material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// The shape.
    pub geometry: Geometry,
    /// Index into [`World::materials`].
    pub material: usize,
}

/// Everything that is rendered: objects, materials, lights and the background colour.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    /// The objects, tested in this order (the first wins an exact tie).
    pub objects: Vec<Object>,
    /// The materials the objects refer to.
    pub materials: Vec<Material>,
    /// The lights other than ambient ones.
    pub lights: Vec<Light>,
    /// The ambient radiance `La` (sum of all ambient lights; black when there is none).
    pub ambient: Color,
    /// The colour of rays that hit nothing (seed §1: black by default).
    pub background: Color,
    /// The environment light, if any: rays that hit nothing see it instead of the
    /// background (also in [`World::lights`], which samples it).
    pub environment: Option<Environment>,
    /// The ambient occluder, if any (RTFGU ch. 17), added to `ambient`.
    pub ambient_occlusion: Option<AmbientOcclusion>,
    /// The smallest valid ray parameter (seed §2: ε = 1e-6).
    pub epsilon: f64,
}

impl Default for World {
    fn default() -> World {
        World {
            objects: Vec::new(),
            materials: Vec::new(),
            lights: Vec::new(),
            ambient: Color::BLACK,
            background: Color::BLACK,
            environment: None,
            ambient_occlusion: None,
            epsilon: EPSILON,
        }
    }
}

impl World {
    /// The nearest hit of `ray` among **all** objects with `t` in `[epsilon, t_max]`
    /// (seed §1, step 3): every object is tested and the smallest `t` wins; the hit
    /// point and normal are computed for the winner only.
    #[inline]
    pub fn nearest_hit(&self, ray: &Ray, t_max: f64) -> Option<Hit> {
        let (t, object, part) = self.nearest_t(ray, t_max)?;
        Some(self.hit_at(ray, t, object, part))
    }

    /// The `t`, object index and part (the triangle of a mesh, see
    /// [`Geometry::hit_part`]) of the nearest hit, without its surface data.
    ///
    /// The seed's spheres and planes are tested in a first pass whose loop contains no
    /// call, so the ray stays in registers (a call anywhere in the loop, even on a path
    /// never taken, made the compiler spill the ray around it: +45% time on the flat
    /// seed scene, at an equal instruction count); the other shapes in a second pass,
    /// only when the first met one. Either way the smallest `t` wins and, on an exact
    /// tie, the object that comes first.
    #[inline(always)]
    pub fn nearest_t(&self, ray: &Ray, t_max: f64) -> Option<(f64, usize, u32)> {
        let mut best_t = t_max;
        let mut best = usize::MAX;
        let mut others = false;
        for (i, object) in self.objects.iter().enumerate() {
            // Passing the best t so far prunes farther roots; `<` keeps the earlier
            // object on an exact tie.
            let hit = match &object.geometry {
                Geometry::Sphere(s) => s.hit_t(ray, self.epsilon, best_t),
                Geometry::Plane(p) => p.hit_t(ray, self.epsilon, best_t),
                _ => {
                    others = true;
                    None
                }
            };
            if let Some(t) = hit {
                if t < best_t || best == usize::MAX {
                    best_t = t;
                    best = i;
                }
            }
        }
        let mut part = 0;
        if others {
            self.nearest_other(ray, &mut best_t, &mut best, &mut part);
        }
        (best != usize::MAX).then_some((best_t, best, part))
    }

    /// The second pass of [`World::nearest_t`]: the shapes other than spheres and planes.
    #[inline(never)]
    fn nearest_other(&self, ray: &Ray, best_t: &mut f64, best: &mut usize, part: &mut u32) {
        for (i, object) in self.objects.iter().enumerate() {
            if matches!(object.geometry, Geometry::Sphere(_) | Geometry::Plane(_)) {
                continue;
            }
            if let Some((t, p)) = object.geometry.hit_part(ray, self.epsilon, *best_t) {
                // An earlier object wins an exact tie, whichever pass found it.
                if t < *best_t || *best == usize::MAX || (t == *best_t && i < *best) {
                    *best_t = t;
                    *best = i;
                    *part = p;
                }
            }
        }
    }

    /// The full hit record of part `part` of object `object` at parameter `t` of `ray`
    /// (as [`World::nearest_t`] returned them).
    #[inline]
    pub fn hit_at(&self, ray: &Ray, t: f64, object: usize, part: u32) -> Hit {
        let o = &self.objects[object];
        Hit {
            t,
            surface: o.geometry.surface_at_part(ray, t, part),
            object,
            material: o.material,
        }
    }

    /// Whether anything blocks `ray` within `[epsilon, t_max]`: the shadow-ray query,
    /// which stops at the first blocker instead of looking for the nearest. Spheres and
    /// planes first, in a call-free loop, as in [`World::nearest_t`].
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f64) -> bool {
        let mut others = false;
        for object in &self.objects {
            let blocked = match &object.geometry {
                Geometry::Sphere(s) => s.occludes(ray, self.epsilon, t_max),
                Geometry::Plane(p) => p.occludes(ray, self.epsilon, t_max),
                _ => {
                    others = true;
                    false
                }
            };
            if blocked {
                return true;
            }
        }
        others && self.occluded_other(ray, t_max)
    }

    /// The second pass of [`World::occluded`].
    #[inline(never)]
    fn occluded_other(&self, ray: &Ray, t_max: f64) -> bool {
        self.objects
            .iter()
            .filter(|o| !matches!(o.geometry, Geometry::Sphere(_) | Geometry::Plane(_)))
            .any(|o| o.geometry.occludes(ray, self.epsilon, t_max))
    }

    /// Whether the light at `target` (at distance `t_max` along the unit direction `wi`,
    /// infinite for a directional light) is visible from the surface point `surface`.
    /// Counts one shadow ray.
    pub fn visible(
        &self,
        surface: &SurfacePoint,
        wi: Vec3,
        t_max: f64,
        stats: &mut RayStats,
    ) -> bool {
        stats.count(RayKind::Shadow);
        let origin = offset_ray_origin(surface, wi);
        // The offset moved the origin by at most |error|; shorten the segment to match.
        let t_max = if t_max.is_finite() {
            t_max * (1.0 - 1e-9)
        } else {
            t_max
        };
        !self.occluded(&Ray::new(origin, wi), t_max)
    }

    /// The radiance of a ray that hits nothing: the environment's in its direction when
    /// there is an environment light, else the background colour (seed §1).
    #[inline]
    pub fn miss(&self, ray: &Ray) -> Color {
        match &self.environment {
            None => self.background,
            Some(env) => env.radiance(ray.direction.normalize()),
        }
    }
}

/// Moves a ray origin off the surface along the normal, to the side `w` points to, far
/// enough that the floating-point error of the hit point cannot put it back behind the
/// surface (pbrt-v4 §6.8.6, `OffsetRayOrigin`). Together with `t_min = ε` this keeps
/// shadow rays from hitting the surface they start on ("shadow acne").
#[inline]
pub fn offset_ray_origin(surface: &SurfacePoint, w: Vec3) -> Point3 {
    let n = surface.normal;
    let d = n.abs().dot(surface.error);
    let mut offset = n * d;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    let mut p = surface.point + offset;
    // Round away from the surface, so the offset is not lost to rounding.
    for (c, o) in [
        (&mut p.x, offset.x),
        (&mut p.y, offset.y),
        (&mut p.z, offset.z),
    ] {
        if o > 0.0 {
            *c = c.next_up();
        } else if o < 0.0 {
            *c = c.next_down();
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Plane, Sphere};
    use crate::material::{Flat, Material};

    fn world_of(geoms: Vec<Geometry>) -> World {
        World {
            materials: vec![Material::Flat(Flat {
                color: Color::WHITE.into(),
            })],
            objects: geoms
                .into_iter()
                .map(|geometry| Object {
                    geometry,
                    material: 0,
                })
                .collect(),
            ..World::default()
        }
    }

    #[test]
    fn nearest_of_all_objects_wins_regardless_of_order() {
        let near = Geometry::Sphere(Sphere::new(Vec3::new(0.0, 0.0, 0.0), 1.0));
        let far = Geometry::Sphere(Sphere::new(Vec3::new(0.0, 0.0, -10.0), 1.0));
        let ray = Ray::new(Vec3::new(0.0, 0.0, 10.0), Vec3::new(0.0, 0.0, -1.0));
        let w = world_of(vec![far.clone(), near.clone()]);
        let h = w.nearest_hit(&ray, f64::INFINITY).unwrap();
        assert_eq!((h.t, h.object), (9.0, 1));
        let w = world_of(vec![near, far]);
        let h = w.nearest_hit(&ray, f64::INFINITY).unwrap();
        assert_eq!((h.t, h.object), (9.0, 0));
    }

    #[test]
    fn exact_tie_keeps_the_first_object() {
        let a = Geometry::Plane(Plane::new(Vec3::ZERO, Vec3::Z).unwrap());
        let b = Geometry::Plane(Plane::new(Vec3::ZERO, -Vec3::Z).unwrap());
        let ray = Ray::new(Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(
            world_of(vec![a, b])
                .nearest_hit(&ray, f64::INFINITY)
                .unwrap()
                .object,
            0
        );
    }

    #[test]
    fn exact_tie_across_the_two_passes_keeps_the_first_object() {
        use crate::geometry::Rectangle;
        // A rectangle (second pass) before a plane (first pass), both at z = 0.
        let rect = Rectangle::new(
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        )
        .unwrap();
        let a = Geometry::Rectangle(Box::new(rect));
        let b = Geometry::Plane(Plane::new(Vec3::ZERO, Vec3::Z).unwrap());
        let ray = Ray::new(Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(
            world_of(vec![a.clone(), b.clone()]).nearest_t(&ray, f64::INFINITY),
            Some((1.0, 0, 0))
        );
        assert_eq!(
            world_of(vec![b, a.clone()]).nearest_t(&ray, f64::INFINITY),
            Some((1.0, 0, 0))
        );
        // The second pass still finds a nearer shape behind a farther first-pass one.
        let far = Geometry::Plane(Plane::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z).unwrap());
        assert_eq!(
            world_of(vec![far, a]).nearest_t(&ray, f64::INFINITY),
            Some((1.0, 1, 0))
        );
    }

    #[test]
    fn empty_world_misses() {
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        assert!(world_of(vec![]).nearest_hit(&ray, f64::INFINITY).is_none());
        assert!(!world_of(vec![]).occluded(&ray, f64::INFINITY));
    }
}
