//! Materials, inline or named in `[materials.NAME]`.

use super::texture::texture;
use super::{type_of, Result};
use crate::material::{Flat, Material, Matte};
use crate::scene::node::Node;
use crate::scene::reader::Fields;
use crate::scene::Source;

pub(super) fn material(file: &Source, path: &str, node: &Node) -> Result<Material> {
    let kind = type_of(file, path, node, &["flat", "matte"])?;
    Ok(match kind.as_str() {
        "flat" => {
            let f = Fields::new(file, path, node, &["type", "color"])?;
            Material::Flat(Flat {
                color: f.required("color", texture(&f, "color")?)?,
            })
        }
        _ => {
            let f = Fields::new(file, path, node, &["type", "color", "ka", "kd"])?;
            Material::Matte(Matte {
                color: f.required("color", texture(&f, "color")?)?,
                ka: f.non_negative("ka")?.unwrap_or(0.0),
                kd: f.non_negative("kd")?.unwrap_or(1.0),
            })
        }
    })
}
