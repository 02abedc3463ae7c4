//! `[integrator]`: how radiance is computed.

use super::Result;
use crate::integrator::Integrator;
use crate::scene::node::Node;
use crate::scene::reader::Fields;
use crate::scene::Source;

/// The default bound on secondary bounces (RTFGU's `max_depth` in its examples).
pub(crate) const DEFAULT_MAX_DEPTH: i64 = 5;

pub(super) fn integrator(file: &Source, node: &Node) -> Result<Integrator> {
    let f = Fields::new(file, "integrator", node, &["type", "max_depth"])?;
    let kind = f.choice("type", &["raycast", "whitted", "area_lighting"])?;
    let depth = f.int_in("max_depth", 0, 64)?;
    let max_depth = depth.unwrap_or(DEFAULT_MAX_DEPTH) as u32;
    Ok(match kind {
        Some("whitted") => Integrator::Whitted { max_depth },
        Some("area_lighting") => Integrator::AreaLighting { max_depth },
        _ => {
            if let (Some(_), Some(n)) = (depth, f.get("max_depth")) {
                return Err(f.error("max_depth", n, "ray casting follows no secondary rays: use type = \"whitted\" or \"area_lighting\""));
            }
            Integrator::RayCast
        }
    })
}
