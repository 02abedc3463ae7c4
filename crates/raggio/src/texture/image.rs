//! Images loaded from PNG or OpenEXR files, looked up with bilinear filtering, for image
//! textures and environment maps.

use crate::color::Color;
use crate::input::{self, InputError, Kind};
use std::path::Path;

/// A linear RGB image held in memory, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageMap {
    width: u32,
    height: u32,
    texels: Vec<[f32; 3]>,
}

impl ImageMap {
    /// An image from its texels (row by row from the top). Returns `None` when the size
    /// does not match or is zero.
    pub fn from_texels(width: u32, height: u32, texels: Vec<[f32; 3]>) -> Option<ImageMap> {
        (width > 0 && height > 0 && texels.len() == width as usize * height as usize).then_some(
            ImageMap {
                width,
                height,
                texels,
            },
        )
    }

    /// Loads a PNG (8- or 16-bit, sRGB-encoded: decoded to linear) or an OpenEXR file
    /// (linear, used as is), by extension, refusing an image of more texels than the
    /// default texel budget ([`crate::scene::Limits`]). The error is a message for the
    /// user.
    pub fn load(path: &Path) -> Result<ImageMap, String> {
        Self::load_within(path, crate::scene::Limits::default().texels).map_err(|e| e.message)
    }

    /// [`ImageMap::load`] refusing an image of more than `max_texels` texels, before its
    /// pixels are decoded: the size in a file's header is untrusted (a 530-byte EXR can
    /// claim 65536 × 65536 pixels). The file is opened through [`crate::input`].
    pub fn load_within(path: &Path, max_texels: u64) -> Result<ImageMap, ImageError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let shown = path.display();
        match ext.as_str() {
            "exr" => Self::load_exr(path, max_texels),
            "png" => Self::load_png(path, max_texels),
            "hdr" => Self::load_hdr(path, max_texels),
            _ => Err(LoadError::Format),
        }
        .map_err(|e| ImageError {
            over_budget: matches!(e, LoadError::TooMany { .. }),
            message: match e {
            LoadError::Input(InputError::Io(e)) => format!("cannot read {shown}: {e}"),
            LoadError::Input(e) => format!("cannot read {shown}: {e}"),
            LoadError::Decode(e) => format!("cannot read {shown}: {e}"),
            LoadError::TooMany { width, height } => format!(
                "{shown}: the image is {width}×{height} = {} texels, over the texel budget ({max_texels})",
                u64::from(width) * u64::from(height)
            ),
            LoadError::Memory { width, height } => format!(
                "{shown}: out of memory for the {width}×{height} texels ({} bytes)",
                u64::from(width) * u64::from(height) * 12
            ),
            LoadError::NotFinite { x, y, value } => format!(
                "{shown}: texel ({x}, {y}) is {value}: texels must be finite numbers"
            ),
            LoadError::Empty => format!("{shown}: empty image"),
            LoadError::Format => format!("{shown}: unknown image format (use .png, .exr or .hdr)"),
        }})
    }

    fn load_png(path: &Path, max_texels: u64) -> Result<ImageMap, LoadError> {
        use image::codecs::png::PngDecoder;
        use image::ImageDecoder;
        let file = std::io::BufReader::new(input::open(path, Kind::IMAGE)?);
        // image's own allocation limit, a second guard behind the texel check below: a
        // decoded texel is at most 8 bytes (16-bit RGBA).
        let mut limits = image::Limits::default();
        limits.max_alloc = Some(max_texels.saturating_mul(8).max(1 << 20));
        let decoder = PngDecoder::with_limits(file, limits).map_err(LoadError::decode)?;
        let (width, height) = decoder.dimensions();
        check_size(width, height, max_texels)?;
        let img = image::DynamicImage::from_decoder(decoder).map_err(LoadError::decode)?;
        let mut texels = reserve(width, height)?;
        // PNG texels are sRGB-encoded; shading works on linear values. The conversions
        // to [0, 1] are image's (`FromPrimitive`): v / 255 and v / 65535.
        let lut: Vec<f32> = (0..=255u8)
            .map(|v| srgb_to_linear(f32::from(v) / 255.0))
            .collect();
        let from8 = |v: u8| lut[usize::from(v)];
        let from16 = |v: u16| srgb_to_linear(f32::from(v) / 65535.0);
        use image::DynamicImage as D;
        match &img {
            D::ImageLuma8(b) => fill(&mut texels, b.as_raw(), 1, from8),
            D::ImageLumaA8(b) => fill(&mut texels, b.as_raw(), 2, from8),
            D::ImageRgb8(b) => fill(&mut texels, b.as_raw(), 3, from8),
            D::ImageRgba8(b) => fill(&mut texels, b.as_raw(), 4, from8),
            D::ImageLuma16(b) => fill(&mut texels, b.as_raw(), 1, from16),
            D::ImageLumaA16(b) => fill(&mut texels, b.as_raw(), 2, from16),
            D::ImageRgb16(b) => fill(&mut texels, b.as_raw(), 3, from16),
            D::ImageRgba16(b) => fill(&mut texels, b.as_raw(), 4, from16),
            // PNG decodes to the types above only; any other goes through image's
            // conversion.
            other => fill(&mut texels, other.to_rgb32f().as_raw(), 3, srgb_to_linear),
        }
        ImageMap::from_texels(width, height, texels).ok_or(LoadError::Empty)
    }

    /// A Radiance RGBE (`.hdr`) file through `image`'s decoder, whose texels are linear
    /// radiance (the RGBE mantissas times 2^(E − 136), Ward's "Real Pixels", Graphics
    /// Gems II): used as they are, like an EXR's.
    fn load_hdr(path: &Path, max_texels: u64) -> Result<ImageMap, LoadError> {
        use image::codecs::hdr::HdrDecoder;
        use image::ImageDecoder;
        let file = std::io::BufReader::new(input::open(path, Kind::IMAGE)?);
        // The header alone is read here, so the size is checked before any texel is.
        let decoder = HdrDecoder::new(file).map_err(LoadError::decode)?;
        let (width, height) = decoder.dimensions();
        check_size(width, height, max_texels)?;
        let bytes = usize::try_from(decoder.total_bytes())
            .map_err(|_| LoadError::Memory { width, height })?;
        let mut raw: Vec<u8> = Vec::new();
        raw.try_reserve_exact(bytes)
            .map_err(|_| LoadError::Memory { width, height })?;
        raw.resize(bytes, 0);
        decoder.read_image(&mut raw).map_err(LoadError::decode)?;
        let mut texels = reserve(width, height)?;
        // The decoder's buffer is Rgb32F, in native byte order.
        let f = |b: &[u8]| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]);
        texels.extend(
            raw.chunks_exact(12)
                .map(|t| [f(&t[0..4]), f(&t[4..8]), f(&t[8..12])]),
        );
        radiance_texels(&mut texels, width)?;
        ImageMap::from_texels(width, height, texels).ok_or(LoadError::Empty)
    }

    fn load_exr(path: &Path, max_texels: u64) -> Result<ImageMap, LoadError> {
        use exr::prelude::*;
        // The headers first (they are a few hundred bytes), so that no layer is decoded,
        // and nothing allocated for it, before its size is checked.
        let meta = exr::meta::MetaData::read_from_buffered(
            std::io::BufReader::new(input::open(path, Kind::IMAGE)?),
            false,
        )
        .map_err(LoadError::decode)?;
        for h in &meta.headers {
            let size = h.layer_size;
            let (w, h) = (
                u32::try_from(size.width()).unwrap_or(u32::MAX),
                u32::try_from(size.height()).unwrap_or(u32::MAX),
            );
            check_size(w, h, max_texels)?;
        }
        let file = std::io::BufReader::new(input::open(path, Kind::IMAGE)?);
        let image = read()
            .no_deep_data()
            .largest_resolution_level()
            .rgba_channels(
                |res, _| {
                    // Checked above, so the product fits; the reservation may still fail
                    // under a memory limit, which is reported after reading.
                    let n = res.width() * res.height();
                    let mut texels: Vec<[f32; 3]> = Vec::new();
                    let ok = texels.try_reserve_exact(n).is_ok();
                    if ok {
                        texels.resize(n, [0.0; 3]);
                    }
                    (res.width(), ok.then_some(texels))
                },
                |(w, texels), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                    if let Some(t) = texels {
                        t[pos.y() * *w + pos.x()] = [r, g, b];
                    }
                },
            )
            .first_valid_layer()
            .all_attributes()
            .from_buffered(file)
            .map_err(LoadError::decode)?;
        let size = image.layer_data.size;
        let (w, h) = (size.width() as u32, size.height() as u32);
        let (_, texels) = image.layer_data.channel_data.pixels;
        let mut texels = texels.ok_or(LoadError::Memory {
            width: w,
            height: h,
        })?;
        radiance_texels(&mut texels, w)?;
        ImageMap::from_texels(w, h, texels).ok_or(LoadError::Empty)
    }

    /// Width in texels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The texel in column `x`, row `y` (row 0 at the top).
    pub fn texel(&self, x: u32, y: u32) -> Color {
        let [r, g, b] = self.texels[y as usize * self.width as usize + x as usize];
        Color::new(f64::from(r), f64::from(g), f64::from(b))
    }

    /// The bilinearly filtered colour at `(u, v) ∈ [0, 1]²`, `v = 0` at the **bottom**
    /// row (texture convention, RTFGU §29.3); `u` wraps around, `v` is clamped.
    pub fn lookup(&self, u: f64, v: f64) -> Color {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let x = u.rem_euclid(1.0) * w - 0.5;
        let y = (1.0 - v.clamp(0.0, 1.0)) * h - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let wrap = |i: f64| (i.rem_euclid(w)) as u32;
        let clamp = |j: f64| j.clamp(0.0, h - 1.0) as u32;
        let (xa, xb) = (wrap(x0), wrap(x0 + 1.0));
        let (ya, yb) = (clamp(y0), clamp(y0 + 1.0));
        let top = self.texel(xa, ya) * (1.0 - fx) + self.texel(xb, ya) * fx;
        let bottom = self.texel(xa, yb) * (1.0 - fx) + self.texel(xb, yb) * fx;
        top * (1.0 - fy) + bottom * fy
    }
}

/// Why [`ImageMap::load_within`] failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImageError {
    /// What is wrong, naming the file.
    pub message: String,
    /// Whether the image has more texels than the budget allowed.
    pub over_budget: bool,
}

impl std::fmt::Display for ImageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ImageError {}

/// Why an image file could not be loaded (made an [`ImageError`] by
/// [`ImageMap::load_within`]).
enum LoadError {
    Format,
    Input(InputError),
    Decode(String),
    TooMany { width: u32, height: u32 },
    Memory { width: u32, height: u32 },
    NotFinite { x: usize, y: usize, value: f32 },
    Empty,
}

/// Makes float texels (EXR) usable as colours and radiance: a NaN or infinite texel is
/// refused, since it would reach every pixel that filters it; a negative one, which
/// resampling filters leave in real files, is read as 0, as pbrt-v4's image textures
/// and lights clamp it (`ClampZero`).
fn radiance_texels(texels: &mut [[f32; 3]], width: u32) -> Result<(), LoadError> {
    let width = width.max(1) as usize;
    for (i, texel) in texels.iter_mut().enumerate() {
        for c in texel.iter_mut() {
            if !c.is_finite() {
                return Err(LoadError::NotFinite {
                    x: i % width,
                    y: i / width,
                    value: *c,
                });
            }
            *c = c.max(0.0);
        }
    }
    Ok(())
}

impl LoadError {
    fn decode(e: impl std::fmt::Display) -> LoadError {
        LoadError::Decode(e.to_string())
    }
}

impl From<InputError> for LoadError {
    fn from(e: InputError) -> LoadError {
        LoadError::Input(e)
    }
}

/// Refuses a `width × height` image of more than `max_texels` texels.
fn check_size(width: u32, height: u32, max_texels: u64) -> Result<(), LoadError> {
    if u64::from(width) * u64::from(height) > max_texels {
        return Err(LoadError::TooMany { width, height });
    }
    Ok(())
}

/// Room for `width × height` texels, or the error that memory ran out.
fn reserve(width: u32, height: u32) -> Result<Vec<[f32; 3]>, LoadError> {
    let mut v = Vec::new();
    usize::try_from(u64::from(width) * u64::from(height))
        .ok()
        .and_then(|n| v.try_reserve_exact(n).ok())
        .ok_or(LoadError::Memory { width, height })?;
    Ok(v)
}

/// Appends the texels of `raw` (`channels` samples each; grey is copied to r, g and b,
/// alpha dropped), each sample decoded by `f`.
fn fill<T: Copy>(out: &mut Vec<[f32; 3]>, raw: &[T], channels: usize, f: impl Fn(T) -> f32) {
    out.extend(raw.chunks_exact(channels).map(|p| {
        if channels < 3 {
            [f(p[0]); 3]
        } else {
            [f(p[0]), f(p[1]), f(p[2])]
        }
    }));
}

/// The sRGB decoding curve (IEC 61966-2-1).
fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::{Film, ImageFormat};

    #[test]
    fn bilinear_lookup_hits_texel_centres_and_interpolates() {
        let img = ImageMap::from_texels(2, 1, vec![[0.0; 3], [1.0; 3]]).unwrap();
        assert_eq!(img.lookup(0.25, 0.5).r, 0.0);
        assert_eq!(img.lookup(0.75, 0.5).r, 1.0);
        assert!((img.lookup(0.5, 0.5).r - 0.5).abs() < 1e-12);
        // u wraps: halfway between the last and the first texel.
        assert!((img.lookup(0.0, 0.5).r - 0.5).abs() < 1e-12);
    }

    #[test]
    fn exr_and_png_round_trip_through_the_film_writers() {
        let dir = std::env::temp_dir().join(format!("raggio-imagemap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut film = Film::new(3, 2).unwrap();
        film.pixels_mut()[1] = [0.25, 2.0, 0.5];
        let exr = dir.join("t.exr");
        std::fs::write(
            &exr,
            film.encode(ImageFormat::Exr, &Default::default()).unwrap(),
        )
        .unwrap();
        let img = ImageMap::load(&exr).unwrap();
        assert_eq!((img.width(), img.height()), (3, 2));
        assert_eq!(img.texel(1, 0), Color::new(0.25, 2.0, 0.5));
        let png = dir.join("t.png");
        film.pixels_mut()[1] = [0.25, 1.0, 0.5];
        std::fs::write(
            &png,
            film.encode(ImageFormat::Png, &Default::default()).unwrap(),
        )
        .unwrap();
        let img = ImageMap::load(&png).unwrap();
        assert!((img.texel(1, 0).r - 0.25).abs() < 0.01 && img.texel(1, 0).g == 1.0);
        assert!(ImageMap::load(&dir.join("missing.png")).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn radiance_hdr_files_load_with_their_texel_values() {
        // A 3 × 2 RGBE file written byte by byte (flat scanlines, as for widths below
        // 8): each texel is (r, g, b, e) with value m · 2^(e − 136) (Ward, "Real
        // Pixels"), so (128, 64, 32, 129) is (1, ½, ¼) and (192, 96, 48, 130) is
        // (3, 1.5, 0.75); e = 0 is black.
        let dir = std::env::temp_dir().join(format!("raggio-hdr-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut bytes = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n".to_vec();
        let texels: [[u8; 4]; 6] = [
            [128, 64, 32, 129],
            [192, 96, 48, 130],
            [0, 0, 0, 0],
            [128, 128, 128, 137],
            [255, 0, 1, 128],
            [128, 0, 0, 120],
        ];
        for t in texels {
            bytes.extend_from_slice(&t);
        }
        let path = dir.join("t.hdr");
        std::fs::write(&path, &bytes).unwrap();
        let img = ImageMap::load(&path).unwrap();
        assert_eq!((img.width(), img.height()), (3, 2));
        assert_eq!(img.texel(0, 0), Color::new(1.0, 0.5, 0.25));
        assert_eq!(img.texel(1, 0), Color::new(3.0, 1.5, 0.75));
        assert_eq!(img.texel(2, 0), Color::BLACK);
        assert_eq!(img.texel(0, 1), Color::splat(256.0));
        assert_eq!(img.texel(1, 1), Color::new(255.0 / 256.0, 0.0, 1.0 / 256.0));
        assert_eq!(img.texel(2, 1), Color::new(1.0 / 512.0, 0.0, 0.0));
        // Over the texel budget: refused from the header.
        let e = ImageMap::load_within(&path, 5).unwrap_err();
        assert!(e.over_budget, "{}", e.message);
        // A truncated file is an error, not a panic.
        std::fs::write(&path, &bytes[..bytes.len() - 3]).unwrap();
        assert!(ImageMap::load(&path).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
