//! `[integrator]`: how radiance is computed.

use super::Result;
use crate::integrator::Integrator;
use crate::scene::node::Node;
use crate::scene::reader::Fields;
use crate::scene::Source;

/// The default bound on secondary bounces (RTFGU's `max_depth` in its examples; also
/// pbrt-v4's default `maxdepth` for its path tracer, which counts bounces as raggio's).
pub(crate) const DEFAULT_MAX_DEPTH: i64 = 5;

/// The most bounces a path tracer may follow: enough that a path in a closed room of
/// albedo 0.98 has lost all but 10⁻⁹ of its throughput (0.98¹⁰²⁴ ≈ 1e-9), few enough
/// that a room of albedo 1, where Russian roulette never ends a path, still finishes.
const MAX_PATH_DEPTH: i64 = 1024;

/// The default bounce from which Russian roulette may end a path (Mitsuba 3's
/// `rr_depth` default).
const DEFAULT_RR_DEPTH: i64 = 5;

/// The most samples of each strategy the `direct` integrator may take per point.
const MAX_DIRECT_SAMPLES: i64 = 1024;

pub(super) fn integrator(file: &Source, node: &Node) -> Result<Integrator> {
    let kind = Fields::any(file, "integrator", node)?.choice(
        "type",
        &["raycast", "whitted", "area_lighting", "path", "direct"],
    )?;
    let allowed: &[&str] = match kind {
        Some("path") => &["type", "max_depth", "rr_depth"],
        Some("direct") => &["type", "emitter_samples", "bsdf_samples"],
        _ => &["type", "max_depth"],
    };
    let f = Fields::new(file, "integrator", node, allowed)?;
    if kind == Some("path") {
        let max_depth = f
            .int_in("max_depth", 0, MAX_PATH_DEPTH)?
            .unwrap_or(DEFAULT_MAX_DEPTH) as u32;
        let rr_depth = f
            .int_in("rr_depth", 1, MAX_PATH_DEPTH)?
            .unwrap_or(DEFAULT_RR_DEPTH) as u32;
        return Ok(Integrator::Path {
            max_depth,
            rr_depth,
        });
    }
    if kind == Some("direct") {
        let emitter_samples = f
            .int_in("emitter_samples", 0, MAX_DIRECT_SAMPLES)?
            .unwrap_or(1) as u32;
        let bsdf_samples = f
            .int_in("bsdf_samples", 0, MAX_DIRECT_SAMPLES)?
            .unwrap_or(1) as u32;
        if emitter_samples == 0 && bsdf_samples == 0 {
            let key = "emitter_samples";
            return Err(f.error(
                key,
                f.get(key).unwrap_or(node),
                "emitter_samples and bsdf_samples are both 0: at least one must be positive",
            ));
        }
        return Ok(Integrator::Direct {
            emitter_samples,
            bsdf_samples,
        });
    }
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
