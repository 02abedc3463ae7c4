//! `[[objects]]`: shapes, the material each one uses, their transforms, compound groups
//! and instances of named `[shapes]`.

use super::mesh::{self, MeshCache};
use super::names::Names;
use super::{material::material, transform::transform, type_of, Result};
use crate::color::Color;
use crate::geometry::{
    AaBox, Annulus, Cone, Cylinder, Disk, Geometry, Instance, Plane, Rectangle, Sphere, Torus,
    Triangle,
};
use crate::light::{Light, ShapeLight, ShapeSampler};
use crate::material::{Material, Matte};
use crate::math::Transform;
use crate::scene::node::{Node, Value};
use crate::scene::reader::{join, Fields};
use crate::scene::Source;
use crate::world::Object;
use std::cell::RefCell;
use std::sync::Arc;

const SHAPES: &[&str] = &[
    "sphere",
    "plane",
    "rectangle",
    "disk",
    "triangle",
    "box",
    "annulus",
    "cylinder",
    "torus",
    "mesh",
    "cone",
];

/// The named shapes of `[shapes]`, each shared by every object that instances it.
#[derive(Default)]
pub(super) struct Shapes<'a> {
    names: Names<'a>,
    shapes: Vec<Arc<Geometry>>,
    /// The meshes loaded so far, shared by named shapes and objects alike.
    meshes: RefCell<MeshCache>,
}

/// Reads `[shapes]`: a table of named shape tables (with an optional `transform`).
pub(super) fn shapes<'a>(file: &Source, top: &Fields, node: &'a Node) -> Result<Shapes<'a>> {
    let Value::Table(entries) = &node.value else {
        return Err(top.error(
            "shapes",
            node,
            format!(
                "expected a table of named shapes, found {}",
                node.value.type_name()
            ),
        ));
    };
    let mut out = Shapes::default();
    for (name, _, n) in entries {
        let path = join("shapes", name);
        let kind = type_of(file, &path, n, SHAPES)?;
        let mut allowed = keys(&kind).to_vec();
        allowed.push("transform");
        let f = Fields::new(file, &path, n, &allowed)?;
        let g = if kind == "mesh" {
            let mut parts = mesh::parts(&f, n, &mut out.meshes.borrow_mut())?;
            if parts.len() != 1 {
                return Err(f.error(
                    "file",
                    f.get("file").unwrap_or(n),
                    format!(
                        "a named shape must be one mesh, but this OBJ file has {} material groups: use it as an object",
                        parts.len()
                    ),
                ));
            }
            Geometry::Mesh(parts.remove(0).mesh)
        } else {
            shape(&f, &kind, n)?
        };
        let g = place(g, transform(file, &f)?);
        out.names.push(name);
        out.shapes.push(Arc::new(g));
    }
    Ok(out)
}

/// What an object is read with: the scene's names, and where the results go.
pub(super) struct Ctx<'a> {
    pub(super) file: &'a Source,
    pub(super) names: &'a Names<'a>,
    pub(super) shapes: &'a Shapes<'a>,
    pub(super) materials: &'a mut Vec<Material>,
    pub(super) out: &'a mut Vec<Object>,
    /// Where the lights of objects with `emission` go.
    pub(super) lights: &'a mut Vec<Light>,
}

/// Reads one `[[objects]]` entry, appending it to `ctx.out` (a compound appends all its
/// members, flattened).
pub(super) fn object(ctx: &mut Ctx, path: &str, node: &Node) -> Result<()> {
    object_in(ctx, path, node, None, None, None)
}

/// The object's `emission`, or the enclosing group's; `None` for none or black.
fn emission_of(f: &Fields, inherited: Option<Color>) -> Result<Option<Color>> {
    Ok(f.color("emission")?
        .or(inherited)
        .filter(|c| c.r > 0.0 || c.g > 0.0 || c.b > 0.0))
}

/// Appends the object, and its light when it has `emission` (pbrt-v4 §12.2.1: a
/// diffuse area light over the shape; Mitsuba 3's `area` emitter on a shape).
fn push(
    ctx: &mut Ctx,
    f: &Fields,
    node: &Node,
    geometry: Geometry,
    material: usize,
    emission: Option<Color>,
) -> Result<()> {
    if let Some(radiance) = emission {
        let Some(sampler) = ShapeSampler::new(&geometry) else {
            let plane = match &geometry {
                Geometry::Instance(i) => matches!(*i.shape, Geometry::Plane(_)),
                g => matches!(g, Geometry::Plane(_)),
            };
            return Err(f.error(
                "emission",
                f.get("emission").unwrap_or(node),
                if plane {
                    "an infinite plane cannot emit (it would have infinite power): use a rectangle or a disk"
                } else {
                    "the shape has no area to emit from"
                },
            ));
        };
        ctx.lights.push(Light::Shape(ShapeLight {
            object: ctx.out.len(),
            radiance,
            sampler,
        }));
    }
    ctx.out.push(Object { geometry, material });
    Ok(())
}

/// `parent` is the transform of the enclosing groups, applied after the object's own;
/// `inherited` the enclosing group's material, for members without one.
fn object_in(
    ctx: &mut Ctx,
    path: &str,
    node: &Node,
    parent: Option<&Transform>,
    inherited: Option<usize>,
    inherited_emission: Option<Color>,
) -> Result<()> {
    let file = ctx.file;
    let is_named = matches!(&node.value, Value::Table(e) if e.iter().any(|(k, _, _)| k == "shape"));
    if is_named {
        let f = Fields::new(
            file,
            path,
            node,
            &["shape", "name", "material", "transform", "emission"],
        )?;
        f.str("name")?;
        let name = f.required("shape", f.str("shape")?)?;
        let Some(i) = ctx.shapes.names.get(name) else {
            return Err(f.error(
                "shape",
                f.get("shape").unwrap_or(node),
                ctx.shapes.names.unknown("shape", "[shapes.NAME]", name),
            ));
        };
        let t = compose(transform(file, &f)?, parent);
        let shared = ctx.shapes.shapes[i].clone();
        let geometry = match t {
            Some(t) => Geometry::Instance(Box::new(Instance::new(shared, t))),
            // No transform: the shape itself (an instance of an instance is flattened).
            None => (*shared).clone(),
        };
        let material = material_of(ctx, &f, path, node, inherited)?;
        let emission = emission_of(&f, inherited_emission)?;
        return push(ctx, &f, node, geometry, material, emission);
    }
    let mut kinds = SHAPES.to_vec();
    kinds.push("compound");
    let kind = type_of(file, path, node, &kinds)?;
    if kind == "compound" {
        let f = Fields::new(
            file,
            path,
            node,
            &[
                "type",
                "name",
                "material",
                "transform",
                "objects",
                "emission",
            ],
        )?;
        let emission = f.color("emission")?.or(inherited_emission);
        f.str("name")?;
        let t = compose(transform(file, &f)?, parent);
        let default = match f.get("material") {
            Some(_) => Some(material_of(ctx, &f, path, node, inherited)?),
            None => inherited,
        };
        let members = f.get("objects").ok_or_else(|| f.missing("objects"))?;
        let Value::Array(items) = &members.value else {
            return Err(f.error(
                "objects",
                members,
                format!(
                    "expected an array of object tables, found {}",
                    members.value.type_name()
                ),
            ));
        };
        for (i, m) in items.iter().enumerate() {
            object_in(
                ctx,
                &format!("{path}.objects[{i}]"),
                m,
                t.as_ref(),
                default,
                emission,
            )?;
        }
        return Ok(());
    }
    let mut allowed = keys(&kind).to_vec();
    allowed.extend(["name", "material", "transform", "emission"]);
    let f = Fields::new(file, path, node, &allowed)?;
    f.str("name")?;
    let emission = emission_of(&f, inherited_emission)?;
    if kind == "mesh" {
        return mesh_object(ctx, &f, path, node, parent, inherited, emission);
    }
    let g = shape(&f, &kind, node)?;
    let geometry = place(g, compose(transform(file, &f)?, parent));
    let material = material_of(ctx, &f, path, node, inherited)?;
    push(ctx, &f, node, geometry, material, emission)
}

/// A mesh object: one object per part (OBJ material group). Without a `material` of
/// its own, a group with an MTL `Kd` colour becomes a matte object of that colour.
fn mesh_object(
    ctx: &mut Ctx,
    f: &Fields,
    path: &str,
    node: &Node,
    parent: Option<&Transform>,
    inherited: Option<usize>,
    emission: Option<Color>,
) -> Result<()> {
    let parts = mesh::parts(f, node, &mut ctx.shapes.meshes.borrow_mut())?;
    let t = compose(transform(ctx.file, f)?, parent);
    let own = match f.get("material") {
        Some(_) => Some(material_of(ctx, f, path, node, inherited)?),
        None => None,
    };
    for p in parts {
        let material = match (own, p.diffuse) {
            (Some(m), _) => m,
            (None, Some(kd)) => {
                ctx.materials.push(Material::Matte(Matte {
                    color: kd.into(),
                    ka: 0.0,
                    kd: 1.0,
                }));
                ctx.materials.len() - 1
            }
            (None, None) => match inherited {
                Some(m) => m,
                None => {
                    let what = match &p.material {
                        Some(name) => format!("the OBJ material \"{name}\" has no `Kd` colour"),
                        None => "the mesh has no MTL colour".to_owned(),
                    };
                    return Err(f.error(
                        "material",
                        node,
                        format!("missing key: {what}, so this object needs `material`"),
                    ));
                }
            },
        };
        let geometry = place(Geometry::Mesh(p.mesh), t);
        push(ctx, f, node, geometry, material, emission)?;
    }
    Ok(())
}

/// The object's own transform followed by its groups'.
fn compose(own: Option<Transform>, parent: Option<&Transform>) -> Option<Transform> {
    match (own, parent) {
        (Some(o), Some(p)) => Some(o.then(p)),
        (o, None) => o,
        (None, Some(p)) => Some(*p),
    }
}

fn place(g: Geometry, t: Option<Transform>) -> Geometry {
    match t {
        Some(t) => Geometry::Instance(Box::new(Instance::new(Arc::new(g), t))),
        None => g,
    }
}

/// The keys of each shape type (besides `name`, `material` and `transform`).
fn keys(kind: &str) -> &'static [&'static str] {
    match kind {
        "sphere" => &["type", "center", "radius"],
        "plane" => &["type", "point", "normal"],
        "rectangle" => &["type", "p0", "a", "b"],
        "disk" => &["type", "center", "normal", "radius"],
        "triangle" => &["type", "v0", "v1", "v2"],
        "box" => &["type", "min", "max"],
        "annulus" => &["type", "center", "normal", "inner_radius", "outer_radius"],
        "cylinder" => &["type", "y0", "y1", "radius", "closed"],
        "mesh" => mesh::KEYS,
        "cone" => &["type", "y0", "y1", "bottom_radius", "top_radius"],
        _ => &["type", "swept_radius", "tube_radius"],
    }
}

fn shape(f: &Fields, kind: &str, node: &Node) -> Result<Geometry> {
    let at = |key: &str| f.get(key).unwrap_or(node);
    Ok(match kind {
        "sphere" => Geometry::Sphere(Sphere::new(
            f.required("center", f.vec3("center")?)?,
            f.required("radius", f.positive("radius")?)?,
        )),
        "rectangle" => Geometry::Rectangle(Box::new(rectangle(f, node)?)),
        "disk" => Geometry::Disk(Box::new(disk(f, node)?)),
        "plane" => {
            let point = f.required("point", f.vec3("point")?)?;
            let normal = f.required("normal", f.direction("normal")?)?;
            match Plane::new(point, normal) {
                Some(p) => Geometry::Plane(p),
                None => return Err(f.error("normal", at("normal"), "must be a non-zero vector")),
            }
        }
        "triangle" => {
            let v0 = f.required("v0", f.vec3("v0")?)?;
            let v1 = f.required("v1", f.vec3("v1")?)?;
            let v2 = f.required("v2", f.vec3("v2")?)?;
            match Triangle::new(v0, v1, v2) {
                Some(t) => Geometry::Triangle(t),
                None if !(v1 - v0).cross(v2 - v0).length_squared().is_finite() => return Err(f
                    .error(
                    "v2",
                    at("v2"),
                    "coordinates too large: the triangle's normal (v1 − v0) × (v2 − v0) overflows",
                )),
                None => {
                    return Err(f.error(
                        "v2",
                        at("v2"),
                        "zero-area triangle: the three vertices are collinear",
                    ))
                }
            }
        }
        "box" => {
            let min = f.required("min", f.vec3("min")?)?;
            let max = f.required("max", f.vec3("max")?)?;
            match AaBox::new(min, max) {
                Some(b) => Geometry::AaBox(b),
                None => {
                    return Err(f.error(
                        "max",
                        at("max"),
                        "empty box: every component of `max` must exceed that of `min`",
                    ))
                }
            }
        }
        "annulus" => {
            let center = f.required("center", f.vec3("center")?)?;
            let normal = f.required("normal", f.direction("normal")?)?;
            let inner = f.non_negative("inner_radius")?.unwrap_or(0.0);
            let outer = f.required("outer_radius", f.positive("outer_radius")?)?;
            match Annulus::new(center, normal, inner, outer) {
                Some(a) => Geometry::Annulus(a),
                None => {
                    return Err(f.error(
                        "inner_radius",
                        at("inner_radius"),
                        format!(
                            "`inner_radius` ({inner}) must be less than `outer_radius` ({outer})"
                        ),
                    ))
                }
            }
        }
        "cylinder" => {
            let y0 = f.f64("y0")?.unwrap_or(-1.0);
            let y1 = f.f64("y1")?.unwrap_or(1.0);
            let radius = f.positive("radius")?.unwrap_or(1.0);
            let closed = f.bool("closed")?.unwrap_or(false);
            match Cylinder::new(y0, y1, radius, closed) {
                Some(c) => Geometry::Cylinder(c),
                None => {
                    return Err(f.error(
                        "y1",
                        at("y1"),
                        format!("`y1` ({y1}) must be greater than `y0` ({y0})"),
                    ))
                }
            }
        }
        "cone" => {
            let y0 = f.f64("y0")?.unwrap_or(0.0);
            let y1 = f.f64("y1")?.unwrap_or(1.0);
            let r0 = f.non_negative("bottom_radius")?.unwrap_or(1.0);
            let r1 = f.non_negative("top_radius")?.unwrap_or(0.0);
            match Cone::new(y0, y1, r0, r1) {
                Some(c) => Geometry::Cone(c),
                None if y0 >= y1 => {
                    return Err(f.error(
                        "y1",
                        at("y1"),
                        format!("`y1` ({y1}) must be greater than `y0` ({y0})"),
                    ))
                }
                None => {
                    return Err(f.error(
                        "top_radius",
                        at("top_radius"),
                        "`bottom_radius` and `top_radius` must not both be 0",
                    ))
                }
            }
        }
        _ => {
            let a = f.required("swept_radius", f.positive("swept_radius")?)?;
            let b = f.required("tube_radius", f.positive("tube_radius")?)?;
            match Torus::new(a, b) {
                Some(t) => Geometry::Torus(t),
                None => {
                    return Err(f.error(
                        "tube_radius",
                        at("tube_radius"),
                        format!("`tube_radius` ({b}) must be less than `swept_radius` ({a})"),
                    ))
                }
            }
        }
    })
}

fn material_of(
    ctx: &mut Ctx,
    f: &Fields,
    path: &str,
    node: &Node,
    inherited: Option<usize>,
) -> Result<usize> {
    let _ = node;
    let Some(m) = f.get("material") else {
        return inherited.ok_or_else(|| f.missing("material"));
    };
    let names = ctx.names;
    match &m.value {
        Value::Str(name) => names.get(name).ok_or_else(|| {
            f.error(
                "material",
                m,
                names.unknown("material", "[materials.NAME]", name),
            )
        }),
        Value::Table(_) => {
            ctx.materials
                .push(material(ctx.file, &join(path, "material"), m)?);
            Ok(ctx.materials.len() - 1)
        }
        v => Err(f.error(
            "material",
            m,
            format!(
                "expected a material table or the name of one, found {}",
                v.type_name()
            ),
        )),
    }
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
