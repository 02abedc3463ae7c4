//! `raggio render`.

use crate::interrupt;
use crate::output::Target;
use crate::progress::Bar;
use crate::stream::{self, printable};
use crate::{Failure, Stop};
use clap::Args;
use raggio::render::{render, Flow, Progress, RenderOptions};
use raggio::scene::{check_resolution, Scene};
use std::path::PathBuf;
use std::time::Instant;

/// The most threads `--threads` accepts: more cores than machines have, and few enough
/// to start quickly (a hundred thousand threads took over a minute to start).
const MAX_THREADS: u32 = 1024;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The scene file (.toml, .json, or .nff for an NFF scene).
    scene: PathBuf,
    /// The image to write: .png (8-bit sRGB), .pfm or .exr (linear float). It must be
    /// a file name in an existing, writable directory, and neither the scene nor any
    /// file the scene reads (meshes, MTLs, textures, maps); all but the last are checked
    /// before the scene is loaded.
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// Image width in pixels. Keeps the view window's width and rescales the pixel size;
    /// without --height, the height follows the window's aspect ratio.
    #[arg(long, value_name = "W", value_parser = clap::value_parser!(u32).range(1..))]
    width: Option<u32>,
    /// Image height in pixels. With --width, sets the height at the new pixel size;
    /// alone, keeps the window's height and rescales the pixel size.
    #[arg(long, value_name = "H", value_parser = clap::value_parser!(u32).range(1..))]
    height: Option<u32>,
    /// Samples per pixel (overrides `samples` in `[image]`); 1 is the pixel centre.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=i64::from(raggio::scene::MAX_SAMPLES)))]
    samples: Option<u32>,
    /// Worker threads; 0 uses every core. The image is identical for any count.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = clap::value_parser!(u32).range(..=i64::from(MAX_THREADS)))]
    threads: u32,
    /// Seed of the random sample patterns; the same seed gives the same image.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// Print nothing but errors: no progress bar, no summary line.
    #[arg(short, long)]
    quiet: bool,
    #[command(flatten)]
    limits: crate::limits::LimitArgs,
}

pub fn run(args: &RenderArgs) -> Result<(), Stop> {
    // Every argument is checked before the scene is loaded, so that a mistake in one
    // costs no load and no render.
    let target = Target::new(&args.output)?;
    let overrides = Overrides::new(args.width, args.height)?;
    target.refuse_inputs([&args.scene])?;
    // Loading builds the acceleration structures in parallel: on as many threads as
    // the render will use.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads as usize)
        .build()
        .map_err(|e| Failure(format!("--threads: {e}")))?;
    // Loading (parsing, mesh files, acceleration structures) is part of the wait, so
    // the summary reports it apart from the render.
    let load_start = Instant::now();
    let mut scene = pool
        .install(|| Scene::load_with(&args.scene, &args.limits.limits()))
        .map_err(|e| Failure(e.to_string()))?;
    let load_seconds = load_start.elapsed().as_secs_f64();
    target.refuse_inputs(&scene.inputs)?;
    if let Some(o) = &overrides {
        o.apply(&mut scene)?;
    }
    if let Some(n) = args.samples {
        scene
            .set_samples(n)
            .map_err(|m| Failure(format!("--samples: {m}")))?;
    }
    let options = RenderOptions {
        threads: args.threads as usize,
        seed: args.seed,
        ..RenderOptions::default()
    };

    // From here on a SIGINT or SIGTERM stops the render or the write cleanly.
    interrupt::install()?;
    let bar = Bar::new(args.quiet);
    let on_progress = |p: Progress| {
        bar.update(p);
        if interrupt::pending().is_some() {
            Flow::Cancel
        } else {
            Flow::Continue
        }
    };
    let start = Instant::now();
    let rendered = render(&scene, &options, &on_progress);
    let seconds = start.elapsed().as_secs_f64();
    let bar_result = bar.finish();
    if let Some(signal) = interrupt::pending() {
        return Err(Stop::Signal(signal));
    }
    let rendered = rendered.map_err(|e| Failure(e.to_string()))?;

    let bytes = rendered
        .film
        .encode(target.format, &scene.encoding)
        .map_err(|e| Failure(e.to_string()))?;
    if let Some(signal) = interrupt::pending() {
        return Err(Stop::Signal(signal));
    }
    let out = target.path.clone();
    target.write(&bytes)?;
    if let Some(signal) = interrupt::pending() {
        return Err(Stop::Signal(signal));
    }
    // The image is written; a standard error that failed under the bar fails the
    // command now, and the summary is not tried.
    bar_result?;

    if !args.quiet {
        let s = rendered.stats;
        let mrays = s.total() as f64 / seconds.max(1e-9) / 1e6;
        let line = format!(
            "{} → {}: {}×{}, {} spp, loaded in {:.3} s, rendered in {:.3} s; \
             rays: {} primary, {} shadow; {:.1} Mrays/s\n",
            printable(&args.scene.display().to_string()),
            printable(&out.display().to_string()),
            scene.image.width,
            scene.image.height,
            scene.image.samples,
            load_seconds,
            seconds,
            s.primary,
            s.shadow,
            mrays
        );
        stream::err(&line)?;
    }
    Ok(())
}

/// `--width` and `--height`, named in every error they cause.
struct Overrides {
    width: Option<u32>,
    height: Option<u32>,
    /// The flags as given, e.g. `--width 800 --height 600`.
    flags: String,
}

impl Overrides {
    /// Checks what can be checked before the scene is loaded: both flags together, or
    /// one alone (which is at least one pixel in the other direction), against the
    /// library's pixel limit.
    fn new(width: Option<u32>, height: Option<u32>) -> Result<Option<Overrides>, Failure> {
        let (flags, w, h) = match (width, height) {
            (None, None) => return Ok(None),
            (Some(w), Some(h)) => (format!("--width {w} --height {h}"), w, h),
            (Some(w), None) => (format!("--width {w}"), w, 1),
            (None, Some(h)) => (format!("--height {h}"), 1, h),
        };
        check_resolution(w, h).map_err(|e| match (width, height) {
            (Some(_), Some(_)) => Failure(format!("{flags}: {e}; found {w}×{h}")),
            _ => Failure(format!("{flags}: {e}; found at least {w}×{h}")),
        })?;
        Ok(Some(Overrides {
            width,
            height,
            flags,
        }))
    }

    /// Sets the resolution; the film must fit too (a stereo camera's is wider).
    fn apply(&self, scene: &mut Scene) -> Result<(), Failure> {
        let fail = |m: String| Failure(format!("{}: {m}", self.flags));
        scene
            .set_resolution(self.width, self.height)
            .map_err(fail)?;
        let (fw, fh) = scene.film_size();
        check_resolution(fw, fh).map_err(|e| fail(format!("{e}; the film would be {fw}×{fh}")))
    }
}
