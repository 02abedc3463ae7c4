//! `[camera]`.

use super::Result;
use crate::camera::{AnyCamera, Orthographic};
use crate::math::Vec3;
use crate::scene::error::SceneError;
use crate::scene::node::Node;
use crate::scene::reader::Fields;

pub(super) fn default_camera() -> AnyCamera {
    // (0, 0, 100) looking at the origin with +y up: always a valid frame.
    match Orthographic::new(Vec3::new(0.0, 0.0, 100.0), Vec3::ZERO, Vec3::Y) {
        Some(c) => AnyCamera::Orthographic(c),
        None => unreachable!("the default frame is not degenerate"),
    }
}

pub(super) fn camera(file: &str, node: &Node) -> Result<AnyCamera> {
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
