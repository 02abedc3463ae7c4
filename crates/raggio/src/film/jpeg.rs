//! The JPEG writer (through the `image` crate's baseline encoder).

use super::{FilmError, JPEG_MAX_SIDE, JPEG_QUALITY};
use image::codecs::jpeg::JpegEncoder;
use image::ExtendedColorType;

/// Encodes 8-bit RGB values, row by row from the top, as a JPEG of [`JPEG_QUALITY`].
pub(super) fn encode(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>, FilmError> {
    if width > JPEG_MAX_SIDE || height > JPEG_MAX_SIDE {
        return Err(FilmError::Encode(format!(
            "a JPEG is at most {JPEG_MAX_SIDE} pixels a side, this image is {width}×{height}"
        )));
    }
    let mut out = Vec::new();
    JpegEncoder::new_with_quality(&mut out, JPEG_QUALITY)
        .encode(rgb, width, height, ExtendedColorType::Rgb8)
        .map_err(|e| FilmError::Encode(e.to_string()))?;
    Ok(out)
}
