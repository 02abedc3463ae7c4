//! The OpenEXR writer (through the `exr` crate): linear 32-bit float RGB, unclamped,
//! and the film's AOV layers.

use super::{Film, FilmError};
use exr::prelude::*;
use std::io::Cursor;

/// Encodes the film as an OpenEXR file: RGB, and with AOV layers their channels too.
pub(super) fn encode(film: &Film) -> std::result::Result<Vec<u8>, FilmError> {
    if film.layers().is_empty() {
        return encode_rgb(film);
    }
    encode_layered(film)
}

/// The colour alone, as before AOVs existed.
fn encode_rgb(film: &Film) -> std::result::Result<Vec<u8>, FilmError> {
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

/// The colour as `R`, `G`, `B` and each AOV layer as channels `NAME.C` (`albedo.R`,
/// `normal.X`, `depth.T`, ...) in the same part: the layout Mitsuba 3 writes, which
/// viewers (tev, Nuke, OpenImageIO) show as layers: the part of a channel's name
/// before the last dot names its layer (OpenEXR's "Technical Introduction", layers).
fn encode_layered(film: &Film) -> std::result::Result<Vec<u8>, FilmError> {
    let (w, h) = (film.width() as usize, film.height() as usize);
    let n = w * h;
    let mut list: SmallVec<[AnyChannel<FlatSamples>; 4]> = SmallVec::new();
    for (k, name) in ["R", "G", "B"].into_iter().enumerate() {
        let samples = film.pixels().iter().map(|p| p[k]).collect();
        list.push(AnyChannel::new(name, FlatSamples::F32(samples)));
    }
    for layer in film.layers() {
        let c = layer.aov.channels();
        for (k, channel) in layer.aov.exr_channels().iter().enumerate() {
            let samples = (0..n).map(|i| layer.data[i * c + k]).collect();
            let name = format!("{}.{channel}", layer.aov.name());
            list.push(AnyChannel::new(name.as_str(), FlatSamples::F32(samples)));
        }
    }
    let layer = Layer::new(
        (w, h),
        LayerAttributes::default(),
        Encoding::default(),
        AnyChannels::sort(list),
    );
    let image = Image::from_layer(layer);
    let mut out = Cursor::new(Vec::new());
    image
        .write()
        .non_parallel()
        .to_buffered(&mut out)
        .map_err(|e| FilmError::Encode(e.to_string()))?;
    Ok(out.into_inner())
}
