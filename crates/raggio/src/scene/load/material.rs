//! Materials, inline or named in `[materials.NAME]`.

use super::texture::texture;
use super::{type_of, Result};
use crate::bsdf::{ComplexIor, METALS};
use crate::color::Color;
use crate::material::btdf::{IOR_MAX, IOR_MIN};
use crate::material::{
    Conductor, Dielectric, Emissive, Flat, GlossyReflector, Material, Matte, Phong, Plastic,
    Reflective, RoughConductor, RoughDielectric, Transparent,
};
use crate::scene::node::{Node, Value};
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
        "conductor" => {
            let f = Fields::new(
                file,
                path,
                node,
                &["type", "material", "eta", "k", "specular_reflectance"],
            )?;
            Material::Conductor(Conductor {
                ior: complex_ior(&f)?,
                specular_reflectance: spectrum(&f, "specular_reflectance")?.unwrap_or(Color::WHITE),
            })
        }
        "roughconductor" => {
            let f = Fields::new(
                file,
                path,
                node,
                &[
                    "type",
                    "material",
                    "eta",
                    "k",
                    "specular_reflectance",
                    "distribution",
                    "alpha",
                    "alpha_u",
                    "alpha_v",
                ],
            )?;
            f.choice("distribution", &["ggx"])?;
            let (alpha_u, alpha_v) = alphas(&f)?;
            Material::RoughConductor(RoughConductor {
                ior: complex_ior(&f)?,
                specular_reflectance: spectrum(&f, "specular_reflectance")?.unwrap_or(Color::WHITE),
                alpha_u,
                alpha_v,
            })
        }
        "roughdielectric" => {
            let f = Fields::new(
                file,
                path,
                node,
                &[
                    "type",
                    "int_ior",
                    "ext_ior",
                    "distribution",
                    "alpha",
                    "alpha_u",
                    "alpha_v",
                    "specular_reflectance",
                    "specular_transmittance",
                ],
            )?;
            f.choice("distribution", &["ggx"])?;
            let (alpha_u, alpha_v) = alphas(&f)?;
            Material::RoughDielectric(RoughDielectric {
                int_ior: named_ior(&f, "int_ior", 1.5046)?,
                ext_ior: named_ior(&f, "ext_ior", 1.000277)?,
                alpha_u,
                alpha_v,
                specular_reflectance: spectrum(&f, "specular_reflectance")?.unwrap_or(Color::WHITE),
                specular_transmittance: spectrum(&f, "specular_transmittance")?
                    .unwrap_or(Color::WHITE),
            })
        }
        "plastic" => {
            let f = Fields::new(
                file,
                path,
                node,
                &[
                    "type",
                    "diffuse_reflectance",
                    "specular_reflectance",
                    "int_ior",
                    "ext_ior",
                    "nonlinear",
                ],
            )?;
            Material::Plastic(Plastic {
                diffuse_reflectance: texture(&f, "diffuse_reflectance")?
                    .unwrap_or_else(|| Color::splat(0.5).into()),
                specular_reflectance: spectrum(&f, "specular_reflectance")?.unwrap_or(Color::WHITE),
                int_ior: named_ior(&f, "int_ior", 1.49)?,
                ext_ior: named_ior(&f, "ext_ior", 1.000277)?,
                nonlinear: f.bool("nonlinear")?.unwrap_or(false),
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

/// Mitsuba 3's table of named indices of refraction (`include/mitsuba/render/ior.h`,
/// `ior_data`: Hecht, *Optics*, 4th ed., at about 589 nm), for `int_ior` and `ext_ior`.
pub const NAMED_IORS: &[(&str, f64)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// An index of refraction given as a number (checked by [`ior`]) or by a name of
/// [`NAMED_IORS`] (case-insensitive, as Mitsuba's `lookup_ior`).
fn named_ior(f: &Fields<'_>, key: &str, default: f64) -> Result<f64> {
    match f.get(key) {
        Some(node) if matches!(node.value, Value::Str(_)) => {
            let name = f.str(key)?.unwrap_or_default().to_lowercase();
            match NAMED_IORS.iter().find(|(n, _)| *n == name) {
                Some(&(_, v)) => Ok(v),
                None => {
                    let names: Vec<&str> = NAMED_IORS.iter().map(|(n, _)| *n).collect();
                    // `choice` words the error (with a near-miss suggestion).
                    f.choice(key, &names)?;
                    Ok(default)
                }
            }
        }
        _ => ior(f, key, default),
    }
}

/// A spectrum-like parameter: one number for all channels or `[r, g, b]`, each `≥ 0`.
fn spectrum(f: &Fields<'_>, key: &str) -> Result<Option<Color>> {
    match f.get(key) {
        Some(node) if matches!(node.value, Value::Integer(_) | Value::Float(_)) => {
            Ok(f.non_negative(key)?.map(Color::splat))
        }
        _ => f.color(key),
    }
}

/// A conductor's complex index: `material` (a name of [`METALS`], Mitsuba's default
/// `"none"`, a perfect mirror) or both `eta` and `k`.
fn complex_ior(f: &Fields<'_>) -> Result<ComplexIor> {
    let names: Vec<&str> = METALS.iter().map(|(n, _, _)| *n).collect();
    let material = f.choice("material", &names)?;
    let (eta, k) = (spectrum(f, "eta")?, spectrum(f, "k")?);
    match (material, eta, k) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            let key = if eta.is_some() { "eta" } else { "k" };
            Err(f.error(
                key,
                f.get(key).expect("present"),
                "give either `material` or `eta` and `k`, not both",
            ))
        }
        (None, Some(eta), Some(k)) => Ok(ComplexIor { eta, k }),
        (None, Some(_), None) => Err(f.missing("k")),
        (None, None, Some(_)) => Err(f.missing("eta")),
        (Some(name), None, None) => Ok(ComplexIor::named(name).unwrap_or(ComplexIor::NONE)),
        (None, None, None) => Ok(ComplexIor::NONE),
    }
}

/// The smallest GGX roughness used: Mitsuba's `MicrofacetDistribution` clamps α to
/// 10⁻⁴ too, below which `D` overflows the float range it is computed in.
const ALPHA_MIN: f64 = 1e-4;

/// GGX roughness: `alpha` (both axes) or `alpha_u` and `alpha_v`, default 0.1, each
/// `≥ 0` and clamped to [`ALPHA_MIN`].
fn alphas(f: &Fields<'_>) -> Result<(f64, f64)> {
    let a = f.non_negative("alpha")?;
    let (u, v) = (f.non_negative("alpha_u")?, f.non_negative("alpha_v")?);
    let (au, av) = match (a, u, v) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            let key = if u.is_some() { "alpha_u" } else { "alpha_v" };
            return Err(f.error(
                key,
                f.get(key).expect("present"),
                "give either `alpha` or `alpha_u` and `alpha_v`, not both",
            ));
        }
        (None, Some(u), Some(v)) => (u, v),
        (None, Some(_), None) => return Err(f.missing("alpha_v")),
        (None, None, Some(_)) => return Err(f.missing("alpha_u")),
        (a, None, None) => {
            let a = a.unwrap_or(0.1);
            (a, a)
        }
    };
    Ok((au.max(ALPHA_MIN), av.max(ALPHA_MIN)))
}
