//! Two-level hierarchy: instances — an affine transform and a shared bottom-level
//! [`Bvh`] (BLAS) — gathered in a top-level [`Bvh`] (TLAS) (pbrt-v4 §7.1.4, "Object
//! Instancing"). A mesh used a thousand times is stored and built once.
//!
//! The ray is carried into each instance's object space by the inverse transform,
//! without renormalising the direction, so hit distances `t` are the same in both
//! spaces and can be compared across instances directly (pbrt-v4 §7.1.4).

use super::{Bvh, Primitive};
use crate::math::{Aabb, Transform, Vec3};
use crate::ray::Ray;

/// One placement of a shared bottom-level hierarchy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    /// Which BLAS (index into the slice given to [`Tlas::build`]).
    pub blas: u32,
    /// Object to world (with its inverse, world to object).
    pub transform: Transform,
}

impl Instance {
    /// Places BLAS `blas` with `transform` (object to world); `None` when the transform
    /// is singular or so ill-conditioned that its inverse would amplify rounding.
    pub fn new(blas: u32, transform: Transform) -> Option<Instance> {
        transform
            .is_well_conditioned()
            .then_some(Instance { blas, transform })
    }
}

/// An instance's world box, as the TLAS's primitive.
struct Placed(Aabb);

impl Primitive for Placed {
    fn bounds(&self) -> Aabb {
        self.0
    }
}

/// The top-level hierarchy over instances.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tlas {
    instances: Vec<Instance>,
    top: Bvh,
}

impl Tlas {
    /// Builds the TLAS over `instances` of the bottom-level hierarchies `blases`.
    /// Instances of an empty BLAS (or naming a BLAS out of range) are kept but can never
    /// be hit.
    pub fn build(blases: &[Bvh], instances: Vec<Instance>) -> Tlas {
        let placed: Vec<Placed> = instances
            .iter()
            .map(|inst| {
                let b = blases.get(inst.blas as usize).and_then(Bvh::bounds);
                Placed(match b {
                    Some(b) => inst.transform.aabb(&b),
                    // An empty box (min > max) that no ray enters.
                    None => Aabb::new(Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)),
                })
            })
            .collect();
        Tlas {
            top: Bvh::build(&placed),
            instances,
        }
    }

    /// The instances, in the order given.
    pub fn instances(&self) -> &[Instance] {
        &self.instances
    }

    /// The top-level hierarchy.
    pub fn top(&self) -> &Bvh {
        &self.top
    }

    /// The nearest hit: `hit(instance, prim, object_ray, t_max)` tests primitive `prim`
    /// of the instance's BLAS against the ray carried into object space. Returns
    /// `(instance, prim, t)`.
    pub fn nearest<F>(
        &self,
        blases: &[Bvh],
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        mut hit: F,
    ) -> Option<(u32, u32, f64)>
    where
        F: FnMut(u32, u32, &Ray, f64) -> Option<f64>,
    {
        let mut best_prim = 0;
        let found = self.top.nearest(ray, t_min, t_max, |i, ray, t_max| {
            let inst = &self.instances[i as usize];
            let blas = blases.get(inst.blas as usize)?;
            let local = Ray::new(
                inst.transform.inverse_point(ray.origin),
                inst.transform.inverse_vector(ray.direction),
            );
            let (prim, t) = blas.nearest(&local, t_min, t_max, |p, r, tm| hit(i, p, r, tm))?;
            best_prim = prim;
            Some(t)
        });
        // `best_prim` was last written by the winning instance: later instances only
        // write it when they improve on it.
        found.map(|(i, t)| (i, best_prim, t))
    }

    /// Whether anything is hit in `[t_min, t_max]` (shadow rays).
    pub fn any<F>(&self, blases: &[Bvh], ray: &Ray, t_min: f64, t_max: f64, mut hit: F) -> bool
    where
        F: FnMut(u32, u32, &Ray, f64) -> bool,
    {
        self.top.any(ray, t_min, t_max, |i, ray, t_max| {
            let inst = &self.instances[i as usize];
            let Some(blas) = blases.get(inst.blas as usize) else {
                return false;
            };
            let local = Ray::new(
                inst.transform.inverse_point(ray.origin),
                inst.transform.inverse_vector(ray.direction),
            );
            blas.any(&local, t_min, t_max, |p, r, tm| hit(i, p, r, tm))
        })
    }
}
