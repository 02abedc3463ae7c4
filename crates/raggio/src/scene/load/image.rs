//! `[image]`: resolution, pixel size, sampling and the display encoding.

use super::Result;
use crate::film::{Aov, Encoding, OutOfGamut, Tonemap, Transfer};
use crate::filter::{BoxFilter, Filter, Gaussian, Mitchell, Tent};
use crate::sampling::SamplerKind;
use crate::scene::echo;
use crate::scene::node::{Node, Value};
use crate::scene::reader::{suggest, Fields};
use crate::scene::Source;
use crate::scene::{check_resolution, ImageSettings, MAX_SAMPLES};

pub(super) fn image(file: &Source, node: &Node) -> Result<(ImageSettings, Encoding)> {
    let f = Fields::new(
        file,
        "image",
        node,
        &[
            "width",
            "height",
            "pixel_size",
            "samples",
            "sampler",
            "filter",
            "filter_radius",
            "filter_sigma",
            "filter_b",
            "filter_c",
            "gamma",
            "out_of_gamut",
            "exposure",
            "tonemap",
            "bit_depth",
            "aovs",
        ],
    )?;
    let max = i64::from(u32::MAX);
    let width = f.required("width", f.int_in("width", 1, max)?)? as u32;
    let height = f.required("height", f.int_in("height", 1, max)?)? as u32;
    if let Err(m) = check_resolution(width, height) {
        return Err(f.error(
            "width",
            f.get("width").unwrap_or(node),
            format!("{m}; found {width}×{height}"),
        ));
    }
    let samples = f.int_in("samples", 1, i64::from(MAX_SAMPLES))?.unwrap_or(1) as u32;
    let names = SamplerKind::ALL.map(SamplerKind::name);
    let sampler = match f.choice("sampler", &names)? {
        Some(name) => SamplerKind::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .unwrap_or(SamplerKind::Jittered),
        None => SamplerKind::Jittered,
    };
    let filter = filter(&f)?;
    let transfer = match f.get("gamma") {
        None => Transfer::Srgb,
        Some(Node {
            value: Value::Str(s),
            ..
        }) if s == "srgb" => Transfer::Srgb,
        Some(
            n @ Node {
                value: Value::Str(_),
                ..
            },
        ) => return Err(f.error("gamma", n, "expected a number or \"srgb\"")),
        Some(_) => Transfer::Gamma(f.positive("gamma")?.unwrap_or(1.0)),
    };
    let out_of_gamut = match f.choice("out_of_gamut", &["clamp", "scale"])? {
        Some("scale") => OutOfGamut::Scale,
        _ => OutOfGamut::Clamp,
    };
    let exposure = f.f64("exposure")?.unwrap_or(0.0);
    if let (true, Some(n)) = (exposure.abs() > MAX_EXPOSURE, f.get("exposure")) {
        return Err(f.error(
            "exposure",
            n,
            format!("must be between -{MAX_EXPOSURE} and {MAX_EXPOSURE} stops, found {exposure}"),
        ));
    }
    let tonemap = f
        .choice("tonemap", &Tonemap::NAMES)?
        .and_then(Tonemap::from_name)
        .unwrap_or(Tonemap::Clamp);
    let bit_depth = match (
        f.int_in("bit_depth", i64::MIN, i64::MAX)?,
        f.get("bit_depth"),
    ) {
        (None, _) => 8,
        (Some(b @ (8 | 16)), _) => b as u8,
        (Some(b), Some(n)) => {
            return Err(f.error("bit_depth", n, format!("must be 8 or 16, found {b}")));
        }
        (Some(_), None) => 8,
    };
    let settings = ImageSettings {
        width,
        height,
        pixel_size: f.positive("pixel_size")?.unwrap_or(1.0),
        samples,
        sampler,
        filter,
        aovs: aovs(&f)?,
    };
    Ok((
        settings,
        Encoding {
            transfer,
            out_of_gamut,
            exposure,
            tonemap,
            bit_depth,
        },
    ))
}

/// The largest exposure accepted, in stops: `2^64` takes the dimmest radiance a scene
/// can give (about `1e-30`) far above white, and its square stays finite in the curves.
const MAX_EXPOSURE: f64 = 64.0;

/// `aovs`: an array of distinct AOV names (Mitsuba 3's `aov` integrator's types).
fn aovs(f: &Fields) -> Result<Vec<Aov>> {
    let Some(node) = f.get("aovs") else {
        return Ok(Vec::new());
    };
    let Value::Array(items) = &node.value else {
        return Err(f.error(
            "aovs",
            node,
            format!(
                "expected an array of AOV names, found {}",
                node.value.type_name()
            ),
        ));
    };
    let names = Aov::ALL.map(Aov::name);
    let mut out = Vec::with_capacity(items.len());
    for item in items {
        let Value::Str(name) = &item.value else {
            return Err(f.error(
                "aovs",
                item,
                format!("expected an AOV name, found {}", item.value.type_name()),
            ));
        };
        let Some(aov) = Aov::from_name(name) else {
            let hint = match suggest(name, &names) {
                Some(c) => format!(" (did you mean \"{c}\"?)"),
                None => String::new(),
            };
            return Err(f.error(
                "aovs",
                item,
                format!(
                    "unknown AOV {}{hint}; expected any of: {}",
                    echo::quoted(name),
                    names.join(", ")
                ),
            ));
        };
        if out.contains(&aov) {
            return Err(f.error(
                "aovs",
                item,
                format!("{} is listed twice", echo::quoted(name)),
            ));
        }
        out.push(aov);
    }
    Ok(out)
}

/// The widest filter radius accepted, in pixels: wider is a blur better done otherwise,
/// and would spread a pixel's samples over thousands of pixels.
const MAX_FILTER_RADIUS: f64 = 64.0;

/// The smallest filter radius or Gaussian σ accepted, in pixels: below it the filter is
/// a point sample anyway, and `exp(−x²/2σ²)` would lose all precision.
const MIN_FILTER_SIZE: f64 = 1e-3;

/// A positive number in `[lo, hi]` (pixels).
fn in_range(f: &Fields, key: &str, lo: f64, hi: f64) -> Result<Option<f64>> {
    let v = f.positive(key)?;
    if let (Some(x), Some(n)) = (v, f.get(key)) {
        if !(lo..=hi).contains(&x) {
            return Err(f.error(
                key,
                n,
                format!("must be between {lo} and {hi} pixels, found {x}"),
            ));
        }
    }
    Ok(v)
}

/// `filter`, `filter_radius` and the parameters of the filter chosen (pbrt-v4 §8.8);
/// a parameter of another filter than the one chosen is an error, not ignored.
fn filter(f: &Fields) -> Result<Filter> {
    let name = f.choice("filter", &["box", "tent", "gaussian", "mitchell"])?;
    let name = name.unwrap_or("box");
    for (key, owner) in [
        ("filter_sigma", "gaussian"),
        ("filter_b", "mitchell"),
        ("filter_c", "mitchell"),
    ] {
        if name != owner {
            if let Some(n) = f.get(key) {
                return Err(f.error(
                    key,
                    n,
                    format!("only applies to filter = \"{owner}\" (the filter is \"{name}\")"),
                ));
            }
        }
    }
    let radius = in_range(f, "filter_radius", MIN_FILTER_SIZE, MAX_FILTER_RADIUS)?;
    let unit = |key: &str, default: f64| -> Result<f64> {
        match (f.f64(key)?, f.get(key)) {
            (Some(v), Some(n)) if !(0.0..=1.0).contains(&v) => {
                Err(f.error(key, n, format!("must be between 0 and 1, found {v}")))
            }
            (v, _) => Ok(v.unwrap_or(default)),
        }
    };
    Ok(match name {
        "tent" => Filter::Tent(Tent::new(radius.unwrap_or(1.0))),
        "gaussian" => {
            let sigma = in_range(f, "filter_sigma", MIN_FILTER_SIZE, MAX_FILTER_RADIUS)?;
            let sigma = sigma.unwrap_or(0.5);
            Filter::Gaussian(Gaussian::new(radius.unwrap_or(1.5), sigma))
        }
        "mitchell" => Filter::Mitchell(Mitchell::new(
            radius.unwrap_or(2.0),
            unit("filter_b", 1.0 / 3.0)?,
            unit("filter_c", 1.0 / 3.0)?,
        )),
        _ => Filter::Box(BoxFilter::new(radius.unwrap_or(0.5))),
    })
}
