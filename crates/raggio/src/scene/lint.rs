//! The warnings found once a scene is loaded: settings its integrator ignores, and
//! scenes that will render black (no light, or lights that provably reach nothing).
//! Each check is cheap and conservative: it warns only where it can tell for sure.

use super::node::{Node, Value};
use super::{Pos, Scene, Warning};
use crate::camera::{AnyCamera, Eye};
use crate::geometry::{Geometry, Plane};
use crate::integrator::Integrator;
use crate::light::Light;
use crate::material::Material;
use crate::math::{Point3, Vec3};

/// One `[[lights]]` table: its key path, its node, and the light it became in
/// [`crate::world::World::lights`] (none for ambient lights and the occluder).
pub(crate) struct LightSite<'a> {
    pub(crate) path: String,
    pub(crate) node: &'a Node,
    pub(crate) index: Option<usize>,
}

/// Every warning about `scene`, loaded from `file` with the light tables `sites` (none
/// for NFF, whose lights are all point lights).
pub(crate) fn lint(file: &str, scene: &Scene, sites: &[LightSite<'_>]) -> Vec<Warning> {
    let mut out = Vec::new();
    for s in sites {
        ignored_samples(file, scene.integrator, s, &mut out);
    }
    if let Some(w) = unlit(file, scene) {
        out.push(w);
    }
    for s in sites {
        if let Some(w) = s.index.and_then(|i| behind_a_plane(file, scene, s, i)) {
            out.push(w);
        }
    }
    out
}

/// The value of `key` in the table `node`, if it is given.
fn key<'a>(node: &'a Node, key: &str) -> Option<&'a Node> {
    match &node.value {
        Value::Table(entries) => entries.iter().find(|(k, _, _)| k == key).map(|(_, _, n)| n),
        _ => None,
    }
}

fn str_of<'a>(node: &'a Node, k: &str) -> Option<&'a str> {
    match key(node, k).map(|n| &n.value) {
        Some(Value::Str(s)) => Some(s),
        _ => None,
    }
}

fn at(file: &str, pos: Option<Pos>, key: String, message: String) -> Warning {
    Warning {
        file: file.to_owned(),
        pos,
        key: Some(key),
        message,
    }
}

/// `samples` given to a light the integrator samples otherwise (`Tracer::light_samples`
/// in `integrator/mod.rs`; `path` and `direct` take their light samples per vertex and
/// by `emitter_samples`), and lights the physically based integrators do not use.
fn ignored_samples(file: &str, integrator: Integrator, s: &LightSite<'_>, out: &mut Vec<Warning>) {
    let name = integrator.name();
    let physical = matches!(
        integrator,
        Integrator::Path { .. } | Integrator::Direct { .. }
    );
    let how = match integrator {
        Integrator::Direct { .. } => "it takes `emitter_samples` light samples per shading point",
        _ => "it takes one light sample per path vertex",
    };
    match str_of(s.node, "type") {
        Some("area") => {
            if let Some(n) = key(s.node, "samples") {
                if !matches!(integrator, Integrator::AreaLighting { .. }) {
                    let why = if physical {
                        how.to_owned()
                    } else {
                        "it lights from the area light's centre with one shadow ray (hard \
                         shadows); `area_lighting` samples the light's surface"
                            .to_owned()
                    };
                    out.push(at(
                        file,
                        Some(n.pos),
                        format!("{}.samples", s.path),
                        format!("ignored by the `{name}` integrator: {why}"),
                    ));
                }
            }
        }
        Some("environment") if physical => {
            if let Some(n) = key(s.node, "samples") {
                out.push(at(
                    file,
                    Some(n.pos),
                    format!("{}.samples", s.path),
                    format!("ignored by the `{name}` integrator: {how}"),
                ));
            }
        }
        Some(kind @ ("ambient" | "ambient_occlusion")) if physical => {
            let k = key(s.node, "type").map(|n| n.pos);
            out.push(at(
                file,
                k,
                format!("{}.type", s.path),
                format!(
                    "the `{name}` integrator ignores {kind} light: it takes light from lights \
                     and emitters only"
                ),
            ));
        }
        _ => {}
    }
}

/// Whether some object's surface shades with light (anything but `flat` and `emissive`).
fn has_lit_surface(scene: &Scene) -> bool {
    let m = &scene.world.materials;
    scene.world.objects().iter().any(|o| {
        !matches!(
            m.get(o.material),
            Some(Material::Flat(_) | Material::Emissive(_))
        )
    })
}

/// The scene has surfaces that need light and nothing that gives any: it renders them
/// black. Flat scenes are unlit by design; emissive surfaces count as light.
fn unlit(file: &str, scene: &Scene) -> Option<Warning> {
    let w = &scene.world;
    let physical = matches!(
        scene.integrator,
        Integrator::Path { .. } | Integrator::Direct { .. }
    );
    let ambient = !physical && (!w.ambient.is_black() || w.ambient_occlusion.is_some());
    let emissive = w
        .objects()
        .iter()
        .any(|o| matches!(w.materials.get(o.material), Some(Material::Emissive(_))));
    if !w.lights.is_empty() || ambient || emissive || !has_lit_surface(scene) {
        return None;
    }
    let what = if physical && (!w.ambient.is_black() || w.ambient_occlusion.is_some()) {
        format!(
            "no light the `{}` integrator uses (it ignores ambient light)",
            scene.integrator.name()
        )
    } else {
        "no lights and no emissive surface".to_owned()
    };
    Some(Warning::scene(
        file,
        format!("the scene has {what}: every surface but flat ones renders black"),
    ))
}

/// Where a delta light's light comes from.
#[derive(Clone, Copy)]
enum Origin {
    /// Travelling along this direction (a directional light).
    Travelling(Vec3),
    /// From this point (a point or spot light).
    At(Point3),
}

/// Where the camera's rays start from: points, each with the radius about it that its
/// rays may start within (an orthographic window's half-diagonal, a lens's radius).
fn eyes(scene: &Scene) -> Vec<(Point3, f64)> {
    let vp = scene.view_plane();
    let eye = |e: &Eye| match e {
        Eye::Pinhole(p) => (p.frame().eye, 0.0),
        Eye::ThinLens(t) => (t.pinhole().frame().eye, t.lens_radius()),
    };
    match &scene.camera {
        AnyCamera::Orthographic(o) => {
            vec![(o.eye(), 0.5 * vp.window_width().hypot(vp.window_height()))]
        }
        AnyCamera::Pinhole(p) => vec![(p.frame().eye, 0.0)],
        AnyCamera::ThinLens(t) => vec![(t.pinhole().frame().eye, t.lens_radius())],
        AnyCamera::Fisheye(f) => vec![(f.frame().eye, 0.0)],
        AnyCamera::Spherical(s) => vec![(s.frame().eye, 0.0)],
        AnyCamera::Stereo(s) => {
            let (l, r) = s.eyes();
            vec![eye(l), eye(r)]
        }
    }
}

/// A delta light, casting shadows, behind an opaque plane (a directional one
/// travelling along the plane's normal, a point or spot light on its back side) that
/// the camera sees from the front: every path from the light to the camera crosses the
/// plane, which stops it, and the plane's own front faces away from the light, so the
/// light changes no pixel. (Issue 15's `scenes/mesh/files.toml` had a directional light
/// travelling upwards from under its floor.)
fn behind_a_plane(file: &str, scene: &Scene, s: &LightSite<'_>, index: usize) -> Option<Warning> {
    let w = &scene.world;
    // Where the light comes from: a direction it travels in, or a position.
    let (from, k) = match w.lights.get(index)? {
        Light::Directional(d) if d.shadows => (Origin::Travelling(d.direction), "direction"),
        Light::Point(l) if l.shadows => (Origin::At(l.position), "position"),
        Light::Spot(l) if l.shadows => (Origin::At(l.position), "position"),
        _ => return None,
    };
    // How far behind the plane the light is: > 0 behind.
    let behind = |p: &Plane| match from {
        Origin::Travelling(dir) => dir.dot(p.normal),
        Origin::At(at) => (p.point - at).dot(p.normal),
    };
    let eyes = eyes(scene);
    let plane = w.objects().iter().find_map(|o| {
        let Geometry::Plane(p) = &o.geometry else {
            return None;
        };
        // Light passes through these (refraction, or the book's transparency).
        let opaque = !matches!(
            w.materials.get(o.material),
            Some(Material::Transparent(_) | Material::Dielectric(_) | Material::RoughDielectric(_))
        );
        let seen_from_front = eyes.iter().all(|&(e, r)| (e - p.point).dot(p.normal) > r);
        (opaque && seen_from_front && behind(p) > 0.0).then_some(p)
    })?;
    Some(at(
        file,
        key(s.node, k).map(|n| n.pos).or(Some(s.node.pos)),
        format!("{}.{k}", s.path),
        format!(
            "the light lights nothing the camera sees: it is behind the plane through {} \
             with normal {}, which the camera sees from the front",
            short(plane.point),
            short(plane.normal)
        ),
    ))
}

/// A vector with at most 4 decimals, trailing zeros dropped, for messages.
pub(crate) fn short(v: Vec3) -> String {
    format!("({}, {}, {})", num(v.x), num(v.y), num(v.z))
}

/// `x` with at most 4 decimals, trailing zeros dropped (`0.7071`, `1`, `-0.5`).
pub(crate) fn num(x: f64) -> String {
    let s = format!("{:.4}", x + 0.0);
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    };
    if s == "-0" {
        "0".to_owned()
    } else {
        s
    }
}
