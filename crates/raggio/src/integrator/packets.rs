//! Camera rays in packets: the integrator's fast path for the worlds whose camera rays
//! it can trace and shade in SIMD lanes with the result of tracing them one by one.

use super::lit_packets::LitPackets;
use super::Integrator;
use crate::color::Color;
use crate::math::lanes::Lanes;
use crate::ray::{RayLanes, RayStats};
use crate::world::World;

/// The packet paths, for the worlds they know, with the general path's colours and ray
/// counts, bit for bit.
// One per tile, on the stack: the variants' sizes cost nothing there (a box would be an
// allocation per tile).
#[allow(clippy::large_enum_variant)]
pub(super) enum Packets {
    /// Every object unlit: a colour by object.
    Flat(FlatColors),
    /// Matte spheres and planes under point and directional lights (`lit_packets.rs`).
    Lit(LitPackets),
}

impl Packets {
    /// The packet path for `integrator` in `world`, if it has one: only when the
    /// integrator says that it shades camera rays as the packets do
    /// ([`Integrator::shades_first_hits_directly`]); then the flat path first (it does
    /// less).
    pub(super) fn new(world: &World, integrator: Integrator) -> Option<Packets> {
        // The packets shade materials only, not an object's `emission`.
        if !integrator.shades_first_hits_directly() || world.has_object_emission() {
            return None;
        }
        FlatColors::new(world)
            .map(Packets::Flat)
            .or_else(|| LitPackets::new(world).map(Packets::Lit))
    }

    /// Whether this is the lit path (for the tests).
    #[cfg(test)]
    pub(super) fn is_lit(&self) -> bool {
        matches!(self, Packets::Lit(_))
    }

    /// The radiance along the [`Lanes::N`] camera rays of `rays`, into `out[..N]`, with
    /// their rays counted in `stats`; `false`, with nothing counted, when the general
    /// path must trace them.
    #[inline(always)]
    pub(super) fn shade<V: Lanes>(
        &self,
        world: &World,
        rays: &RayLanes<V>,
        stats: &mut RayStats,
        out: &mut [Color],
    ) -> bool {
        match self {
            Packets::Flat(colors) => {
                let hits = world.nearest_lanes(rays, f64::INFINITY);
                stats.primary += V::N as u64;
                for (out, &object) in out[..V::N].iter_mut().zip(&hits.object) {
                    *out = colors.get(object);
                }
                true
            }
            Packets::Lit(lit) => lit.shade(world, rays, stats, out),
        }
    }
}

/// The colour of every object of a world whose materials are all unlit
/// ([`crate::material::Material::unlit`]), and of a miss: what
/// [`super::Tracer::trace_primary`] returns for a camera ray, found without its per-ray
/// dispatch on the material. Kept on the stack (no allocation per tile) for worlds of up
/// to [`FlatColors::MAX`] objects; larger ones spend their time in the nearest-hit
/// search anyway.
pub(super) struct FlatColors {
    /// Entry `i` is object `i`'s colour; entry `len` the background.
    colors: [Color; FlatColors::MAX + 1],
    /// The number of objects.
    len: usize,
}

impl FlatColors {
    /// The most objects the flat path takes.
    const MAX: usize = 16;

    /// The colours of `world`'s objects, or `None` when any of them is shaded (or the
    /// world has an environment, whose colour depends on the ray, or too many objects).
    fn new(world: &World) -> Option<FlatColors> {
        let objects = world.objects();
        if objects.len() > FlatColors::MAX || world.environment.is_some() {
            return None;
        }
        let mut colors = [world.background; FlatColors::MAX + 1];
        for (slot, o) in colors.iter_mut().zip(objects) {
            *slot = world.materials.get(o.material)?.unlit()?;
        }
        colors[objects.len()] = world.background;
        Some(FlatColors {
            colors,
            len: objects.len(),
        })
    }

    /// The colour of a camera ray that hit `object` (`u32::MAX`: nothing).
    #[inline(always)]
    fn get(&self, object: u32) -> Color {
        self.colors[(object as usize).min(self.len)]
    }
}
