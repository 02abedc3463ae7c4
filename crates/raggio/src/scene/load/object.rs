//! `[[objects]]`: shapes and the material each one uses.

use super::{material::material, type_of, Result};
use crate::geometry::{Disk, Geometry, Plane, Rectangle, Sphere};
use crate::material::Material;
use crate::scene::node::{Node, Value};
use crate::scene::reader::{join, suggest, Fields};
use crate::scene::Source;
use crate::world::Object;

pub(super) fn object(
    file: &Source,
    path: &str,
    node: &Node,
    names: &[&str],
    materials: &mut Vec<Material>,
) -> Result<Object> {
    let kind = type_of(file, path, node, &["sphere", "plane", "rectangle", "disk"])?;
    let allowed: &[&str] = match kind.as_str() {
        "sphere" => &["type", "name", "material", "center", "radius"],
        "rectangle" => &["type", "name", "material", "p0", "a", "b"],
        "disk" => &["type", "name", "material", "center", "normal", "radius"],
        _ => &["type", "name", "material", "point", "normal"],
    };
    let f = Fields::new(file, path, node, allowed)?;
    f.str("name")?;
    let geometry = match kind.as_str() {
        "sphere" => Geometry::Sphere(Sphere::new(
            f.required("center", f.vec3("center")?)?,
            f.required("radius", f.positive("radius")?)?,
        )),
        "rectangle" => Geometry::Rectangle(rectangle(&f, node)?),
        "disk" => Geometry::Disk(disk(&f, node)?),
        _ => {
            let point = f.required("point", f.vec3("point")?)?;
            let normal = f.required("normal", f.direction("normal")?)?;
            match Plane::new(point, normal) {
                Some(p) => Geometry::Plane(p),
                None => {
                    return Err(f.error(
                        "normal",
                        f.get("normal").unwrap_or(node),
                        "must be a non-zero vector",
                    ))
                }
            }
        }
    };
    let m = f.get("material").ok_or_else(|| f.missing("material"))?;
    let material = match &m.value {
        Value::Str(name) => match names.iter().position(|n| n == name) {
            Some(i) => i,
            None => {
                let hint = suggest(name, names)
                    .map_or(String::new(), |s| format!(" (did you mean \"{s}\"?)"));
                let known = if names.is_empty() {
                    "no named materials are defined (`[materials.NAME]`)".to_owned()
                } else {
                    format!("defined: {}", names.join(", "))
                };
                return Err(f.error(
                    "material",
                    m,
                    format!("unknown material \"{name}\"{hint}; {known}"),
                ));
            }
        },
        Value::Table(_) => {
            materials.push(material(file, &join(path, "material"), m)?);
            materials.len() - 1
        }
        v => {
            return Err(f.error(
                "material",
                m,
                format!(
                    "expected a material table or the name of one, found {}",
                    v.type_name()
                ),
            ))
        }
    };
    Ok(Object { geometry, material })
}

/// A rectangle from `p0`, `a`, `b` (objects and area lights).
pub(super) fn rectangle(f: &Fields<'_>, node: &Node) -> Result<Rectangle> {
    let p0 = f.required("p0", f.vec3("p0")?)?;
    let a = f.required("a", f.vec3("a")?)?;
    let b = f.required("b", f.vec3("b")?)?;
    Rectangle::new(p0, a, b).ok_or_else(|| {
        f.error(
            "b",
            f.get("b").unwrap_or(node),
            "degenerate rectangle: edges `a` and `b` must be non-zero and not parallel (its area |a × b| is zero)",
        )
    })
}

/// A disk from `center`, `normal`, `radius` (objects and area lights).
pub(super) fn disk(f: &Fields<'_>, node: &Node) -> Result<Disk> {
    let center = f.required("center", f.vec3("center")?)?;
    let normal = f.required("normal", f.direction("normal")?)?;
    let radius = f.required("radius", f.positive("radius")?)?;
    Disk::new(center, normal, radius)
        .ok_or_else(|| f.error("radius", f.get("radius").unwrap_or(node), "invalid disk"))
}
