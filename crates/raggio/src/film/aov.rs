//! Arbitrary output variables (AOVs): what the camera ray's first hit was, per pixel,
//! beside the colour: for denoisers (albedo and normal are what OpenImageDenoise and
//! OptiX take as guides) and compositors. The names and conventions are those of
//! Mitsuba 3's `aov` integrator (`src/integrators/aov.cpp`), so that images map one to
//! one: values of a ray that hits nothing are all 0, and the object id is 1 + the
//! object's index in scene order, 0 being the background.

use super::tonemap::{quantize, to_gamut};
use super::{Encoding, FilmError};
use crate::color::Color;

/// One arbitrary output variable, as named in `[image] aovs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Aov {
    /// The material's diffuse (base) reflectance at the hit ([`crate::material::Material::albedo`]).
    Albedo,
    /// The world-space unit shading normal, on the outward side of the surface, not
    /// turned towards the ray (Mitsuba's `sh_normal`: `si.sh_frame.n`).
    Normal,
    /// The distance along the camera ray to the hit (Mitsuba's `depth`, `si.t` of a unit
    /// ray): `t·|d|`, which is `t` for the unit directions raggio's cameras make.
    Depth,
    /// The world-space hit point.
    Position,
    /// The surface's (u, v), and 0 as a third channel in the files of three channels.
    Uv,
    /// 1 + the index of the object hit in scene order (the order of `[[objects]]`, then
    /// the shapes of area lights); 0 for the background (Mitsuba's `shape_index`).
    ObjectId,
}

impl Aov {
    /// Every AOV, in the order of the documentation.
    pub const ALL: [Aov; 6] = [
        Aov::Albedo,
        Aov::Normal,
        Aov::Depth,
        Aov::Position,
        Aov::Uv,
        Aov::ObjectId,
    ];

    /// The name in scene files, in file names (`OUT.albedo.png`) and in EXR layers.
    pub fn name(self) -> &'static str {
        match self {
            Aov::Albedo => "albedo",
            Aov::Normal => "normal",
            Aov::Depth => "depth",
            Aov::Position => "position",
            Aov::Uv => "uv",
            Aov::ObjectId => "object_id",
        }
    }

    /// The AOV named `name`, if any.
    pub fn from_name(name: &str) -> Option<Aov> {
        Aov::ALL.into_iter().find(|a| a.name() == name)
    }

    /// The channels the film keeps: three, or one for depth and the object id.
    pub fn channels(self) -> usize {
        match self {
            Aov::Depth | Aov::ObjectId => 1,
            _ => 3,
        }
    }

    /// The channel names in an EXR file, after the layer's name and a dot (`normal.X`):
    /// Mitsuba 3's names. The uv layer has U and V only: the third channel the film keeps
    /// is always 0.
    pub fn exr_channels(self) -> &'static [&'static str] {
        match self {
            Aov::Albedo => &["R", "G", "B"],
            Aov::Normal | Aov::Position => &["X", "Y", "Z"],
            Aov::Depth => &["T"],
            Aov::Uv => &["U", "V"],
            Aov::ObjectId => &["I"],
        }
    }
}

/// One AOV over the whole film: `channels()` floats per pixel, row by row from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// Which variable.
    pub aov: Aov,
    /// The values, pixel by pixel, each pixel's channels together.
    pub data: Vec<f32>,
}

impl Layer {
    /// The channels of pixel `i` (row by row from the top).
    pub fn pixel(&self, i: usize) -> &[f32] {
        let c = self.aov.channels();
        &self.data[i * c..(i + 1) * c]
    }

    /// The layer as three channels per pixel for an RGB file: a one-channel layer in
    /// all three (grey), and for a PNG the values mapped to `[0, 1]` as the scene format
    /// documents (`png`), or left linear and raw for a PFM.
    pub(super) fn rgb(&self, png: bool) -> Vec<[f32; 3]> {
        let n = self.data.len() / self.aov.channels();
        let px = |i: usize| -> [f32; 3] {
            match self.pixel(i) {
                [v] => [*v; 3],
                [a, b, c] => [*a, *b, *c],
                _ => [0.0; 3],
            }
        };
        let mut out: Vec<[f32; 3]> = (0..n).map(px).collect();
        if !png {
            return out;
        }
        match self.aov {
            // Already in [0, 1] for reflectances (the PNG encoder clamps the rest).
            Aov::Albedo | Aov::Uv => {}
            // The usual normal-map encoding: n·0.5 + 0.5.
            Aov::Normal => {
                for p in &mut out {
                    *p = p.map(|x| x * 0.5 + 0.5);
                }
            }
            // Divided by the largest value, so that the farthest hit (or the highest id)
            // is white and the background (0) black.
            Aov::Depth | Aov::ObjectId => {
                let max = out.iter().map(|p| p[0]).fold(0.0f32, f32::max);
                if max > 0.0 {
                    for p in &mut out {
                        *p = p.map(|x| x / max);
                    }
                }
            }
            // Each axis mapped from the range of its values over the image (the
            // background's 0 included) onto [0, 1].
            Aov::Position => {
                let mut lo = [f32::INFINITY; 3];
                let mut hi = [f32::NEG_INFINITY; 3];
                for p in &out {
                    for k in 0..3 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
                for p in &mut out {
                    for k in 0..3 {
                        let span = hi[k] - lo[k];
                        p[k] = if span > 0.0 {
                            (p[k] - lo[k]) / span
                        } else {
                            0.0
                        };
                    }
                }
            }
        }
        out
    }
}

/// The bytes of an 8-bit RGB PNG of `pixels` (`width` per row), each channel
/// quantised as it is: the albedo through the scene's transfer curve (it is a colour),
/// every other AOV linearly (it is data, as normal maps are stored).
pub(super) fn png_rgb8(
    pixels: &[[f32; 3]],
    width: u32,
    height: u32,
    encoding: Option<&Encoding>,
) -> Result<Vec<u8>, FilmError> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::{ExtendedColorType, ImageEncoder};
    let rgb = rgb8(pixels, width, height, encoding)?;
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive)
        .write_image(&rgb, width, height, ExtendedColorType::Rgb8)
        .map_err(|e| FilmError::Encode(e.to_string()))?;
    Ok(out)
}

/// A layer's three channels as 8-bit RGB: through `encoding`'s out-of-gamut handling
/// and transfer curve (not its exposure or tone mapping), or clamped to `[0, 1]`
/// linearly without one.
pub(super) fn rgb8(
    pixels: &[[f32; 3]],
    width: u32,
    height: u32,
    encoding: Option<&Encoding>,
) -> Result<Vec<u8>, FilmError> {
    let mut rgb = Vec::new();
    rgb.try_reserve_exact(pixels.len() * 3)
        .map_err(|_| FilmError::OutOfMemory {
            width,
            height,
            bytes: pixels.len() as u64 * 3,
        })?;
    for p in pixels {
        let c = Color::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
        let bytes = match encoding {
            Some(enc) => {
                let c = to_gamut(c, enc.out_of_gamut);
                [c.r, c.g, c.b].map(|v| quantize(enc.transfer.encode(v)))
            }
            None => [c.r, c.g, c.b].map(|v| quantize(v.clamp(0.0, 1.0))),
        };
        rgb.extend_from_slice(&bytes);
    }
    Ok(rgb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_distinct() {
        for a in Aov::ALL {
            assert_eq!(Aov::from_name(a.name()), Some(a));
            assert!(a.exr_channels().len() <= a.channels());
        }
        assert_eq!(Aov::from_name("Albedo"), None);
    }

    #[test]
    fn png_mappings_land_in_the_unit_interval() {
        let normal = Layer {
            aov: Aov::Normal,
            data: vec![0.0, 0.0, 1.0, -1.0, 0.0, 0.0],
        };
        assert_eq!(normal.rgb(true), vec![[0.5, 0.5, 1.0], [0.0, 0.5, 0.5]]);
        assert_eq!(normal.rgb(false)[1], [-1.0, 0.0, 0.0]);
        let depth = Layer {
            aov: Aov::Depth,
            data: vec![0.0, 2.0, 4.0],
        };
        assert_eq!(depth.rgb(true), vec![[0.0; 3], [0.5; 3], [1.0; 3]]);
        assert_eq!(depth.rgb(false)[2], [4.0; 3]);
        let position = Layer {
            aov: Aov::Position,
            data: vec![-2.0, 1.0, 5.0, 2.0, 1.0, 7.0],
        };
        assert_eq!(position.rgb(true), vec![[0.0, 0.0, 0.0], [1.0, 0.0, 1.0]]);
    }
}
