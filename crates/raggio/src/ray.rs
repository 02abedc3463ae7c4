//! The ray: an infinite half-line `p(t) = o + t d` (seed §2).

use crate::math::lanes::Lanes;
use crate::math::{Point3, Vec3};

/// The smallest valid ray parameter by default: the seed's `kEpsilon` (RTFGU ch. 3).
///
/// The book's own code uses 0.001; the seed fixes 1e-6, and a scene may change it with
/// its top-level `epsilon` key. Shadow rays do not rely on it alone: their origins are
/// also pushed off the surface by a floating-point error bound (see `world.rs`).
pub const EPSILON: f64 = 1e-6;

/// A ray with origin `origin` and direction `direction` (not necessarily unit length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts, `o`.
    pub origin: Point3,
    /// Which way it goes, `d`.
    pub direction: Vec3,
}

impl Ray {
    /// Builds a ray from its origin and direction.
    #[inline]
    pub const fn new(origin: Point3, direction: Vec3) -> Ray {
        Ray { origin, direction }
    }

    /// The point at parameter `t`: `o + t d`.
    #[inline]
    pub fn at(&self, t: f64) -> Point3 {
        self.origin + self.direction * t
    }
}

/// [`Lanes::N`] rays, coordinate by coordinate (lane `k` of each is ray `k`): the
/// layout the shapes' lane kernels compute in (`geometry/sphere.rs`), so that a camera
/// can write its rays straight into SIMD lanes (of type `V`: see [`crate::math::lanes`]).
#[derive(Clone, Copy, Debug)]
pub struct RayLanes<V> {
    /// The origins' x, y and z.
    pub origin: [V; 3],
    /// The directions' x, y and z.
    pub direction: [V; 3],
}

impl<V: Lanes> RayLanes<V> {
    /// Packs the first [`Lanes::N`] rays of `rays`.
    ///
    /// # Panics
    /// If there are fewer.
    #[inline(always)]
    pub fn new(rays: &[Ray]) -> RayLanes<V> {
        let rays = &rays[..V::N];
        // Lane operations only in `#[inline(always)]` functions: see `math/lanes.rs`.
        #[inline(always)]
        fn lane<V: Lanes>(rays: &[Ray], f: fn(&Ray) -> f64) -> V {
            V::from_fn(|k| f(&rays[k]))
        }
        RayLanes {
            origin: [
                lane(rays, |r| r.origin.x),
                lane(rays, |r| r.origin.y),
                lane(rays, |r| r.origin.z),
            ],
            direction: [
                lane(rays, |r| r.direction.x),
                lane(rays, |r| r.direction.y),
                lane(rays, |r| r.direction.z),
            ],
        }
    }

    /// Ray `k` (below [`Lanes::N`]) on its own.
    #[inline(always)]
    pub fn get(&self, k: usize) -> Ray {
        let [o, d] = [self.origin, self.direction];
        Ray::new(
            Point3::new(o[0].lane(k), o[1].lane(k), o[2].lane(k)),
            Vec3::new(d[0].lane(k), d[1].lane(k), d[2].lane(k)),
        )
    }
}

impl From<&Ray> for RayLanes<f64> {
    /// One ray as one lane: what the scalar shape code runs its kernel on.
    #[inline(always)]
    fn from(r: &Ray) -> RayLanes<f64> {
        RayLanes {
            origin: [r.origin.x, r.origin.y, r.origin.z],
            direction: [r.direction.x, r.direction.y, r.direction.z],
        }
    }
}

/// The kinds of ray the seed names (§2); raggio counts rays cast by kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RayKind {
    /// From the camera through a pixel.
    Primary,
    /// Reflected or refracted at a surface.
    Secondary,
    /// From a surface point towards a light, to test visibility.
    Shadow,
    /// From a light source, for effects simulated from the light's side.
    Light,
}

/// Counts of rays cast, by kind, for the end-of-render report.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayStats {
    /// Camera rays.
    pub primary: u64,
    /// Reflected and refracted rays.
    pub secondary: u64,
    /// Visibility rays towards lights.
    pub shadow: u64,
    /// Rays shot from lights.
    pub light: u64,
}

impl RayStats {
    /// Counts one ray of `kind`.
    #[inline]
    pub fn count(&mut self, kind: RayKind) {
        match kind {
            RayKind::Primary => self.primary += 1,
            RayKind::Secondary => self.secondary += 1,
            RayKind::Shadow => self.shadow += 1,
            RayKind::Light => self.light += 1,
        }
    }

    /// All rays of every kind.
    pub fn total(&self) -> u64 {
        self.primary + self.secondary + self.shadow + self.light
    }

    /// Adds another tally to this one.
    pub fn merge(&mut self, o: &RayStats) {
        self.primary += o.primary;
        self.secondary += o.secondary;
        self.shadow += o.shadow;
        self.light += o.light;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_follows_the_parametric_form() {
        let r = Ray::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.0, -2.0));
        assert_eq!(r.at(0.0), r.origin);
        assert_eq!(r.at(1.5), Vec3::new(1.0, 2.0, 0.0));
    }
}
