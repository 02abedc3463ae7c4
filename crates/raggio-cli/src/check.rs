//! `raggio check`: validate a scene and summarise it.

use crate::Failure;
use raggio::camera::AnyCamera;
use raggio::color::Color;
use raggio::film::Transfer;
use raggio::filter::Reconstruct;
use raggio::geometry::Geometry;
use raggio::light::{Falloff, Light};
use raggio::material::Material;
use raggio::math::Vec3;
use raggio::scene::Scene;
use std::path::Path;

pub fn run(path: &Path) -> Result<(), Failure> {
    let scene = Scene::load(path).map_err(|e| Failure(e.to_string()))?;
    print!("{}", summary(path, &scene));
    Ok(())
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
    let mut out = format!("{}: ok\n", path.display());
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
    out += &format!(
        "  encoding    {transfer}, out-of-gamut colours {:?}\n",
        scene.encoding.out_of_gamut
    );
    match &scene.camera {
        AnyCamera::Orthographic(o) => {
            out += &format!(
                "  camera      orthographic, rays along {}\n",
                v(o.direction())
            )
        }
    }
    let spheres = w
        .objects
        .iter()
        .filter(|o| matches!(o.geometry, Geometry::Sphere(_)))
        .count();
    let planes = w.objects.len() - spheres;
    let parts: Vec<String> = [
        count(spheres, "sphere", "spheres"),
        count(planes, "plane", "planes"),
    ]
    .into_iter()
    .flatten()
    .collect();
    out += &format!("  objects     {} ({})\n", w.objects.len(), parts.join(", "));
    let flat = w
        .materials
        .iter()
        .filter(|m| matches!(m, Material::Flat(_)))
        .count();
    let parts: Vec<String> = [
        count(flat, "flat", "flat"),
        count(w.materials.len() - flat, "matte", "matte"),
    ]
    .into_iter()
    .flatten()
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
        };
        out += &format!("{label}{line}\n");
    }
    out += &format!("  ambient     {}\n", c(w.ambient));
    out += &format!("  background  {}\n", c(w.background));
    out += &format!("  epsilon     {}\n", w.epsilon);
    out
}
