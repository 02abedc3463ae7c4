//! `[image]`: resolution, pixel size, sampling and the 8-bit encoding.

use super::Result;
use crate::film::{Encoding, OutOfGamut, Transfer};
use crate::sampling::SamplerKind;
use crate::scene::node::{Node, Value};
use crate::scene::reader::Fields;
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
            "gamma",
            "out_of_gamut",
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
    let settings = ImageSettings {
        width,
        height,
        pixel_size: f.positive("pixel_size")?.unwrap_or(1.0),
        samples,
        sampler,
    };
    Ok((
        settings,
        Encoding {
            transfer,
            out_of_gamut,
        },
    ))
}
