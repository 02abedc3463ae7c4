//! `[camera]`: one function per camera type, sharing the frame keys.

use super::Result;
use crate::camera::{
    AnyCamera, Camera, Eye, Fisheye, Frame, Orthographic, Pinhole, Projection, Spherical, Stereo,
    ThinLens, ViewPlane, Viewing,
};
use crate::math::{Point3, Vec3};
use crate::scene::node::Node;
use crate::scene::reader::Fields;
use crate::scene::{check_resolution, ImageSettings, Source};

/// The camera types, for `type`.
const TYPES: &[&str] = &[
    "orthographic",
    "pinhole",
    "thin_lens",
    "fisheye",
    "spherical",
    "stereo",
];

/// The keys every camera but the stereo pair has: where it stands and looks.
const FRAME: &[&str] = &["type", "eye", "look_at", "up"];
/// The pinhole's keys beyond the frame.
const PINHOLE: &[&str] = &["distance", "zoom", "fov"];
/// The thin lens's keys beyond the pinhole's.
const LENS: &[&str] = &["lens_radius", "focal_distance"];

/// The horizontal field of view of a perspective camera given neither `fov` nor
/// `distance`, in degrees, whatever the resolution: a normal lens. Mitsuba 3's
/// `perspective` defaults to `focal_length = 50mm` on a 36 mm film, 2 atan(18/50) =
/// 39.6° across; pbrt-v4's to `fov = 90` over the shorter side (cameras.cpp). Until
/// issue 15 the default was a view plane at 100 units: 135° over a 480-pixel window.
const DEFAULT_FOV: f64 = 50.0;

pub(super) fn default_camera() -> AnyCamera {
    // (0, 0, 100) looking at the origin with +y up: always a valid frame.
    match Orthographic::new(Vec3::new(0.0, 0.0, 100.0), Vec3::ZERO, Vec3::Y) {
        Some(c) => AnyCamera::Orthographic(c),
        None => unreachable!("the default frame is not degenerate"),
    }
}

pub(super) fn camera(file: &Source, node: &Node, image: &ImageSettings) -> Result<AnyCamera> {
    let any = Fields::any(file, "camera", node)?;
    let kind = any.choice("type", TYPES)?.unwrap_or("orthographic");
    let path = "camera";
    Ok(match kind {
        "pinhole" => {
            let f = Fields::new(file, path, node, &keys(&[PINHOLE]))?;
            AnyCamera::Pinhole(pinhole(&f, node)?)
        }
        "thin_lens" => {
            let f = Fields::new(file, path, node, &keys(&[PINHOLE, LENS]))?;
            AnyCamera::ThinLens(thin_lens(&f, node)?)
        }
        "fisheye" => {
            let f = Fields::new(file, path, node, &keys(&[&["psi_max"]]))?;
            let frame = frame(&f, node)?;
            let psi = degrees(&f, "psi_max", 180.0, 360.0, true)?;
            AnyCamera::Fisheye(Fisheye::new(frame, psi).ok_or_else(|| invalid(&f, node))?)
        }
        "spherical" => {
            let f = Fields::new(file, path, node, &keys(&[&["lambda_max", "psi_max"]]))?;
            let frame = frame(&f, node)?;
            let lambda = degrees(&f, "lambda_max", 360.0, 360.0, true)?;
            let psi = degrees(&f, "psi_max", 180.0, 180.0, true)?;
            let cam = Spherical::new(frame, lambda, psi).ok_or_else(|| invalid(&f, node))?;
            AnyCamera::Spherical(cam)
        }
        "stereo" => AnyCamera::Stereo(stereo(file, node, image)?),
        _ => {
            let f = Fields::new(file, path, node, FRAME)?;
            let (eye, look_at, up) = frame_keys(&f)?;
            let cam = Orthographic::new(eye, look_at, up)
                .ok_or_else(|| degenerate(&f, node, eye, look_at))?;
            AnyCamera::Orthographic(cam)
        }
    })
}

/// The frame's keys and `extra`.
fn keys(extra: &[&[&'static str]]) -> Vec<&'static str> {
    let mut k = FRAME.to_vec();
    for e in extra {
        k.extend_from_slice(e);
    }
    k
}

fn frame_keys(f: &Fields<'_>) -> Result<(Point3, Point3, Vec3)> {
    let eye = f.vec3("eye")?.unwrap_or(Vec3::new(0.0, 0.0, 100.0));
    let look_at = f.vec3("look_at")?.unwrap_or(Vec3::ZERO);
    let up = f.vec3("up")?.unwrap_or(Vec3::Y);
    Ok((eye, look_at, up))
}

fn frame(f: &Fields<'_>, node: &Node) -> Result<Frame> {
    let (eye, look_at, up) = frame_keys(f)?;
    Frame::new(eye, look_at, up).ok_or_else(|| degenerate(f, node, eye, look_at))
}

/// The error for a degenerate frame, blaming the key that makes it so, at its line: no
/// viewing direction is `look_at`'s fault (or `eye`'s, when `look_at` is the default);
/// otherwise `up` is parallel to it.
fn degenerate(
    f: &Fields<'_>,
    node: &Node,
    eye: Point3,
    look_at: Point3,
) -> crate::scene::SceneError {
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
}

/// Values each checked on its own that still make no camera (should not happen: the
/// keys' ranges are those the constructors accept).
fn invalid(f: &Fields<'_>, node: &Node) -> crate::scene::SceneError {
    f.error("type", f.get("type").unwrap_or(node), "invalid camera")
}

/// An angle in degrees in `(0, max]` (or `(0, max)` when `max_inclusive` is false),
/// `default` when absent.
fn degrees(f: &Fields<'_>, key: &str, default: f64, max: f64, max_inclusive: bool) -> Result<f64> {
    let Some(v) = f.f64(key)? else {
        return Ok(default);
    };
    let ok = v > 0.0 && (v < max || (max_inclusive && v == max));
    if !ok {
        let node = f
            .get(key)
            .unwrap_or_else(|| unreachable!("the key was read"));
        let upper = if max_inclusive {
            format!("at most {max}")
        } else {
            format!("less than {max}")
        };
        return Err(f.error(
            key,
            node,
            format!("must be an angle in degrees greater than 0 and {upper}, found {v}"),
        ));
    }
    Ok(v)
}

fn pinhole(f: &Fields<'_>, node: &Node) -> Result<Pinhole> {
    let frame = frame(f, node)?;
    let projection = if let Some(fov_node) = f.get("fov") {
        // Two ways of giving one distance: refuse the ambiguity rather than pick one.
        for other in ["distance", "zoom"] {
            if f.get(other).is_some() {
                return Err(f.error(
                    "fov",
                    fov_node,
                    format!(
                        "give either `fov` or `distance`/`zoom`, not both (`{other}` is set too)"
                    ),
                ));
            }
        }
        let fov = degrees(f, "fov", 0.0, 180.0, false)?;
        Projection::fov(fov).ok_or_else(|| invalid(f, node))?
    } else {
        let zoom = f.positive("zoom")?.unwrap_or(1.0);
        match f.positive("distance")? {
            Some(d) => Projection::Distance { d, zoom },
            // `zoom` alone magnifies the default view: it divides the pixel size, so
            // `tan(fov / 2)` (RTFGU §9.6).
            None => {
                let tan_half = (0.5 * DEFAULT_FOV).to_radians().tan() / zoom;
                Projection::Fov {
                    degrees: 2.0 * tan_half.atan().to_degrees(),
                    tan_half,
                }
            }
        }
    };
    Ok(Pinhole::new(frame, projection))
}

fn thin_lens(f: &Fields<'_>, node: &Node) -> Result<ThinLens> {
    let pin = pinhole(f, node)?;
    let radius = f.required("lens_radius", f.non_negative("lens_radius")?)?;
    let focal = f.required("focal_distance", f.positive("focal_distance")?)?;
    ThinLens::new(pin, radius, focal).ok_or_else(|| invalid(f, node))
}

fn stereo(file: &Source, node: &Node, image: &ImageSettings) -> Result<Stereo> {
    let f = Fields::new(
        file,
        "camera",
        node,
        &["type", "base", "viewing", "pixel_gap", "stereo_angle"],
    )?;
    let base_node = f.get("base").ok_or_else(|| f.missing("base"))?;
    let any = Fields::any(file, "camera.base", base_node)?;
    let kind = any.required("type", any.choice("type", &["pinhole", "thin_lens"])?)?;
    let mut allowed = FRAME.to_vec();
    allowed.extend_from_slice(PINHOLE);
    if kind == "thin_lens" {
        allowed.extend_from_slice(LENS);
    }
    let b = Fields::new(file, "camera.base", base_node, &allowed)?;
    let base = if kind == "thin_lens" {
        Eye::ThinLens(thin_lens(&b, base_node)?)
    } else {
        Eye::Pinhole(pinhole(&b, base_node)?)
    };
    let (_, look_at, _) = frame_keys(&b)?;
    let viewing = match f.choice("viewing", &["parallel", "transverse"])? {
        Some("transverse") => Viewing::Transverse,
        _ => Viewing::Parallel,
    };
    let gap = f.int_in("pixel_gap", 0, 65_536)?.unwrap_or(5) as u32;
    let angle_node = f
        .get("stereo_angle")
        .ok_or_else(|| f.missing("stereo_angle"))?;
    let angle = f.required("stereo_angle", f.f64("stereo_angle")?)?;
    if !(0.0..180.0).contains(&angle) {
        return Err(f.error(
            "stereo_angle",
            angle_node,
            format!("must be an angle in degrees from 0 to less than 180, found {angle}"),
        ));
    }
    let cam = Stereo::new(base, look_at, angle, viewing, gap).ok_or_else(|| invalid(&f, node))?;
    // The film holds both images and the gap: it must fit in memory too.
    let vp = ViewPlane {
        width: image.width,
        height: image.height,
        pixel_size: image.pixel_size,
    };
    let (w, h) = cam.film_size(&vp);
    if let Err(m) = check_resolution(w, h) {
        let at = f.get("pixel_gap").unwrap_or(node);
        return Err(f.error(
            "pixel_gap",
            at,
            format!("the stereo film (2 × width + pixel_gap) × height = {w}×{h}: {m}"),
        ));
    }
    Ok(cam)
}
