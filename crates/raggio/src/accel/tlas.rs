//! Two-level hierarchy: instances — an affine transform and a shared bottom-level
//! [`Bvh`] (BLAS) — gathered in a top-level [`Bvh`] (TLAS) (pbrt-v4 §7.1.4, "Object
//! Instancing"). A mesh used a thousand times is stored and built once.
//!
//! The ray is carried into each instance's object space by the inverse transform,
//! without renormalising the direction, so hit distances `t` are the same in both
//! spaces and can be compared across instances directly (pbrt-v4 §7.1.4).

use super::{Bvh, Primitive};
use crate::math::{gamma, Aabb, Point3, Vec3};
use crate::ray::Ray;

/// An affine map `p ↦ M p + t`, stored as the rows `[m₀ m₁ m₂ t]` of a 3×4 matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine {
    /// Rows of `[M | t]`.
    pub rows: [[f64; 4]; 3],
}

impl Affine {
    /// The identity.
    pub const IDENTITY: Affine = Affine {
        rows: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ],
    };

    /// A translation by `v`.
    pub fn translate(v: Vec3) -> Affine {
        let mut a = Affine::IDENTITY;
        for i in 0..3 {
            a.rows[i][3] = v[i];
        }
        a
    }

    /// A scaling by `s` along each axis.
    pub fn scale(s: Vec3) -> Affine {
        let mut a = Affine::IDENTITY;
        for i in 0..3 {
            a.rows[i][i] = s[i];
        }
        a
    }

    /// `self ∘ o`: first `o`, then `self`.
    pub fn then_after(&self, o: &Affine) -> Affine {
        let mut r = [[0.0; 4]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                let mut s = if j == 3 { self.rows[i][3] } else { 0.0 };
                for k in 0..3 {
                    s += self.rows[i][k] * o.rows[k][j];
                }
                *e = s;
            }
        }
        Affine { rows: r }
    }

    /// `M p + t`.
    #[inline]
    pub fn point(&self, p: Point3) -> Point3 {
        let r = &self.rows;
        Vec3::new(
            r[0][0] * p.x + r[0][1] * p.y + r[0][2] * p.z + r[0][3],
            r[1][0] * p.x + r[1][1] * p.y + r[1][2] * p.z + r[1][3],
            r[2][0] * p.x + r[2][1] * p.y + r[2][2] * p.z + r[2][3],
        )
    }

    /// `M v` (directions ignore the translation).
    #[inline]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        let r = &self.rows;
        Vec3::new(
            r[0][0] * v.x + r[0][1] * v.y + r[0][2] * v.z,
            r[1][0] * v.x + r[1][1] * v.y + r[1][2] * v.z,
            r[2][0] * v.x + r[2][1] * v.y + r[2][2] * v.z,
        )
    }

    /// The inverse map, or `None` when `M` is singular or not finite.
    ///
    /// `M⁻¹ = adj(M) / det M` (cofactors), and the translation becomes `−M⁻¹ t`.
    pub fn inverse(&self) -> Option<Affine> {
        let m = &self.rows;
        let c = |i: usize, j: usize| {
            // Cofactor of entry (j, i) gives entry (i, j) of the adjugate.
            let (r0, r1) = ((j + 1) % 3, (j + 2) % 3);
            let (c0, c1) = ((i + 1) % 3, (i + 2) % 3);
            m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
        };
        let det = m[0][0] * c(0, 0) + m[0][1] * c(1, 0) + m[0][2] * c(2, 0);
        if !(det.abs() > 0.0) || !det.is_finite() {
            return None;
        }
        let mut r = [[0.0; 4]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().take(3).enumerate() {
                *e = c(i, j) / det;
            }
        }
        let t = Vec3::new(m[0][3], m[1][3], m[2][3]);
        let mut inv = Affine { rows: r };
        let it = inv.vector(t);
        for i in 0..3 {
            inv.rows[i][3] = -it[i];
        }
        if inv.rows.iter().flatten().all(|x| x.is_finite()) {
            Some(inv)
        } else {
            None
        }
    }

    /// A box enclosing the image of `b`: the eight transformed corners, widened by the
    /// rounding bound `γ(3)` of each coordinate's three products and sums (pbrt-v4
    /// §6.8.1), so the box stays conservative.
    pub fn bounds(&self, b: &Aabb) -> Aabb {
        let mut out: Option<Aabb> = None;
        for k in 0..8 {
            let corner = Vec3::new(
                if k & 1 == 0 { b.min.x } else { b.max.x },
                if k & 2 == 0 { b.min.y } else { b.max.y },
                if k & 4 == 0 { b.min.z } else { b.max.z },
            );
            let p = self.point(corner);
            let r = &self.rows;
            let err = Vec3::new(
                (r[0][0] * corner.x).abs()
                    + (r[0][1] * corner.y).abs()
                    + (r[0][2] * corner.z).abs()
                    + r[0][3].abs(),
                (r[1][0] * corner.x).abs()
                    + (r[1][1] * corner.y).abs()
                    + (r[1][2] * corner.z).abs()
                    + r[1][3].abs(),
                (r[2][0] * corner.x).abs()
                    + (r[2][1] * corner.y).abs()
                    + (r[2][2] * corner.z).abs()
                    + r[2][3].abs(),
            ) * gamma(4);
            let cb = Aabb::new(p - err, p + err);
            out = Some(out.map_or(cb, |o| o.union(&cb)));
        }
        out.expect("eight corners")
    }
}

/// One placement of a shared bottom-level hierarchy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    /// Which BLAS (index into the slice given to [`Tlas::build`]).
    pub blas: u32,
    /// Object to world.
    pub to_world: Affine,
    /// World to object, precomputed.
    pub to_object: Affine,
}

impl Instance {
    /// Places BLAS `blas` with `to_world`; `None` when the transform is not invertible.
    pub fn new(blas: u32, to_world: Affine) -> Option<Instance> {
        Some(Instance {
            blas,
            to_world,
            to_object: to_world.inverse()?,
        })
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
                    Some(b) => inst.to_world.bounds(&b),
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
                inst.to_object.point(ray.origin),
                inst.to_object.vector(ray.direction),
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
                inst.to_object.point(ray.origin),
                inst.to_object.vector(ray.direction),
            );
            blas.any(&local, t_min, t_max, |p, r, tm| hit(i, p, r, tm))
        })
    }
}
