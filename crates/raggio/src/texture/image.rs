//! Images loaded from PNG or OpenEXR files, looked up with bilinear filtering, for image
//! textures and environment maps.

use crate::color::Color;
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
    /// (linear, used as is), by extension. The error is a message for the user.
    pub fn load(path: &Path) -> Result<ImageMap, String> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "exr" => Self::load_exr(path),
            "png" => Self::load_png(path),
            _ => Err(format!(
                "{}: unknown image format (use .png or .exr)",
                path.display()
            )),
        }
    }

    fn load_png(path: &Path) -> Result<ImageMap, String> {
        let img = image::open(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let rgb = img.to_rgb32f();
        let (w, h) = rgb.dimensions();
        // PNG texels are sRGB-encoded; shading works on linear values.
        let texels = rgb.pixels().map(|p| p.0.map(srgb_to_linear)).collect();
        ImageMap::from_texels(w, h, texels)
            .ok_or_else(|| format!("{}: empty image", path.display()))
    }

    fn load_exr(path: &Path) -> Result<ImageMap, String> {
        use exr::prelude::*;
        let image = read_first_rgba_layer_from_file(
            path,
            |res, _| (res.width(), vec![[0.0f32; 3]; res.width() * res.height()]),
            |(w, texels), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                texels[pos.y() * *w + pos.x()] = [r, g, b]
            },
        )
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let size = image.layer_data.size;
        let (_, texels) = image.layer_data.channel_data.pixels;
        ImageMap::from_texels(size.width() as u32, size.height() as u32, texels)
            .ok_or_else(|| format!("{}: empty image", path.display()))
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
}
