//! Rendering: tiles, threads, progress and cancellation.
//!
//! The core renders one tile deterministically ([`render_tile`]); who schedules the tiles
//! (this module's thread pool, later a distributed backend) is a separate concern. Each
//! pixel's samples depend only on the seed and the pixel's index, and each pixel sums its
//! samples in a fixed order, so the bytes of the image do not depend on the number of
//! threads or the order in which tiles finish.

use crate::camera::{AnyCamera, Camera, CameraSample};
use crate::color::Color;
use crate::film::{Film, FilmError};
use crate::filter::{Filter, Reconstruct};
use crate::integrator::{Primaries, Tracer};
use crate::math::lanes::{dispatch, run_on, Isa, Lanes, WithLanes};
use crate::ray::RayStats;
use crate::sampling::{Pcg32, Sampler, SamplerKind};
use crate::scene::Scene;
use rayon::prelude::*;
use std::fmt;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The default side of a square tile, in pixels.
pub const DEFAULT_TILE_SIZE: u32 = 32;

/// How a render is carried out (not what is rendered: that is the [`Scene`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderOptions {
    /// Worker threads; 0 means one per available core.
    pub threads: usize,
    /// The seed of every random choice; the same seed gives the same image.
    pub seed: u64,
    /// The side of a square tile in pixels.
    pub tile_size: u32,
}

impl Default for RenderOptions {
    fn default() -> RenderOptions {
        RenderOptions {
            threads: 0,
            seed: 0,
            tile_size: DEFAULT_TILE_SIZE,
        }
    }
}

/// A rectangle of pixels `[x0, x1) × [y0, y1)`, row 0 at the top.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tile {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl Tile {
    /// The number of pixels in the tile.
    pub fn pixel_count(&self) -> usize {
        (self.x1 - self.x0) as usize * (self.y1 - self.y0) as usize
    }
}

/// The tiles covering a `width × height` image, row by row.
pub fn tiles(width: u32, height: u32, size: u32) -> Vec<Tile> {
    let size = size.max(1);
    let mut out = Vec::new();
    for y0 in (0..height).step_by(size as usize) {
        for x0 in (0..width).step_by(size as usize) {
            out.push(Tile {
                x0,
                y0,
                x1: (x0 + size).min(width),
                y1: (y0 + size).min(height),
            });
        }
    }
    out
}

/// How far a render has come, passed to the progress callback after each tile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Tiles finished.
    pub tiles_done: usize,
    /// Tiles in all.
    pub tiles_total: usize,
}

/// What the progress callback asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Go on rendering.
    Continue,
    /// Stop as soon as possible; the render returns [`RenderError::Cancelled`].
    Cancel,
}

/// A finished render.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    /// The image.
    pub film: Film,
    /// The rays cast, by kind.
    pub stats: RayStats,
}

/// Why a render did not finish.
#[derive(Debug)]
pub enum RenderError {
    /// The progress callback asked to stop.
    Cancelled,
    /// The film could not be allocated.
    Film(FilmError),
    /// The worker threads could not be started.
    Threads(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Cancelled => write!(f, "render cancelled"),
            RenderError::Film(e) => e.fmt(f),
            RenderError::Threads(e) => write!(f, "cannot start render threads: {e}"),
        }
    }
}

impl std::error::Error for RenderError {}

/// Renders `tile` of `scene` into `out` (one pixel per entry, row by row) and returns
/// the rays it cast. Deterministic: the result depends only on the scene, the seed and
/// the tile. `samples` is scratch space, reused across tiles so no ray allocates.
pub fn render_tile(
    scene: &Scene,
    seed: u64,
    tile: Tile,
    out: &mut [[f32; 3]],
    samples: &mut Vec<[f64; 2]>,
) -> RayStats {
    // Dispatch on the camera once per tile, not once per sample: each camera gets its own
    // copy of the sample loop, with its ray generation inlined.
    match &scene.camera {
        AnyCamera::Orthographic(c) => tile_with(scene, c, seed, tile, out, samples, Paths::ANY),
        AnyCamera::Pinhole(c) => tile_with(scene, c, seed, tile, out, samples, Paths::ANY),
        AnyCamera::ThinLens(c) => tile_with(scene, c, seed, tile, out, samples, Paths::ANY),
        AnyCamera::Fisheye(c) => tile_with(scene, c, seed, tile, out, samples, Paths::ANY),
        AnyCamera::Spherical(c) => tile_with(scene, c, seed, tile, out, samples, Paths::ANY),
        AnyCamera::Stereo(c) => tile_with(scene, c, seed, tile, out, samples, Paths::ANY),
    }
}

/// The paths a tile may take: the tests compare them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Paths {
    /// As the integrator decides ([`Primaries`]), in the lanes of `Isa`
    /// ([`Isa::Best`]: the fastest this CPU has, [`dispatch`]); a CPU without them runs
    /// the portable ones.
    Lanes(Isa),
    /// The general path only, never the packets.
    #[cfg_attr(not(test), allow(dead_code))]
    General,
}

impl Paths {
    /// As the renderer runs.
    const ANY: Paths = Paths::Lanes(Isa::Best);
}

/// [`render_tile`] with the scene's camera `camera`, of a concrete type, on `paths`.
fn tile_with<C: Camera>(
    scene: &Scene,
    camera: &C,
    seed: u64,
    tile: Tile,
    out: &mut [[f32; 3]],
    samples: &mut Vec<[f64; 2]>,
    paths: Paths,
) -> RayStats {
    let spp = scene.image.samples as usize;
    samples.resize(spp, [0.0; 2]);
    let primaries = match paths {
        Paths::General => Primaries::general(&scene.world, spp),
        Paths::Lanes(_) => Primaries::new(&scene.world, scene.integrator, spp),
    };
    let op = TileOp {
        scene,
        camera,
        seed,
        tile,
        out,
        samples,
        primaries,
    };
    match paths {
        Paths::Lanes(Isa::Best) => dispatch(op),
        Paths::Lanes(isa) => run_on(isa, op).unwrap_or_else(|op| op.run::<wide::f64x4>()),
        Paths::General => op.run::<f64>(),
    }
}

/// A tile's pixels, run by [`dispatch`] so that the integrator's packets
/// ([`Primaries`]) are in the widest lanes the CPU has.
struct TileOp<'a, C> {
    scene: &'a Scene,
    camera: &'a C,
    seed: u64,
    tile: Tile,
    out: &'a mut [[f32; 3]],
    samples: &'a mut [[f64; 2]],
    primaries: Primaries<'a>,
}

impl<C: Camera> WithLanes for TileOp<'_, C> {
    type Output = RayStats;

    #[inline(always)]
    fn run<V: Lanes>(self) -> RayStats {
        let TileOp {
            scene,
            camera,
            seed,
            tile,
            out,
            samples,
            mut primaries,
        } = self;
        let vp = scene.view_plane();
        let spp = samples.len();
        let pixels = PixelSamples::new(scene, seed);
        let filter = pixels.filter;
        let weighted = pixels.spread && !filter.equal_weights();
        let uses_lens = camera.uses_lens();
        let mut radiance = vec![Color::BLACK; spp];
        let mut stats = RayStats::default();
        let mut i = 0;
        for row in tile.y0..tile.y1 {
            for col in tile.x0..tile.x1 {
                let mut rng = pixels.fill(col, row, samples);
                let mut tracer = Tracer::new(&scene.world, scene.integrator, &mut rng, &mut stats);
                if uses_lens {
                    // A lens sample is drawn from the pixel's stream before each ray,
                    // after the previous ray's shading drew its own: the rays are made
                    // and traced one by one, in that order.
                    for (l, &offset) in radiance.iter_mut().zip(samples.iter()) {
                        let sample = CameraSample {
                            col,
                            row,
                            offset,
                            lens: tracer.next_2d(),
                        };
                        *l = match camera.generate_ray(&vp, &sample) {
                            Some(ray) => tracer.trace_primary(&ray),
                            None => scene.world.background,
                        };
                    }
                } else {
                    // Without a lens no random number is drawn between two samples'
                    // rays: the pixel's camera rays go to the integrator in one batch.
                    primaries.trace::<V, C>(
                        &mut tracer,
                        camera,
                        &vp,
                        col,
                        row,
                        samples,
                        &mut radiance,
                    );
                }
                let mut sum = Color::BLACK;
                let (mut weighted_sum, mut weight_sum) = (Color::BLACK, 0.0);
                for (&l, offset) in radiance.iter().zip(samples.iter()) {
                    debug_check_sample([l.r, l.g, l.b], col, row);
                    sum += l;
                    if weighted {
                        let w = filter.weight([offset[0] - 0.5, offset[1] - 0.5]);
                        weighted_sum += l * w;
                        weight_sum += w;
                    }
                }
                // The box filter: the mean of the pixel's samples (RTFGU §4.1). A
                // weighted filter: Σ wᵢ Lᵢ / Σ wᵢ (pbrt-v4 §8.8.1), falling back to the
                // mean in the rare case that negative lobes (Mitchell) leave no positive
                // total weight.
                let c = if spp == 1 {
                    sum
                } else if weighted && weight_sum > 0.0 {
                    weighted_sum / weight_sum
                } else {
                    sum / spp as f64
                };
                out[i] = to_film([c.r, c.g, c.b]);
                i += 1;
            }
        }
        stats
    }
}

/// Every radiance sample is finite and non-negative: no input the loader accepts may
/// give a NaN or infinite pixel (issue 12), and a negative radiance is a bug. Checked
/// where the film accumulates, in debug builds, naming the pixel (row 0 at the top).
#[inline(always)]
fn debug_check_sample(l: [f64; 3], col: u32, row: u32) {
    debug_assert!(
        l.iter().all(|c| c.is_finite() && *c >= 0.0),
        "radiance sample {l:?} of the pixel in column {col}, row {row} (0 at the top) is not finite and non-negative"
    );
}

/// A pixel's value as the film stores it, in 32-bit floats: saturated at ±`f32::MAX`
/// (`as f32` would round a finite f64 beyond it to infinity), so that a finite radiance
/// stays a finite pixel. Values within f32's range are converted exactly as before.
#[inline(always)]
fn to_film(c: [f64; 3]) -> [f32; 3] {
    let max = f64::from(f32::MAX);
    c.map(|x| x.clamp(-max, max) as f32)
}

/// What every pixel of a tile starts with: its random stream, seeded from the pixel's
/// index, and its samples' positions in the pixel.
#[derive(Clone, Copy)]
struct PixelSamples {
    seed: u64,
    film_width: u32,
    sampler: SamplerKind,
    filter: Filter,
    /// Whether the filter spreads the samples over its support.
    spread: bool,
}

impl PixelSamples {
    /// The pixels of `scene`'s image under `seed`.
    fn new(scene: &Scene, seed: u64) -> PixelSamples {
        let filter = scene.image.filter;
        PixelSamples {
            seed,
            film_width: scene.film_size().0,
            sampler: scene.image.sampler,
            filter,
            // The box over the pixel (the default) takes the samples as they are and
            // averages them: no per-sample work beyond the seed's. Other filters spread
            // the samples over their support (one sample stays the pixel centre); those
            // that are not sampled in proportion to themselves also weigh each sample
            // (see `crate::filter`).
            spread: scene.image.samples > 1 && !filter.is_pixel_box(),
        }
    }

    /// Fills `samples` with pixel `(col, row)`'s sample positions and returns its
    /// random stream, as the samples left it.
    #[inline(always)]
    fn fill(&self, col: u32, row: u32, samples: &mut [[f64; 2]]) -> Pcg32 {
        let index = u64::from(row) * u64::from(self.film_width) + u64::from(col);
        let mut rng = Pcg32::new(self.seed, index);
        self.sampler.pixel_samples(&mut rng, samples);
        if self.spread {
            for s in samples.iter_mut() {
                let p = self.filter.sample(*s);
                *s = [0.5 + p[0], 0.5 + p[1]];
            }
        }
        rng
    }
}

/// A rendered tile: where it goes, its pixels and the rays it cast.
/// Renders the whole image on a pool of `options.threads` threads made for this call,
/// calling `progress` after each tile (from whichever thread finished it). The
/// callback returns [`Flow::Cancel`] to stop the render.
///
/// Each thread renders into one tile buffer of its own, reused, and copies each tile
/// into the film as it finishes, so the render needs the film and a tile per thread,
/// not a second copy of the image in tiles.
pub fn render(
    scene: &Scene,
    options: &RenderOptions,
    progress: &(dyn Fn(Progress) -> Flow + Sync),
) -> Result<Rendered, RenderError> {
    let (width, height) = scene.film_size();
    let film = std::sync::Mutex::new(Film::new(width, height).map_err(RenderError::Film)?);
    let all = tiles(width, height, options.tile_size);
    let total = all.len();
    let done = AtomicUsize::new(0);
    let cancelled = AtomicBool::new(false);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| RenderError::Threads(e.to_string()))?;
    let tile_pixels = all.iter().map(Tile::pixel_count).max().unwrap_or(0);
    let stats: Result<RayStats, FilmError> = pool.install(|| {
        all.par_iter()
            .map_init(
                || {
                    // Reserved once per thread, fallibly: the tile side is the caller's.
                    let mut out: Vec<[f32; 3]> = Vec::new();
                    let ok = out.try_reserve_exact(tile_pixels).is_ok();
                    (Vec::new(), out, ok)
                },
                |(samples, out, ok), &tile| {
                    if !*ok {
                        return Err(FilmError::OutOfMemory {
                            width: tile.x1 - tile.x0,
                            height: tile.y1 - tile.y0,
                            bytes: tile_pixels as u64 * 12,
                        });
                    }
                    if cancelled.load(Ordering::Relaxed) {
                        return Ok(RayStats::default());
                    }
                    out.clear();
                    out.resize(tile.pixel_count(), [0.0f32; 3]);
                    let stats = render_tile(scene, options.seed, tile, out, samples);
                    {
                        // A panicking thread cannot leave the film half-copied in a
                        // way that matters: the render fails as a whole then.
                        let mut film = film.lock().unwrap_or_else(|e| e.into_inner());
                        let pixels = film.pixels_mut();
                        let tw = (tile.x1 - tile.x0) as usize;
                        for (r, src) in out.chunks_exact(tw).enumerate() {
                            let start = (tile.y0 as usize + r) * width as usize + tile.x0 as usize;
                            pixels[start..start + tw].copy_from_slice(src);
                        }
                    }
                    let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                    let p = Progress {
                        tiles_done: n,
                        tiles_total: total,
                    };
                    if progress(p) == Flow::Cancel {
                        cancelled.store(true, Ordering::Relaxed);
                    }
                    Ok(stats)
                },
            )
            // Sums of integers: the same in any order, so the same for any threads.
            .try_reduce(RayStats::default, |mut a, b| {
                a.merge(&b);
                Ok(a)
            })
    });
    let stats = stats.map_err(RenderError::Film)?;
    if cancelled.load(Ordering::Relaxed) {
        return Err(RenderError::Cancelled);
    }
    let film = film.into_inner().unwrap_or_else(|e| e.into_inner());
    Ok(Rendered { film, stats })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Integrator;
    use crate::ray::RayLanes;
    use crate::scene::Syntax;
    use proptest::prelude::*;

    /// A seed scene's text, from `scenes/seed/`.
    fn seed_scene(name: &str) -> String {
        let path = format!("{}/../../scenes/seed/{name}", env!("CARGO_MANIFEST_DIR"));
        std::fs::read_to_string(path).unwrap()
    }

    /// `text` with its orthographic camera at `eye` looking at `look_at`.
    fn with_camera(text: &str, eye: &str, look_at: &str) -> String {
        let moved = text.replace(
            "type = \"orthographic\"",
            &format!("type = \"orthographic\"\neye = {eye}\nlook_at = {look_at}"),
        );
        assert_ne!(text, moved);
        moved
    }

    /// `text` with its orthographic camera turned off the axes, so that its rays'
    /// |d|² is not exactly 1 (the four-ray search's shortcut for it is then off).
    fn tilted(text: &str) -> String {
        with_camera(text, "[3.0, 7.0, 100.0]", "[0.5, -0.25, 0.0]")
    }

    /// Renders a tile of `text` at 4, 9 and 16 samples per pixel (packets with and
    /// without a remainder) through the packets, in every lane type, and without, and
    /// asserts the same pixels and ray counts, bit for bit, and the same radiance ray
    /// by ray in `f64`.
    /// `lit` says which packet path the scene takes.
    fn assert_quad_path_matches(text: &str, lit: bool) {
        let mut scene = Scene::parse(text, Syntax::Toml, "quads.toml").unwrap();
        let packets = Primaries::new(&scene.world, scene.integrator, 4).packets();
        assert_eq!(packets, Some(lit), "a packet path");
        for spp in [4, 9, 16] {
            scene.set_samples(spp).unwrap();
            let [general, paths @ ..] = all_paths(&scene, TILE);
            for (mut packets, isa) in paths.into_iter().zip(ISAS) {
                assert_eq!(bits(&packets.0), bits(&general.0), "{spp} spp, {isa:?}");
                assert_eq!(packets.1, general.1, "{isa:?}");
                assert_eq!(packets.1.shadow > 0, lit);
                // Not a trivial image: many colours show.
                packets.0.sort_by(|a, b| a.partial_cmp(b).unwrap());
                packets.0.dedup();
                assert!(packets.0.len() > 4, "{spp} spp");
            }
        }
        scene.set_samples(8).unwrap();
        assert!(assert_quads_match_rays(&scene, TILE) > 0);
    }

    /// The tile the hand-made scenes are compared on: most of the seed scenes' image.
    const TILE: Tile = Tile {
        x0: 60,
        y0: 10,
        x1: 140,
        y1: 190,
    };

    /// The lane types the packets are compared in (a CPU without one runs the portable
    /// ones instead).
    const ISAS: [Isa; 4] = [Isa::Best, Isa::Avx512, Isa::Avx2, Isa::Portable];

    /// `tile` of `scene` (with an orthographic or pinhole camera) rendered on
    /// [`Paths::General`] and then through the packets in each of [`ISAS`]: pixels and
    /// ray counts.
    fn all_paths(scene: &Scene, tile: Tile) -> [(Vec<[f32; 3]>, RayStats); 5] {
        let mut samples = Vec::new();
        let [a, b, c, d] = ISAS.map(Paths::Lanes);
        [Paths::General, a, b, c, d].map(|paths| {
            let mut out = vec![[0.0f32; 3]; tile.pixel_count()];
            let (o, s) = (&mut out, &mut samples);
            let stats = match &scene.camera {
                AnyCamera::Orthographic(c) => tile_with(scene, c, 7, tile, o, s, paths),
                AnyCamera::Pinhole(c) => tile_with(scene, c, 7, tile, o, s, paths),
                _ => panic!("orthographic or pinhole expected"),
            };
            (out, stats)
        })
    }

    /// The camera rays of pixel (`col`, `row`) at `offsets` in one packet of
    /// `wide::f64x4` lanes, from an orthographic or pinhole camera.
    fn packet(scene: &Scene, col: u32, row: u32, offsets: &[[f64; 2]]) -> RayLanes<wide::f64x4> {
        let vp = scene.view_plane();
        match &scene.camera {
            AnyCamera::Orthographic(c) => c.generate_lanes(&vp, col, row, offsets),
            AnyCamera::Pinhole(c) => c.generate_lanes(&vp, col, row, offsets),
            _ => panic!("orthographic or pinhole expected"),
        }
        .expect("a packet of rays")
    }

    /// Asserts that the packets give each camera ray of `tile` (four samples per pixel)
    /// the general path's radiance in `f64`, bit for bit (the image, in `f32`, would
    /// hide a difference of an ulp or two), with the same ray counts, for every packet
    /// they take; returns how many they took.
    fn assert_quads_match_rays(scene: &Scene, tile: Tile) -> usize {
        let primaries = Primaries::new(&scene.world, scene.integrator, 4);
        let mut taken = 0;
        for row in tile.y0..tile.y1 {
            for col in tile.x0..tile.x1 {
                let mut rng = Pcg32::new(3, u64::from(row * 1000 + col));
                let mut offsets = [[0.0; 2]; 4];
                scene.image.sampler.pixel_samples(&mut rng, &mut offsets);
                let rays = packet(scene, col, row, &offsets);
                let mut packet_stats = RayStats::default();
                let mut colors = [Color::BLACK; 4];
                if !primaries.shade_packet(&rays, &mut packet_stats, &mut colors) {
                    assert_eq!(packet_stats, RayStats::default());
                    continue;
                }
                taken += 1;
                let mut stats = RayStats::default();
                for (k, lane) in colors.iter().enumerate() {
                    let mut tracer =
                        Tracer::new(&scene.world, scene.integrator, &mut rng, &mut stats);
                    let l = tracer.trace_primary(&rays.get(k));
                    assert_eq!(
                        [l.r, l.g, l.b].map(f64::to_bits),
                        [lane.r, lane.g, lane.b].map(f64::to_bits),
                        "pixel ({col}, {row}), sample {k}"
                    );
                }
                assert_eq!(packet_stats, stats);
            }
        }
        taken
    }

    /// `tile` of `scene` as the integrator computes it ray by ray, with nothing of the
    /// renderer's batches: each sample's lens drawn, its ray traced by
    /// [`Tracer::trace_primary`], the radiances summed in order and averaged (the box
    /// filter). The reference the renderer's image must equal, bit for bit.
    fn reference_tile(scene: &Scene, seed: u64, tile: Tile) -> (Vec<[f32; 3]>, RayStats) {
        let vp = scene.view_plane();
        let pixels = PixelSamples::new(scene, seed);
        assert!(!pixels.spread, "the box filter");
        let mut samples = vec![[0.0; 2]; scene.image.samples as usize];
        let mut stats = RayStats::default();
        let mut out = vec![];
        for row in tile.y0..tile.y1 {
            for col in tile.x0..tile.x1 {
                let mut rng = pixels.fill(col, row, &mut samples);
                let mut tracer = Tracer::new(&scene.world, scene.integrator, &mut rng, &mut stats);
                let mut sum = Color::BLACK;
                for &offset in &samples {
                    let lens = if scene.camera.uses_lens() {
                        tracer.next_2d()
                    } else {
                        [0.5; 2]
                    };
                    let sample = CameraSample {
                        col,
                        row,
                        offset,
                        lens,
                    };
                    sum += match scene.camera.generate_ray(&vp, &sample) {
                        Some(ray) => tracer.trace_primary(&ray),
                        None => scene.world.background,
                    };
                }
                let c = sum / samples.len() as f64;
                out.push(to_film([c.r, c.g, c.b]));
            }
        }
        (out, stats)
    }

    /// Every integrator gets, through the renderer's batches and packets, the image it
    /// computes ray by ray ([`reference_tile`]): on the flat and the lit seed scene
    /// (which the packets take for every integrator that says it shades as they do),
    /// and on one with an area light and a mirror, where the integrators differ. An
    /// integrator that does something else at a matte surface than direct lighting, yet
    /// were given the packets, would fail here.
    #[test]
    fn every_integrator_gets_its_own_image_through_the_batch() {
        let integrators = [
            Integrator::RayCast,
            Integrator::Whitted { max_depth: 3 },
            Integrator::AreaLighting { max_depth: 3 },
            Integrator::Path {
                max_depth: 3,
                rr_depth: 2,
            },
            Integrator::Direct {
                emitter_samples: 2,
                bsdf_samples: 1,
            },
        ];
        // A new integrator is a compile error here until it is added to the list above.
        for i in integrators {
            match i {
                Integrator::RayCast
                | Integrator::Whitted { .. }
                | Integrator::AreaLighting { .. }
                | Integrator::Path { .. }
                | Integrator::Direct { .. } => {}
            }
        }
        let area = seed_scene("multiple-objects-direct.toml")
            + r#"
[materials.mirror]
type = "reflective"
color = [0.9, 0.9, 0.9]
kd = 0.2
ks = 0.0
kr = 0.7

[[objects]]
type = "sphere"
center = [-40.0, 40.0, 70.0]
radius = 12.0
material = "mirror"

[[lights]]
type = "area"
color = [1.0, 1.0, 1.0]
intensity = 2.0
samples = 4
shape = { type = "sphere", center = [-40.0, 120.0, 120.0], radius = 30.0 }
"#;
        let tile = Tile {
            x0: 40,
            y0: 40,
            x1: 120,
            y1: 100,
        };
        let mut images = vec![];
        for text in [
            seed_scene("multiple-objects.toml"),
            seed_scene("multiple-objects-direct.toml"),
            area,
        ] {
            let mut scene = Scene::parse(&text, Syntax::Toml, "integrators.toml").unwrap();
            scene.set_samples(9).unwrap();
            for integrator in integrators {
                scene.integrator = integrator;
                let (want, want_stats) = reference_tile(&scene, 5, tile);
                let mut out = vec![[0.0f32; 3]; tile.pixel_count()];
                let stats = render_tile(&scene, 5, tile, &mut out, &mut Vec::new());
                assert_eq!(bits(&out), bits(&want), "{integrator:?}");
                assert_eq!(stats, want_stats, "{integrator:?}");
                images.push(bits(&out));
            }
        }
        // The last scene tells the integrators apart (the mirror, the area light's
        // samples, indirect light, multiple importance sampling), so the comparison
        // can fail.
        let last = &images[images.len() - integrators.len()..];
        for (a, b) in (0..last.len()).flat_map(|a| (a + 1..last.len()).map(move |b| (a, b))) {
            assert_ne!(
                last[a], last[b],
                "{:?} against {:?}",
                integrators[a], integrators[b]
            );
        }
    }

    /// A camera with a lens draws its lens samples from the pixel's stream between the
    /// rays; its rays are traced one by one, and its image is the reference's.
    #[test]
    fn a_lens_camera_gets_the_reference_image() {
        let path = format!(
            "{}/../../scenes/book/cameras-thin-lens.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(path).unwrap();
        let mut scene = Scene::parse(&text, Syntax::Toml, "thin-lens.toml").unwrap();
        scene.set_samples(4).unwrap();
        assert!(scene.camera.uses_lens());
        let (w, h) = scene.film_size();
        let tile = Tile {
            x0: w / 3,
            y0: h / 3,
            x1: w / 3 + 24,
            y1: h / 3 + 16,
        };
        let (want, want_stats) = reference_tile(&scene, 9, tile);
        let mut out = vec![[0.0f32; 3]; tile.pixel_count()];
        let stats = render_tile(&scene, 9, tile, &mut out, &mut Vec::new());
        assert_eq!(bits(&out), bits(&want));
        assert_eq!(stats, want_stats);
    }

    /// The bits of a tile's pixels.
    fn bits(pixels: &[[f32; 3]]) -> Vec<u32> {
        pixels.iter().flatten().map(|v| v.to_bits()).collect()
    }

    /// The flat path gives the general path's pixels and ray counts, bit for bit: the
    /// seed's flat scene, and with its camera turned off the axes (no |d|² = 1
    /// shortcut).
    #[test]
    fn the_flat_path_gives_the_general_path_s_image() {
        let text = seed_scene("multiple-objects.toml");
        assert_quad_path_matches(&text, false);
        assert_quad_path_matches(&tilted(&text), false);
    }

    /// The lit path gives the general path's pixels and ray counts, bit for bit: the
    /// seed's lit scene; with its camera turned off the axes; with an ambient light, a
    /// flat sphere, a directional light and a point light without falloff or shadows;
    /// and with the camera inside a sphere, whose shadow rays the general path traces.
    #[test]
    fn the_lit_path_gives_the_general_path_s_image() {
        let text = seed_scene("multiple-objects-direct.toml");
        assert_quad_path_matches(&text, true);
        assert_quad_path_matches(&tilted(&text), true);
        let rich = text.replace("kd = 1.0", "kd = 0.8\nka = 0.5")
            + r#"
[materials.white]
type = "flat"
color = [1.0, 1.0, 1.0]

[[objects]]
type = "sphere"
center = [60.0, 60.0, 40.0]
radius = 15.0
material = "white"

[[lights]]
type = "ambient"
intensity = 0.2

[[lights]]
type = "directional"
direction = [1.0, -1.0, -0.5]
intensity = 0.7

[[lights]]
type = "point"
position = [-100.0, 20.0, 150.0]
intensity = 0.4
falloff = "none"
shadows = false
"#;
        assert_quad_path_matches(&rich, true);
        // The light inside the sphere too, so that its inside is lit.
        let inside = with_camera(&text, "[0.0, -25.0, 0.0]", "[0.0, -25.0, -1.0]").replace(
            "position = [100.0, 100.0, 200.0]",
            "position = [20.0, -5.0, 30.0]",
        );
        assert_ne!(inside.matches("20.0, -5.0").count(), 0);
        assert_quad_path_matches(&inside, true);
    }

    /// A vector in the scene format.
    fn vec3(v: [f64; 3]) -> String {
        format!("[{}, {}, {}]", v[0], v[1], v[2])
    }

    /// A point in `[-r, r]³`.
    fn point(r: f64) -> impl Strategy<Value = [f64; 3]> {
        [-r..r, -r..r, -r..r]
    }

    /// A random world the lit path takes, as a scene file: matte (and one flat) spheres
    /// and planes, point and directional lights with and without shadows and falloff,
    /// an ambient light, under a tilted orthographic or pinhole camera.
    fn lit_scene() -> impl Strategy<Value = String> {
        let sphere = (point(80.0), 5.0..60.0f64, 0..4usize);
        let plane = (point(40.0), point(1.0), 0..4usize);
        let light = (any::<bool>(), point(250.0), any::<bool>(), any::<bool>());
        let material = ([0.0..1.0f64, 0.0..1.0, 0.0..1.0], 0.0..1.0f64, 0.0..1.0f64);
        (
            prop::collection::vec(sphere, 1..5),
            prop::collection::vec(plane, 0..3),
            prop::collection::vec(light, 1..4),
            prop::collection::vec(material, 3),
            (point(60.0), point(20.0), 2.0..12.0f64, 0.0..0.5f64, any::<bool>()),
        )
            .prop_map(|(spheres, planes, lights, materials, (eye, at, size, ambient, pinhole))| {
                let camera = if pinhole {
                    "type = \"pinhole\"\nfov = 60.0"
                } else {
                    "type = \"orthographic\""
                };
                let mut t = format!(
                    "[image]\nwidth = 24\nheight = 16\npixel_size = {size}\nsamples = 4\n\n\
                     [camera]\n{camera}\neye = {}\nlook_at = {}\n\n\
                     [materials.m3]\ntype = \"flat\"\ncolor = [0.5, 0.25, 1.0]\n",
                    vec3([eye[0], eye[1], 150.0 + eye[2]]),
                    vec3(at),
                );
                for (k, (cd, kd, ka)) in materials.iter().enumerate() {
                    t += &format!(
                        "[materials.m{k}]\ntype = \"matte\"\ncolor = {}\nkd = {kd}\nka = {ka}\n",
                        vec3(*cd)
                    );
                }
                for (c, r, m) in spheres {
                    t += &format!(
                        "[[objects]]\ntype = \"sphere\"\ncenter = {}\nradius = {r}\nmaterial = \"m{m}\"\n",
                        vec3(c)
                    );
                }
                for (p, n, m) in planes {
                    let n = [n[0], n[1] + 1.5, n[2] + 0.5];
                    t += &format!(
                        "[[objects]]\ntype = \"plane\"\npoint = {}\nnormal = {}\nmaterial = \"m{m}\"\n",
                        vec3(p),
                        vec3(n)
                    );
                }
                t += &format!("[[lights]]\ntype = \"ambient\"\nintensity = {ambient}\n");
                for (point_light, p, falloff, shadows) in lights {
                    t += &if point_light {
                        let falloff = if falloff { "inverse_square" } else { "none" };
                        let intensity = if falloff == "none" { 1.0 } else { 40000.0 };
                        format!(
                            "[[lights]]\ntype = \"point\"\nposition = {}\nintensity = {intensity}\nfalloff = \"{falloff}\"\nshadows = {shadows}\n",
                            vec3(p)
                        )
                    } else {
                        let d = [p[0], p[1] - 300.0, p[2]];
                        format!(
                            "[[lights]]\ntype = \"directional\"\ndirection = {}\nshadows = {shadows}\n",
                            vec3(d)
                        )
                    };
                }
                t
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// The lit path (and the flat one) gives the general path's pixels and ray
        /// counts, bit for bit, on random worlds of its kind.
        #[test]
        fn the_lit_path_agrees_with_the_general_path_on_random_worlds(text in lit_scene()) {
            let scene = Scene::parse(&text, Syntax::Toml, "random.toml").unwrap();
            // A packet path (the flat one when every object drawn is flat).
            prop_assert!(Primaries::new(&scene.world, scene.integrator, 4).packets().is_some());
            let tile = Tile { x0: 0, y0: 0, x1: 24, y1: 16 };
            let [general, paths @ ..] = all_paths(&scene, tile);
            for (packets, isa) in paths.into_iter().zip(ISAS) {
                prop_assert_eq!(bits(&packets.0), bits(&general.0), "{} {:?}", text, isa);
                prop_assert_eq!(packets.1, general.1);
            }
            prop_assert!(assert_quads_match_rays(&scene, tile) > 0);
        }
    }

    #[test]
    fn tiles_cover_the_image_once() {
        for (w, h, s) in [(200, 200, 32), (6, 4, 32), (1, 1, 1), (65, 33, 16)] {
            let mut hits = vec![0u8; (w * h) as usize];
            for t in tiles(w, h, s) {
                for y in t.y0..t.y1 {
                    for x in t.x0..t.x1 {
                        hits[(y * w + x) as usize] += 1;
                    }
                }
            }
            assert!(hits.iter().all(|&c| c == 1));
        }
    }
}
