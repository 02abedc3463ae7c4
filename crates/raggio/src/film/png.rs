//! The PNG writer, 8 or 16 bits a channel (through the `image` crate's encoder).

use super::tonemap::{quantize, quantize16};
use super::{Encoding, Film, FilmError};
use crate::color::Color;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};

/// The film's display values ([`Encoding::display`]) quantised by `q`, three a pixel.
fn quantised<T: Copy>(
    film: &Film,
    enc: &Encoding,
    q: impl Fn(f64) -> T,
    bytes_per_value: u64,
) -> Result<Vec<T>, FilmError> {
    let mut out = Vec::new();
    out.try_reserve_exact(film.pixels().len() * 3)
        .map_err(|_| FilmError::OutOfMemory {
            width: film.width(),
            height: film.height(),
            bytes: film.pixels().len() as u64 * 3 * bytes_per_value,
        })?;
    // A flat image has few distinct colours: a one-entry cache makes the transfer curve
    // cost nothing on the seed's scenes.
    let mut last: Option<([f32; 3], [T; 3])> = None;
    for &p in film.pixels() {
        let v = match last {
            Some((k, v)) if k == p => v,
            _ => {
                let c = Color::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
                let v = enc.display(c).map(&q);
                last = Some((p, v));
                v
            }
        };
        out.extend_from_slice(&v);
    }
    Ok(out)
}

/// The film as 8-bit RGB values, row by row from the top (for PNG and JPEG).
pub(super) fn rgb8(film: &Film, enc: &Encoding) -> Result<Vec<u8>, FilmError> {
    quantised(film, enc, quantize, 1)
}

/// Encodes the film as an 8-bit RGB PNG.
pub(super) fn encode(film: &Film, enc: &Encoding) -> Result<Vec<u8>, FilmError> {
    let rgb = rgb8(film, enc)?;
    write(&rgb, film, ExtendedColorType::Rgb8)
}

/// Encodes the film as a 16-bit RGB PNG.
pub(super) fn encode16(film: &Film, enc: &Encoding) -> Result<Vec<u8>, FilmError> {
    let values = quantised(film, enc, quantize16, 2)?;
    // The encoder takes 16-bit samples as native-endian bytes and writes them big-endian
    // as PNG requires (`PngEncoder::write_image`).
    let mut bytes = Vec::new();
    bytes
        .try_reserve_exact(values.len() * 2)
        .map_err(|_| FilmError::OutOfMemory {
            width: film.width(),
            height: film.height(),
            bytes: values.len() as u64 * 2,
        })?;
    for v in values {
        bytes.extend_from_slice(&v.to_ne_bytes());
    }
    write(&bytes, film, ExtendedColorType::Rgb16)
}

fn write(data: &[u8], film: &Film, color: ExtendedColorType) -> Result<Vec<u8>, FilmError> {
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive)
        .write_image(data, film.width(), film.height(), color)
        .map_err(|e| FilmError::Encode(e.to_string()))?;
    Ok(out)
}
