//! The 8-bit PNG writer (through the `image` crate's encoder).

use super::tonemap::{quantize, to_gamut};
use super::{Encoding, Film, FilmError};
use crate::color::Color;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};

/// Encodes the film as an 8-bit RGB PNG.
pub(super) fn encode(film: &Film, enc: &Encoding) -> Result<Vec<u8>, FilmError> {
    let mut rgb = Vec::new();
    rgb.try_reserve_exact(film.pixels().len() * 3)
        .map_err(|_| FilmError::OutOfMemory {
            width: film.width(),
            height: film.height(),
            bytes: film.pixels().len() as u64 * 3,
        })?;
    // A flat image has few distinct colours: a one-entry cache makes the transfer curve
    // cost nothing on the seed's scenes.
    let mut last: Option<([f32; 3], [u8; 3])> = None;
    for &p in film.pixels() {
        let bytes = match last {
            Some((k, v)) if k == p => v,
            _ => {
                let c = to_gamut(
                    Color::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])),
                    enc.out_of_gamut,
                );
                let v = [
                    quantize(enc.transfer.encode(c.r)),
                    quantize(enc.transfer.encode(c.g)),
                    quantize(enc.transfer.encode(c.b)),
                ];
                last = Some((p, v));
                v
            }
        };
        rgb.extend_from_slice(&bytes);
    }
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive)
        .write_image(&rgb, film.width(), film.height(), ExtendedColorType::Rgb8)
        .map_err(|e| FilmError::Encode(e.to_string()))?;
    Ok(out)
}
