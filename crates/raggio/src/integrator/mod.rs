//! Integrators ("tracers" in RTFGU ch. 3, 14, 18, 24): how the radiance along a ray is
//! computed from the world. The integrator is chosen per scene (`[integrator]`).
//!
//! A [`Tracer`] carries what one camera sample's computation needs: the world, the
//! chosen integrator, the recursion depth, a random stream and the ray counters.
//! Materials receive it in [`crate::material::Shade::shade`] and use it to cast shadow
//! and secondary rays.

use crate::color::Color;
use crate::hit::{Hit, SurfacePoint};
use crate::light::{Illuminate, Light};
use crate::material::Shade;
use crate::math::{Onb, Vec3};
use crate::ray::{Ray, RayKind, RayStats};
use crate::sampling::mapping::hemisphere_cosine_power;
use crate::sampling::strata::Strata;
use crate::sampling::Pcg32;
use crate::world::{offset_ray_origin, NearestHit, World};

mod direct;
mod lit_packets;
mod packets;
mod path;
mod primaries;

pub use primaries::Primaries;

/// The integrators raggio knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Ray casting (RTFGU ch. 3, 14): direct lighting at the first hit, no secondary rays.
    /// Emissive surfaces show their radiance; an area light lights the scene from one
    /// fixed point, its centre (hard shadows, no noise); environment and ambient
    /// occlusion are sampled.
    RayCast,
    /// Whitted ray tracing (RTFGU ch. 24): mirror reflection and refraction recursively,
    /// up to `max_depth` bounces; lights as in [`Integrator::RayCast`].
    Whitted {
        /// The most secondary bounces along one path.
        max_depth: u32,
    },
    /// Area lighting (RTFGU ch. 18): like Whitted, but area lights are sampled over
    /// their surface, `samples` shadow rays per shading point, for soft shadows.
    AreaLighting {
        /// The most secondary bounces along one path.
        max_depth: u32,
    },
    /// Path tracing (pbrt-v4 §13.4, `PathIntegrator`; Mitsuba 3's `path`): next-event
    /// estimation and BSDF sampling at every vertex, combined by the power heuristic,
    /// and Russian roulette (`integrator/path.rs`). Works with BSDFs and the lights'
    /// pdfs only: ambient light and ambient occlusion are not light here.
    Path {
        /// The most bounces along a path: 1 is direct lighting (pbrt-v4's `maxdepth`;
        /// Mitsuba's `max_depth` is this + 1).
        max_depth: u32,
        /// The bounce after which Russian roulette may end a path (Mitsuba's
        /// `rr_depth`).
        rr_depth: u32,
    },
    /// Direct lighting by multiple importance sampling (Mitsuba 3's `direct`,
    /// `integrator/direct.rs`).
    Direct {
        /// Light samples per shading point.
        emitter_samples: u32,
        /// BSDF samples per shading point.
        bsdf_samples: u32,
    },
}

impl Integrator {
    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::RayCast => "raycast",
            Integrator::Whitted { .. } => "whitted",
            Integrator::AreaLighting { .. } => "area_lighting",
            Integrator::Path { .. } => "path",
            Integrator::Direct { .. } => "direct",
        }
    }

    /// Whether this integrator's radiance along a camera ray is the unlit colour of the
    /// surface it hits, or the ambient term plus the direct lighting of point and
    /// directional lights there for a matte one, as [`crate::material::Matte::shade`]
    /// computes it: then [`Primaries`] may trace camera rays as packets in SIMD lanes,
    /// which compute just that (`integrator/packets.rs`), on the worlds they know.
    ///
    /// Every integrator must answer here, so that none is silently replaced by direct
    /// lighting: one that does something else at a matte surface (a path tracer, an
    /// integrator that shows normals) answers `false`. The test
    /// `every_integrator_gets_its_own_image_through_the_batch` (in `render.rs`) renders
    /// each integrator through the batch and ray by ray and compares the bits.
    pub fn shades_first_hits_directly(self) -> bool {
        match self {
            // Matte shading at the first hit is direct lighting, and a matte or flat
            // surface casts no secondary rays; area lights and environments, where these
            // differ, are not on the packets' worlds.
            Integrator::RayCast | Integrator::Whitted { .. } | Integrator::AreaLighting { .. } => {
                true
            }
            // Multiple importance sampling and indirect light: never the packets.
            Integrator::Path { .. } | Integrator::Direct { .. } => false,
        }
    }

    /// The most secondary bounces this integrator follows (0 for ray casting, 1 for
    /// direct lighting, whose BSDF samples are one bounce).
    pub fn max_depth(self) -> u32 {
        match self {
            Integrator::RayCast => 0,
            Integrator::Whitted { max_depth }
            | Integrator::AreaLighting { max_depth }
            | Integrator::Path { max_depth, .. } => max_depth,
            Integrator::Direct { .. } => 1,
        }
    }
}

/// The most secondary rays one camera sample may cast. Glass branches into a reflected
/// and a refracted ray at every bounce, so the tree of a sample can hold `2^max_depth`
/// rays: at the largest `max_depth` that would never end. The tree is walked depth
/// first, and once the budget is spent every further branch is black, so the image stays
/// deterministic; any tree of `max_depth` ≤ 15 fits whole.
pub const MAX_SECONDARY_RAYS: u32 = 1 << 16;

/// The state of one camera sample's radiance computation.
pub struct Tracer<'a> {
    /// What is rendered.
    pub world: &'a World,
    /// How.
    pub integrator: Integrator,
    /// Bounces taken so far: 0 for the primary ray.
    pub depth: u32,
    /// Secondary rays this camera sample may still cast ([`MAX_SECONDARY_RAYS`]).
    secondary_left: u32,
    /// The random stream of this pixel (deterministic: seeded from the pixel index).
    pub rng: &'a mut Pcg32,
    /// Rays cast, by kind.
    pub stats: &'a mut RayStats,
    /// The stratification of the pixel's samples over the path's dimensions
    /// ([`Tracer::stratified`]); none by default.
    strata: Strata,
    /// The index of the next camera sample of the pixel.
    next_sample: u32,
}

impl<'a> Tracer<'a> {
    /// The tracer of one camera sample (depth 0) in `world`, drawing from `rng` and
    /// counting its rays in `stats`.
    pub fn new(
        world: &'a World,
        integrator: Integrator,
        rng: &'a mut Pcg32,
        stats: &'a mut RayStats,
    ) -> Tracer<'a> {
        Tracer {
            world,
            integrator,
            depth: 0,
            secondary_left: MAX_SECONDARY_RAYS,
            rng,
            stats,
            strata: Strata::default(),
            next_sample: 0,
        }
    }

    /// This tracer for the `count` samples of one pixel, traced in order, with the
    /// numbers of the `path` and `direct` integrators stratified over them
    /// ([`Strata`], as Mitsuba 3's `stratified` sampler): their estimates are the same
    /// in expectation and less noisy. The book's integrators draw plain uniform numbers
    /// as before, so their images do not change.
    pub fn stratified(mut self, count: usize) -> Tracer<'a> {
        if matches!(
            self.integrator,
            Integrator::Path { .. } | Integrator::Direct { .. }
        ) {
            self.strata = Strata::new(u32::try_from(count).unwrap_or(u32::MAX), self.rng);
        }
        self
    }

    /// A uniform number in `[0, 1)` for the path's next dimension (stratified over the
    /// pixel's samples under [`Tracer::stratified`]); one number of the stream either way.
    #[inline]
    pub fn sample_1d(&mut self) -> f64 {
        let j = self.rng.next_f64();
        self.strata.sample_1d(j)
    }

    /// A uniform point of `[0, 1)²` for the path's next dimension, as
    /// [`Tracer::sample_1d`]; two numbers of the stream.
    #[inline]
    pub fn sample_2d(&mut self) -> [f64; 2] {
        let j = self.next_2d();
        self.strata.sample_2d(j)
    }

    /// Moves the stratified draws to dimension `dim` (a path vertex's first).
    #[inline]
    pub fn set_dimension(&mut self, dim: u32) {
        self.strata.set_dimension(dim);
    }

    /// The radiance arriving along a camera ray.
    #[inline]
    pub fn trace_primary(&mut self, ray: &Ray) -> Color {
        let nearest = self.world.nearest_t(ray, f64::INFINITY);
        self.trace_primary_hit(ray, nearest)
    }

    /// [`Tracer::trace_primary`] for a camera ray whose nearest hit (`World::nearest_t`'s
    /// answer) was found already, in a batch ([`Primaries`]): the same colour, and the
    /// same random numbers drawn.
    #[inline]
    pub fn trace_primary_hit(&mut self, ray: &Ray, nearest: Option<NearestHit>) -> Color {
        self.strata.start(self.next_sample);
        self.next_sample = self.next_sample.wrapping_add(1);
        self.depth = 0;
        self.secondary_left = MAX_SECONDARY_RAYS;
        self.stats.count(RayKind::Primary);
        match self.integrator {
            Integrator::Path {
                max_depth,
                rr_depth,
            } => path::radiance(self, ray, nearest, max_depth, rr_depth),
            Integrator::Direct {
                emitter_samples,
                bsdf_samples,
            } => direct::radiance(self, ray, nearest, emitter_samples, bsdf_samples),
            _ => self.shade_nearest(ray, nearest).0,
        }
    }

    /// The radiance arriving along a reflected or refracted ray, one bounce deeper, or
    /// black beyond the integrator's maximum depth or the sample's
    /// [`MAX_SECONDARY_RAYS`].
    pub fn trace_secondary(&mut self, ray: &Ray) -> Color {
        if self.depth >= self.integrator.max_depth() || self.secondary_left == 0 {
            return Color::BLACK;
        }
        self.secondary_left -= 1;
        self.stats.count(RayKind::Secondary);
        self.depth += 1;
        let c = self.radiance(ray);
        self.depth -= 1;
        c
    }

    /// As [`Tracer::trace_secondary`], with the distance along `ray` to the surface it
    /// hit (infinite when it hits nothing or is not traced): the path length through a
    /// medium for Beer–Lambert attenuation (RTFGU §28.6). `ray.direction` must be unit.
    pub fn trace_secondary_with_distance(&mut self, ray: &Ray) -> (Color, f64) {
        if self.depth >= self.integrator.max_depth() || self.secondary_left == 0 {
            return (Color::BLACK, f64::INFINITY);
        }
        self.secondary_left -= 1;
        self.stats.count(RayKind::Secondary);
        self.depth += 1;
        let c = self.radiance_and_distance(ray);
        self.depth -= 1;
        c
    }

    /// Whether a light in unit direction `wi`, at distance `distance` (infinite for a
    /// directional light), is visible from the surface of `hit`. Casts one shadow ray.
    #[inline]
    pub fn visible(&mut self, hit: &Hit, wi: Vec3, distance: f64) -> bool {
        self.world
            .visible(&hit.surface, hit.object, wi, distance, self.stats)
    }

    /// [`Tracer::visible`] for the shadow rays towards each `wi[k]` at `distance[k]` from
    /// the surface of `hit`, into `visible[k]`: one batch ([`World::visible_many`]).
    #[inline]
    pub fn visible_many(&mut self, hit: &Hit, wi: &[Vec3], distance: &[f64], visible: &mut [bool]) {
        self.world
            .visible_many(&hit.surface, hit.object, wi, distance, visible, self.stats);
    }

    /// Shadow samples to take of `light` at one shading point: its `samples`, except
    /// that only [`Integrator::AreaLighting`] samples area lights (the others use one
    /// fixed point of them).
    #[inline]
    pub fn light_samples(&self, light: &Light) -> u32 {
        match (light, self.integrator) {
            (Light::Area(_), Integrator::AreaLighting { .. }) => light.samples(),
            (Light::Area(_), _) => 1,
            _ => light.samples(),
        }
    }

    /// The unit-square sample for one shadow sample of `light`: none is drawn for
    /// delta lights, nor for area lights outside [`Integrator::AreaLighting`], which
    /// get the centre `(½, ½)`.
    #[inline]
    pub fn light_u(&mut self, light: &Light) -> [f64; 2] {
        match (light, self.integrator) {
            (Light::Area(_), Integrator::AreaLighting { .. }) => self.next_2d(),
            (Light::Area(_), _) => [0.5; 2],
            _ if light.is_delta() => [0.5; 2],
            _ => self.next_2d(),
        }
    }

    /// The ambient radiance `La` at `surface` with the viewer-facing normal `n`: the
    /// world's constant ambient, plus, with an ambient occluder, its radiance weighted
    /// by the fraction of cosine-distributed rays that escape (RTFGU §17.4).
    #[inline]
    pub fn ambient(&mut self, surface: &SurfacePoint, n: Vec3) -> Color {
        match &self.world.ambient_occlusion {
            None => self.world.ambient,
            Some(_) => self.occluded_ambient(surface, n),
        }
    }

    /// [`Tracer::ambient`] with an ambient occluder, out of line.
    #[inline(never)]
    fn occluded_ambient(&mut self, surface: &SurfacePoint, n: Vec3) -> Color {
        let world = self.world;
        let Some(ao) = &world.ambient_occlusion else {
            return world.ambient;
        };
        let frame = Onb::from_w(n);
        let mut open = 0;
        for _ in 0..ao.samples {
            let w = frame.to_world(hemisphere_cosine_power(self.next_2d(), 1.0));
            self.stats.count(RayKind::Shadow);
            let ray = Ray::new(offset_ray_origin(surface, w), w);
            if !world.occluded(&ray, ao.distance) {
                open += 1;
            }
        }
        world.ambient + ao.radiance(open)
    }

    /// A uniform sample of the unit square, for lens, light and glossy sampling.
    #[inline]
    pub fn next_2d(&mut self) -> [f64; 2] {
        [self.rng.next_f64(), self.rng.next_f64()]
    }

    #[inline]
    fn radiance(&mut self, ray: &Ray) -> Color {
        self.radiance_and_distance(ray).0
    }

    #[inline(always)]
    fn radiance_and_distance(&mut self, ray: &Ray) -> (Color, f64) {
        let nearest = self.world.nearest_t(ray, f64::INFINITY);
        self.shade_nearest(ray, nearest)
    }

    /// The radiance along `ray` given its nearest hit, and the distance to it.
    #[inline(always)]
    fn shade_nearest(&mut self, ray: &Ray, nearest: Option<NearestHit>) -> (Color, f64) {
        let world = self.world;
        let Some((t, object, part)) = nearest else {
            return (world.miss(ray), f64::INFINITY);
        };
        let material = &world.materials[world.objects()[object].material];
        let emits = world.has_emission(object);
        // An unlit material needs no hit point: the seed computes it only for shading.
        if let Some(color) = material.unlit().filter(|_| !emits) {
            return (color, t);
        }
        let hit = world.hit_at(ray, t, object, part);
        let shaded = material.shade(&hit, ray, self);
        // An object's `emission` is seen on its front side, on top of its material's
        // reflection (an area light's emissive surface shades itself).
        if emits {
            return (shaded + world.object_emission(&hit, -ray.direction), t);
        }
        (shaded, t)
    }
}
