//! Materials, inline or named in `[materials.NAME]`.

use super::texture::texture;
use super::{type_of, Result};
use crate::color::Color;
use crate::material::btdf::{IOR_MAX, IOR_MIN};
use crate::material::{
    Dielectric, Emissive, Flat, GlossyReflector, Material, Matte, Phong, Reflective, Transparent,
};
use crate::scene::node::Node;
use crate::scene::reader::Fields;
use crate::scene::Source;
use crate::texture::Texture;

/// The keys of the Phong part that the Phong-based materials share.
const PHONG_KEYS: &[&str] = &["type", "color", "ka", "kd", "ks", "exp", "cs"];

pub(super) fn material(file: &Source, path: &str, node: &Node) -> Result<Material> {
    let kind = type_of(file, path, node, Material::NAMES)?;
    let keys = |extra: &[&'static str]| -> Vec<&'static str> {
        PHONG_KEYS.iter().chain(extra).copied().collect()
    };
    Ok(match kind.as_str() {
        "flat" => {
            let f = Fields::new(file, path, node, &["type", "color"])?;
            Material::Flat(Flat {
                color: f.required("color", texture(&f, "color")?)?,
            })
        }
        "matte" => {
            let f = Fields::new(file, path, node, &["type", "color", "ka", "kd"])?;
            Material::Matte(Matte {
                color: f.required("color", texture(&f, "color")?)?,
                ka: f.non_negative("ka")?.unwrap_or(0.0),
                kd: f.non_negative("kd")?.unwrap_or(1.0),
            })
        }
        "phong" => {
            let f = Fields::new(file, path, node, PHONG_KEYS)?;
            Material::Phong(phong(&f, OPAQUE)?)
        }
        "reflective" => {
            let f = Fields::new(file, path, node, &keys(&["kr", "cr"]))?;
            Material::Reflective(Reflective {
                phong: phong(&f, OPAQUE)?,
                kr: f.non_negative("kr")?.unwrap_or(0.75),
                cr: white_unless(&f, "cr")?,
            })
        }
        "glossy_reflector" => {
            let f = Fields::new(file, path, node, &keys(&["kr", "cr", "exp_r"]))?;
            let phong = phong(&f, OPAQUE)?;
            Material::GlossyReflector(GlossyReflector {
                kr: f.non_negative("kr")?.unwrap_or(0.75),
                cr: white_unless(&f, "cr")?,
                exp_r: f.non_negative("exp_r")?.unwrap_or(phong.exp),
                phong,
            })
        }
        "transparent" => {
            let f = Fields::new(file, path, node, &keys(&["kr", "cr", "kt", "ior"]))?;
            Material::Transparent(Transparent {
                phong: phong(&f, CLEAR)?,
                kr: f.non_negative("kr")?.unwrap_or(0.1),
                cr: white_unless(&f, "cr")?,
                kt: f.non_negative("kt")?.unwrap_or(0.9),
                ior: ior(&f, "ior", 1.5)?,
            })
        }
        "dielectric" => {
            let f = Fields::new(
                file,
                path,
                node,
                &keys(&["ior", "ior_out", "cf_in", "cf_out"]),
            )?;
            Material::Dielectric(Dielectric {
                phong: phong(&f, CLEAR)?,
                ior: ior(&f, "ior", 1.5)?,
                ior_out: ior(&f, "ior_out", 1.0)?,
                cf_in: filter(&f, "cf_in")?,
                cf_out: filter(&f, "cf_out")?,
            })
        }
        _ => {
            let f = Fields::new(file, path, node, &["type", "color", "intensity"])?;
            Material::Emissive(Emissive {
                color: white_unless(&f, "color")?,
                intensity: f.non_negative("intensity")?.unwrap_or(1.0),
            })
        }
    })
}

/// The defaults of the Phong part: opaque materials need a colour and are diffuse;
/// glass is white, not diffuse and has no highlight unless asked.
struct PhongDefaults {
    color_required: bool,
    kd: f64,
    ks: f64,
}

const OPAQUE: PhongDefaults = PhongDefaults {
    color_required: true,
    kd: 1.0,
    ks: 0.25,
};

const CLEAR: PhongDefaults = PhongDefaults {
    color_required: false,
    kd: 0.0,
    ks: 0.0,
};

fn phong(f: &Fields<'_>, d: PhongDefaults) -> Result<Phong> {
    let color = match texture(f, "color")? {
        Some(t) => t,
        None if d.color_required => return Err(f.missing("color")),
        None => Color::WHITE.into(),
    };
    Ok(Phong {
        color,
        ka: f.non_negative("ka")?.unwrap_or(0.0),
        kd: f.non_negative("kd")?.unwrap_or(d.kd),
        ks: f.non_negative("ks")?.unwrap_or(d.ks),
        exp: f.non_negative("exp")?.unwrap_or(20.0),
        cs: white_unless(f, "cs")?,
    })
}

fn white_unless(f: &Fields<'_>, key: &str) -> Result<Texture> {
    Ok(texture(f, key)?.unwrap_or_else(|| Color::WHITE.into()))
}

/// A Beer–Lambert filter colour: the fraction left per unit length, so each channel in
/// `[0, 1]` (above 1 the medium would amplify light, without bound over long paths).
fn filter(f: &Fields<'_>, key: &str) -> Result<Color> {
    match (f.color(key)?, f.get(key)) {
        (Some(c), Some(node)) if c.max_channel() > 1.0 => Err(f.error(
            key,
            node,
            format!(
                "filter colour channels must be at most 1 (the fraction left per unit length), found {}",
                c.max_channel()
            ),
        )),
        (Some(c), _) => Ok(c),
        (None, _) => Ok(Color::WHITE),
    }
}

/// An index of refraction: positive, and within `[IOR_MIN, IOR_MAX]` so that the
/// Fresnel terms and the `1/η²` radiance factor stay finite.
fn ior(f: &Fields<'_>, key: &str, default: f64) -> Result<f64> {
    match (f.positive(key)?, f.get(key)) {
        (Some(x), Some(node)) if !(IOR_MIN..=IOR_MAX).contains(&x) => Err(f.error(
            key,
            node,
            format!("an index of refraction must be between {IOR_MIN} and {IOR_MAX}, found {x}"),
        )),
        (v, _) => Ok(v.unwrap_or(default)),
    }
}
