//! The film: linear float radiance per pixel, and the image writers (PNG, PFM, EXR).

mod exr;
mod pfm;
mod png;
mod tonemap;

pub use tonemap::{OutOfGamut, Transfer};

use crate::color::Color;
use std::fmt;
use std::path::Path;

/// The largest image raggio allocates: 2²⁸ pixels (16384 × 16384), 3 GiB of film.
pub const MAX_PIXELS: u64 = 1 << 28;

/// A `width × height` grid of linear RGB radiance, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    width: u32,
    height: u32,
    pixels: Vec<[f32; 3]>,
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
    /// 8-bit sRGB (or gamma-encoded) PNG: clamps or scales out-of-gamut colours.
    Png,
    /// Portable float map: linear 32-bit float, little-endian, rows bottom to top.
    Pfm,
    /// OpenEXR: linear 32-bit float, unclamped.
    Exr,
}

impl ImageFormat {
    /// The format named by a file's extension (case-insensitive), if raggio writes it.
    pub fn from_path(path: &Path) -> Option<ImageFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "png" => Some(ImageFormat::Png),
            "pfm" => Some(ImageFormat::Pfm),
            "exr" => Some(ImageFormat::Exr),
            _ => None,
        }
    }
}

/// How an 8-bit image is encoded from linear radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Encoding {
    /// The transfer curve.
    pub transfer: Transfer,
    /// What happens to channels above 1.
    pub out_of_gamut: OutOfGamut,
}

impl Default for Encoding {
    fn default() -> Encoding {
        Encoding {
            transfer: Transfer::Srgb,
            out_of_gamut: OutOfGamut::Clamp,
        }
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

    /// The image encoded in `format`, as the bytes of a file.
    pub fn encode(&self, format: ImageFormat, encoding: &Encoding) -> Result<Vec<u8>, FilmError> {
        match format {
            ImageFormat::Png => png::encode(self, encoding),
            ImageFormat::Pfm => pfm::encode(self),
            ImageFormat::Exr => exr::encode(self),
        }
    }
}
