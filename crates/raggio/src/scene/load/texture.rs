//! Textures: a colour key may hold a colour `[r, g, b]` or a texture table
//! `{ type = "checker3d", … }` (documented in `docs/scene-format.md`, "Textures").

use super::{type_of, Result};
use crate::color::Color;
use crate::math::Vec3;
use crate::scene::node::{Node, Value};
use crate::scene::reader::{join, Fields};
use crate::scene::Source;
use crate::texture::{
    Checker3d, CheckerPlane, Fractal, ImageMap, ImageTexture, LatticeNoise, Mapping, Marble,
    NoisePattern, NoiseTexture, Texture, TextureSpace, Wood,
};
use std::sync::Arc;

const KINDS: &[&str] = &[
    "constant",
    "checker",
    "checker3d",
    "checker_plane",
    "image",
    "noise",
    "fbm",
    "turbulence",
    "marble",
    "wood",
];

/// The keys of every solid texture and mapping: where it sits and how large it is.
const SPACE: &[&str] = &["center", "scale"];
/// The keys of the noise and its octaves.
const NOISE: &[&str] = &["noise"];
const OCTAVES: &[&str] = &["octaves", "lacunarity", "gain"];
const COLORS: &[&str] = &["color1", "color2"];

/// The texture at `key`: a constant colour given as `[r, g, b]`, or a texture table.
pub(super) fn texture(f: &Fields<'_>, key: &str) -> Result<Option<Texture>> {
    let Some(node) = f.get(key) else {
        return Ok(None);
    };
    match &node.value {
        Value::Table(_) => table(f, &join(&f.path, key), node).map(Some),
        Value::Array(_) => Ok(f.color(key)?.map(Texture::Constant)),
        v => Err(f.error(
            key,
            node,
            format!(
                "expected a colour [r, g, b] or a texture table, found {}",
                v.type_name()
            ),
        )),
    }
}

fn table(parent: &Fields<'_>, path: &str, node: &Node) -> Result<Texture> {
    let file = parent.file;
    let kind = type_of(file, path, node, KINDS)?;
    let mut allowed: Vec<&str> = vec!["type"];
    let extra: &[&[&str]] = match kind.as_str() {
        "constant" => &[&["color"]],
        "checker" | "checker3d" => &[&["size"], COLORS, SPACE],
        "checker_plane" => &[&["size", "line_width", "line_color"], COLORS, SPACE],
        "image" => &[&["file", "mapping"], SPACE],
        "noise" => &[NOISE, COLORS, SPACE],
        "fbm" | "turbulence" => &[NOISE, OCTAVES, COLORS, SPACE],
        "marble" => &[&["amplitude"], NOISE, OCTAVES, COLORS, SPACE],
        _ => &[&["rings", "amplitude"], NOISE, OCTAVES, COLORS, SPACE],
    };
    allowed.extend(extra.iter().flat_map(|keys| keys.iter()));
    let f = Fields::new(file, path, node, &allowed)?;
    let color1 = f.color("color1")?.unwrap_or(Color::BLACK);
    let color2 = f.color("color2")?.unwrap_or(Color::WHITE);
    let space = space(&f)?;
    Ok(match kind.as_str() {
        "constant" => Texture::Constant(f.required("color", f.color("color")?)?),
        "checker" | "checker3d" => Texture::Checker3d(Checker3d {
            size: f.positive("size")?.unwrap_or(1.0),
            color1,
            color2,
            space,
        }),
        "checker_plane" => Texture::CheckerPlane(CheckerPlane {
            size: f.positive("size")?.unwrap_or(1.0),
            color1,
            color2,
            line_width: f.non_negative("line_width")?.unwrap_or(0.0),
            line_color: f.color("line_color")?.unwrap_or(Color::BLACK),
            space,
        }),
        "image" => {
            // The mapping first: a typo there is reported without reading the file.
            let mapping =
                match f.choice("mapping", &["uv", "spherical", "cylindrical", "planar"])? {
                    None | Some("uv") => Mapping::Uv,
                    Some("spherical") => Mapping::Spherical,
                    Some("cylindrical") => Mapping::Cylindrical,
                    Some(_) => Mapping::Planar,
                };
            let name = f.required("file", f.str("file")?)?;
            let image = image_map(file, name)
                .map_err(|m| f.error("file", f.get("file").unwrap_or(node), m))?;
            Texture::Image(ImageTexture {
                image,
                mapping,
                space,
            })
        }
        "noise" | "fbm" | "turbulence" => Texture::Noise(NoiseTexture {
            pattern: if kind == "turbulence" {
                NoisePattern::Turbulence
            } else {
                NoisePattern::Fbm
            },
            fractal: fractal(&f, if kind == "noise" { 1 } else { 6 })?,
            color1,
            color2,
            space,
        }),
        "marble" => Texture::Marble(Marble {
            fractal: fractal(&f, 6)?,
            amplitude: f.non_negative("amplitude")?.unwrap_or(1.0),
            color1,
            color2,
            space,
        }),
        _ => Texture::Wood(Wood {
            fractal: fractal(&f, 6)?,
            rings: f.positive("rings")?.unwrap_or(1.0),
            amplitude: f.non_negative("amplitude")?.unwrap_or(0.1),
            color1,
            color2,
            space,
        }),
    })
}

/// Loads the image file `name` of the scene `file`, within what is left of the texel
/// budget, and counts its texels as used; a file loaded before (by its canonical path)
/// is shared instead, and not counted again.
pub(super) fn image_map(file: &Source, name: &str) -> std::result::Result<Arc<ImageMap>, String> {
    let path = file.resolve(name);
    let budget = file.budget();
    budget.read(path.clone());
    let key = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
    if let Some(image) = budget.usage.borrow().images.0.get(&key) {
        return Ok(Arc::clone(image));
    }
    let image = ImageMap::load_within(&path, budget.texels_left()).map_err(|e| {
        if e.over_budget {
            format!("{}; {}", e.message, budget.texel_advice())
        } else {
            e.message
        }
    })?;
    budget.use_texels(u64::from(image.width()) * u64::from(image.height()));
    let image = Arc::new(image);
    budget
        .usage
        .borrow_mut()
        .images
        .0
        .insert(key, Arc::clone(&image));
    Ok(image)
}

/// `center` (vec3, default origin) and `scale` (a number or three numbers, all `> 0`,
/// default 1).
fn space(f: &Fields<'_>) -> Result<TextureSpace> {
    let center = f.vec3("center")?.unwrap_or(Vec3::ZERO);
    let scale = match f.get("scale") {
        None => Vec3::splat(1.0),
        Some(n) if matches!(n.value, Value::Array(_)) => {
            let s = f.required("scale", f.vec3("scale")?)?;
            if !(s.x > 0.0 && s.y > 0.0 && s.z > 0.0) {
                return Err(f.error("scale", n, "every component must be positive"));
            }
            s
        }
        Some(_) => Vec3::splat(f.required("scale", f.positive("scale")?)?),
    };
    Ok(TextureSpace { center, scale })
}

/// The noise (`"perlin"` or `"value"`) and, where the texture takes them, its octaves
/// (defaults: 1 octave for `noise`, else 6, lacunarity 2, gain ½).
fn fractal(f: &Fields<'_>, default_octaves: u32) -> Result<Fractal> {
    let noise = match f.choice("noise", &["perlin", "value"])? {
        Some("value") => LatticeNoise::Value,
        _ => LatticeNoise::Perlin,
    };
    Ok(Fractal {
        noise,
        octaves: f
            .int_in("octaves", 1, 16)?
            .map_or(default_octaves, |o| o as u32),
        lacunarity: within(f, "lacunarity", f.positive("lacunarity")?, 1.0 / MAX_RATIO)?
            .unwrap_or(2.0),
        gain: within(f, "gain", f.non_negative("gain")?, 0.0)?.unwrap_or(0.5),
    })
}

/// The largest `lacunarity` and `gain` (and the smallest `lacunarity`, its inverse):
/// raised to the 15th power over 16 octaves they stay within 1e45 (a `gain` of 1e30
/// made `Σ gainⁱ` infinite and `fbm/Σ gainⁱ` NaN).
const MAX_RATIO: f64 = 1e3;

/// `v`, read from `key`, unless it lies outside `[lo, MAX_RATIO]`.
fn within(f: &Fields<'_>, key: &str, v: Option<f64>, lo: f64) -> Result<Option<f64>> {
    match (v, f.get(key)) {
        (Some(x), Some(n)) if !(lo..=MAX_RATIO).contains(&x) => Err(f.error(
            key,
            n,
            format!("must be between {lo:e} and {MAX_RATIO:e}, found {x:e}"),
        )),
        _ => Ok(v),
    }
}
