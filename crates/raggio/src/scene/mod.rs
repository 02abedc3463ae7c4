//! The scene description: what is rendered, read from TOML or JSON files.
//!
//! The schema is documented key by key in `docs/scene-format.md`. Every error names the
//! file, the line and the key (see [`SceneError`]); unknown keys are errors.

mod doc;
mod echo;
mod error;
mod json;
mod limits;
mod lint;
mod load;
mod nff;
mod node;
mod reader;
mod summary;
mod toml;
mod warning;

pub use doc::{Doc, Matrix, NumKind};
pub use echo::escape_controls;
pub use error::{Pos, SceneError};
pub use limits::{Limits, DEFAULT_TEXELS, DEFAULT_TRIANGLES};
pub use nff::NFF_MAX_DEPTH;
pub use reader::{MAX_MAGNITUDE, MIN_MAGNITUDE};
pub use summary::summary;
pub use warning::{warning_lines, Warning};

use crate::camera::{AnyCamera, Camera, ViewPlane};
use crate::film::{Aov, Encoding, MAX_PIXELS};
use crate::filter::Filter;
use crate::input::{self, InputError, Kind};
use crate::integrator::Integrator;
use crate::sampling::SamplerKind;
use crate::world::World;
use std::path::{Path, PathBuf};

/// The most samples per pixel a scene may ask for.
pub const MAX_SAMPLES: u32 = 1 << 16;

/// The `[image]` settings: resolution, pixel size and sampling.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageSettings {
    /// Pixels per row (`hres`).
    pub width: u32,
    /// Rows (`vres`).
    pub height: u32,
    /// The side of a pixel in world units (`s`).
    pub pixel_size: f64,
    /// Samples per pixel; 1 is the pixel centre.
    pub samples: u32,
    /// The pattern of samples inside a pixel.
    pub sampler: SamplerKind,
    /// How the samples are combined into the pixel's value (the box over the pixel, the
    /// mean, unless the scene says otherwise).
    pub filter: Filter,
    /// The arbitrary output variables rendered beside the colour, in the order asked for
    /// (`aovs`; none by default).
    pub aovs: Vec<Aov>,
}

/// A complete scene: image settings, camera, world and the 8-bit encoding.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Resolution and sampling.
    pub image: ImageSettings,
    /// The camera.
    pub camera: AnyCamera,
    /// Objects, materials, lights, background.
    pub world: World,
    /// How 8-bit images are encoded (transfer curve, out-of-gamut colours).
    pub encoding: Encoding,
    /// How radiance is computed.
    pub integrator: Integrator,
    /// Every file the load read, in the order first read: the scene file itself (as
    /// given), then meshes, MTL libraries, image textures and environment maps (resolved
    /// against the scene's directory). Empty for parsed text that names no file.
    pub inputs: Vec<PathBuf>,
    /// What loads but is probably not meant, in the order found: settings the
    /// integrator ignores, a scene without light, an MTL library that is missing (see
    /// `docs/scene-format.md`, *Warnings*). The library does not print them.
    pub warnings: Vec<Warning>,
}

/// Where scene text came from: the name used in error messages, and the directory that
/// relative file names in the scene (image textures, meshes) are resolved against; with
/// the budgets of the load ([`Limits`]) and what it has used of them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Source {
    /// The file name as given, for messages.
    pub name: String,
    /// The directory of the scene file (the working directory for parsed strings).
    pub base: PathBuf,
    budget: limits::Budget,
}

impl Source {
    /// A source named `name` whose files are resolved against `base`, with the default
    /// [`Limits`].
    pub fn new(name: impl Into<String>, base: impl Into<PathBuf>) -> Source {
        Source {
            name: name.into(),
            base: base.into(),
            budget: limits::Budget::default(),
        }
    }

    /// The same source with the budgets `limits`.
    pub fn with_limits(mut self, limits: Limits) -> Source {
        self.budget.limits = limits;
        self
    }

    /// The budgets of loads from this source.
    pub fn limits(&self) -> Limits {
        self.budget.limits
    }

    pub(crate) fn budget(&self) -> &limits::Budget {
        &self.budget
    }

    /// The path of a file the scene refers to: absolute as given, relative to the
    /// scene's directory otherwise.
    pub fn resolve(&self, file: &str) -> PathBuf {
        self.base.join(file)
    }
}

impl std::ops::Deref for Source {
    type Target = str;
    fn deref(&self) -> &str {
        &self.name
    }
}

/// The syntax of a scene file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Syntax {
    /// TOML (the default, `.toml` and any other extension).
    Toml,
    /// JSON with the same schema (`.json`).
    Json,
    /// A whole scene in Haines' Neutral File Format (`.nff`), imported (see
    /// `docs/scene-format.md`, *NFF import*).
    Nff,
}

impl Syntax {
    /// The syntax a file's extension implies: `.json` is JSON, `.nff` NFF, anything
    /// else TOML.
    pub fn from_path(path: &Path) -> Syntax {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("json") => Syntax::Json,
            Some(e) if e.eq_ignore_ascii_case("nff") => Syntax::Nff,
            _ => Syntax::Toml,
        }
    }
}

impl Scene {
    /// Reads and validates a scene file, with the default [`Limits`].
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        Scene::load_with(path, &Limits::default())
    }

    /// Reads and validates a scene file; the images and meshes it names may use at most
    /// `limits`.
    pub fn load_with(path: &Path, limits: &Limits) -> Result<Scene, SceneError> {
        Scene::load_reporting(path, limits, None)
    }

    /// [`Scene::load_with`], telling `progress` what the load is doing as it goes (each
    /// file it reads, the index it builds), for a caller that shows it.
    pub fn load_reporting(
        path: &Path,
        limits: &Limits,
        progress: Option<&LoadProgress>,
    ) -> Result<Scene, SceneError> {
        let name = path.display().to_string();
        let bytes = input::read(path, Kind::SCENE).map_err(|e| read_error(&name, e))?;
        let base = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut source = Source::new(name, base).with_limits(*limits);
        source.budget.reporter = Reporter(progress.cloned());
        source.budget.read(path.to_path_buf());
        Scene::parse_bytes(&bytes, Syntax::from_path(path), &source)
    }

    /// Reads a TOML scene from a stream (standard input) to its end, within the cap of
    /// scene files; `name` is used in messages (`<stdin>`), and relative file names in
    /// the scene are resolved against the working directory.
    pub fn read_reporting(
        stream: impl std::io::Read,
        name: &str,
        limits: &Limits,
        progress: Option<&LoadProgress>,
    ) -> Result<Scene, SceneError> {
        let bytes = input::read_stream(stream, Kind::SCENE).map_err(|e| read_error(name, e))?;
        let mut source = Source::new(name, ".").with_limits(*limits);
        source.budget.reporter = Reporter(progress.cloned());
        Scene::parse_bytes(&bytes, Syntax::Toml, &source)
    }

    /// Decodes scene bytes and parses them. Decoded here rather than by
    /// `read_to_string` so the message can say where the first byte that is not UTF-8
    /// is.
    fn parse_bytes(bytes: &[u8], syntax: Syntax, source: &Source) -> Result<Scene, SceneError> {
        let text = std::str::from_utf8(bytes).map_err(|e| {
            let valid = &bytes[..e.valid_up_to()];
            let pos = std::str::from_utf8(valid)
                .ok()
                .map(|v| node::LineIndex::new(v).pos(v.len()));
            SceneError::new(&source.name, pos, None, "not a UTF-8 text file")
        })?;
        Scene::parse_source(text, syntax, source)
    }

    /// Parses and validates scene text; `name` is used in error messages, and relative
    /// file names in the scene are resolved against the working directory.
    pub fn parse(text: &str, syntax: Syntax, name: &str) -> Result<Scene, SceneError> {
        Scene::parse_source(text, syntax, &Source::new(name, "."))
    }

    /// Parses and validates scene text from `source` (within its limits).
    pub fn parse_source(text: &str, syntax: Syntax, source: &Source) -> Result<Scene, SceneError> {
        let scene = match syntax {
            Syntax::Toml => load::scene(&toml::parse(text, source)?, source)?,
            Syntax::Json => load::scene(&json::parse(text, source)?, source)?,
            Syntax::Nff => nff::scene(text, source)?,
        };
        Ok(scene.with_usage(source))
    }

    /// The scene with what its load read and warned about, from `source`'s budget.
    fn with_usage(mut self, source: &Source) -> Scene {
        let usage = source.budget.usage.borrow();
        self.inputs = usage.inputs.clone();
        // The readers' warnings (found while loading) before the scene's (found after).
        let mut warnings = usage.warnings.clone();
        warnings.append(&mut self.warnings);
        self.warnings = warnings;
        self
    }

    /// The view plane the image settings describe.
    pub fn view_plane(&self) -> ViewPlane {
        ViewPlane {
            width: self.image.width,
            height: self.image.height,
            pixel_size: self.image.pixel_size,
        }
    }

    /// The size of the rendered image: the view plane's, or larger for a camera that
    /// puts several views side by side (stereo).
    pub fn film_size(&self) -> (u32, u32) {
        self.camera.film_size(&self.view_plane())
    }

    /// Changes the resolution while keeping the view window: with a new width the window's
    /// width is kept and the pixel size rescaled (and, without a new height, the height
    /// follows the window's aspect ratio); with only a new height the window's height is
    /// kept. This is how one scene renders at 6×4 … 150×100 over the same window.
    ///
    /// The film must fit the pixel limit too ([`check_resolution`]): a stereo camera's
    /// is wider than the view plane. On an error the scene is left as it was.
    pub fn set_resolution(
        &mut self,
        width: Option<u32>,
        height: Option<u32>,
    ) -> Result<(), String> {
        let vp = self.view_plane();
        let (w, h, s) = match (width, height) {
            (None, None) => return Ok(()),
            (Some(w), h) => {
                let s = vp.window_width() / f64::from(w.max(1));
                let h = h.unwrap_or_else(|| (vp.window_height() / s).round().max(1.0) as u32);
                (w, h, s)
            }
            (None, Some(h)) => {
                let s = vp.window_height() / f64::from(h.max(1));
                let w = (vp.window_width() / s)
                    .round()
                    .max(1.0)
                    .min(f64::from(u32::MAX)) as u32;
                (w, h, s)
            }
        };
        check_resolution(w, h).map_err(|e| format!("{e}; found {w}×{h}"))?;
        if !(s > 0.0 && s.is_finite()) {
            return Err(format!("the pixel size for {w}×{h} would be {s}"));
        }
        let before = (self.image.width, self.image.height, self.image.pixel_size);
        (self.image.width, self.image.height, self.image.pixel_size) = (w, h, s);
        let (fw, fh) = self.film_size();
        if let Err(e) = check_resolution(fw, fh) {
            (self.image.width, self.image.height, self.image.pixel_size) = before;
            return Err(format!("{e}; the film would be {fw}×{fh}"));
        }
        Ok(())
    }

    /// Changes the samples per pixel.
    pub fn set_samples(&mut self, samples: u32) -> Result<(), String> {
        if samples == 0 || samples > MAX_SAMPLES {
            return Err(format!(
                "must be between 1 and {MAX_SAMPLES}, found {samples}"
            ));
        }
        self.image.samples = samples;
        Ok(())
    }
}

/// The message of a scene file that could not be read.
fn read_error(name: &str, e: InputError) -> SceneError {
    let msg = match e {
        InputError::NotFound => "no such file".to_owned(),
        e @ InputError::Io(_) => e.to_string(),
        e => format!("cannot read: {e}"),
    };
    SceneError::new(name, None, None, msg)
}

/// What a load is doing, told to a [`LoadProgress`] callback.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadStep<'a> {
    /// Reading (and, for a mesh, indexing) a file the scene names.
    Reading(&'a Path),
    /// Building the index over the scene's objects, once all are read.
    Indexing {
        /// The objects indexed.
        objects: usize,
    },
}

/// A callback told each [`LoadStep`] of a load (the CLI's spinner).
pub type LoadProgress = std::sync::Arc<dyn Fn(LoadStep<'_>) + Send + Sync>;

/// A [`LoadProgress`] or none, as a field of a [`Source`]: not part of its identity.
#[derive(Clone, Default)]
pub(crate) struct Reporter(pub(crate) Option<LoadProgress>);

impl std::fmt::Debug for Reporter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.0.is_some() {
            "Reporter(Some)"
        } else {
            "Reporter(None)"
        })
    }
}

impl PartialEq for Reporter {
    fn eq(&self, _: &Reporter) -> bool {
        true
    }
}

impl Eq for Reporter {}

/// Checks that a `width × height` image is non-empty and small enough to allocate.
pub fn check_resolution(width: u32, height: u32) -> Result<(), &'static str> {
    if width == 0 || height == 0 {
        return Err("width and height must be at least 1");
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err("image too large for memory: at most 268435456 pixels (16384×16384)");
    }
    Ok(())
}
