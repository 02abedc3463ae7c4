//! Rendering: tiles, threads, progress and cancellation.
//!
//! The core renders one tile deterministically ([`render_tile`]); who schedules the tiles
//! (this module's thread pool, later a distributed backend) is a separate concern. Each
//! pixel's samples depend only on the seed and the pixel's index, and each pixel sums its
//! samples in a fixed order, so the bytes of the image do not depend on the number of
//! threads or the order in which tiles finish.
//!
//! A render is one pass of the scene's samples per pixel, or several
//! ([`render_passes`]): progressive rendering. Pass k (from 0) draws pixel i's random
//! stream k·N + i of the seed (N: the film's pixels), so pass 0 is the one-pass render
//! and every pass is independent of the others and of how many follow; the image is
//! the mean of the passes, summed in pass order, so it depends only on the number of
//! passes, not on the time they took.
//!
//! The arbitrary output variables the scene asks for ([`crate::film::Aov`]) are
//! computed from each camera sample's first hit and averaged per pixel with the
//! colour's weights, so that they line up with the image.

use crate::camera::{AnyCamera, Camera, CameraSample, ViewPlane};
use crate::color::Color;
use crate::film::{Aov, Film, FilmError};
use crate::filter::{Filter, Reconstruct};
use crate::integrator::{Primaries, Tracer};
use crate::math::lanes::{dispatch, run_on, Isa, Lanes, WithLanes};
use crate::ray::RayStats;
use crate::sampling::{Pcg32, Sampler, SamplerKind};
use crate::scene::Scene;
use crate::world::World;
use rayon::prelude::*;
use std::fmt;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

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
    /// Tiles finished in this pass.
    pub tiles_done: usize,
    /// Tiles in a pass.
    pub tiles_total: usize,
    /// The pass being rendered, from 1.
    pub pass: u32,
    /// The most passes the render makes, if a number bounds them (`None` when only a
    /// time limit does).
    pub passes: Option<u32>,
}

/// How many passes a render makes ([`render_passes`]): passes are made until `max`
/// are done or the `time_limit` is reached, whichever comes first, and at least one.
/// With neither, one pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Passes {
    /// The most passes; `None` for no bound but the time limit.
    pub max: Option<u32>,
    /// The time the render may take, from the call: no pass is started that would,
    /// at the mean duration of those done, end after it, and a pass still running at
    /// it is abandoned (its samples are not in the image). The first pass always
    /// completes.
    pub time_limit: Option<Duration>,
}

/// The most worker threads a front end lets a render ask for
/// ([`RenderOptions::threads`]): more cores than machines have, and few enough to start
/// quickly (a hundred thousand threads took over a minute to start). The command's
/// `--threads` and the Python package's `threads` refuse more.
pub const MAX_THREADS: usize = 1024;

impl Passes {
    /// The time limit of `seconds`, which must be more than 0 and at most a year (beyond
    /// it a `Duration` is not the point); the error is the rule, for the front ends to
    /// name their flag and the value given.
    pub fn time_limit_of(seconds: f64) -> Result<Duration, &'static str> {
        if seconds > 0.0 && seconds <= 365.0 * 86400.0 {
            Ok(Duration::from_secs_f64(seconds))
        } else {
            Err("must be more than 0 and at most a year (31536000 s)")
        }
    }
}

impl Default for Passes {
    /// One pass: the render of [`render`].
    fn default() -> Passes {
        Passes {
            max: Some(1),
            time_limit: None,
        }
    }
}

impl Passes {
    /// Exactly `n` passes (at least one).
    pub fn fixed(n: u32) -> Passes {
        Passes {
            max: Some(n.max(1)),
            time_limit: None,
        }
    }

    /// As many passes as fit in `limit` (at least one).
    pub fn timed(limit: Duration) -> Passes {
        Passes {
            max: None,
            time_limit: Some(limit),
        }
    }
}

/// Why a render of several passes stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// All the passes asked for are done.
    Done,
    /// The time limit was reached.
    TimeLimit,
    /// A callback asked to stop after the first pass was complete: the image is that
    /// of the passes completed before.
    Cancelled,
}

/// What the progress callback asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Go on rendering.
    Continue,
    /// Stop as soon as possible: in the first pass the render returns
    /// [`RenderError::Cancelled`]; later, the image of the passes completed
    /// ([`Ended::Cancelled`]).
    Cancel,
}

/// A finished render, or the state of one after a pass.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    /// The image: the mean of the passes completed, with the scene's AOV layers.
    pub film: Film,
    /// The rays cast, by kind, in the passes completed and the one abandoned, if any
    /// (the AOVs' own camera rays are not counted: they are not the integrator's).
    pub stats: RayStats,
    /// The passes completed; the image has `passes ×` the scene's samples per pixel.
    pub passes: u32,
    /// Why the render stopped (after the last pass: [`Ended::Done`]).
    pub ended: Ended,
}

/// Why a render did not finish.
#[derive(Debug)]
pub enum RenderError {
    /// The progress callback asked to stop before the first pass was complete.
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
    let mut at = TileAt {
        seed,
        pass: 0,
        tile,
        out,
        aovs: &mut [],
    };
    // The scene's AOVs are not asked for here: a tile of colour only.
    tile_on_camera(scene, &mut at, samples, false)
}

/// [`render_tile`] for pass `pass` (from 0; pass 0 is [`render_tile`]'s), with the
/// scene's AOVs too: `aovs` takes each pixel's AOV channels, in the order of
/// `scene.image.aovs` (the channels of [`Aov::channels`] each), pixel after pixel.
pub fn render_tile_pass(
    scene: &Scene,
    seed: u64,
    pass: u32,
    tile: Tile,
    out: &mut [[f32; 3]],
    aovs: &mut [f32],
    samples: &mut Vec<[f64; 2]>,
) -> RayStats {
    let mut at = TileAt {
        seed,
        pass,
        tile,
        out,
        aovs,
    };
    tile_on_camera(scene, &mut at, samples, true)
}

/// Where a tile goes and which of its samples are drawn.
struct TileAt<'a> {
    seed: u64,
    pass: u32,
    tile: Tile,
    out: &'a mut [[f32; 3]],
    aovs: &'a mut [f32],
}

/// Dispatches on the camera once per tile, not once per sample: each camera gets its
/// own copy of the sample loop, with its ray generation inlined.
fn tile_on_camera(
    scene: &Scene,
    at: &mut TileAt<'_>,
    samples: &mut Vec<[f64; 2]>,
    aovs: bool,
) -> RayStats {
    let aovs: &[Aov] = if aovs { &scene.image.aovs } else { &[] };
    let p = Paths::ANY;
    match &scene.camera {
        AnyCamera::Orthographic(c) => tile_with(scene, c, at, aovs, samples, p),
        AnyCamera::Pinhole(c) => tile_with(scene, c, at, aovs, samples, p),
        AnyCamera::ThinLens(c) => tile_with(scene, c, at, aovs, samples, p),
        AnyCamera::Fisheye(c) => tile_with(scene, c, at, aovs, samples, p),
        AnyCamera::Spherical(c) => tile_with(scene, c, at, aovs, samples, p),
        AnyCamera::Stereo(c) => tile_with(scene, c, at, aovs, samples, p),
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
    at: &mut TileAt<'_>,
    aovs: &[Aov],
    samples: &mut Vec<[f64; 2]>,
    paths: Paths,
) -> RayStats {
    let spp = scene.image.samples as usize;
    samples.resize(spp, [0.0; 2]);
    let primaries = match paths {
        Paths::General => Primaries::general(&scene.world, spp),
        Paths::Lanes(_) => Primaries::new(&scene.world, scene.integrator, spp),
    };
    // A lens camera's lens positions are drawn between the rays' shading: the AOVs'
    // rays need them, so with AOVs such a tile takes a loop that keeps them. Every
    // other tile's colour is the same code with and without AOVs.
    let mut lenses = Vec::new();
    let stats = if !aovs.is_empty() && camera.uses_lens() {
        lens_tile(scene, camera, at, samples, &mut lenses)
    } else {
        let op = TileOp {
            scene,
            camera,
            seed: at.seed,
            pass: at.pass,
            tile: at.tile,
            out: &mut *at.out,
            samples,
            primaries,
        };
        match paths {
            Paths::Lanes(Isa::Best) => dispatch(op),
            Paths::Lanes(isa) => run_on(isa, op).unwrap_or_else(|op| op.run::<wide::f64x4>()),
            Paths::General => op.run::<f64>(),
        }
    };
    if !aovs.is_empty() {
        let aov_tile = AovTile {
            seed: at.seed,
            pass: at.pass,
            tile: at.tile,
            list: aovs,
            lenses: &lenses,
        };
        aov_tile.render(scene, camera, at.aovs, samples);
    }
    stats
}

/// The colour of a tile seen through a lens, as [`TileOp`] renders it (its lens
/// path: rays made and traced one by one, each lens position drawn from the pixel's
/// stream before its ray), keeping the lens positions in `lenses`, pixel after pixel.
#[inline(never)]
fn lens_tile<C: Camera>(
    scene: &Scene,
    camera: &C,
    at: &mut TileAt<'_>,
    samples: &mut [[f64; 2]],
    lenses: &mut Vec<[f64; 2]>,
) -> RayStats {
    let vp = scene.view_plane();
    let pixels = PixelSamples::new(scene, at.seed, at.pass);
    let weights = pixels.weights();
    let mut stats = RayStats::default();
    let mut i = 0;
    for row in at.tile.y0..at.tile.y1 {
        for col in at.tile.x0..at.tile.x1 {
            let mut rng = pixels.fill(col, row, samples);
            let mut tracer = Tracer::new(&scene.world, scene.integrator, &mut rng, &mut stats)
                .stratified(samples.len());
            let mut sum = PixelSum::default();
            for &offset in samples.iter() {
                let sample = CameraSample {
                    col,
                    row,
                    offset,
                    lens: tracer.next_2d(),
                };
                lenses.push(sample.lens);
                let l = match camera.generate_ray(&vp, &sample) {
                    Some(ray) => tracer.trace_primary(&ray),
                    None => scene.world.background,
                };
                debug_check_sample([l.r, l.g, l.b], col, row);
                sum.add(l, offset, weights);
            }
            let c = sum.value(samples.len(), weights);
            at.out[i] = to_film([c.r, c.g, c.b]);
            i += 1;
        }
    }
    stats
}

/// A tile's pixels, run by [`dispatch`] so that the integrator's packets
/// ([`Primaries`]) are in the widest lanes the CPU has.
struct TileOp<'a, C> {
    scene: &'a Scene,
    camera: &'a C,
    seed: u64,
    pass: u32,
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
            pass,
            tile,
            out,
            samples,
            mut primaries,
        } = self;
        let vp = scene.view_plane();
        let spp = samples.len();
        let pixels = PixelSamples::new(scene, seed, pass);
        let weights = pixels.weights();
        let uses_lens = camera.uses_lens();
        let mut radiance = vec![Color::BLACK; spp];
        let mut stats = RayStats::default();
        let mut i = 0;
        for row in tile.y0..tile.y1 {
            for col in tile.x0..tile.x1 {
                let mut rng = pixels.fill(col, row, samples);
                let mut tracer = Tracer::new(&scene.world, scene.integrator, &mut rng, &mut stats)
                    .stratified(samples.len());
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
                let mut sum = PixelSum::default();
                for (&l, &offset) in radiance.iter().zip(samples.iter()) {
                    debug_check_sample([l.r, l.g, l.b], col, row);
                    sum.add(l, offset, weights);
                }
                let c = sum.value(spp, weights);
                out[i] = to_film([c.r, c.g, c.b]);
                i += 1;
            }
        }
        stats
    }
}

/// A tile's AOVs, computed after its colour in a loop of their own, so that the
/// colour's loop is the same code with and without them.
struct AovTile<'a> {
    seed: u64,
    pass: u32,
    tile: Tile,
    list: &'a [Aov],
    /// The lens positions of the colour's rays, pixel after pixel (empty without a
    /// lens).
    lenses: &'a [[f64; 2]],
}

impl AovTile<'_> {
    /// The AOVs of every pixel of the tile into `out`, each pixel's channels together.
    /// Each pixel's sample positions are drawn again from its stream, as the colour's
    /// were: the same positions.
    #[inline(never)]
    fn render<C: Camera>(
        &self,
        scene: &Scene,
        camera: &C,
        out: &mut [f32],
        samples: &mut [[f64; 2]],
    ) {
        let vp = scene.view_plane();
        let pixels = PixelSamples::new(scene, self.seed, self.pass);
        let weights = pixels.weights();
        let spp = samples.len();
        let mut aov = AovPixel::new(self.list);
        let n = aov.channels;
        let mut i = 0;
        for row in self.tile.y0..self.tile.y1 {
            for col in self.tile.x0..self.tile.x1 {
                pixels.fill(col, row, samples);
                let lenses = self.lenses.get(i * spp..(i + 1) * spp).unwrap_or(&[]);
                let px = Px { col, row, vp: &vp };
                let dst = &mut out[i * n..(i + 1) * n];
                aov.pixel(&scene.world, camera, px, samples, lenses, weights, dst);
                i += 1;
            }
        }
    }
}

/// A pixel of the view plane.
#[derive(Clone, Copy)]
struct Px<'a> {
    col: u32,
    row: u32,
    vp: &'a ViewPlane,
}

/// The AOVs of a tile's pixels, and the scratch space they are summed in.
struct AovPixel<'a> {
    list: &'a [Aov],
    /// The channels of all of `list`.
    channels: usize,
    /// The plain and the filter-weighted sums of each channel.
    sum: Vec<f64>,
    weighted: Vec<f64>,
}

impl<'a> AovPixel<'a> {
    fn new(list: &'a [Aov]) -> AovPixel<'a> {
        let channels = list.iter().map(|a| a.channels()).sum();
        AovPixel {
            list,
            channels,
            sum: vec![0.0; channels],
            weighted: vec![0.0; channels],
        }
    }

    /// The AOVs of pixel `px` into `out`: each sample's camera ray made again (the
    /// same ray as the colour's: the same sample position and lens position, from
    /// `lenses` or the centre without a lens), its first hit found, and the values
    /// combined as the colour is (the mean, or the filter-weighted mean under
    /// `weights`).
    #[allow(clippy::too_many_arguments)]
    fn pixel<C: Camera>(
        &mut self,
        world: &World,
        camera: &C,
        px: Px<'_>,
        samples: &[[f64; 2]],
        lenses: &[[f64; 2]],
        weights: Option<&Filter>,
        out: &mut [f32],
    ) {
        self.sum.fill(0.0);
        self.weighted.fill(0.0);
        let mut weight_sum = 0.0;
        for (k, &offset) in samples.iter().enumerate() {
            let sample = CameraSample {
                col: px.col,
                row: px.row,
                offset,
                lens: lenses.get(k).copied().unwrap_or([0.5; 2]),
            };
            let w = weights.map(|f| sample_weight(f, offset));
            weight_sum += w.unwrap_or(0.0);
            let hit = camera.generate_ray(px.vp, &sample).and_then(|ray| {
                let (t, object, part) = world.nearest_t(&ray, f64::INFINITY)?;
                Some((ray, world.hit_at_with_uv(&ray, t, object, part)))
            });
            let mut j = 0;
            for &aov in self.list {
                // A ray that hits nothing: every value 0 (Mitsuba's `aov`).
                let v = hit.as_ref().map_or([0.0; 3], |(ray, hit)| match aov {
                    Aov::Albedo => {
                        let c = world.materials[hit.material].albedo(hit);
                        [c.r, c.g, c.b]
                    }
                    Aov::Normal => {
                        let n = hit.normal();
                        [n.x, n.y, n.z]
                    }
                    Aov::Depth => [hit.t * ray.direction.length(), 0.0, 0.0],
                    Aov::Position => {
                        let p = hit.point();
                        [p.x, p.y, p.z]
                    }
                    Aov::Uv => [hit.surface.uv[0], hit.surface.uv[1], 0.0],
                    Aov::ObjectId => [(hit.object + 1) as f64, 0.0, 0.0],
                });
                for (c, &x) in v.iter().take(aov.channels()).enumerate() {
                    self.sum[j + c] += x;
                    if let Some(w) = w {
                        self.weighted[j + c] += x * w;
                    }
                }
                j += aov.channels();
            }
        }
        // As the colour.
        let spp = samples.len();
        for (o, (&s, &ws)) in out.iter_mut().zip(self.sum.iter().zip(&self.weighted)) {
            let v = combine(s, weights.map(|_| (ws, weight_sum)), spp);
            *o = to_film([v, 0.0, 0.0])[0];
        }
    }
}

/// The filter's weight of a sample at `offset` in its pixel (`[0, 1)²`).
#[inline(always)]
fn sample_weight(filter: &Filter, offset: [f64; 2]) -> f64 {
    filter.weight([offset[0] - 0.5, offset[1] - 0.5])
}

/// A pixel's value from its `spp` samples' `sum` and, under a weighing filter, their
/// filter-weighted sum and total weight. The box filter: the mean of the samples
/// (RTFGU §4.1); one sample as it is. A weighted filter: Σ wᵢ Lᵢ / Σ wᵢ (pbrt-v4
/// §8.8.1), falling back to the mean in the rare case that negative lobes (Mitchell)
/// leave no positive total weight. The colour and every AOV channel combine so.
#[inline(always)]
fn combine<T: std::ops::Div<f64, Output = T>>(sum: T, weighted: Option<(T, f64)>, spp: usize) -> T {
    match weighted {
        _ if spp == 1 => sum,
        Some((ws, w)) if w > 0.0 => ws / w,
        _ => sum / spp as f64,
    }
}

/// A pixel's colour samples summed for [`combine`]: plainly, and weighted by the
/// filter when it weighs them.
#[derive(Clone, Copy, Default)]
struct PixelSum {
    sum: Color,
    weighted: Color,
    weight: f64,
}

impl PixelSum {
    #[inline(always)]
    fn add(&mut self, l: Color, offset: [f64; 2], weights: Option<&Filter>) {
        self.sum += l;
        if let Some(f) = weights {
            let w = sample_weight(f, offset);
            self.weighted += l * w;
            self.weight += w;
        }
    }

    #[inline(always)]
    fn value(&self, spp: usize, weights: Option<&Filter>) -> Color {
        combine(self.sum, weights.map(|_| (self.weighted, self.weight)), spp)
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
    /// The first stream of the pass: the pass's index times the film's pixels.
    stream_base: u64,
    film_width: u32,
    sampler: SamplerKind,
    filter: Filter,
    /// Whether the filter spreads the samples over its support.
    spread: bool,
}

impl PixelSamples {
    /// The pixels of `scene`'s image under `seed` in pass `pass` (from 0).
    fn new(scene: &Scene, seed: u64, pass: u32) -> PixelSamples {
        let filter = scene.image.filter;
        let (w, h) = scene.film_size();
        PixelSamples {
            seed,
            // At most 2²⁸ pixels times 2³² passes: below the 2⁶³ streams of a PCG32.
            stream_base: u64::from(pass) * u64::from(w) * u64::from(h),
            film_width: w,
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

    /// The filter, when it weighs its samples (it spreads them and is not sampled in
    /// proportion to itself); `None` when the mean is the pixel's value.
    #[inline]
    fn weights(&self) -> Option<&Filter> {
        (self.spread && !self.filter.equal_weights()).then_some(&self.filter)
    }

    /// Fills `samples` with pixel `(col, row)`'s sample positions and returns its
    /// random stream, as the samples left it.
    #[inline(always)]
    fn fill(&self, col: u32, row: u32, samples: &mut [[f64; 2]]) -> Pcg32 {
        let index = u64::from(row) * u64::from(self.film_width) + u64::from(col);
        let mut rng = Pcg32::new(self.seed, self.stream_base + index);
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

/// Renders the whole image in one pass on a pool of `options.threads` threads made
/// for this call, calling `progress` after each tile (from whichever thread finished
/// it). The callback returns [`Flow::Cancel`] to stop the render.
///
/// Each thread renders into one tile buffer of its own, reused, and copies each tile
/// into the film as it finishes, so the render needs the film and a tile per thread,
/// not a second copy of the image in tiles.
pub fn render(
    scene: &Scene,
    options: &RenderOptions,
    progress: &(dyn Fn(Progress) -> Flow + Sync),
) -> Result<Rendered, RenderError> {
    render_passes(scene, options, &Passes::default(), progress, &mut |_| {
        Flow::Continue
    })
}

/// Renders `passes` passes of the scene's samples per pixel (progressive rendering),
/// each as [`render`] renders its one, with `progress` after each tile, and
/// `on_pass` after each pass with the image so far (the mean of the passes done:
/// what a live preview shows), from the calling thread.
///
/// Either callback may return [`Flow::Cancel`]: during the first pass the render
/// returns [`RenderError::Cancelled`]; after it, the image of the passes completed
/// (a pass in flight is abandoned) with [`Ended::Cancelled`]. The image after n
/// passes is the same whether a number or a time limit stopped the render there.
///
/// One pass needs the film; more, a second film for the pass in flight and the sums
/// of the passes in 64-bit floats (four films' memory in all).
pub fn render_passes(
    scene: &Scene,
    options: &RenderOptions,
    passes: &Passes,
    progress: &(dyn Fn(Progress) -> Flow + Sync),
    on_pass: &mut dyn FnMut(&Rendered) -> Flow,
) -> Result<Rendered, RenderError> {
    let start = Instant::now();
    let deadline = passes.time_limit.and_then(|d| start.checked_add(d));
    let max = match (passes.max, deadline) {
        (Some(n), _) => n.max(1),
        (None, Some(_)) => u32::MAX,
        // A time limit too far to be represented, and no number: one pass.
        (None, None) => 1,
    };
    let (width, height) = scene.film_size();
    let aovs = &scene.image.aovs;
    let mut film = Film::with_aovs(width, height, aovs).map_err(RenderError::Film)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| RenderError::Threads(e.to_string()))?;
    let job = Pass {
        scene,
        options,
        tiles: tiles(width, height, options.tile_size),
        progress,
        passes: passes.max,
    };
    let stats = match job.run(&pool, 0, &mut film, None)? {
        PassEnd::Done(s) => s,
        PassEnd::Cancelled(_) | PassEnd::TimeUp(_) => return Err(RenderError::Cancelled),
    };
    let mut current = Rendered {
        film,
        stats,
        passes: 1,
        ended: Ended::Done,
    };
    let mut next: Option<Film> = None;
    let mut sums: Option<Sums> = None;
    loop {
        if on_pass(&current) == Flow::Cancel {
            current.ended = Ended::Cancelled;
            break;
        }
        let done = current.passes;
        if done >= max {
            break;
        }
        if let Some(deadline) = deadline {
            // No pass is started that would end after the limit at the mean pace.
            let now = Instant::now();
            let mean = now.duration_since(start) / done;
            if now.checked_add(mean).is_none_or(|end| end > deadline) {
                current.ended = Ended::TimeLimit;
                break;
            }
        }
        let pass_film = match &mut next {
            Some(f) => f,
            None => next.insert(Film::with_aovs(width, height, aovs).map_err(RenderError::Film)?),
        };
        let end = job.run(&pool, done, pass_film, deadline)?;
        match end {
            PassEnd::Done(s) => {
                current.stats.merge(&s);
                let sums = match &mut sums {
                    Some(s) => s,
                    None => sums.insert(Sums::of(&current.film).map_err(RenderError::Film)?),
                };
                sums.add(pass_film);
                current.passes += 1;
                sums.mean_into(&mut current.film, current.passes);
            }
            PassEnd::Cancelled(s) | PassEnd::TimeUp(s) => {
                current.stats.merge(&s);
                current.ended = if matches!(end, PassEnd::TimeUp(_)) {
                    Ended::TimeLimit
                } else {
                    Ended::Cancelled
                };
                break;
            }
        }
    }
    Ok(current)
}

/// The sums of the passes' pixels, colour and AOV channels, in 64-bit floats: exact
/// for any number of passes a render makes, so the mean does not depend on how the
/// passes were grouped, only on their number.
struct Sums {
    color: Vec<[f64; 3]>,
    layers: Vec<Vec<f64>>,
}

impl Sums {
    /// The sums of one pass: `film`'s values.
    fn of(film: &Film) -> Result<Sums, FilmError> {
        let oom = |n: usize| FilmError::OutOfMemory {
            width: film.width(),
            height: film.height(),
            bytes: n as u64 * 8,
        };
        let mut color = Vec::new();
        color
            .try_reserve_exact(film.pixels().len())
            .map_err(|_| oom(film.pixels().len() * 3))?;
        color.extend(film.pixels().iter().map(|p| p.map(f64::from)));
        let mut layers = Vec::new();
        for l in film.layers() {
            let mut v = Vec::new();
            v.try_reserve_exact(l.data.len())
                .map_err(|_| oom(l.data.len()))?;
            v.extend(l.data.iter().map(|&x| f64::from(x)));
            layers.push(v);
        }
        Ok(Sums { color, layers })
    }

    /// Adds one pass's film.
    fn add(&mut self, film: &Film) {
        for (s, p) in self.color.iter_mut().zip(film.pixels()) {
            for k in 0..3 {
                s[k] += f64::from(p[k]);
            }
        }
        for (s, l) in self.layers.iter_mut().zip(film.layers()) {
            for (s, &x) in s.iter_mut().zip(&l.data) {
                *s += f64::from(x);
            }
        }
    }

    /// The mean of `passes` passes into `film`.
    fn mean_into(&self, film: &mut Film, passes: u32) {
        let n = f64::from(passes);
        for (p, s) in film.pixels_mut().iter_mut().zip(&self.color) {
            *p = to_film(s.map(|x| x / n));
        }
        for (l, s) in film.layers_mut().iter_mut().zip(&self.layers) {
            for (x, &v) in l.data.iter_mut().zip(s) {
                *x = (v / n) as f32;
            }
        }
    }
}

/// How a pass ended, with the rays it cast.
enum PassEnd {
    Done(RayStats),
    /// The progress callback asked to stop.
    Cancelled(RayStats),
    /// The deadline came before the pass was done.
    TimeUp(RayStats),
}

/// What every pass of a render shares.
struct Pass<'a> {
    scene: &'a Scene,
    options: &'a RenderOptions,
    tiles: Vec<Tile>,
    progress: &'a (dyn Fn(Progress) -> Flow + Sync),
    passes: Option<u32>,
}

impl Pass<'_> {
    /// Renders pass `pass` (from 0) into `film` on `pool`, stopping early when the
    /// progress callback asks to or `deadline` passes. A pass that did not end
    /// [`PassEnd::Done`] leaves `film` partly written.
    fn run(
        &self,
        pool: &rayon::ThreadPool,
        pass: u32,
        film: &mut Film,
        deadline: Option<Instant>,
    ) -> Result<PassEnd, RenderError> {
        let scene = self.scene;
        let width = film.width() as usize;
        let total = self.tiles.len();
        let done = AtomicUsize::new(0);
        let cancelled = AtomicBool::new(false);
        let timed_out = AtomicBool::new(false);
        let aov_n = film.aov_channels();
        let film = std::sync::Mutex::new(film);
        let tile_pixels = self.tiles.iter().map(Tile::pixel_count).max().unwrap_or(0);
        let stats: Result<RayStats, FilmError> = pool.install(|| {
            self.tiles
                .par_iter()
                .map_init(
                    || {
                        // Reserved once per thread, fallibly: the tile side is the caller's.
                        let mut out: Vec<[f32; 3]> = Vec::new();
                        let mut aovs: Vec<f32> = Vec::new();
                        let ok = out.try_reserve_exact(tile_pixels).is_ok()
                            && aovs.try_reserve_exact(tile_pixels * aov_n).is_ok();
                        (Vec::new(), out, aovs, ok)
                    },
                    |(samples, out, aovs, ok), &tile| {
                        if !*ok {
                            return Err(FilmError::OutOfMemory {
                                width: tile.x1 - tile.x0,
                                height: tile.y1 - tile.y0,
                                bytes: tile_pixels as u64 * (12 + 4 * aov_n as u64),
                            });
                        }
                        if cancelled.load(Ordering::Relaxed) || timed_out.load(Ordering::Relaxed) {
                            return Ok(RayStats::default());
                        }
                        if deadline.is_some_and(|d| Instant::now() >= d) {
                            timed_out.store(true, Ordering::Relaxed);
                            return Ok(RayStats::default());
                        }
                        out.clear();
                        out.resize(tile.pixel_count(), [0.0f32; 3]);
                        aovs.clear();
                        aovs.resize(tile.pixel_count() * aov_n, 0.0);
                        let seed = self.options.seed;
                        let stats = render_tile_pass(scene, seed, pass, tile, out, aovs, samples);
                        {
                            // A panicking thread cannot leave the film half-copied in a
                            // way that matters: the render fails as a whole then.
                            let mut film = film.lock().unwrap_or_else(|e| e.into_inner());
                            copy_tile(&mut film, width, tile, out, aovs);
                        }
                        let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                        let p = Progress {
                            tiles_done: n,
                            tiles_total: total,
                            pass: pass + 1,
                            passes: self.passes,
                        };
                        if (self.progress)(p) == Flow::Cancel {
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
        Ok(if cancelled.load(Ordering::Relaxed) {
            PassEnd::Cancelled(stats)
        } else if timed_out.load(Ordering::Relaxed) {
            PassEnd::TimeUp(stats)
        } else {
            PassEnd::Done(stats)
        })
    }
}

/// Copies a rendered tile, colour and AOV channels, into its place in `film`.
fn copy_tile(film: &mut Film, width: usize, tile: Tile, out: &[[f32; 3]], aovs: &[f32]) {
    let tw = (tile.x1 - tile.x0) as usize;
    let pixels = film.pixels_mut();
    for (r, src) in out.chunks_exact(tw).enumerate() {
        let start = (tile.y0 as usize + r) * width + tile.x0 as usize;
        pixels[start..start + tw].copy_from_slice(src);
    }
    if aovs.is_empty() {
        return;
    }
    // The tile's AOV channels are interleaved per pixel, the film's apart per layer.
    let n: usize = film.layers().iter().map(|l| l.aov.channels()).sum();
    let mut offset = 0;
    for layer in film.layers_mut() {
        let c = layer.aov.channels();
        for (k, px) in aovs.chunks_exact(n).enumerate() {
            let (r, col) = (k / tw, k % tw);
            let i = (tile.y0 as usize + r) * width + tile.x0 as usize + col;
            layer.data[i * c..(i + 1) * c].copy_from_slice(&px[offset..offset + c]);
        }
        offset += c;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Integrator;
    use crate::ray::RayLanes;
    use crate::scene::Syntax;
    use proptest::prelude::*;

    #[test]
    fn a_time_limit_is_more_than_zero_and_at_most_a_year() {
        assert_eq!(Passes::time_limit_of(0.25), Ok(Duration::from_millis(250)));
        assert_eq!(
            Passes::time_limit_of(31_536_000.0),
            Ok(Duration::from_secs(31_536_000))
        );
        for bad in [0.0, -1.0, 31_536_000.5, f64::NAN, f64::INFINITY] {
            assert!(Passes::time_limit_of(bad).is_err(), "{bad}");
        }
    }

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
            let mut at = TileAt {
                seed: 7,
                pass: 0,
                tile,
                out: o,
                aovs: &mut [],
            };
            let stats = match &scene.camera {
                AnyCamera::Orthographic(c) => tile_with(scene, c, &mut at, &[], s, paths),
                AnyCamera::Pinhole(c) => tile_with(scene, c, &mut at, &[], s, paths),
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
        let pixels = PixelSamples::new(scene, seed, 0);
        assert!(!pixels.spread, "the box filter");
        let mut samples = vec![[0.0; 2]; scene.image.samples as usize];
        let mut stats = RayStats::default();
        let mut out = vec![];
        for row in tile.y0..tile.y1 {
            for col in tile.x0..tile.x1 {
                let mut rng = pixels.fill(col, row, &mut samples);
                let mut tracer = Tracer::new(&scene.world, scene.integrator, &mut rng, &mut stats)
                    .stratified(samples.len());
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
