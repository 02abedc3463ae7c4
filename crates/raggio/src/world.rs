//! The world: objects with their materials, lights and the background (seed §1, §6),
//! and the index that finds the nearest of them along a ray.

use crate::accel::{Bvh, Primitive};
use crate::color::Color;
use crate::geometry::{Geometry, Plane, Shape, Sphere};
use crate::hit::{Hit, SurfacePoint};
use crate::light::{AmbientOcclusion, Environment, Light};
use crate::material::Material;
use crate::math::lanes::{dispatch, Lanes, Mask, WithLanes, MAX_LANES};
use crate::math::{Aabb, Point3, Vec3};
use crate::ray::{Ray, RayKind, RayLanes, RayStats, EPSILON};

/// One object of the scene: a shape and the index of its material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// The shape.
    pub geometry: Geometry,
    /// Index into [`World::materials`].
    pub material: usize,
}

/// Everything that is rendered: objects, materials, lights and the background colour.
///
/// The objects are set with [`World::set_objects`], which also builds the index the
/// nearest-hit search uses; they are read with [`World::objects`].
#[derive(Clone, Debug)]
pub struct World {
    /// The objects, in scene order (the first wins an exact tie). The scene loader
    /// pushes to it directly and calls [`World::reindex`] when done.
    pub(crate) objects: Vec<Object>,
    /// How rays find the objects; derived from `objects`.
    index: Index,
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
            index: Index::default(),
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

/// Two worlds are equal when they render the same: the index is derived from the
/// objects and not compared.
impl PartialEq for World {
    fn eq(&self, other: &World) -> bool {
        self.objects == other.objects
            && self.materials == other.materials
            && self.lights == other.lights
            && self.ambient == other.ambient
            && self.background == other.background
            && self.environment == other.environment
            && self.ambient_occlusion == other.ambient_occlusion
            && self.epsilon.to_bits() == other.epsilon.to_bits()
    }
}

/// Up to this many bounded objects are tested one after the other; more go into a
/// BVH. Below it a tree's box tests cost more than they save: the seed's scenes have
/// three objects, and a sphere test is about as dear as a box test.
pub const LINEAR_MAX: usize = 8;

/// How the nearest-hit search reaches the objects (built by [`World::set_objects`]).
///
/// Spheres and planes, the seed's shapes, are copied into arrays of their own and
/// tested in loops without a call, so the ray stays in registers (a call anywhere in
/// the loop, even on a path never taken, made the compiler spill the ray around it:
/// +45% time on the flat seed scene); every other shape goes through
/// [`Geometry::hit_part`] out of line. Unbounded objects (planes) are always tested
/// one by one; bounded ones too while there are at most [`LINEAR_MAX`] of them, and
/// otherwise through a BVH over their boxes (pbrt-v4 §7.3). A mesh or an instance is
/// one object of that BVH with its own hierarchy inside, shared between instances:
/// the two-level scheme of pbrt-v4 §7.1.4.
#[derive(Clone, Debug, Default, PartialEq)]
struct Index {
    /// Spheres tested one by one, with their object indices, in object order.
    spheres: Vec<(Sphere, u32)>,
    /// Planes, with their object indices, in object order.
    planes: Vec<(Plane, u32)>,
    /// Other objects tested one by one (unbounded ones, and bounded ones in the linear
    /// case), in object order.
    others: Vec<u32>,
    /// The hierarchy over the bounded objects when there are more than [`LINEAR_MAX`];
    /// empty otherwise. Its primitive `k` is `bvh_prims[k]`.
    bvh: Bvh,
    /// The BVH's primitives in leaf order, spheres copied in (a leaf's spheres are then
    /// adjacent in memory, and a million-sphere scene reads 40 bytes per sphere test
    /// instead of a whole `Object`).
    bvh_prims: Vec<BvhPrim>,
}

/// A primitive of the world's BVH.
#[derive(Clone, Copy, Debug, PartialEq)]
enum BvhPrim {
    /// A sphere, with its object index.
    Sphere(Sphere, u32),
    /// Any other object, by index.
    Other(u32),
}

/// A bounded object as a BVH primitive.
struct Boxed(Aabb);

impl Primitive for Boxed {
    fn bounds(&self) -> Aabb {
        self.0
    }
}

impl Index {
    /// Sorts the objects into the arrays above. The BVH is built on the current rayon
    /// pool (call inside `ThreadPool::install` to choose the threads).
    fn build(objects: &[Object]) -> Index {
        let mut index = Index::default();
        let bounds: Vec<Option<Aabb>> = objects.iter().map(|o| o.geometry.bounds()).collect();
        let bounded = bounds.iter().filter(|b| b.is_some()).count();
        let linear = bounded <= LINEAR_MAX;
        let mut boxes = Vec::new();
        let mut prims = Vec::new();
        for (i, (o, b)) in objects.iter().zip(&bounds).enumerate() {
            let i = i as u32;
            match (&o.geometry, b) {
                (Geometry::Plane(p), _) => index.planes.push((*p, i)),
                (g, Some(b)) if !linear => {
                    boxes.push(Boxed(*b));
                    prims.push(match g {
                        Geometry::Sphere(s) => BvhPrim::Sphere(*s, i),
                        _ => BvhPrim::Other(i),
                    });
                }
                (Geometry::Sphere(s), _) => index.spheres.push((*s, i)),
                _ => index.others.push(i),
            }
        }
        if !boxes.is_empty() {
            index.bvh = Bvh::build(&boxes);
            let order = index.bvh.renumber_in_leaf_order();
            index.bvh_prims = order.iter().map(|&k| prims[k as usize]).collect();
        }
        index
    }
}

/// The nearest hits of the rays of a packet ([`World::nearest_lanes`]), lane by lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneHits {
    /// The ray parameter of each hit (`t_max` for a miss).
    pub t: [f64; MAX_LANES],
    /// The object each ray hit, `u32::MAX` for a miss.
    pub object: [u32; MAX_LANES],
    /// The part of the object (a mesh's triangle, else 0).
    pub part: [u32; MAX_LANES],
}

impl LaneHits {
    /// Ray `k`'s hit as [`World::nearest_t`] gives it.
    pub fn get(&self, k: usize) -> Option<(f64, usize, u32)> {
        (self.object[k] != u32::MAX).then_some((self.t[k], self.object[k] as usize, self.part[k]))
    }
}

/// The object each shadow ray of a packet does not test ([`World::occluded_lanes`]).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Skip<V> {
    /// Object `i` in every lane.
    One(u32),
    /// An object index per lane, as a float (as in [`World::nearest_lanes`]).
    Lanes(V),
}

impl<V: Lanes> Skip<V> {
    /// Whether every lane skips object `i`.
    #[inline(always)]
    fn all(&self, i: u32) -> bool {
        matches!(*self, Skip::One(j) if j == i)
    }

    /// The lanes of `active` that test object `i` (for [`Skip::One`], the caller has
    /// already passed over the object it skips).
    #[inline(always)]
    fn testing(&self, i: u32, active: V::Mask) -> V::Mask {
        match *self {
            Skip::Lanes(skip) => skip.cmp_ne(V::splat(f64::from(i))) & active,
            Skip::One(_) => active,
        }
    }
}

/// [`Best::offer`] in lanes, where `take` is set: nearer, or as near and earlier in the
/// scene. (A function, not a closure: see the note in `math/lanes.rs`.)
#[inline(always)]
fn offer_lanes<V: Lanes>(take: V::Mask, t: V, i: V, best_t: &mut V, best_i: &mut V) {
    let take = take & (t.cmp_lt(*best_t) | (t.cmp_eq(*best_t) & i.cmp_lt(*best_i)));
    *best_t = V::select(take, t, *best_t);
    *best_i = V::select(take, i, *best_i);
}

/// [`World::nearest_many`]'s body, run by [`dispatch`] in the widest lanes.
struct NearestMany<'a> {
    world: &'a World,
    rays: &'a [Ray],
    t_max: f64,
    out: &'a mut [Option<(f64, usize, u32)>],
}

impl WithLanes for NearestMany<'_> {
    type Output = ();

    #[inline(always)]
    fn run<V: Lanes>(self) {
        let NearestMany {
            world,
            rays,
            t_max,
            out,
        } = self;
        let chunks = rays.chunks_exact(V::N);
        let rest = chunks.remainder();
        let mut outs = out.chunks_exact_mut(V::N);
        // No lane operation in a closure (see `math/lanes.rs`): loops here.
        for (chunk, out) in chunks.zip(&mut outs) {
            let hits = world.nearest_lanes_of(&RayLanes::<V>::new(chunk), Some(chunk), t_max);
            for (k, out) in out.iter_mut().enumerate() {
                *out = hits.get(k);
            }
        }
        for (ray, out) in rest.iter().zip(outs.into_remainder()) {
            *out = world.nearest_t(ray, t_max);
        }
    }
}

/// The running nearest hit: distance, object and part. `object == u32::MAX` until a hit.
#[derive(Clone, Copy)]
struct Best {
    t: f64,
    object: u32,
    part: u32,
}

impl Best {
    /// Takes the hit at `t` of `object` if it is nearer, or as near and earlier in the
    /// scene (an exact tie goes to the first object, whichever structure found it).
    #[inline(always)]
    fn offer(&mut self, t: f64, object: u32, part: u32) -> bool {
        if t < self.t || (t == self.t && object < self.object) {
            *self = Best { t, object, part };
            true
        } else {
            false
        }
    }
}

impl World {
    /// A world with these objects and materials and everything else at its default.
    pub fn new(objects: Vec<Object>, materials: Vec<Material>) -> World {
        let mut world = World {
            materials,
            ..World::default()
        };
        world.set_objects(objects);
        world
    }

    /// The objects, in scene order.
    #[inline]
    pub fn objects(&self) -> &[Object] {
        &self.objects
    }

    /// Replaces the objects and rebuilds the index over them (a BVH when there are more
    /// than [`LINEAR_MAX`] bounded objects, built on the current rayon pool).
    ///
    /// # Panics
    /// If there are more than `u32::MAX − 1` objects.
    pub fn set_objects(&mut self, objects: Vec<Object>) {
        self.objects = objects;
        self.reindex();
    }

    /// Rebuilds the index after `objects` changed in place.
    pub(crate) fn reindex(&mut self) {
        assert!(self.objects.len() < u32::MAX as usize, "too many objects");
        self.index = Index::build(&self.objects);
    }

    /// Appends one object and rebuilds the index: for adding a few objects to a built
    /// world; many are better set at once with [`World::set_objects`].
    pub fn push_object(&mut self, object: Object) {
        let mut objects = std::mem::take(&mut self.objects);
        objects.push(object);
        self.set_objects(objects);
    }

    /// The nearest hit of `ray` among **all** objects with `t` in `[epsilon, t_max]`
    /// (seed §1, step 3): every object is tested and the smallest `t` wins; the hit
    /// point and normal are computed for the winner only.
    #[inline]
    pub fn nearest_hit(&self, ray: &Ray, t_max: f64) -> Option<Hit> {
        let (t, object, part) = self.nearest_t(ray, t_max)?;
        Some(self.hit_at(ray, t, object, part))
    }

    /// The `t`, object index and part (a mesh's triangle, else 0) of the nearest hit,
    /// without its surface data. The smallest `t` wins and, on an exact tie, the object
    /// that comes first in the scene.
    #[inline(always)]
    pub fn nearest_t(&self, ray: &Ray, t_max: f64) -> Option<(f64, usize, u32)> {
        let eps = self.epsilon;
        let ix = &self.index;
        let mut best = Best {
            t: t_max,
            object: u32::MAX,
            part: 0,
        };
        // The shapes' kernels in one lane (`geometry/sphere.rs`, `plane.rs`).
        let lane = RayLanes::from(ray);
        let a = ray.direction.dot(ray.direction);
        let unit = a == 1.0;
        // Passing the best t so far prunes farther roots.
        for (s, i) in &ix.spheres {
            let (hit, t) = s.lanes::<f64>().hit(&lane, a, unit, eps, best.t);
            if hit {
                best.offer(t, *i, 0);
            }
        }
        for (p, i) in &ix.planes {
            let (hit, t) = p.lanes::<f64>().hit(&lane, eps, best.t);
            if hit {
                best.offer(t, *i, 0);
            }
        }
        if !ix.others.is_empty() || !ix.bvh_prims.is_empty() {
            self.nearest_rest(ray, &mut best);
        }
        (best.object != u32::MAX).then_some((best.t, best.object as usize, best.part))
    }

    /// [`World::nearest_t`] for each of `rays`, into `out` (of the same length): the
    /// batch entry of the renderer's camera rays (`integrator::Primaries`), which
    /// shades them afterwards in order. Here a world of spheres and planes only is
    /// searched in packets of the widest lanes the CPU has ([`World::nearest_lanes`]),
    /// any other ray by ray; a packet traversal of the scene's acceleration structure can
    /// take the place of this body without a change to any caller, as long as each ray
    /// gets what [`World::nearest_t`] gives it (`nearest_many_gets_what_each_ray_gets_alone`,
    /// in `tests/properties.rs`).
    ///
    /// # Panics
    /// If `out` is shorter than `rays`.
    pub fn nearest_many(&self, rays: &[Ray], t_max: f64, out: &mut [Option<(f64, usize, u32)>]) {
        let out = &mut out[..rays.len()];
        // Lanes where spheres and planes are all there is; with other shapes, whose
        // search is ray by ray, packing the rays cost more than the lanes saved.
        if rays.len() < 2 || !self.only_spheres_and_planes() {
            for (ray, out) in rays.iter().zip(out) {
                *out = self.nearest_t(ray, t_max);
            }
            return;
        }
        dispatch(NearestMany {
            world: self,
            rays,
            t_max,
            out,
        });
    }

    /// [`World::nearest_t`] for the [`Lanes::N`] rays of a packet, with the same result
    /// for each as alone, bit for bit: the spheres' and planes' kernels, and the choice
    /// of the nearest hit, run in lanes without a branch per lane (a lane's `if` was a
    /// third of the flat seed scene's instructions); the other shapes are then tested
    /// ray by ray. For the integrator's packets (`integrator/packets.rs`).
    #[inline(always)]
    pub fn nearest_lanes<V: Lanes>(&self, rays: &RayLanes<V>, t_max: f64) -> LaneHits {
        self.nearest_lanes_of(rays, None, t_max)
    }

    /// [`World::nearest_lanes`], with the packet's rays also as `Ray`s in memory when
    /// the caller has them (`scalar`): the other shapes' search reads those. A ray put
    /// together from the lanes would be read from the narrow stores that built it by the
    /// wider loads of the search, which stalls on the failed store-to-load forwarding
    /// (Intel optimization manual §3.6.5).
    #[inline(always)]
    fn nearest_lanes_of<V: Lanes>(
        &self,
        rays: &RayLanes<V>,
        scalar: Option<&[Ray]>,
        t_max: f64,
    ) -> LaneHits {
        let eps = V::splat(self.epsilon);
        let ix = &self.index;
        let splat = V::splat;
        // The object index rides in a float lane (exact up to 2⁵³), so that one blend
        // moves it with `t`; u32::MAX is "no hit yet".
        let mut best_t = splat(t_max);
        let mut best_i = splat(f64::from(u32::MAX));
        let [dx, dy, dz] = rays.direction;
        let a = dx * dx + dy * dy + dz * dz;
        // |d|² = 1 exactly (an axis-aligned orthographic camera's rays): the divisions
        // by it are exact no-ops, skipped (see `SphereLanes::roots`).
        let unit = a.cmp_eq(splat(1.0)).all();
        for (s, i) in &ix.spheres {
            let (hit, t) = s.lanes::<V>().hit(rays, a, unit, eps, best_t);
            if hit.any() {
                offer_lanes(hit, t, splat(f64::from(*i)), &mut best_t, &mut best_i);
            }
        }
        for (p, i) in &ix.planes {
            let (hit, t) = p.lanes::<V>().hit(rays, eps, best_t);
            offer_lanes(hit, t, splat(f64::from(*i)), &mut best_t, &mut best_i);
        }
        // The index's bits: an integer i < 2⁵² plus 2⁵² is exact, with i in the low bits
        // of the mantissa (cheaper than saturating `as u32` lane by lane).
        let i = (best_i + splat(4503599627370496.0)).to_array();
        let t = best_t.to_array();
        let mut out = LaneHits {
            t: [0.0; MAX_LANES],
            object: [u32::MAX; MAX_LANES],
            part: [0; MAX_LANES],
        };
        for k in 0..V::N {
            out.t[k] = t.as_ref()[k];
            out.object[k] = i.as_ref()[k].to_bits() as u32;
        }
        if !ix.others.is_empty() || !ix.bvh_prims.is_empty() {
            for k in 0..V::N {
                let mut best = Best {
                    t: out.t[k],
                    object: out.object[k],
                    part: 0,
                };
                match scalar {
                    Some(scalar) => self.nearest_rest(&scalar[k], &mut best),
                    None => self.nearest_rest(&rays.get(k), &mut best),
                }
                (out.t[k], out.object[k], out.part[k]) = (best.t, best.object, best.part);
            }
        }
        out
    }

    /// The rest of [`World::nearest_t`]: the other shapes, and the BVH.
    #[inline(never)]
    fn nearest_rest(&self, ray: &Ray, best: &mut Best) {
        let eps = self.epsilon;
        let ix = &self.index;
        for &i in &ix.others {
            if let Some((t, part)) = self.objects[i as usize].geometry.hit_part(ray, eps, best.t) {
                best.offer(t, i, part);
            }
        }
        if ix.bvh_prims.is_empty() {
            return;
        }
        ix.bvh.nearest(ray, eps, best.t, |k, ray, t_max| {
            let (t, i, part) = match ix.bvh_prims[k as usize] {
                BvhPrim::Sphere(s, i) => (s.hit_t(ray, eps, t_max)?, i, 0),
                BvhPrim::Other(i) => {
                    let (t, part) = self.objects[i as usize]
                        .geometry
                        .hit_part(ray, eps, t_max)?;
                    (t, i, part)
                }
            };
            // The BVH keeps a hit at `t <= t_max`; `offer` decides ties by object.
            best.offer(t, i, part).then_some(t)
        });
    }

    /// The full hit record of object `object` at parameter `t` of `ray`, on the part
    /// (triangle) [`World::nearest_t`] reported. The surface's (u, v) are computed only
    /// when the object's material reads them ([`Material::uses_uv`]). Inlined, so that
    /// the surface is built in place rather than copied into the `Hit`.
    #[inline(always)]
    pub fn hit_at(&self, ray: &Ray, t: f64, object: usize, part: u32) -> Hit {
        let o = &self.objects[object];
        let uv = self.materials.get(o.material).is_none_or(Material::uses_uv);
        let material = o.material;
        // One `Hit` per arm, built in place: a surface chosen by a `match` and then moved
        // into the `Hit` was a 136-byte `memcpy` per hit (6% of the lit seed scene).
        match &o.geometry {
            Geometry::Sphere(s) => Hit {
                t,
                surface: s.surface_point(ray, t, uv),
                object,
                material,
            },
            Geometry::Plane(p) => Hit {
                t,
                surface: p.surface_at(ray, t),
                object,
                material,
            },
            g => Hit {
                t,
                surface: g.surface_at_part(ray, t, part),
                object,
                material,
            },
        }
    }

    /// Whether anything blocks `ray` within `[epsilon, t_max]`: the shadow-ray query,
    /// which stops at the first blocker instead of looking for the nearest. Spheres and
    /// planes first, in call-free loops, as in [`World::nearest_t`].
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f64) -> bool {
        self.occluded_except(*ray, t_max, u32::MAX)
    }

    /// [`World::occluded`] without testing the sphere or plane with index `skip` (one
    /// the ray provably cannot hit; see [`World::visible`]).
    #[inline(always)]
    fn occluded_except(&self, ray: Ray, t_max: f64, skip: u32) -> bool {
        let eps = self.epsilon;
        let ix = &self.index;
        let a = ray.direction.dot(ray.direction);
        let inv_a = 1.0 / a;
        // The shapes' kernels in one lane (`geometry/sphere.rs`, `plane.rs`).
        let lane = RayLanes::from(&ray);
        for (s, i) in &ix.spheres {
            if *i != skip && s.occludes_segment(&ray, a, inv_a, eps, t_max) {
                return true;
            }
        }
        for (p, i) in &ix.planes {
            if *i != skip && p.lanes::<f64>().hit(&lane, eps, t_max).0 {
                return true;
            }
        }
        // A copy for the call: were `ray` itself passed by reference, it would live in
        // memory, and the loops above would reload it from there, stalling on the
        // stores that built it (store-to-load forwarding fails across their widths).
        (!ix.others.is_empty() || !ix.bvh_prims.is_empty())
            && self.occluded_rest(&Ray::new(ray.origin, ray.direction), t_max)
    }

    /// Whether every object is a sphere or a plane: the shapes the lane queries test
    /// themselves (those of [`World::occluded_lanes`] test nothing else).
    pub(crate) fn only_spheres_and_planes(&self) -> bool {
        self.index.others.is_empty() && self.index.bvh_prims.is_empty()
    }

    /// [`World::occluded_except`] for the shadow rays of the lanes of `active`, each with
    /// its own `t_max` and object to skip: the lanes that are blocked, with the same
    /// answer, bit for bit, as each ray's own query (the same kernels). Only spheres
    /// and planes are tested: the caller checks [`World::only_spheres_and_planes`]. For
    /// the lit packets (`integrator/lit_packets.rs`).
    #[inline(always)]
    pub(crate) fn occluded_lanes<V: Lanes>(
        &self,
        rays: &RayLanes<V>,
        t_max: V,
        skip: Skip<V>,
        active: V::Mask,
    ) -> V::Mask {
        let ix = &self.index;
        let eps = V::splat(self.epsilon);
        let [dx, dy, dz] = rays.direction;
        let a = dx * dx + dy * dy + dz * dz;
        let inv_a = V::splat(1.0) / a;
        // No lane blocked yet (a comparison false in every lane).
        let mut blocked = V::zero().cmp_lt(V::zero());
        for (s, i) in &ix.spheres {
            if skip.all(*i) {
                continue;
            }
            let test = skip.testing(*i, active & !blocked);
            blocked |= s.lanes::<V>().occludes(rays, a, inv_a, eps, t_max, test);
        }
        for (p, i) in &ix.planes {
            if skip.all(*i) {
                continue;
            }
            blocked |= p.lanes::<V>().hit(rays, eps, t_max).0 & skip.testing(*i, active);
        }
        blocked
    }

    /// The rest of [`World::occluded`].
    #[inline(never)]
    fn occluded_rest(&self, ray: &Ray, t_max: f64) -> bool {
        let eps = self.epsilon;
        let ix = &self.index;
        ix.others
            .iter()
            .any(|&i| self.objects[i as usize].geometry.occludes(ray, eps, t_max))
            || (!ix.bvh_prims.is_empty()
                && ix.bvh.any(ray, eps, t_max, |k, ray, t_max| {
                    match ix.bvh_prims[k as usize] {
                        BvhPrim::Sphere(s, _) => s.occludes(ray, eps, t_max),
                        BvhPrim::Other(i) => {
                            self.objects[i as usize].geometry.occludes(ray, eps, t_max)
                        }
                    }
                }))
    }

    /// Whether the light at `target` (at distance `t_max` along the unit direction `wi`,
    /// infinite for a directional light) is visible from the surface point `surface`.
    /// Counts one shadow ray.
    ///
    /// `object` is the index of the object `surface` lies on (or `usize::MAX`). A
    /// shadow ray cannot hit that object again when it is a plane (the ray starts on
    /// its side of it) or a sphere it leaves outwards (`n·wi > 0`: |o + t·wi − c|² grows
    /// with t from the surface on, the sphere being convex), so that object is not
    /// tested: a third of the lit seed scene's shadow-ray tests. The ray then starts at
    /// the surface point itself: the offset off the surface ([`offset_ray_origin`]) only
    /// keeps a ray from meeting the object it starts on.
    pub fn visible(
        &self,
        surface: &SurfacePoint,
        object: usize,
        wi: Vec3,
        t_max: f64,
        stats: &mut RayStats,
    ) -> bool {
        stats.count(RayKind::Shadow);
        let skip = match self.objects.get(object).map(|o| &o.geometry) {
            Some(Geometry::Plane(_)) => object as u32,
            Some(Geometry::Sphere(_)) if surface.normal.dot(wi) > 0.0 => object as u32,
            _ => u32::MAX,
        };
        // The origin offset only keeps the ray off the surface it starts on; when that
        // object is skipped there is nothing to keep it off, and the offset (an eighth
        // of the lit seed scene's instructions) is saved.
        let origin = if skip == u32::MAX {
            offset_ray_origin(surface, wi)
        } else {
            surface.point
        };
        // An offset moved the origin by at most |error|; the segment is shortened to
        // match, and also without an offset, so that nothing at the light itself (an
        // emitter's own surface) counts as blocking it.
        let t_max = if t_max.is_finite() {
            t_max * (1.0 - 1e-9)
        } else {
            t_max
        };
        !self.occluded_except(Ray::new(origin, wi), t_max, skip)
    }

    /// [`World::visible`] for the shadow rays from `surface` (on object `object`)
    /// towards each `wi[k]` at distance `t_max[k]`, into `visible[k]`: the batch entry
    /// of shadow rays (a shading point's samples of one area light), for a packet
    /// traversal to take the place of this loop as in [`World::nearest_many`]. Counts
    /// one shadow ray each.
    ///
    /// # Panics
    /// If `t_max` or `visible` is shorter than `wi`.
    pub fn visible_many(
        &self,
        surface: &SurfacePoint,
        object: usize,
        wi: &[Vec3],
        t_max: &[f64],
        visible: &mut [bool],
        stats: &mut RayStats,
    ) {
        let n = wi.len();
        for ((&wi, &t_max), visible) in wi.iter().zip(&t_max[..n]).zip(&mut visible[..n]) {
            *visible = self.visible(surface, object, wi, t_max, stats);
        }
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
        World::new(
            geoms
                .into_iter()
                .map(|geometry| Object {
                    geometry,
                    material: 0,
                })
                .collect(),
            vec![Material::Flat(Flat {
                color: Color::WHITE.into(),
            })],
        )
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
