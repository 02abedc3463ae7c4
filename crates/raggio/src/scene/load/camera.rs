//! `[camera]`.

use super::Result;
use crate::camera::{AnyCamera, Orthographic};
use crate::math::Vec3;
use crate::scene::node::Node;
use crate::scene::reader::Fields;
use crate::scene::Source;

pub(super) fn default_camera() -> AnyCamera {
    // (0, 0, 100) looking at the origin with +y up: always a valid frame.
    match Orthographic::new(Vec3::new(0.0, 0.0, 100.0), Vec3::ZERO, Vec3::Y) {
        Some(c) => AnyCamera::Orthographic(c),
        None => unreachable!("the default frame is not degenerate"),
    }
}

pub(super) fn camera(file: &Source, node: &Node) -> Result<AnyCamera> {
    let f = Fields::new(file, "camera", node, &["type", "eye", "look_at", "up"])?;
    f.choice("type", &["orthographic"])?;
    let eye = f.vec3("eye")?.unwrap_or(Vec3::new(0.0, 0.0, 100.0));
    let look_at = f.vec3("look_at")?.unwrap_or(Vec3::ZERO);
    let up = f.vec3("up")?.unwrap_or(Vec3::Y);
    let cam = Orthographic::new(eye, look_at, up).ok_or_else(|| {
        // Blame the key that makes the frame degenerate, at its line: no viewing
        // direction is `look_at`'s fault (or `eye`'s, when `look_at` is the default);
        // otherwise `up` is parallel to it.
        let (key, msg) = if (look_at - eye).try_normalize().is_none() {
            let key = if f.get("look_at").is_some() || f.get("eye").is_none() {
                "look_at"
            } else {
                "eye"
            };
            (
                key,
                "degenerate camera: `look_at` − `eye`, the viewing direction, must be non-zero and of finite length",
            )
        } else {
            (
                "up",
                "degenerate camera: `up` must not be parallel to the viewing direction (`look_at` − `eye`)",
            )
        };
        f.error(key, f.get(key).unwrap_or(node), msg)
    })?;
    Ok(AnyCamera::Orthographic(cam))
}
