//! `raggio check`: validate a scene and summarise it.

use crate::stream::{self, printable};
use crate::{Failure, Stop};
use raggio::camera::{AnyCamera, Pinhole, Projection, Viewing};
use raggio::color::Color;
use raggio::film::Transfer;
use raggio::filter::Reconstruct;
use raggio::geometry::Geometry;
use raggio::integrator::Integrator;
use raggio::light::{Emitter, Falloff, Illuminate, Light};
use raggio::material::Material;
use raggio::math::Vec3;
use raggio::scene::{Limits, Scene};
use std::path::Path;

pub fn run(path: &Path, limits: &Limits) -> Result<(), Stop> {
    let scene = Scene::load_with(path, limits).map_err(|e| Failure(e.to_string()))?;
    stream::out(&summary(path, &scene))?;
    Ok(())
}

/// A perspective camera's eye, direction and view-plane distance.
fn perspective(p: &Pinhole) -> String {
    let f = p.frame();
    let d = match *p.projection() {
        Projection::Distance { d, zoom } => format!("view plane at {d}, zoom {zoom}"),
        Projection::Fov { degrees, .. } => format!("horizontal fov {degrees}°"),
    };
    format!("at {} looking along {}, {d}", v(f.eye), v(-f.w))
}

fn v(p: Vec3) -> String {
    format!("({}, {}, {})", p.x + 0.0, p.y + 0.0, p.z + 0.0)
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

fn summary(path: &Path, scene: &Scene) -> String {
    let img = &scene.image;
    let vp = scene.view_plane();
    let w = &scene.world;
    let mut out = format!("{}: ok\n", printable(&path.display().to_string()));
    out += &format!(
        "  image       {}×{} pixels of {} (window {} × {}), {} sample{} per pixel ({})\n",
        img.width,
        img.height,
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
    // The display keys of issue 15 only when set, so that older scenes' summaries stay.
    let e = &scene.encoding;
    let mut display = String::new();
    if e.exposure != 0.0 {
        display += &format!(", exposure {} stops", e.exposure);
    }
    if e.tonemap != raggio::film::Tonemap::Clamp {
        display += &format!(", tonemap {}", e.tonemap.name());
    }
    if e.bit_depth != 8 {
        display += &format!(", {}-bit PNG", e.bit_depth);
    }
    out += &format!(
        "  encoding    {transfer}, out-of-gamut colours {:?}{display}\n",
        scene.encoding.out_of_gamut
    );
    match &scene.camera {
        AnyCamera::Orthographic(o) => {
            out += &format!(
                "  camera      orthographic, rays along {}\n",
                v(o.direction())
            )
        }
        AnyCamera::Pinhole(p) => {
            out += &format!("  camera      pinhole, {}\n", perspective(p));
        }
        AnyCamera::ThinLens(t) => {
            out += &format!(
                "  camera      thin lens, {}, lens radius {}, in focus at {}\n",
                perspective(t.pinhole()),
                t.lens_radius(),
                t.focal_distance()
            );
        }
        AnyCamera::Fisheye(f) => {
            out += &format!(
                "  camera      fisheye at {} looking along {}, psi_max {}°\n",
                v(f.frame().eye),
                v(-f.frame().w),
                f.psi_max()
            );
        }
        AnyCamera::Spherical(c) => {
            let (lambda, psi) = c.fields_of_view();
            out += &format!(
                "  camera      spherical at {} looking along {}, lambda_max {lambda}°, psi_max {psi}°\n",
                v(c.frame().eye),
                v(-c.frame().w)
            );
        }
        AnyCamera::Stereo(st) => {
            let (l, r) = st.eyes();
            let (fw, fh) = scene.film_size();
            out += &format!(
                "  camera      stereo ({} viewing), film {fw}×{fh}, eyes {} apart; left eye {}\n",
                match st.viewing() {
                    Viewing::Parallel => "parallel",
                    Viewing::Transverse => "transverse",
                },
                (r.pinhole().frame().eye - l.pinhole().frame().eye).length(),
                perspective(l.pinhole())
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
    out += &format!(
        "  objects     {} ({})\n",
        w.objects().len(),
        parts.join(", ")
    );
    let parts: Vec<String> = Material::NAMES
        .iter()
        .filter_map(|&kind| {
            let n = w.materials.iter().filter(|m| m.name() == kind).count();
            count(n, kind, kind)
        })
        .collect();
    out += &format!(
        "  materials   {} ({})\n",
        w.materials.len(),
        parts.join(", ")
    );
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
                v(d.direction),
                c(d.color),
                d.intensity,
                if d.shadows { ", shadows" } else { "" }
            ),
            Light::Area(a) => format!(
                "area ({}), radiance {} × {}, {} shadow sample(s)",
                match a.shape {
                    Emitter::Rectangle(_) => "rectangle",
                    Emitter::Disk(_) => "disk",
                    Emitter::Sphere(_) => "sphere",
                },
                c(a.color),
                a.intensity,
                a.samples
            ),
            Light::Environment(e) => format!(
                "environment{}, radiance {} × {}, {} sample(s)",
                if e.image.is_some() { " map" } else { "" },
                c(e.color),
                e.intensity,
                e.samples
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
                v(s.direction),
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
