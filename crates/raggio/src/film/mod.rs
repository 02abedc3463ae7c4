//! The film: linear float radiance per pixel, and the image writers (PNG, JPEG, PFM,
//! EXR).

mod aov;
mod exr;
mod jpeg;
mod pfm;
mod png;
mod tonemap;

pub use aov::{Aov, Layer};
pub use tonemap::{OutOfGamut, Tonemap, Transfer};

use crate::color::Color;
use std::fmt;
use std::path::Path;

/// The largest image raggio allocates: 2²⁸ pixels (16384 × 16384), 3 GiB of film.
pub const MAX_PIXELS: u64 = 1 << 28;

/// A `width × height` grid of linear RGB radiance, row 0 at the top, and the
/// arbitrary output variables asked for ([`Aov`]), each in a layer of its own.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    width: u32,
    height: u32,
    pixels: Vec<[f32; 3]>,
    layers: Vec<Layer>,
}

/// Why a film could not be made or written.
#[derive(Debug)]
pub enum FilmError {
    /// The image has more pixels than [`MAX_PIXELS`].
    TooLarge {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// Memory ran out for a buffer of the image (the film, or an encoder's buffer),
    /// under whatever limit the process runs with.
    OutOfMemory {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The bytes asked for.
        bytes: u64,
    },
    /// The encoder failed (out of memory or an internal encoder error).
    Encode(String),
}

impl fmt::Display for FilmError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FilmError::TooLarge { width, height } => write!(
                f,
                "image of {width}×{height} pixels is too large for memory (at most {MAX_PIXELS} pixels)"
            ),
            FilmError::OutOfMemory {
                width,
                height,
                bytes,
            } => write!(
                f,
                "out of memory: a {width}×{height} image needs {bytes} bytes ({} MiB) here, which could not be allocated",
                bytes.div_ceil(1 << 20)
            ),
            FilmError::Encode(m) => write!(f, "cannot encode the image: {m}"),
        }
    }
}

impl std::error::Error for FilmError {}

/// The image file formats raggio writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// 8- or 16-bit sRGB (or gamma-encoded) PNG: exposed, tone mapped, and clamps or
    /// scales out-of-gamut colours ([`Encoding`]).
    Png,
    /// Baseline JPEG of quality [`JPEG_QUALITY`], encoded as an 8-bit PNG is.
    Jpeg,
    /// Portable float map: linear 32-bit float, little-endian, rows bottom to top.
    Pfm,
    /// OpenEXR: linear 32-bit float, unclamped.
    Exr,
}

/// The quality of JPEG output (of 100, the `image` crate's scale, as libjpeg's): high
/// enough that its artefacts are not seen at 1:1, about a third of a PNG's size on a
/// photographic render.
pub const JPEG_QUALITY: u8 = 90;

/// The widest or tallest JPEG (its header stores each side in 16 bits).
pub const JPEG_MAX_SIDE: u32 = 65535;

impl ImageFormat {
    /// Every format, in the order the CLI lists them.
    pub const ALL: [ImageFormat; 4] = [
        ImageFormat::Png,
        ImageFormat::Jpeg,
        ImageFormat::Pfm,
        ImageFormat::Exr,
    ];

    /// The format named by a file's extension (case-insensitive), if raggio writes it:
    /// `.png`, `.jpg` or `.jpeg`, `.pfm`, `.exr`.
    pub fn from_path(path: &Path) -> Option<ImageFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "png" => Some(ImageFormat::Png),
            "jpg" | "jpeg" => Some(ImageFormat::Jpeg),
            "pfm" => Some(ImageFormat::Pfm),
            "exr" => Some(ImageFormat::Exr),
            _ => None,
        }
    }

    /// The usual extension of the format, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Png => "png",
            ImageFormat::Jpeg => "jpg",
            ImageFormat::Pfm => "pfm",
            ImageFormat::Exr => "exr",
        }
    }

    /// The format's name (`png`, `jpeg`, `pfm`, `exr`).
    pub fn name(self) -> &'static str {
        match self {
            ImageFormat::Jpeg => "jpeg",
            f => f.extension(),
        }
    }

    /// Whether the format is for display (8- or 16-bit, through the [`Encoding`]) rather
    /// than linear radiance.
    pub fn is_display(self) -> bool {
        matches!(self, ImageFormat::Png | ImageFormat::Jpeg)
    }
}

/// How a display image (PNG, JPEG) is encoded from linear radiance: the exposed
/// radiance `L · 2^exposure` goes through the tone-mapping operator, the out-of-gamut
/// handling and the transfer curve, and is quantised to `bit_depth` bits. Float outputs
/// (PFM, EXR) are the linear radiance, untouched.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Encoding {
    /// The transfer curve.
    pub transfer: Transfer,
    /// What happens to channels above 1.
    pub out_of_gamut: OutOfGamut,
    /// Exposure in stops: radiance is multiplied by `2^exposure`.
    pub exposure: f64,
    /// The tone-mapping operator.
    pub tonemap: Tonemap,
    /// Bits per channel of a PNG: 8 or 16 (a JPEG is always 8).
    pub bit_depth: u8,
}

impl Default for Encoding {
    fn default() -> Encoding {
        Encoding {
            transfer: Transfer::Srgb,
            out_of_gamut: OutOfGamut::Clamp,
            exposure: 0.0,
            tonemap: Tonemap::Clamp,
            bit_depth: 8,
        }
    }
}

impl Encoding {
    /// A linear colour as display values in `[0, 1]`, before quantisation. With the
    /// defaults (exposure 0, `Clamp`) the exposure multiplies by exactly 1 and the
    /// operator is the identity, so the values are bit for bit those of the
    /// out-of-gamut step and transfer curve alone.
    #[inline]
    pub fn display(&self, c: Color) -> [f64; 3] {
        let k = self.exposure.exp2();
        let t = self.tonemap;
        let c = Color::new(t.apply(c.r * k), t.apply(c.g * k), t.apply(c.b * k));
        let c = tonemap::to_gamut(c, self.out_of_gamut);
        [c.r, c.g, c.b].map(|v| self.transfer.encode(v))
    }
}

impl Film {
    /// A black film, or [`FilmError::TooLarge`] when it cannot be allocated.
    pub fn new(width: u32, height: u32) -> Result<Film, FilmError> {
        let n = u64::from(width) * u64::from(height);
        if n > MAX_PIXELS {
            return Err(FilmError::TooLarge { width, height });
        }
        let mut pixels = Vec::new();
        pixels
            .try_reserve_exact(n as usize)
            .map_err(|_| FilmError::OutOfMemory {
                width,
                height,
                bytes: n * 12,
            })?;
        pixels.resize(n as usize, [0.0; 3]);
        Ok(Film {
            width,
            height,
            pixels,
            layers: Vec::new(),
        })
    }

    /// A film of `pixels` (row by row from the top), without AOV layers: an image made
    /// elsewhere (the Python package's arrays), to be encoded as a render's is.
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<[f32; 3]>) -> Result<Film, FilmError> {
        let n = u64::from(width) * u64::from(height);
        if n > MAX_PIXELS {
            return Err(FilmError::TooLarge { width, height });
        }
        if pixels.len() as u64 != n {
            return Err(FilmError::Encode(format!(
                "{} pixels for an image of {width}×{height}",
                pixels.len()
            )));
        }
        Ok(Film {
            width,
            height,
            pixels,
            layers: Vec::new(),
        })
    }

    /// A black film with a zeroed layer for each of `aovs`, in that order.
    pub fn with_aovs(width: u32, height: u32, aovs: &[Aov]) -> Result<Film, FilmError> {
        let mut film = Film::new(width, height)?;
        let n = u64::from(width) * u64::from(height);
        for &aov in aovs {
            let len = n * aov.channels() as u64;
            let mut data = Vec::new();
            data.try_reserve_exact(len as usize)
                .map_err(|_| FilmError::OutOfMemory {
                    width,
                    height,
                    bytes: len * 4,
                })?;
            data.resize(len as usize, 0.0);
            film.layers.push(Layer { aov, data });
        }
        Ok(film)
    }

    /// The AOV layers, in the order asked for.
    pub fn layers(&self) -> &[Layer] {
        &self.layers
    }

    /// The AOV layers, mutable.
    pub fn layers_mut(&mut self) -> &mut [Layer] {
        &mut self.layers
    }

    /// The layer of `aov`, if the film has one.
    pub fn layer(&self, aov: Aov) -> Option<&Layer> {
        self.layers.iter().find(|l| l.aov == aov)
    }

    /// The AOV channels of all layers together, per pixel.
    pub fn aov_channels(&self) -> usize {
        self.layers.iter().map(|l| l.aov.channels()).sum()
    }

    /// The layer of `aov` as the bytes of a file of its own in `format` (PNG, JPEG or
    /// PFM: an EXR has its layers inside, [`Film::encode`]): three channels per pixel (a
    /// one-channel layer is grey), linear and raw in a PFM; in a PNG or JPEG (8-bit),
    /// the albedo through the scene's transfer curve and out-of-gamut handling (not its
    /// exposure and tone mapping: an albedo is a reflectance, not a radiance) and the
    /// others mapped to `[0, 1]` linearly
    /// (normals as n·0.5 + 0.5, depth and object id divided by their largest value,
    /// positions by each axis's range). `None` if the film has no such layer.
    pub fn encode_layer(
        &self,
        aov: Aov,
        format: ImageFormat,
        encoding: &Encoding,
    ) -> Option<Result<Vec<u8>, FilmError>> {
        let layer = self.layer(aov)?;
        let display = format.is_display();
        let pixels = layer.rgb(display);
        let enc = (aov == Aov::Albedo).then_some(encoding);
        Some(match format {
            ImageFormat::Png => aov::png_rgb8(&pixels, self.width, self.height, enc),
            ImageFormat::Jpeg => aov::rgb8(&pixels, self.width, self.height, enc)
                .and_then(|rgb| jpeg::encode(self.width, self.height, &rgb)),
            _ => pfm::encode_pixels(&pixels, self.width, self.height),
        })
    }

    /// Pixels per row.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// All pixels, row by row from the top.
    pub fn pixels(&self) -> &[[f32; 3]] {
        &self.pixels
    }

    /// All pixels, mutable.
    pub fn pixels_mut(&mut self) -> &mut [[f32; 3]] {
        &mut self.pixels
    }

    /// The pixel in column `x`, row `y` (row 0 at the top).
    pub fn get(&self, x: u32, y: u32) -> Color {
        let [r, g, b] = self.pixels[y as usize * self.width as usize + x as usize];
        Color::new(f64::from(r), f64::from(g), f64::from(b))
    }

    /// The image encoded in `format`, as the bytes of a file: in an EXR with its AOV
    /// layers; a PNG or PFM has the colour only ([`Film::encode_layer`]).
    pub fn encode(&self, format: ImageFormat, encoding: &Encoding) -> Result<Vec<u8>, FilmError> {
        match format {
            ImageFormat::Png if encoding.bit_depth == 16 => png::encode16(self, encoding),
            ImageFormat::Png => png::encode(self, encoding),
            ImageFormat::Jpeg => jpeg::encode(self.width, self.height, &png::rgb8(self, encoding)?),
            ImageFormat::Pfm => pfm::encode_pixels(&self.pixels, self.width, self.height),
            ImageFormat::Exr => exr::encode(self),
        }
    }
}
