//! The OpenEXR writer (through the `exr` crate): linear 32-bit float RGB, unclamped.

use super::{Film, FilmError};
use exr::prelude::*;
use std::io::Cursor;

/// Encodes the film as an RGB OpenEXR file.
pub(super) fn encode(film: &Film) -> std::result::Result<Vec<u8>, FilmError> {
    let w = film.width() as usize;
    let pixels = film.pixels();
    let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
        let [r, g, b] = pixels[p.y() * w + p.x()];
        (r, g, b)
    });
    let image = Image::from_channels((w, film.height() as usize), channels);
    let mut out = Cursor::new(Vec::new());
    image
        .write()
        .non_parallel()
        .to_buffered(&mut out)
        .map_err(|e| FilmError::Encode(e.to_string()))?;
    Ok(out.into_inner())
}
