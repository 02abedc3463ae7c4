//! The summary `raggio check` prints, and the Python package's `Scene` shows: image,
//! camera, objects, materials, lights and integrator, one line each. Here rather than in
//! the command so that both show the same text.

use super::Scene;
use crate::camera::ViewPlane;
use crate::camera::{AnyCamera, Pinhole, Projection, Viewing};
use crate::color::Color;
use crate::film::{OutOfGamut, Transfer};
use crate::filter::Reconstruct;
use crate::geometry::Geometry;
use crate::integrator::Integrator;
use crate::light::{Emitter, Falloff, Illuminate, Light};
use crate::material::Material;
use crate::math::Vec3;

/// A perspective camera's eye (written by `eye`), direction and view-plane distance,
/// with the horizontal field of view it gives over the window `vp`.
fn perspective(p: &Pinhole, vp: &ViewPlane, eye: fn(Vec3) -> String) -> String {
    let f = p.frame();
    let d = match *p.projection() {
        Projection::Distance { d, zoom } => {
            // The window's half-width over the distance, after zoom (RTFGU §9.6).
            let fov = 2.0 * (0.5 * vp.window_width() / zoom / d).atan().to_degrees();
            format!(
                "view plane at {d}, zoom {zoom} (horizontal fov {}°)",
                num(fov)
            )
        }
        Projection::Fov { degrees, .. } => format!("horizontal fov {}°", num(degrees)),
    };
    format!("at {} looking along {}, {d}", eye(f.eye), dir(-f.w))
}

/// A point, each coordinate as given (the shortest text that reads back the same).
fn v(p: Vec3) -> String {
    format!("({}, {}, {})", p.x + 0.0, p.y + 0.0, p.z + 0.0)
}

/// A direction, normalised by the loader, or a point the loader computed (a stereo
/// eye): 4 decimals are plenty to read it by.
fn dir(p: Vec3) -> String {
    format!("({}, {}, {})", num(p.x), num(p.y), num(p.z))
}

/// `x` with at most 4 decimals, trailing zeros dropped (`0.7071`, `1`, `-0.5`).
fn num(x: f64) -> String {
    let s = format!("{:.4}", x);
    let s = match s.contains('.') {
        true => s.trim_end_matches('0').trim_end_matches('.'),
        false => s.as_str(),
    };
    match s {
        "-0" => "0".to_owned(),
        s => s.to_owned(),
    }
}

fn c(c: Color) -> String {
    format!("({}, {}, {})", c.r, c.g, c.b)
}

fn count(n: usize, one: &str, many: &str) -> Option<String> {
    match n {
        0 => None,
        1 => Some(format!("1 {one}")),
        _ => Some(format!("{n} {many}")),
    }
}

/// The summary of `scene`, as `raggio check` prints it: `NAME: ok` and a line for each
/// part of the scene, the name's control characters escaped.
pub fn summary(name: &str, scene: &Scene) -> String {
    let img = &scene.image;
    let vp = scene.view_plane();
    let w = &scene.world;
    let mut out = format!("{}: ok\n", super::escape_controls(name));
    out += &format!(
        "  image       {}×{} pixels{} of {} (window {} × {}), {} sample{} per pixel ({})\n",
        img.width,
        img.height,
        match scene.camera {
            AnyCamera::Stereo(_) => " per eye",
            _ => "",
        },
        img.pixel_size,
        vp.window_width(),
        vp.window_height(),
        img.samples,
        if img.samples == 1 { "" } else { "s" },
        if img.samples == 1 {
            "pixel centre".to_owned()
        } else {
            format!(
                "{}, {} filter of radius {}",
                img.sampler.name(),
                img.filter.name(),
                img.filter.radius()
            )
        }
    );
    let transfer = match scene.encoding.transfer {
        Transfer::Srgb => "sRGB".to_owned(),
        Transfer::Gamma(g) => format!("gamma {g}"),
    };
    // The scene keys' spelling (`out_of_gamut = "clamp"`).
    let gamut = match scene.encoding.out_of_gamut {
        OutOfGamut::Clamp => "clamp",
        OutOfGamut::Scale => "scale",
    };
    // The display keys of issue 15 only when set, so that older scenes' summaries stay.
    let e = &scene.encoding;
    let mut display = String::new();
    if e.exposure != 0.0 {
        display += &format!(", exposure {} stops", e.exposure);
    }
    if e.tonemap != crate::film::Tonemap::Clamp {
        display += &format!(", tonemap {}", e.tonemap.name());
    }
    if e.bit_depth != 8 {
        display += &format!(", {}-bit PNG", e.bit_depth);
    }
    out += &format!("  encoding    {transfer}, out-of-gamut colours {gamut}{display}\n");
    match &scene.camera {
        AnyCamera::Orthographic(o) => {
            out += &format!(
                "  camera      orthographic, rays along {}\n",
                dir(o.direction())
            )
        }
        AnyCamera::Pinhole(p) => {
            out += &format!("  camera      pinhole, {}\n", perspective(p, &vp, v));
        }
        AnyCamera::ThinLens(t) => {
            out += &format!(
                "  camera      thin lens, {}, lens radius {}, in focus at {}\n",
                perspective(t.pinhole(), &vp, v),
                t.lens_radius(),
                t.focal_distance()
            );
        }
        AnyCamera::Fisheye(f) => {
            out += &format!(
                "  camera      fisheye at {} looking along {}, psi_max {}°\n",
                v(f.frame().eye),
                dir(-f.frame().w),
                f.psi_max()
            );
        }
        AnyCamera::Spherical(c) => {
            let (lambda, psi) = c.fields_of_view();
            out += &format!(
                "  camera      spherical at {} looking along {}, lambda_max {lambda}°, psi_max {psi}°\n",
                v(c.frame().eye),
                dir(-c.frame().w)
            );
        }
        AnyCamera::Stereo(st) => {
            let (l, r) = st.eyes();
            let (fw, fh) = scene.film_size();
            out += &format!(
                "  camera      stereo ({} viewing), film {fw}×{fh} (both eyes), eyes {} apart; left eye {}\n",
                match st.viewing() {
                    Viewing::Parallel => "parallel",
                    Viewing::Transverse => "transverse",
                },
                num((r.pinhole().frame().eye - l.pinhole().frame().eye).length()),
                perspective(l.pinhole(), &vp, dir)
            );
        }
    }
    let mut parts: Vec<String> = Geometry::NAMES
        .iter()
        .filter_map(|&(one, many)| {
            let n = w
                .objects()
                .iter()
                .filter(|o| o.geometry.name() == one)
                .count();
            count(n, one, many)
        })
        .collect();
    let instances = w
        .objects()
        .iter()
        .filter(|o| matches!(o.geometry, Geometry::Instance(_)))
        .count();
    if instances > 0 {
        parts.push(format!("{instances} transformed"));
    }
    out += &match w.objects().len() {
        0 => "  objects     none\n".to_owned(),
        n => format!("  objects     {n} ({})\n", parts.join(", ")),
    };
    let parts: Vec<String> = Material::NAMES
        .iter()
        .filter_map(|&kind| {
            let n = w.materials.iter().filter(|m| m.name() == kind).count();
            count(n, kind, kind)
        })
        .collect();
    out += &match w.materials.len() {
        0 => "  materials   none\n".to_owned(),
        n => format!("  materials   {n} ({})\n", parts.join(", ")),
    };
    if w.lights.is_empty() {
        out += "  lights      none\n";
    }
    for (i, l) in w.lights.iter().enumerate() {
        let label = if i == 0 {
            "  lights      "
        } else {
            "              "
        };
        let line = match l {
            Light::Point(p) => format!(
                "point at {}, colour {} × {}, {}{}",
                v(p.position),
                c(p.color),
                p.intensity,
                if p.falloff == Falloff::None {
                    "no falloff"
                } else {
                    "inverse-square falloff"
                },
                if p.shadows { ", shadows" } else { "" }
            ),
            Light::Directional(d) => format!(
                "directional towards {}, colour {} × {}{}",
                dir(d.direction),
                c(d.color),
                d.intensity,
                if d.shadows { ", shadows" } else { "" }
            ),
            Light::Area(a) => format!(
                "area ({}), radiance {} × {}, {}",
                match a.shape {
                    Emitter::Rectangle(_) => "rectangle",
                    Emitter::Disk(_) => "disk",
                    Emitter::Sphere(_) => "sphere",
                },
                c(a.color),
                a.intensity,
                area_samples(scene.integrator, a.samples)
            ),
            Light::Environment(e) => format!(
                "environment{}, radiance {} × {}, {}",
                if e.image.is_some() { " map" } else { "" },
                c(e.color),
                e.intensity,
                match scene.integrator {
                    Integrator::Path { .. } | Integrator::Direct { .. } => {
                        format!("sampled by {}", scene.integrator.name())
                    }
                    _ => format!("{} sample(s)", e.samples),
                }
            ),
            Light::Shape(s) => format!(
                "emission of object {}, radiance {}, power {:.4}",
                s.object,
                c(s.radiance),
                s.power(1.0)
            ),
            Light::Spot(s) => format!(
                "spot at {} along {}, colour {} × {}, cutoff {}°, beam {}°{}",
                v(s.position),
                dir(s.direction),
                c(s.color),
                s.intensity,
                s.cutoff.to_degrees(),
                s.beam_width.to_degrees(),
                if s.shadows { ", shadows" } else { "" }
            ),
        };
        out += &format!("{label}{line}\n");
    }
    // The physically based integrators take light from lights and emitters only.
    let unlit = match scene.integrator {
        Integrator::Path { .. } | Integrator::Direct { .. } => {
            format!(" (ignored by {})", scene.integrator.name())
        }
        _ => String::new(),
    };
    let ambient_unlit = if w.ambient.is_black() {
        ""
    } else {
        unlit.as_str()
    };
    out += &format!("  ambient     {}{ambient_unlit}\n", c(w.ambient));
    if let Some(ao) = &w.ambient_occlusion {
        out += &format!(
            "  occlusion   {} × {}, min amount {}, {} ray(s){unlit}\n",
            c(ao.color),
            ao.intensity,
            ao.min_amount,
            ao.samples
        );
    }
    out += &format!("  background  {}\n", c(w.background));
    out += &format!("  epsilon     {}\n", w.epsilon);
    out += &format!("  integrator  {}\n", integrator(scene.integrator));
    out
}

/// How an area light of `samples` is sampled under `integrator`: only `area_lighting`
/// takes its `samples` (`Tracer::light_samples`); `raycast` and `whitted` take one shadow
/// ray to its centre, `path` and `direct` sample it as they sample every light.
fn area_samples(integrator: Integrator, samples: u32) -> String {
    match integrator {
        Integrator::AreaLighting { .. } => format!("{samples} shadow sample(s)"),
        Integrator::RayCast | Integrator::Whitted { .. } => {
            "1 shadow ray to its centre (hard shadows)".to_owned()
        }
        _ => format!("sampled by {}", integrator.name()),
    }
}

/// The integrator, with its recursion depth where it has one.
fn integrator(i: Integrator) -> String {
    match i {
        Integrator::RayCast => i.name().to_string(),
        Integrator::Path {
            max_depth,
            rr_depth,
        } => format!(
            "path, max depth {max_depth} bounce(s), Russian roulette from bounce {rr_depth}"
        ),
        Integrator::Direct {
            emitter_samples,
            bsdf_samples,
        } => format!("direct, {emitter_samples} emitter sample(s), {bsdf_samples} BSDF sample(s)"),
        _ => format!("{}, max depth {}", i.name(), i.max_depth()),
    }
}
