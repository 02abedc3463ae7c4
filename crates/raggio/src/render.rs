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
use crate::filter::Reconstruct;
use crate::integrator::Tracer;
use crate::ray::RayStats;
use crate::sampling::{Pcg32, Sampler};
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
        AnyCamera::Orthographic(c) => tile_with(scene, c, seed, tile, out, samples),
        AnyCamera::Pinhole(c) => tile_with(scene, c, seed, tile, out, samples),
        AnyCamera::ThinLens(c) => tile_with(scene, c, seed, tile, out, samples),
        AnyCamera::Fisheye(c) => tile_with(scene, c, seed, tile, out, samples),
        AnyCamera::Spherical(c) => tile_with(scene, c, seed, tile, out, samples),
        AnyCamera::Stereo(c) => tile_with(scene, c, seed, tile, out, samples),
    }
}

/// [`render_tile`] with the scene's camera `camera`, of a concrete type.
fn tile_with<C: Camera>(
    scene: &Scene,
    camera: &C,
    seed: u64,
    tile: Tile,
    out: &mut [[f32; 3]],
    samples: &mut Vec<[f64; 2]>,
) -> RayStats {
    let vp = scene.view_plane();
    let (film_width, _) = scene.film_size();
    let spp = scene.image.samples as usize;
    samples.resize(spp, [0.0; 2]);
    let sampler = scene.image.sampler;
    let filter = scene.image.filter;
    // The box over the pixel (the default) takes the samples as they are and averages
    // them: no per-sample work beyond the seed's. Other filters spread the samples over
    // their support (one sample stays the pixel centre); those that are not sampled in
    // proportion to themselves also weigh each sample (see `crate::filter`).
    let spread = spp > 1 && !filter.is_pixel_box();
    let weighted = spread && !filter.equal_weights();
    let uses_lens = camera.uses_lens();
    let mut stats = RayStats::default();
    let mut i = 0;
    for row in tile.y0..tile.y1 {
        for col in tile.x0..tile.x1 {
            let index = u64::from(row) * u64::from(film_width) + u64::from(col);
            let mut rng = Pcg32::new(seed, index);
            sampler.pixel_samples(&mut rng, samples);
            if spread {
                for s in samples.iter_mut() {
                    let p = filter.sample(*s);
                    *s = [0.5 + p[0], 0.5 + p[1]];
                }
            }
            let mut tracer = Tracer {
                world: &scene.world,
                integrator: scene.integrator,
                depth: 0,
                rng: &mut rng,
                stats: &mut stats,
            };
            let mut sum = Color::BLACK;
            let (mut weighted_sum, mut weight_sum) = (Color::BLACK, 0.0);
            let mut add = |l: Color, offset: [f64; 2]| {
                sum += l;
                if weighted {
                    let w = filter.weight([offset[0] - 0.5, offset[1] - 0.5]);
                    weighted_sum += l * w;
                    weight_sum += w;
                }
            };
            let ray_at = |offset, lens| {
                camera.generate_ray(
                    &vp,
                    &CameraSample {
                        col,
                        row,
                        offset,
                        lens,
                    },
                )
            };
            // Without a lens no random number is drawn between two samples' rays, so
            // they can be traced as a pair (`World::nearest_t2`) and shaded in order:
            // the same image, bit for bit.
            let mut paired = 0;
            if !uses_lens {
                for pair in samples.chunks_exact(2) {
                    let (a, b) = (pair[0], pair[1]);
                    match (ray_at(a, [0.5; 2]), ray_at(b, [0.5; 2])) {
                        (Some(ra), Some(rb)) => {
                            let [la, lb] = tracer.trace_primary2(&[ra, rb]);
                            add(la, a);
                            add(lb, b);
                        }
                        (ra, rb) => {
                            for (ray, offset) in [(ra, a), (rb, b)] {
                                add(
                                    ray.map_or(scene.world.background, |r| {
                                        tracer.trace_primary(&r)
                                    }),
                                    offset,
                                );
                            }
                        }
                    }
                }
                paired = samples.len() / 2 * 2;
            }
            for &offset in &samples[paired..] {
                let lens = if uses_lens {
                    tracer.next_2d()
                } else {
                    [0.5; 2]
                };
                let l = match ray_at(offset, lens) {
                    Some(ray) => tracer.trace_primary(&ray),
                    None => scene.world.background,
                };
                add(l, offset);
            }
            // The box filter: the mean of the pixel's samples (RTFGU §4.1). A weighted
            // filter: Σ wᵢ Lᵢ / Σ wᵢ (pbrt-v4 §8.8.1), falling back to the mean in the
            // rare case that negative lobes (Mitchell) leave no positive total weight.
            let c = if spp == 1 {
                sum
            } else if weighted && weight_sum > 0.0 {
                weighted_sum / weight_sum
            } else {
                sum / spp as f64
            };
            out[i] = [c.r as f32, c.g as f32, c.b as f32];
            i += 1;
        }
    }
    stats
}

/// A rendered tile: where it goes, its pixels and the rays it cast.
type TileResult = (Tile, Vec<[f32; 3]>, RayStats);

/// Renders the whole image on a pool of `options.threads` threads made for this call,
/// calling `progress` after each tile (from whichever thread finished it). The
/// callback returns [`Flow::Cancel`] to stop the render.
pub fn render(
    scene: &Scene,
    options: &RenderOptions,
    progress: &(dyn Fn(Progress) -> Flow + Sync),
) -> Result<Rendered, RenderError> {
    let (width, height) = scene.film_size();
    let mut film = Film::new(width, height).map_err(RenderError::Film)?;
    let all = tiles(width, height, options.tile_size);
    let total = all.len();
    let done = AtomicUsize::new(0);
    let cancelled = AtomicBool::new(false);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| RenderError::Threads(e.to_string()))?;
    let results: Vec<Option<TileResult>> = pool.install(|| {
        all.par_iter()
            .map_init(Vec::new, |samples, &tile| {
                if cancelled.load(Ordering::Relaxed) {
                    return None;
                }
                let mut out = vec![[0.0f32; 3]; tile.pixel_count()];
                let stats = render_tile(scene, options.seed, tile, &mut out, samples);
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                let p = Progress {
                    tiles_done: n,
                    tiles_total: total,
                };
                if progress(p) == Flow::Cancel {
                    cancelled.store(true, Ordering::Relaxed);
                }
                Some((tile, out, stats))
            })
            .collect()
    });
    if cancelled.load(Ordering::Relaxed) {
        return Err(RenderError::Cancelled);
    }
    let mut stats = RayStats::default();
    let width = width as usize;
    let pixels = film.pixels_mut();
    for (tile, out, s) in results.into_iter().flatten() {
        stats.merge(&s);
        let tw = (tile.x1 - tile.x0) as usize;
        for (r, src) in out.chunks_exact(tw).enumerate() {
            let start = (tile.y0 as usize + r) * width + tile.x0 as usize;
            pixels[start..start + tw].copy_from_slice(src);
        }
    }
    Ok(Rendered { film, stats })
}

#[cfg(test)]
mod tests {
    use super::*;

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
