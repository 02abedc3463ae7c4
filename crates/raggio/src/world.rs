//! The world: objects with their materials, lights and the background (seed §1, §6),
//! and the index that finds the nearest of them along a ray.

use crate::accel::{Customs, MeshAccel, MeshPart, CUSTOM_HIT};
use crate::color::Color;
use crate::geometry::{Geometry, Part, Plane, Shape, Sphere};
use crate::hit::{Hit, SurfacePoint};
use crate::light::{AmbientOcclusion, Emitter, Environment, Light, PowerLightSampler};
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
    /// Chooses one light in proportion to its power; derived from `lights` by
    /// [`World::reindex`].
    light_sampler: PowerLightSampler,
    /// Entry `i` is the index in `lights` of object `i`'s light (`u32::MAX` for none):
    /// its `emission` or the area light it is the surface of; derived from `lights` by
    /// [`World::update_lights`].
    object_lights: Vec<u32>,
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
            light_sampler: PowerLightSampler::default(),
            object_lights: Vec::new(),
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

/// Up to this many bounded objects are tested one after the other when none is a
/// mesh; more, or any mesh, go into the scene's accelerator. Below it a tree's box
/// tests cost more than they save: the seed's scenes have three objects, and a sphere
/// test is about as dear as a box test.
pub const LINEAR_MAX: usize = 8;

/// The most rays the batch queries ([`World::nearest_many`], [`World::occluded_many`],
/// [`World::visible_many`]) hold on the stack at once.
const BATCH: usize = 64;

/// How the nearest-hit search reaches the objects (built by [`World::set_objects`]).
///
/// Spheres and planes, the seed's shapes, are copied into arrays of their own and
/// tested in loops without a call, so the ray stays in registers (a call anywhere in
/// the loop, even on a path never taken, made the compiler spill the ray around it);
/// every other shape goes through [`Geometry::hit_part`] out of line. Unbounded
/// objects (planes) are always tested one by one; bounded ones too while there are at
/// most [`LINEAR_MAX`] of them and none is a mesh. Otherwise every bounded object is
/// in one accelerator over the scene ([`MeshAccel::build_scene`], as Embree's scene
/// and pbrt-v4's aggregate, §7.1.4): the triangles of the meshes placed directly in
/// the world, numbered in one sequence, and every other bounded object as a custom
/// primitive tested through [`Customs`] (an instance, with the shared hierarchy of
/// its shape inside: the accelerator is then the TLAS). A ray is set up once for the
/// whole scene.
///
/// Ties: each object has a range of *keys* in scene order (a mesh in the accelerator
/// one per triangle, any other object one), and the accelerator gives an exact tie in
/// `t` to the smaller key, so the first object in the scene still wins it, as
/// [`Best::offer`] decides between the passes; within one mesh, the triangle with the
/// smaller number.
#[derive(Clone, Debug, Default, PartialEq)]
struct Index {
    /// Spheres tested one by one, with their object indices, in object order.
    spheres: Vec<(Sphere, u32)>,
    /// Planes, with their object indices, in object order.
    planes: Vec<(Plane, u32)>,
    /// Other objects tested one by one (unbounded ones, and bounded ones in the linear
    /// case), in object order.
    others: Vec<u32>,
    /// The accelerator over the bounded objects when they are not tested one by one;
    /// empty otherwise. Its custom primitive `k` is `bvh_prims[k]`.
    accel: MeshAccel,
    /// The accelerator's custom primitives in leaf order, spheres copied in (a leaf's
    /// spheres are then adjacent in memory, and a million-sphere scene reads 40 bytes
    /// per sphere test instead of a whole `Object`); then one [`BvhPrim::Mesh`] per
    /// mesh whose triangles it holds, in object order. Empty exactly when the
    /// accelerator is.
    bvh_prims: Vec<BvhPrim>,
    /// The first key of each object (in scene order, increasing), when there is an
    /// accelerator.
    keys: Vec<u32>,
}

/// A primitive of the world's accelerator.
#[derive(Clone, Copy, Debug, PartialEq)]
enum BvhPrim {
    /// A sphere, with its object index.
    Sphere(Sphere, u32),
    /// Any other object, by index.
    Other(u32),
    /// A mesh whose triangles the accelerator holds, by object index (not a custom
    /// primitive: the list's tail, which maps a triangle's key back to its object).
    Mesh(u32),
}

impl Index {
    /// Sorts the objects into the arrays above. The accelerator, and the hierarchies
    /// of instanced meshes, are built on the current rayon pool (call inside
    /// `ThreadPool::install` to choose the threads).
    fn build(objects: &[Object]) -> Index {
        let mut index = Index::default();
        let bounds: Vec<Option<Aabb>> = objects.iter().map(|o| o.geometry.bounds()).collect();
        let bounded = bounds.iter().filter(|b| b.is_some()).count();
        let meshes = objects
            .iter()
            .any(|o| matches!(o.geometry, Geometry::Mesh(_)));
        let linear = bounded <= LINEAR_MAX && !meshes;
        let mut boxes = Vec::new();
        let mut prims = Vec::new();
        let mut parts = Vec::new();
        let mut key = 0u64;
        for (i, (o, b)) in objects.iter().zip(&bounds).enumerate() {
            let i = i as u32;
            let first = u32::try_from(key).expect("fewer than 2³² triangles in a scene");
            let mut keys = 1;
            // A mesh tested through its own hierarchy (instanced, or without triangles,
            // and then not in the accelerator) builds it now, on the build's pool: built
            // by the first ray instead, inside a render's parallel loop, a thread waiting
            // in the build's `join` could take a task that asks for the same hierarchy
            // again. (A world with a mesh is never `linear`.)
            match &o.geometry {
                Geometry::Instance(inst) => {
                    if let Geometry::Mesh(m) = &*inst.shape {
                        m.blas();
                    }
                }
                Geometry::Mesh(m) if b.is_none() => {
                    m.blas();
                }
                _ => {}
            }
            match (&o.geometry, b) {
                (Geometry::Plane(p), _) => index.planes.push((*p, i)),
                (Geometry::Mesh(m), Some(_)) => {
                    parts.push((m.triangles().clone(), first, i));
                    keys = m.triangles().triangle_count().max(1) as u64;
                }
                (g, Some(b)) if !linear => {
                    boxes.push(*b);
                    prims.push(match g {
                        Geometry::Sphere(s) => BvhPrim::Sphere(*s, i),
                        _ => BvhPrim::Other(i),
                    });
                }
                (Geometry::Sphere(s), _) => index.spheres.push((*s, i)),
                _ => index.others.push(i),
            }
            index.keys.push(first);
            key += keys;
        }
        if linear {
            index.keys.clear();
        } else {
            index.keys.shrink_to_fit();
            let meshes: Vec<MeshPart> = parts
                .iter()
                .map(|(m, key, _)| MeshPart { mesh: m, key: *key })
                .collect();
            let (accel, order) = MeshAccel::build_scene(&meshes, &boxes);
            index.accel = accel;
            index.bvh_prims = order.iter().map(|&k| prims[k as usize]).collect();
            index
                .bvh_prims
                .extend(parts.iter().map(|&(_, _, i)| BvhPrim::Mesh(i)));
            index.bvh_prims.shrink_to_fit();
        }
        index
    }

    /// Heap bytes of the index (the arrays and the accelerator; not the objects).
    fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        self.spheres.capacity() * size_of::<(Sphere, u32)>()
            + self.planes.capacity() * size_of::<(Plane, u32)>()
            + self.others.capacity() * size_of::<u32>()
            + self.accel.memory_bytes()
            + self.bvh_prims.capacity() * size_of::<BvhPrim>()
            + self.keys.capacity() * size_of::<u32>()
    }

    /// The object of key `key`, and the part: a mesh's triangle from the key, another
    /// object's from `part`.
    #[inline]
    fn object_of(&self, key: u32, part: u32, custom: bool) -> (u32, u32) {
        let i = self.keys.partition_point(|&k| k <= key).saturating_sub(1);
        if custom {
            (i as u32, part)
        } else {
            (i as u32, key - self.keys[i])
        }
    }

    /// The key of object `i` (for a hit found before the accelerator: a plane's).
    #[inline]
    fn key_of(&self, i: u32) -> u32 {
        self.keys.get(i as usize).copied().unwrap_or(u32::MAX)
    }
}

/// The world's custom primitives as the accelerator tests them: `k` is
/// `bvh_prims[k]`, tested with the world's `epsilon` as `t_min`.
struct WorldCustoms<'a> {
    world: &'a World,
}

impl Customs for WorldCustoms<'_> {
    #[inline]
    fn count(&self) -> u32 {
        self.world.index.accel.customs() as u32
    }

    #[inline(always)]
    fn nearest(&self, k: u32, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, u32, u32)> {
        let ix = &self.world.index;
        match ix.bvh_prims.get(k as usize)? {
            BvhPrim::Sphere(s, i) => Some((s.hit_t(ray, t_min, t_max)?, ix.key_of(*i), 0)),
            BvhPrim::Other(i) => {
                let g = &self.world.objects[*i as usize].geometry;
                let (t, part) = g.hit_part(ray, t_min, t_max)?;
                Some((t, ix.key_of(*i), part))
            }
            BvhPrim::Mesh(_) => None,
        }
    }

    #[inline(always)]
    fn occludes(&self, k: u32, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let ix = &self.world.index;
        match ix.bvh_prims.get(k as usize) {
            Some(BvhPrim::Sphere(s, _)) => s.occludes(ray, t_min, t_max),
            Some(BvhPrim::Other(i)) => {
                let g = &self.world.objects[*i as usize].geometry;
                g.occludes(ray, t_min, t_max)
            }
            _ => false,
        }
    }
}

/// A nearest hit without its surface data, as [`World::nearest_t`] finds it: its `t`,
/// the object's index and the part of the object hit ([`World::hit_at`] takes them).
pub type NearestHit = (f64, usize, Part);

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
    pub fn get(&self, k: usize) -> Option<NearestHit> {
        (self.object[k] != u32::MAX).then(|| {
            let part = Part::of(self.part[k]);
            (self.t[k], self.object[k] as usize, part)
        })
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
    out: &'a mut [Option<NearestHit>],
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
    part: Part,
}

impl Best {
    /// Takes the hit at `t` of `object` if it is nearer, or as near and earlier in the
    /// scene (an exact tie goes to the first object, whichever structure found it).
    #[inline(always)]
    fn offer(&mut self, t: f64, object: u32, part: u32) -> bool {
        if t < self.t || (t == self.t && object < self.object) {
            *self = Best {
                t,
                object,
                part: Part::of(part),
            };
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
        self.update_lights();
    }

    /// Rebuilds what is derived from [`World::lights`] (the light sampler); call it after
    /// changing the lights of a world whose objects are set.
    pub fn update_lights(&mut self) {
        self.light_sampler = PowerLightSampler::new(&self.lights, self.bounding_radius());
        let mut map = vec![u32::MAX; self.objects.len()];
        for (i, light) in self.lights.iter().enumerate() {
            let object = match light {
                Light::Shape(l) => Some(l.object),
                // An area light's visible surface is the emissive object of its shape
                // that the loader adds with it.
                Light::Area(a) => self.objects.iter().position(|o| {
                    matches!(self.materials.get(o.material), Some(Material::Emissive(_)))
                        && match (&o.geometry, &a.shape) {
                            (Geometry::Rectangle(g), Emitter::Rectangle(e)) => **g == *e,
                            (Geometry::Disk(g), Emitter::Disk(e)) => **g == *e,
                            (Geometry::Sphere(g), Emitter::Sphere(e)) => g == e,
                            _ => false,
                        }
                }),
                _ => None,
            };
            if let Some(slot) = object.and_then(|o| map.get_mut(o)) {
                if *slot == u32::MAX {
                    *slot = i as u32;
                }
            }
        }
        self.object_lights = map;
    }

    /// The radius of a sphere about the bounded objects' box centre that holds them
    /// (pbrt-v4's scene bounding sphere), 1 for a world of unbounded objects only.
    pub fn bounding_radius(&self) -> f64 {
        let bounds = self
            .objects
            .iter()
            .filter_map(|o| o.geometry.bounds())
            .reduce(|a, b| a.union(&b));
        match bounds {
            Some(b) => {
                let r = 0.5 * b.diagonal().length();
                if r.is_finite() && r > 0.0 {
                    r
                } else {
                    1.0
                }
            }
            None => 1.0,
        }
    }

    /// The power-proportional light sampler over [`World::lights`].
    #[inline]
    pub fn light_sampler(&self) -> &PowerLightSampler {
        &self.light_sampler
    }

    /// The radiance the surface of `hit` emits towards the unit direction `wo`
    /// (pointing away from it): an `emissive` material's, plus the object's `emission`
    /// on its front side (where the outward geometric normal points).
    #[inline]
    pub fn emitted(&self, hit: &Hit, wo: Vec3) -> Color {
        let material = match &self.materials[hit.material] {
            Material::Emissive(m) => m.emitted(hit, wo),
            _ => Color::BLACK,
        };
        material + self.object_emission(hit, wo)
    }

    /// The radiance of the `emission` of the object of `hit` towards `wo`: its
    /// radiance on the front side, black behind and for objects without `emission`.
    #[inline]
    pub fn object_emission(&self, hit: &Hit, wo: Vec3) -> Color {
        match self.light_of_object(hit.object).map(|i| &self.lights[i]) {
            Some(Light::Shape(l)) if hit.geometric_normal().dot(wo) > 0.0 => l.radiance,
            _ => Color::BLACK,
        }
    }

    /// Whether object `object` has `emission`.
    #[inline]
    pub fn has_emission(&self, object: usize) -> bool {
        matches!(
            self.light_of_object(object).map(|i| &self.lights[i]),
            Some(Light::Shape(_))
        )
    }

    /// Whether any object has `emission` (the packet paths, which shade materials
    /// only, then do not apply).
    #[inline]
    pub fn has_object_emission(&self) -> bool {
        self.lights.iter().any(|l| matches!(l, Light::Shape(_)))
    }

    /// The index in [`World::lights`] of the light whose surface is object `object`,
    /// if it is one (an emitting object's, or the area light's whose emissive object of
    /// the same shape the loader added): for multiple importance sampling of a
    /// BSDF-sampled ray that hits an emitter. Looked up in the map
    /// [`World::update_lights`] builds.
    pub fn light_of_object(&self, object: usize) -> Option<usize> {
        match self.object_lights.get(object) {
            Some(&i) if i != u32::MAX => Some(i as usize),
            _ => None,
        }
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
    pub fn nearest_t(&self, ray: &Ray, t_max: f64) -> Option<NearestHit> {
        let eps = self.epsilon;
        let ix = &self.index;
        let mut best = Best {
            t: t_max,
            object: u32::MAX,
            part: Part::of(0),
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
                    part: Part::of(0),
                };
                match scalar {
                    Some(scalar) => self.nearest_rest(&scalar[k], &mut best),
                    None => self.nearest_rest(&rays.get(k), &mut best),
                }
                (out.t[k], out.object[k], out.part[k]) = (best.t, best.object, best.part.index);
            }
        }
        out
    }

    /// The rest of [`World::nearest_t`]: the other shapes, and the accelerator.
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
        let cust = WorldCustoms { world: self };
        let key = if best.object == u32::MAX {
            u32::MAX
        } else {
            ix.key_of(best.object)
        };
        if let Some(hit) = ix.accel.nearest_with(&cust, ray, eps, best.t, key) {
            self.take_accel_hit(hit, best);
        }
    }

    /// An accelerator hit `(t, key, b)` (nearer than `best`, or as near with a smaller
    /// key) as the nearest hit: a triangle's keeps its barycentrics, so that its
    /// surface is built from them ([`crate::geometry::Mesh::surface_on`]).
    #[inline]
    fn take_accel_hit(&self, (t, key, b): (f64, u32, [f64; 3]), best: &mut Best) {
        let custom = b[1] == CUSTOM_HIT;
        let (object, index) = self.index.object_of(key, b[0] as u32, custom);
        let part = Part {
            index,
            barycentrics: (!custom).then_some(b),
        };
        *best = Best { t, object, part };
    }

    /// [`World::nearest_t`] of each ray, bit for bit, into `out` (one per ray): the
    /// batch entry of the renderer's camera rays (`integrator::Primaries`), which
    /// shades them afterwards in order. The accelerator's part goes in packets of eight
    /// coherent rays where they are ([`MeshAccel::nearest_many_with`]), planes and the
    /// shapes tested one by one first, ray by ray; a world of spheres and planes only
    /// (no accelerator) is searched in packets of the widest lanes the CPU has
    /// ([`World::nearest_lanes`]). `nearest_many_gets_what_each_ray_gets_alone`
    /// (`tests/properties.rs`) and `tests/scene_accel.rs` check it against
    /// [`World::nearest_t`].
    ///
    /// # Panics
    /// If `out` is not as long as `rays`.
    pub fn nearest_many(&self, rays: &[Ray], t_max: f64, out: &mut [Option<NearestHit>]) {
        assert_eq!(rays.len(), out.len(), "one result per ray");
        let ix = &self.index;
        if ix.bvh_prims.is_empty() {
            // Lanes where spheres and planes are all there is; with other shapes, whose
            // search is ray by ray, packing the rays cost more than the lanes saved.
            if rays.len() < 2 || !self.only_spheres_and_planes() {
                for (o, r) in out.iter_mut().zip(rays) {
                    *o = self.nearest_t(r, t_max);
                }
                return;
            }
            dispatch(NearestMany {
                world: self,
                rays,
                t_max,
                out,
            });
            return;
        }
        // The passes before the accelerator's, in `nearest_t`'s order (its spheres are
        // all in the accelerator).
        debug_assert!(ix.spheres.is_empty());
        let eps = self.epsilon;
        let cust = WorldCustoms { world: self };
        let mut best = [Best {
            t: t_max,
            object: u32::MAX,
            part: Part::of(0),
        }; BATCH];
        let mut init = [(0.0, 0u32); BATCH];
        let mut hits = [None; BATCH];
        for (rays, out) in rays.chunks(BATCH).zip(out.chunks_mut(BATCH)) {
            let n = rays.len();
            for (k, ray) in rays.iter().enumerate() {
                let b = &mut best[k];
                *b = Best {
                    t: t_max,
                    object: u32::MAX,
                    part: Part::of(0),
                };
                for (p, i) in &ix.planes {
                    if let Some(t) = p.hit_t(ray, eps, b.t) {
                        b.offer(t, *i, 0);
                    }
                }
                for &i in &ix.others {
                    let g = &self.objects[i as usize].geometry;
                    if let Some((t, part)) = g.hit_part(ray, eps, b.t) {
                        b.offer(t, i, part);
                    }
                }
                let key = if b.object == u32::MAX {
                    u32::MAX
                } else {
                    ix.key_of(b.object)
                };
                init[k] = (b.t, key);
            }
            ix.accel
                .nearest_many_with(&cust, rays, eps, &init[..n], &mut hits[..n]);
            for k in 0..n {
                if let Some(h) = hits[k] {
                    self.take_accel_hit(h, &mut best[k]);
                }
                let b = best[k];
                out[k] = (b.object != u32::MAX).then_some((b.t, b.object as usize, b.part));
            }
        }
    }

    /// [`World::occluded`] of each ray `rays[k]` with its own `t_max[k]`, into
    /// `out[k]`, with the same answers: planes and the shapes tested one by one first,
    /// ray by ray, then the rays they do not block through the accelerator in packets
    /// of eight coherent ones ([`MeshAccel::any_many_with`]; shadow rays from a tile's
    /// hit points towards one light are).
    ///
    /// # Panics
    /// If the three slices' lengths differ.
    pub fn occluded_many(&self, rays: &[Ray], t_max: &[f64], out: &mut [bool]) {
        assert!(rays.len() == t_max.len() && rays.len() == out.len());
        if self.index.bvh_prims.is_empty() {
            for ((o, r), &t) in out.iter_mut().zip(rays).zip(t_max) {
                *o = self.occluded(r, t);
            }
            return;
        }
        for ((rays, t_max), out) in rays
            .chunks(BATCH)
            .zip(t_max.chunks(BATCH))
            .zip(out.chunks_mut(BATCH))
        {
            self.occluded_batch(rays, t_max, None, out);
        }
    }

    /// [`World::occluded_except`] of each of at most [`BATCH`] rays with its own
    /// `t_max[k]` and object to skip (`skip[k]`, none when `skip` is `None`), into
    /// `out[k]`, for a world with an accelerator: the planes (but the one skipped) and
    /// the shapes tested one by one first, ray by ray, then the rays they leave open
    /// through the accelerator together. (The accelerator holds every sphere, so the
    /// sphere loop of `occluded_except` has nothing to test here.)
    fn occluded_batch(&self, rays: &[Ray], t_max: &[f64], skip: Option<&[u32]>, out: &mut [bool]) {
        let ix = &self.index;
        debug_assert!(ix.spheres.is_empty() && rays.len() <= BATCH);
        let eps = self.epsilon;
        // On the stack: no allocation per call.
        let mut open = [Ray::new(Vec3::ZERO, Vec3::Z); BATCH];
        let mut open_t = [0.0; BATCH];
        let mut at = [0usize; BATCH];
        let mut hit = [false; BATCH];
        let mut n = 0;
        for (k, (r, &t)) in rays.iter().zip(t_max).enumerate() {
            let skip = skip.map_or(u32::MAX, |s| s[k]);
            let lane = RayLanes::from(r);
            let blocked = ix
                .planes
                .iter()
                .any(|(p, i)| *i != skip && p.lanes::<f64>().hit(&lane, eps, t).0)
                || ix
                    .others
                    .iter()
                    .any(|&i| self.objects[i as usize].geometry.occludes(r, eps, t));
            out[k] = blocked;
            if !blocked {
                (open[n], open_t[n], at[n]) = (*r, t, k);
                n += 1;
            }
        }
        let cust = WorldCustoms { world: self };
        ix.accel
            .any_many_with(&cust, &open[..n], eps, &open_t[..n], &mut hit[..n]);
        for (&k, &h) in at[..n].iter().zip(&hit[..n]) {
            out[k] = h;
        }
    }

    /// Heap bytes of the index over the objects: the arrays of the shapes tested one
    /// by one and the scene's accelerator (not the objects themselves, nor their
    /// meshes: [`crate::geometry::Mesh::memory_bytes`]).
    pub fn index_memory_bytes(&self) -> usize {
        self.index.memory_bytes()
    }

    /// The full hit record of object `object` at parameter `t` of `ray`, on the part
    /// (triangle) [`World::nearest_t`] reported. The surface's (u, v) are computed only
    /// when the object's material reads them ([`Material::uses_uv`]). Inlined, so that
    /// the surface is built in place rather than copied into the `Hit`.
    #[inline(always)]
    pub fn hit_at(&self, ray: &Ray, t: f64, object: usize, part: Part) -> Hit {
        let uv = self
            .materials
            .get(self.objects[object].material)
            .is_none_or(Material::uses_uv);
        self.hit_at_uv(ray, t, object, part, uv)
    }

    /// [`World::hit_at`] with the surface's (u, v) always computed, whatever the
    /// material reads: for the `uv` AOV.
    pub fn hit_at_with_uv(&self, ray: &Ray, t: f64, object: usize, part: Part) -> Hit {
        self.hit_at_uv(ray, t, object, part, true)
    }

    /// [`World::hit_at`], computing (u, v) where the shape skips them otherwise only
    /// when `uv` is set.
    #[inline(always)]
    fn hit_at_uv(&self, ray: &Ray, t: f64, object: usize, part: Part, uv: bool) -> Hit {
        let o = &self.objects[object];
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
                && ix
                    .accel
                    .any_with(&WorldCustoms { world: self }, ray, eps, t_max))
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
        let (ray, t_max, skip) = self.shadow_ray(surface, object, wi, t_max);
        !self.occluded_except(ray, t_max, skip)
    }

    /// The shadow ray of [`World::visible`]: the ray, its segment's end, and the object
    /// it does not test (`u32::MAX` for none).
    #[inline(always)]
    pub(crate) fn shadow_ray(
        &self,
        surface: &SurfacePoint,
        object: usize,
        wi: Vec3,
        t_max: f64,
    ) -> (Ray, f64, u32) {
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
        (Ray::new(origin, wi), t_max, skip)
    }

    /// [`World::visible`] for the shadow rays from `surface` (on object `object`)
    /// towards each `wi[k]` at distance `t_max[k]`, into `visible[k]`: the batch entry
    /// of shadow rays (a shading point's samples of one area light), with the same
    /// answers: the accelerator's part in packets of eight coherent rays
    /// ([`MeshAccel::any_many_with`]). Counts one shadow ray each.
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
        let (t_max, visible) = (&t_max[..n], &mut visible[..n]);
        let ix = &self.index;
        if n < 2 || ix.bvh_prims.is_empty() {
            for ((&wi, &t_max), visible) in wi.iter().zip(t_max).zip(visible) {
                *visible = self.visible(surface, object, wi, t_max, stats);
            }
            return;
        }
        let mut rays = [Ray::new(Vec3::ZERO, Vec3::Z); BATCH];
        let mut ends = [0.0; BATCH];
        let mut skips = [u32::MAX; BATCH];
        let mut blocked = [false; BATCH];
        for ((wi, t_max), visible) in wi
            .chunks(BATCH)
            .zip(t_max.chunks(BATCH))
            .zip(visible.chunks_mut(BATCH))
        {
            let m = wi.len();
            for (k, (&wi, &t_max)) in wi.iter().zip(t_max).enumerate() {
                stats.count(RayKind::Shadow);
                (rays[k], ends[k], skips[k]) = self.shadow_ray(surface, object, wi, t_max);
            }
            self.occluded_batch(&rays[..m], &ends[..m], Some(&skips[..m]), &mut blocked[..m]);
            for (v, b) in visible.iter_mut().zip(&blocked[..m]) {
                *v = !b;
            }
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
            Some((1.0, 0, Part::of(0)))
        );
        assert_eq!(
            world_of(vec![b, a.clone()]).nearest_t(&ray, f64::INFINITY),
            Some((1.0, 0, Part::of(0)))
        );
        // The second pass still finds a nearer shape behind a farther first-pass one.
        let far = Geometry::Plane(Plane::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z).unwrap());
        assert_eq!(
            world_of(vec![far, a]).nearest_t(&ray, f64::INFINITY),
            Some((1.0, 1, Part::of(0)))
        );
    }

    #[test]
    fn empty_world_misses() {
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        assert!(world_of(vec![]).nearest_hit(&ray, f64::INFINITY).is_none());
        assert!(!world_of(vec![]).occluded(&ray, f64::INFINITY));
    }

    /// A world of eight small meshes (at most [`LINEAR_MAX`] objects, but meshes)
    /// traces each ray through one accelerator with one setup, whatever the number of
    /// meshes: it holds all their triangles, and no mesh built a hierarchy of its own.
    #[test]
    fn many_meshes_cost_one_ray_setup() {
        use crate::accel::SETUPS;
        use crate::geometry::Mesh;
        use crate::mesh::icosphere::icosphere;
        use crate::mesh::TriangleMesh;
        use std::sync::Arc;
        let ball = icosphere(1).unwrap();
        let meshes: Vec<Arc<Mesh>> = (0..8)
            .map(|k| {
                let p = ball.positions().iter();
                let p = p.map(|p| [p[0] + 3.0 * k as f32, p[1], p[2]]).collect();
                let m = TriangleMesh::new(p, None, None, ball.indices().to_vec());
                Arc::new(Mesh::new(Arc::new(m.unwrap().0), false))
            })
            .collect();
        let w = world_of(meshes.iter().map(|m| Geometry::Mesh(m.clone())).collect());
        assert_eq!(w.index.accel.len(), 8 * ball.triangle_count());
        assert!(w.index.spheres.is_empty() && w.index.others.is_empty());
        assert!(meshes.iter().all(|m| !m.has_blas()));
        // Along the row of balls: through all eight.
        let ray = Ray::new(Vec3::new(-5.0, 0.01, 0.02), Vec3::X);
        let before = SETUPS.get();
        let hit = w.nearest_t(&ray, f64::INFINITY).unwrap();
        assert_eq!(SETUPS.get() - before, 1);
        assert_eq!(hit.1, 0);
        assert!(w.occluded(&ray, f64::INFINITY));
        assert_eq!(SETUPS.get() - before, 2);
        // Backwards: the last ball first.
        let back = Ray::new(Vec3::new(30.0, 0.01, 0.02), -Vec3::X);
        assert_eq!(w.nearest_t(&back, f64::INFINITY).unwrap().1, 7);
    }
}
