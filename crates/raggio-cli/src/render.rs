//! `raggio render`.

use crate::interrupt;
use crate::output::{Output, Target};
use crate::progress::{Bar, Spinner};
use crate::stream::{self, printable};
use crate::{Failure, Stop};
use clap::Args;
use raggio::film::{Aov, ImageFormat};
use raggio::render::{render_passes, Ended, Flow, Passes, Progress, RenderOptions};
use raggio::scene::{check_resolution, LoadProgress, Scene};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The most threads `--threads` accepts: the library's bound.
const MAX_THREADS: u32 = raggio::render::MAX_THREADS as u32;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The scene file (.toml, .json, or .nff for an NFF scene); `-` reads a TOML scene
    /// from standard input, whose relative file names resolve from the current
    /// directory.
    scene: PathBuf,
    /// The image to write: .png (8-bit sRGB, or 16-bit with `[image] bit_depth = 16`),
    /// .jpg or .jpeg (quality 90), .pfm or .exr (linear float). It must be a file name in
    /// an existing, writable directory, and neither the scene nor any file the scene
    /// reads (meshes, MTLs, textures, maps); all but the last are checked before the
    /// scene is loaded. `-` writes the image to standard output (not a terminal) once it
    /// is encoded whole; `DIR/` (with its `/`) writes DIR/STEM.png, STEM the scene's
    /// file stem (`stdin` for `-`).
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// The image format: needed only for `-o -` (PNG without it) or `-o DIR/`; with a
    /// file OUT it must agree with OUT's extension (it never overrides it).
    #[arg(long, value_name = "FORMAT", value_parser = parse_format)]
    format: Option<ImageFormat>,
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
    /// Render passes of the scene's samples per pixel until SECONDS have passed (at
    /// least one pass; none is started that would end after the limit, and one
    /// still running at it is dropped). The image is the mean of the passes, the same
    /// for the same number of passes (see --passes).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    time_limit: Option<f64>,
    /// Render N passes of the scene's samples per pixel (N × samples in all), each
    /// with its own random streams: the image of N passes is the same however they
    /// were asked for. With --time-limit, at most N.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    passes: Option<u32>,
    /// Print nothing but errors and warnings: no progress bar, no summary line.
    #[arg(short, long)]
    quiet: bool,
    #[command(flatten)]
    limits: crate::limits::LimitArgs,
}

pub fn run(args: &RenderArgs) -> Result<(), Stop> {
    // Every argument is checked before the scene is loaded, so that a mistake in one
    // costs no load and no render.
    let stdin = args.scene.as_os_str() == "-";
    let stem = match stdin {
        true => "stdin".into(),
        false => args.scene.file_stem().unwrap_or_default().to_string_lossy(),
    };
    let output = Output::new(&args.output, args.format, &stem)?;
    let overrides = Overrides::new(args.width, args.height)?;
    if !stdin {
        output.refuse_inputs([&args.scene])?;
    }
    // Loading builds the acceleration structures in parallel: on as many threads as
    // the render will use.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads as usize)
        .build()
        .map_err(|e| Failure(format!("--threads: {e}")))?;
    // Loading (parsing, mesh files, acceleration structures) is part of the wait, so
    // the summary reports it apart from the render.
    let load_start = Instant::now();
    let shown_scene = match stdin {
        true => "<stdin>".to_owned(),
        false => args.scene.display().to_string(),
    };
    let spinner = Spinner::new(args.quiet, &shown_scene);
    let report: LoadProgress = {
        let s = spinner.clone();
        std::sync::Arc::new(move |step| s.step(step))
    };
    let limits = args.limits.limits();
    let loaded = pool.install(|| match stdin {
        true => Scene::read_reporting(
            std::io::stdin().lock(),
            &shown_scene,
            &limits,
            Some(&report),
        ),
        false => Scene::load_reporting(&args.scene, &limits, Some(&report)),
    });
    spinner.finish()?;
    let mut scene = loaded.map_err(|e| Failure(e.to_string()))?;
    let load_seconds = load_start.elapsed().as_secs_f64();
    crate::check::warn(&scene.warnings)?;
    output.refuse_inputs(&scene.inputs)?;
    if let Some(o) = &overrides {
        o.apply(&mut scene)?;
    }
    if let Some(n) = args.samples {
        scene
            .set_samples(n)
            .map_err(|m| Failure(format!("--samples: {m}")))?;
    }
    // After --width and --height: a JPEG's size limit is the film's.
    check_format(&output, &scene)?;
    // The AOVs' files beside a PNG, JPEG or PFM (an EXR has them inside), checked as
    // OUT is.
    let extra = aov_targets(&output, &scene)?;
    for (_, t) in &extra {
        t.refuse_inputs([&args.scene])?;
        t.refuse_inputs(&scene.inputs)?;
    }
    let options = RenderOptions {
        threads: args.threads as usize,
        seed: args.seed,
        ..RenderOptions::default()
    };
    let time_limit = args.time_limit.map(Duration::from_secs_f64);
    let passes = Passes {
        max: match (args.passes, time_limit) {
            (None, Some(_)) => None,
            (n, _) => Some(n.unwrap_or(1)),
        },
        time_limit,
    };

    // From here on a SIGINT or SIGTERM stops the render or the write cleanly.
    interrupt::install()?;
    let bar = Bar::new(args.quiet, time_limit);
    let on_progress = |p: Progress| {
        bar.update(p);
        if interrupt::pending().is_some() {
            Flow::Cancel
        } else {
            Flow::Continue
        }
    };
    let start = Instant::now();
    let rendered = render_passes(&scene, &options, &passes, &on_progress, &mut |_| {
        Flow::Continue
    });
    let seconds = start.elapsed().as_secs_f64();
    let bar_result = bar.finish();
    if let Some(signal) = interrupt::pending() {
        return Err(Stop::Signal(signal));
    }
    let rendered = rendered.map_err(|e| Failure(e.to_string()))?;
    if rendered.ended == Ended::Cancelled {
        // Only a signal cancels here, and it was seen above; never write a render
        // that stopped for another reason as though it were complete.
        return Err(Stop::Failure(Failure("render cancelled".to_owned())));
    }

    // Every file is encoded before any is written, so that a failure to encode one
    // writes none; then the AOV files, and OUT last: each is put in place whole.
    let bytes = rendered
        .film
        .encode(output.format(), &scene.encoding)
        .map_err(|e| Failure(e.to_string()))?;
    let mut extra_bytes = Vec::with_capacity(extra.len());
    for (aov, t) in &extra {
        let b = rendered
            .film
            .encode_layer(*aov, t.format, &scene.encoding)
            .unwrap_or_else(|| Ok(Vec::new()))
            .map_err(|e| Failure(format!("{}: {e}", t.path.display())))?;
        extra_bytes.push(b);
    }
    if let Some(signal) = interrupt::pending() {
        return Err(Stop::Signal(signal));
    }
    for ((_, t), b) in extra.into_iter().zip(&extra_bytes) {
        t.write(b)?;
        if let Some(signal) = interrupt::pending() {
            return Err(Stop::Signal(signal));
        }
    }
    let out = match &output {
        Output::File(t) => t.path.display().to_string(),
        Output::Stdout(_) => "standard output".to_owned(),
    };
    match output {
        Output::File(t) => t.write(&bytes)?,
        // The image is complete in memory: one write, so a reader sees it whole or,
        // if it stops early, a prefix of a complete image, never a half-encoded one.
        Output::Stdout(_) => stream::out_bytes(&bytes)?,
    }
    if let Some(signal) = interrupt::pending() {
        return Err(Stop::Signal(signal));
    }
    // The image is written; a standard error that failed under the bar fails the
    // command now, and the summary is not tried.
    bar_result?;

    if !args.quiet {
        let s = rendered.stats;
        let mrays = s.total() as f64 / seconds.max(1e-9) / 1e6;
        // One pass as before; several as `P passes × S spp = T spp`.
        let spp = if args.passes.is_none() && args.time_limit.is_none() {
            format!("{}", scene.image.samples)
        } else {
            let n = rendered.passes;
            format!(
                "{n} pass{} × {} spp = {}",
                if n == 1 { "" } else { "es" },
                scene.image.samples,
                u64::from(n) * u64::from(scene.image.samples)
            )
        };
        let line = format!(
            "{} → {}: {}×{}, {} spp, loaded in {:.3} s, rendered in {:.3} s; \
             rays: {} primary, {} secondary, {} shadow; {:.1} Mrays/s\n",
            printable(&shown_scene),
            printable(&out),
            // The film's size: a stereo pair's is both eyes and the gap.
            scene.film_size().0,
            scene.film_size().1,
            spp,
            load_seconds,
            seconds,
            s.primary,
            s.secondary,
            s.shadow,
            mrays
        );
        stream::err(&line)?;
    }
    Ok(())
}

/// `--format`: a format's name, as [`ImageFormat::name`] gives it (`jpg` too).
fn parse_format(s: &str) -> Result<ImageFormat, String> {
    let s = s.to_ascii_lowercase();
    ImageFormat::ALL
        .into_iter()
        .find(|f| f.name() == s || f.extension() == s)
        .ok_or_else(|| "expected one of png, jpeg, pfm, exr".to_owned())
}

/// What only the loaded scene tells about OUT's format: a JPEG has 8 bits and at most
/// 65535 pixels a side, and standard output cannot take the AOVs' files beside OUT.
fn check_format(output: &Output, scene: &Scene) -> Result<(), Failure> {
    let format = output.format();
    let shown = match output {
        Output::File(t) => t.path.display().to_string(),
        Output::Stdout(_) => "-".to_owned(),
    };
    let fail = |m: String| Failure(format!("--output {shown}: {m}"));
    if format == ImageFormat::Jpeg {
        if scene.encoding.bit_depth != 8 {
            return Err(fail(format!(
                "a JPEG has 8 bits a channel, and the scene asks for [image] bit_depth = {}; \
                 write a PNG",
                scene.encoding.bit_depth
            )));
        }
        let (w, h) = scene.film_size();
        let max = raggio::film::JPEG_MAX_SIDE;
        if w > max || h > max {
            return Err(fail(format!(
                "a JPEG is at most {max} pixels a side, and the image is {w}×{h}"
            )));
        }
    }
    if matches!(output, Output::Stdout(_))
        && format != ImageFormat::Exr
        && !scene.image.aovs.is_empty()
    {
        return Err(fail(
            "the scene's aovs are written to files beside OUT, which standard output \
             has not; use --format exr (they are layers in it) or a file OUT"
                .to_owned(),
        ));
    }
    Ok(())
}

/// `--time-limit`: a number of seconds within [`Passes::time_limit_of`]'s bounds.
fn parse_seconds(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("expected a number of seconds, found `{s}`"))?;
    Passes::time_limit_of(v).map_err(|e| format!("{e}, found {s}"))?;
    Ok(v)
}

/// The file of each of the scene's AOVs beside a PNG, JPEG or PFM OUT:
/// `STEM.NAME.EXT` in OUT's directory (`out.png` → `out.albedo.png`); none for an EXR,
/// which has them as layers, or for standard output ([`check_format`]).
fn aov_targets(output: &Output, scene: &Scene) -> Result<Vec<(Aov, Target)>, Failure> {
    let Output::File(target) = output else {
        return Ok(Vec::new());
    };
    if target.format == ImageFormat::Exr {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for &aov in &scene.image.aovs {
        let path = aov_path(&target.path, aov);
        let t = Target::new(&path)
            .map_err(|Failure(m)| Failure(format!("the {} AOV's file: {m}", aov.name())))?;
        out.push((aov, t));
    }
    Ok(out)
}

/// `OUT` with `.NAME` before its extension.
fn aov_path(out: &Path, aov: Aov) -> PathBuf {
    let stem = out.file_stem().unwrap_or_default().to_string_lossy();
    let ext = out.extension().unwrap_or_default().to_string_lossy();
    out.with_file_name(format!("{stem}.{}.{ext}", aov.name()))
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
        scene
            .set_resolution(self.width, self.height)
            .map_err(|m| Failure(format!("{}: {m}", self.flags)))
    }
}
