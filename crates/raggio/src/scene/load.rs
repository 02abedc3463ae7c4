//! The schema: from the positioned document to a validated [`Scene`].

use super::error::SceneError;
use super::node::{Node, Value};
use super::reader::{join, suggest, Fields};
use super::{check_resolution, ImageSettings, Scene, MAX_SAMPLES};
use crate::camera::{AnyCamera, Orthographic};
use crate::color::Color;
use crate::film::{Encoding, OutOfGamut, Transfer};
use crate::geometry::{Geometry, Plane, Sphere};
use crate::light::{Directional, Falloff, Light, PointLight};
use crate::material::{Flat, Material, Matte};
use crate::math::Vec3;
use crate::ray::EPSILON;
use crate::sampling::SamplerKind;
use crate::world::{Object, World};

type Result<T> = std::result::Result<T, SceneError>;

pub(super) fn scene(root: &Node, file: &str) -> Result<Scene> {
    let top = Fields::new(
        file,
        "",
        root,
        &[
            "background",
            "epsilon",
            "image",
            "camera",
            "lights",
            "objects",
            "materials",
        ],
    )?;
    let image_node = top.get("image").ok_or_else(|| top.missing("image"))?;
    let (image, encoding) = image(file, image_node)?;
    let camera = match top.get("camera") {
        Some(n) => camera(file, n)?,
        None => default_camera(),
    };

    let mut world = World {
        background: top.color("background")?.unwrap_or(Color::BLACK),
        epsilon: top.positive("epsilon")?.unwrap_or(EPSILON),
        ..World::default()
    };

    // Named materials first, so objects can refer to them in any order.
    let mut names: Vec<&str> = Vec::new();
    if let Some(n) = top.get("materials") {
        let Value::Table(entries) = &n.value else {
            return Err(top.error(
                "materials",
                n,
                format!(
                    "expected a table of named materials, found {}",
                    n.value.type_name()
                ),
            ));
        };
        for (name, _, m) in entries {
            world
                .materials
                .push(material(file, &join("materials", name), m)?);
            names.push(name);
        }
    }

    if let Some(n) = top.get("lights") {
        for (i, l) in array_of_tables(&top, "lights", n)?.iter().enumerate() {
            light(file, &format!("lights[{i}]"), l, &mut world)?;
        }
    }

    let objects = top.get("objects").ok_or_else(|| top.missing("objects"))?;
    for (i, o) in array_of_tables(&top, "objects", objects)?
        .iter()
        .enumerate()
    {
        let path = format!("objects[{i}]");
        let object = object(file, &path, o, &names, &mut world.materials)?;
        world.objects.push(object);
    }

    Ok(Scene {
        image,
        camera,
        world,
        encoding,
    })
}

fn array_of_tables<'a>(top: &Fields<'a>, key: &str, n: &'a Node) -> Result<&'a [Node]> {
    match &n.value {
        Value::Array(items) => Ok(items),
        v => Err(top.error(
            key,
            n,
            format!(
                "expected an array of tables (`[[{key}]]`), found {}",
                v.type_name()
            ),
        )),
    }
}

fn image(file: &str, node: &Node) -> Result<(ImageSettings, Encoding)> {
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
    let sampler = match f.choice("sampler", &["jittered", "regular", "random"])? {
        Some("regular") => SamplerKind::Regular,
        Some("random") => SamplerKind::Random,
        _ => SamplerKind::Jittered,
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

fn default_camera() -> AnyCamera {
    // (0, 0, 100) looking at the origin with +y up: always a valid frame.
    match Orthographic::new(Vec3::new(0.0, 0.0, 100.0), Vec3::ZERO, Vec3::Y) {
        Some(c) => AnyCamera::Orthographic(c),
        None => unreachable!("the default frame is not degenerate"),
    }
}

fn camera(file: &str, node: &Node) -> Result<AnyCamera> {
    let f = Fields::new(file, "camera", node, &["type", "eye", "look_at", "up"])?;
    f.choice("type", &["orthographic"])?;
    let eye = f.vec3("eye")?.unwrap_or(Vec3::new(0.0, 0.0, 100.0));
    let look_at = f.vec3("look_at")?.unwrap_or(Vec3::ZERO);
    let up = f.vec3("up")?.unwrap_or(Vec3::Y);
    let cam = Orthographic::new(eye, look_at, up).ok_or_else(|| {
        SceneError::new(
            file,
            Some(node.pos),
            Some("camera"),
            "degenerate camera: `eye` must differ from `look_at`, and `up` must not be parallel to the viewing direction",
        )
    })?;
    Ok(AnyCamera::Orthographic(cam))
}

fn type_of(file: &str, path: &str, node: &Node, kinds: &[&str]) -> Result<String> {
    let any = Fields::new(file, path, node, &allow_all(node))?;
    let t = any.required("type", any.str("type")?)?;
    if kinds.contains(&t) {
        return Ok(t.to_owned());
    }
    let hint = suggest(t, kinds).map_or(String::new(), |s| format!(" (did you mean \"{s}\"?)"));
    Err(any.error(
        "type",
        any.get("type").unwrap_or(node),
        format!(
            "unknown type \"{t}\"{hint}; expected one of: {}",
            kinds.join(", ")
        ),
    ))
}

/// Every key of a table, so its `type` can be read before the type's keys are known.
fn allow_all(node: &Node) -> Vec<&str> {
    match &node.value {
        Value::Table(entries) => entries.iter().map(|(k, _, _)| k.as_str()).collect(),
        _ => Vec::new(),
    }
}

fn light(file: &str, path: &str, node: &Node, world: &mut World) -> Result<()> {
    let kind = type_of(file, path, node, &["ambient", "point", "directional"])?;
    let allowed: &[&str] = match kind.as_str() {
        "ambient" => &["type", "color", "intensity"],
        "point" => &[
            "type",
            "color",
            "intensity",
            "position",
            "falloff",
            "shadows",
        ],
        _ => &["type", "color", "intensity", "direction", "shadows"],
    };
    let f = Fields::new(file, path, node, allowed)?;
    let color = f.color("color")?.unwrap_or(Color::WHITE);
    let intensity = f.non_negative("intensity")?.unwrap_or(1.0);
    let shadows = f.bool("shadows")?.unwrap_or(true);
    match kind.as_str() {
        "ambient" => world.ambient += color * intensity,
        "point" => world.lights.push(Light::Point(PointLight {
            position: f.required("position", f.vec3("position")?)?,
            color,
            intensity,
            falloff: match f.choice("falloff", &["inverse_square", "none"])? {
                Some("none") => Falloff::None,
                _ => Falloff::InverseSquare,
            },
            shadows,
        })),
        _ => world.lights.push(Light::Directional(Directional {
            direction: f
                .required("direction", f.direction("direction")?)?
                .normalize(),
            color,
            intensity,
            shadows,
        })),
    }
    Ok(())
}

fn material(file: &str, path: &str, node: &Node) -> Result<Material> {
    let kind = type_of(file, path, node, &["flat", "matte"])?;
    Ok(match kind.as_str() {
        "flat" => {
            let f = Fields::new(file, path, node, &["type", "color"])?;
            Material::Flat(Flat {
                color: f.required("color", f.color("color")?)?,
            })
        }
        _ => {
            let f = Fields::new(file, path, node, &["type", "color", "ka", "kd"])?;
            Material::Matte(Matte {
                color: f.required("color", f.color("color")?)?,
                ka: f.non_negative("ka")?.unwrap_or(0.0),
                kd: f.non_negative("kd")?.unwrap_or(1.0),
            })
        }
    })
}

fn object(
    file: &str,
    path: &str,
    node: &Node,
    names: &[&str],
    materials: &mut Vec<Material>,
) -> Result<Object> {
    let kind = type_of(file, path, node, &["sphere", "plane"])?;
    let allowed: &[&str] = match kind.as_str() {
        "sphere" => &["type", "name", "material", "center", "radius"],
        _ => &["type", "name", "material", "point", "normal"],
    };
    let f = Fields::new(file, path, node, allowed)?;
    f.str("name")?;
    let geometry = match kind.as_str() {
        "sphere" => Geometry::Sphere(Sphere::new(
            f.required("center", f.vec3("center")?)?,
            f.required("radius", f.positive("radius")?)?,
        )),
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
