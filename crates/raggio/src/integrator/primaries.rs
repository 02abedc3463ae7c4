//! The integrator's batch entry for camera rays ([`Primaries`]): the renderer hands it
//! a pixel's camera rays, and the integrator decides how they are traced.

use super::packets::Packets;
use super::{Integrator, Tracer};
use crate::camera::{Camera, CameraSample, ViewPlane};
use crate::color::Color;
use crate::math::lanes::Lanes;
use crate::ray::Ray;
use crate::world::{NearestHit, World};

/// How one integrator traces the camera rays of a tile's pixels: as packets in SIMD
/// lanes where it says that they shade as its own per-ray radiance does
/// ([`Integrator::shades_first_hits_directly`]) and the world is one the packets know,
/// else as a batch through [`World::nearest_many`], shaded ray by ray in sample order.
/// Either way each sample gets the radiance [`Tracer::trace_primary`] gives it, bit for
/// bit, with the same random numbers drawn in the same order (no random number is drawn
/// during a nearest-hit search, so searching first and shading in order changes
/// nothing). Built once per tile: it holds the scratch space of its batches.
pub struct Primaries<'a> {
    world: &'a World,
    packets: Option<Packets>,
    scratch: Scratch,
}

/// The general path's batch: the rays that see something, which sample each is, and
/// their nearest hits.
struct Scratch {
    rays: Vec<Ray>,
    slots: Vec<usize>,
    hits: Vec<Option<NearestHit>>,
}

impl<'a> Primaries<'a> {
    /// The camera-ray tracing of `integrator` in `world`, for pixels of up to `spp`
    /// samples (its buffers are allocated once, here, to that size).
    pub fn new(world: &'a World, integrator: Integrator, spp: usize) -> Primaries<'a> {
        Primaries {
            world,
            packets: Packets::new(world, integrator),
            scratch: Scratch::with_capacity(spp),
        }
    }

    /// The general path only, never the packets (for the tests, which compare them).
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn general(world: &'a World, spp: usize) -> Primaries<'a> {
        Primaries {
            world,
            packets: None,
            scratch: Scratch::with_capacity(spp),
        }
    }

    /// Whether camera rays go through packets, and the lit ones (for the tests).
    #[cfg(test)]
    pub(crate) fn packets(&self) -> Option<bool> {
        self.packets.as_ref().map(Packets::is_lit)
    }

    /// The packets' radiance for the camera rays `rays` into `out`, with their rays
    /// counted in `stats`, or `false` where the general path takes them (for the
    /// tests, which compare the two ray by ray).
    #[cfg(test)]
    pub(crate) fn shade_packet<V: Lanes>(
        &self,
        rays: &crate::ray::RayLanes<V>,
        stats: &mut crate::ray::RayStats,
        out: &mut [Color],
    ) -> bool {
        let packets = self.packets.as_ref().expect("packets");
        packets.shade(self.world, rays, stats, out)
    }

    /// The radiance of each camera ray of pixel `(col, row)` at `offsets`, with the lens
    /// at its centre, into `out[k]` for sample `k` (`out` as long as `offsets`), traced
    /// and shaded by `tracer`'s integrator as [`Primaries`] says, in lanes of type `V`
    /// (a packet of [`Lanes::N`] samples at a time; the samples left over go through the
    /// general path). A sample whose camera sees nothing gets the background.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn trace<V: Lanes, C: Camera>(
        &mut self,
        tracer: &mut Tracer,
        camera: &C,
        vp: &ViewPlane,
        col: u32,
        row: u32,
        offsets: &[[f64; 2]],
        out: &mut [Color],
    ) {
        let Primaries {
            world,
            packets,
            scratch,
        } = self;
        let pixel = Pixel {
            camera,
            vp,
            col,
            row,
        };
        let mut done = 0;
        if let Some(packets) = packets {
            // No lane operation in a closure (see `math/lanes.rs`): a loop here.
            while done + V::N <= offsets.len() {
                let chunk = &offsets[done..done + V::N];
                let shaded = match camera.generate_lanes::<V>(vp, col, row, chunk) {
                    Some(rays) => packets.shade(world, &rays, tracer.stats, &mut out[done..]),
                    None => false,
                };
                if !shaded {
                    scratch.trace(world, tracer, &pixel, chunk, &mut out[done..]);
                }
                done += V::N;
            }
        }
        scratch.trace(world, tracer, &pixel, &offsets[done..], &mut out[done..]);
    }
}

/// The pixel whose camera rays are traced.
struct Pixel<'c, C> {
    camera: &'c C,
    vp: &'c ViewPlane,
    col: u32,
    row: u32,
}

impl Scratch {
    /// Room for `n` rays.
    fn with_capacity(n: usize) -> Scratch {
        Scratch {
            rays: Vec::with_capacity(n),
            slots: Vec::with_capacity(n),
            hits: Vec::with_capacity(n),
        }
    }

    /// The general path for the samples at `offsets` of `pixel`, into `out`: the nearest
    /// hits of all the rays first, in one batch, then each shaded in sample order.
    #[inline]
    fn trace<C: Camera>(
        &mut self,
        world: &World,
        tracer: &mut Tracer,
        pixel: &Pixel<C>,
        offsets: &[[f64; 2]],
        out: &mut [Color],
    ) {
        if offsets.is_empty() {
            return;
        }
        let Scratch { rays, slots, hits } = self;
        rays.clear();
        slots.clear();
        for (k, &offset) in offsets.iter().enumerate() {
            let sample = CameraSample {
                col: pixel.col,
                row: pixel.row,
                offset,
                lens: [0.5; 2],
            };
            match pixel.camera.generate_ray(pixel.vp, &sample) {
                Some(ray) => {
                    rays.push(ray);
                    slots.push(k);
                }
                None => out[k] = world.background,
            }
        }
        hits.clear();
        hits.resize(rays.len(), None);
        world.nearest_many(rays, f64::INFINITY, hits);
        for ((ray, &hit), &k) in rays.iter().zip(hits.iter()).zip(slots.iter()) {
            out[k] = tracer.trace_primary_hit(ray, hit);
        }
    }
}
