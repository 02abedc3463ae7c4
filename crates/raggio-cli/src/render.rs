//! `raggio render`.

use crate::output::Target;
use crate::Failure;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use raggio::render::{render, Flow, Progress, RenderOptions};
use raggio::scene::Scene;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// The most threads `--threads` accepts: more cores than machines have, and few enough
/// to start quickly (a hundred thousand threads took over a minute to start).
const MAX_THREADS: u32 = 1024;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The scene file (.toml, .json, or .nff for an NFF scene).
    scene: PathBuf,
    /// The image to write: .png (8-bit sRGB), .pfm or .exr (linear float).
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

pub fn run(args: &RenderArgs) -> Result<(), Failure> {
    let target = Target::new(&args.output)?;
    // Loading builds the acceleration structures in parallel: on as many threads as
    // the render will use.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads as usize)
        .build()
        .map_err(|e| Failure(format!("--threads: {e}")))?;
    let mut scene = pool
        .install(|| Scene::load_with(&args.scene, &args.limits.limits()))
        .map_err(|e| Failure(e.to_string()))?;
    if args.width.is_some() || args.height.is_some() {
        let flag = if args.width.is_some() {
            "--width"
        } else {
            "--height"
        };
        scene
            .set_resolution(args.width, args.height)
            .map_err(|m| Failure(format!("{flag}: {m}")))?;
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

    let bar = if !args.quiet && std::io::stderr().is_terminal() {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} rendering [{bar:40}] {percent:>3}% {elapsed_precise} (eta {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        Some(bar)
    } else {
        None
    };
    let on_progress = |p: Progress| {
        if let Some(bar) = &bar {
            bar.set_length(p.tiles_total as u64);
            bar.set_position(p.tiles_done as u64);
        }
        Flow::Continue
    };

    let start = Instant::now();
    let rendered = render(&scene, &options, &on_progress).map_err(|e| Failure(e.to_string()))?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }

    let bytes = rendered
        .film
        .encode(target.format, &scene.encoding)
        .map_err(|e| Failure(e.to_string()))?;
    target.write(&bytes)?;

    if !args.quiet {
        let s = rendered.stats;
        let mrays = s.total() as f64 / seconds.max(1e-9) / 1e6;
        eprintln!(
            "{} → {}: {}×{}, {} spp, {:.3} s; rays: {} primary, {} shadow; {:.1} Mrays/s",
            args.scene.display(),
            target.path.display(),
            scene.image.width,
            scene.image.height,
            scene.image.samples,
            seconds,
            s.primary,
            s.shadow,
            mrays
        );
    }
    Ok(())
}
