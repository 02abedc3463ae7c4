//! `[[lights]]`: ambient, point and directional lights.

use super::{type_of, Result};
use crate::color::Color;
use crate::light::{Directional, Falloff, Light, PointLight};
use crate::scene::node::Node;
use crate::scene::reader::Fields;
use crate::scene::Source;
use crate::world::World;

pub(super) fn light(file: &Source, path: &str, node: &Node, world: &mut World) -> Result<()> {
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
