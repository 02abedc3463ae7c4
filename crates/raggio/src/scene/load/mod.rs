//! The schema: from the positioned document to a validated [`Scene`], one file per
//! family of keys (`image.rs` for `[image]`, `object.rs` for `[[objects]]`, …).

mod camera;
mod image;
mod integrator;
mod light;
mod material;
mod mesh;
mod names;
mod object;
mod texture;
mod transform;

use super::echo;
use super::error::SceneError;
use super::node::{Node, Value};
use super::reader::{join, suggest, Fields};
use super::Scene;
use crate::color::Color;
use crate::integrator::Integrator;
use crate::ray::EPSILON;
use crate::scene::Source;
use crate::world::World;

pub(super) type Result<T> = std::result::Result<T, SceneError>;

pub(super) fn scene(root: &Node, file: &Source) -> Result<Scene> {
    let top = Fields::new(
        file,
        "",
        root,
        &[
            "background",
            "epsilon",
            "image",
            "camera",
            "integrator",
            "lights",
            "objects",
            "materials",
            "shapes",
        ],
    )?;
    let image_node = top.get("image").ok_or_else(|| top.missing("image"))?;
    let (image, encoding) = image::image(file, image_node)?;
    let camera = match top.get("camera") {
        Some(n) => camera::camera(file, n, &image)?,
        None => camera::default_camera(),
    };
    let integrator = match top.get("integrator") {
        Some(n) => integrator::integrator(file, n)?,
        None => Integrator::RayCast,
    };

    let mut world = World::default();
    world.background = top.color("background")?.unwrap_or(Color::BLACK);
    world.epsilon = top.positive("epsilon")?.unwrap_or(EPSILON);

    // Named materials first, so objects can refer to them in any order.
    let mut names = names::Names::default();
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
                .push(material::material(file, &join("materials", name), m)?);
            names.push(name);
        }
    }

    if let Some(n) = top.get("lights") {
        for (i, l) in array_of_tables(&top, "lights", n)?.iter().enumerate() {
            light::light(file, &format!("lights[{i}]"), l, &mut world)?;
        }
    }

    let shapes = match top.get("shapes") {
        Some(n) => object::shapes(file, &top, n)?,
        None => object::Shapes::default(),
    };
    let objects = top.get("objects").ok_or_else(|| top.missing("objects"))?;
    let mut ctx = object::Ctx {
        file,
        names: &names,
        shapes: &shapes,
        materials: &mut world.materials,
        out: &mut world.objects,
    };
    for (i, o) in array_of_tables(&top, "objects", objects)?
        .iter()
        .enumerate()
    {
        object::object(&mut ctx, &format!("objects[{i}]"), o)?;
    }

    world.reindex();
    Ok(Scene {
        image,
        camera,
        world,
        encoding,
        integrator,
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

pub(super) fn type_of(file: &Source, path: &str, node: &Node, kinds: &[&str]) -> Result<String> {
    let any = Fields::any(file, path, node)?;
    let t = any.required("type", any.str("type")?)?;
    if kinds.contains(&t) {
        return Ok(t.to_owned());
    }
    let hint = suggest(t, kinds).map_or(String::new(), |s| format!(" (did you mean \"{s}\"?)"));
    Err(any.error(
        "type",
        any.get("type").unwrap_or(node),
        format!(
            "unknown type {}{hint}; expected one of: {}",
            echo::quoted(t),
            kinds.join(", ")
        ),
    ))
}

/// Every key of a table, so its `type` can be read before the type's keys are known.
pub(super) fn allow_all(node: &Node) -> Vec<&str> {
    match &node.value {
        Value::Table(entries) => entries.iter().map(|(k, _, _)| k.as_str()).collect(),
        _ => Vec::new(),
    }
}
