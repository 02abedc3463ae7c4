//! `[[lights]]`: ambient, point, spot, directional, area and environment lights, and
//! the ambient occluder.

use super::object::{disk, rectangle};
use super::texture::image_map;
use super::{type_of, Result};
use crate::color::Color;
use crate::geometry::{Geometry, Sphere};
use crate::light::{
    AmbientOcclusion, AreaLight, Directional, Emitter, Environment, Falloff, Light, PointLight,
    SpotLight,
};
use crate::material::{Emissive, Material};
use crate::scene::node::Node;
use crate::scene::reader::{join, Fields};
use crate::scene::Source;
use crate::world::{Object, World};

/// The most shadow (or occlusion) samples one light may take per shading point.
const MAX_LIGHT_SAMPLES: i64 = 1024;

pub(super) fn light(file: &Source, path: &str, node: &Node, world: &mut World) -> Result<()> {
    let kind = type_of(
        file,
        path,
        node,
        &[
            "ambient",
            "point",
            "spot",
            "directional",
            "area",
            "environment",
            "ambient_occlusion",
        ],
    )?;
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
        "spot" => &[
            "type",
            "color",
            "intensity",
            "position",
            "look_at",
            "direction",
            "cutoff_angle",
            "beam_width",
            "shadows",
        ],
        "area" => &["type", "color", "intensity", "shape", "samples"],
        "environment" => &["type", "color", "intensity", "image", "samples"],
        "ambient_occlusion" => &[
            "type",
            "color",
            "intensity",
            "min_amount",
            "samples",
            "distance",
        ],
        _ => &["type", "color", "intensity", "direction", "shadows"],
    };
    let f = Fields::new(file, path, node, allowed)?;
    let color = f.color("color")?.unwrap_or(Color::WHITE);
    let intensity = f.non_negative("intensity")?.unwrap_or(1.0);
    let shadows = f.bool("shadows")?.unwrap_or(true);
    let samples = f.int_in("samples", 1, MAX_LIGHT_SAMPLES)?.unwrap_or(1) as u32;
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
        "spot" => world
            .lights
            .push(Light::Spot(spot(&f, node, color, intensity, shadows)?)),
        "area" => {
            let shape_node = f.get("shape").ok_or_else(|| f.missing("shape"))?;
            let shape = emitter(file, &join(path, "shape"), shape_node)?;
            // The light's visible surface: an emissive object with the same radiance.
            world.materials.push(Material::Emissive(Emissive {
                color: color.into(),
                intensity,
            }));
            world.objects.push(Object {
                geometry: match shape {
                    Emitter::Rectangle(r) => Geometry::Rectangle(Box::new(r)),
                    Emitter::Disk(d) => Geometry::Disk(Box::new(d)),
                    Emitter::Sphere(s) => Geometry::Sphere(s),
                },
                material: world.materials.len() - 1,
            });
            world.lights.push(Light::Area(AreaLight {
                shape,
                color,
                intensity,
                samples,
            }));
        }
        "environment" => {
            if world.environment.is_some() {
                return Err(f.error(
                    "type",
                    f.get("type").unwrap_or(node),
                    "only one environment light is allowed",
                ));
            }
            let image = match f.str("image")? {
                None => None,
                Some(name) => {
                    let img = image_map(file, name)
                        .map_err(|m| f.error("image", f.get("image").unwrap_or(node), m))?;
                    Some(img)
                }
            };
            let env = Environment::new(color, intensity, image, samples);
            world.environment = Some(env.clone());
            world.lights.push(Light::Environment(env));
        }
        "ambient_occlusion" => {
            if world.ambient_occlusion.is_some() {
                return Err(f.error(
                    "type",
                    f.get("type").unwrap_or(node),
                    "only one ambient_occlusion light is allowed",
                ));
            }
            let min_amount = f.non_negative("min_amount")?.unwrap_or(0.0);
            if min_amount > 1.0 {
                return Err(f.error(
                    "min_amount",
                    f.get("min_amount").unwrap_or(node),
                    format!("must be between 0 and 1, found {min_amount}"),
                ));
            }
            world.ambient_occlusion = Some(AmbientOcclusion {
                color,
                intensity,
                min_amount,
                samples,
                distance: f.positive("distance")?.unwrap_or(f64::INFINITY),
            });
        }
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

/// A `spot` light, with Mitsuba 3's parameters (`src/emitters/spot.cpp`): the axis
/// from `position` towards `look_at`, or along `direction`; `cutoff_angle` (degrees,
/// default 20) and `beam_width` (default ¾ of the cutoff).
fn spot(f: &Fields, node: &Node, color: Color, intensity: f64, shadows: bool) -> Result<SpotLight> {
    let position = f.required("position", f.vec3("position")?)?;
    let direction = match (f.vec3("look_at")?, f.direction("direction")?) {
        (Some(_), Some(_)) => {
            return Err(f.error(
                "direction",
                f.get("direction").unwrap_or(node),
                "give either `look_at` or `direction`, not both",
            ))
        }
        (Some(target), None) => match (target - position).try_normalize() {
            Some(d) => d,
            None => {
                return Err(f.error(
                    "look_at",
                    f.get("look_at").unwrap_or(node),
                    "must differ from `position`",
                ))
            }
        },
        (None, Some(d)) => d.normalize(),
        (None, None) => return Err(f.missing("look_at")),
    };
    let cutoff = f.positive("cutoff_angle")?.unwrap_or(20.0);
    if cutoff > 180.0 {
        return Err(f.error(
            "cutoff_angle",
            f.get("cutoff_angle").unwrap_or(node),
            format!("must be at most 180 degrees, found {cutoff}"),
        ));
    }
    let beam = f.non_negative("beam_width")?.unwrap_or(cutoff * 0.75);
    if beam > cutoff {
        return Err(f.error(
            "beam_width",
            f.get("beam_width").unwrap_or(node),
            format!("must not exceed `cutoff_angle` ({cutoff}), found {beam}"),
        ));
    }
    Ok(SpotLight {
        position,
        direction,
        color,
        intensity,
        cutoff: cutoff.to_radians(),
        beam_width: beam.to_radians(),
        shadows,
    })
}

/// An area light's `shape` table.
fn emitter(file: &Source, path: &str, node: &Node) -> Result<Emitter> {
    let kind = type_of(file, path, node, &["rectangle", "disk", "sphere"])?;
    Ok(match kind.as_str() {
        "rectangle" => {
            let f = Fields::new(file, path, node, &["type", "p0", "a", "b"])?;
            Emitter::Rectangle(rectangle(&f, node)?)
        }
        "disk" => {
            let f = Fields::new(file, path, node, &["type", "center", "normal", "radius"])?;
            Emitter::Disk(disk(&f, node)?)
        }
        _ => {
            let f = Fields::new(file, path, node, &["type", "center", "radius"])?;
            Emitter::Sphere(Sphere::new(
                f.required("center", f.vec3("center")?)?,
                f.required("radius", f.positive("radius")?)?,
            ))
        }
    })
}
