//! `raggio explain`: the seed's algorithm for one pixel, in words and numbers
//! (`raggio::explain` computes it), and optionally as the lecture's figure: the scene's
//! cross-section through the primary ray, as an SVG file.

use crate::interrupt;
use crate::staging::Staging;
use crate::stream::{self, printable};
use crate::{Failure, Stop};
use clap::Args;
use raggio::color::Color;
use raggio::explain::{
    explain, Explanation, LightOutcome, Nearest, RootClass, Roots, Shading, Shadow, Test, Trace,
    TraceKind,
};
use raggio::geometry::Geometry;
use raggio::material::Material;
use raggio::math::Vec3;
use raggio::scene::Scene;
use raggio::texture::Texture;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_are_short_but_tiny_ones_are_not_zero() {
        assert_eq!(super::n(149.5), "149.5");
        assert_eq!(super::n(-0.0), "0");
        assert_eq!(super::n(1.0 / 3.0), "0.333333");
        assert_eq!(super::n(-1.5e-10), "-1.5e-10");
        assert_eq!(super::n(f64::INFINITY), "∞");
    }
}

#[derive(Args, Debug)]
pub struct ExplainArgs {
    /// The scene file (.toml, .json, or .nff for an NFF scene).
    scene: PathBuf,
    /// The pixel, as `X,Y`: X counts columns from the left, Y rows from the top (0,0 is
    /// the top-left pixel, as image viewers count).
    // Parsed in `run`, not by clap, so that a bad pixel is the usual one-line error.
    #[arg(long, value_name = "X,Y")]
    pixel: String,
    /// Also draw the scene's cross-section through the primary ray (the plane of the
    /// ray and the camera's up vector) to FILE, as SVG: the camera, the view plane, the
    /// rays, the objects the plane cuts and the hit points. FILE is written whole or
    /// not at all.
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    #[command(flatten)]
    limits: crate::limits::LimitArgs,
}

/// `X,Y` as two pixel indices.
fn parse_pixel(s: &str) -> Result<(u32, u32), String> {
    let bad =
        || format!("--pixel {s}: not a pixel; expected X,Y, two whole numbers ≥ 0, as 100,50");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    let n = |v: &str| v.trim().parse::<u32>().map_err(|_| bad());
    Ok((n(x)?, n(y)?))
}

pub fn run(args: &ExplainArgs) -> Result<(), Stop> {
    let (x, y) = parse_pixel(&args.pixel).map_err(Failure)?;
    // The SVG's directory is checked (a temporary file is made in it) before the load.
    let svg = match &args.svg {
        Some(path) => Some(SvgTarget::new(path)?),
        None => None,
    };
    let scene =
        Scene::load_with(&args.scene, &args.limits.limits()).map_err(|e| Failure(e.to_string()))?;
    let e = explain(&scene, x, y).map_err(|e| Failure(format!("--pixel {x},{y}: {e}")))?;
    let mut text = format!(
        "{}: pixel ({x}, {y}) (column {x} from the left, row {y} from the top)\n",
        printable(&args.scene.display().to_string())
    );
    text += &describe(&scene, &e);
    if let Some(svg) = svg {
        interrupt::install()?;
        let drawing = draw(&scene, &e);
        let shown = printable(&svg.path.display().to_string()).into_owned();
        svg.write(drawing.as_bytes())?;
        let _ = writeln!(text, "cross-section written to {shown}");
    }
    stream::out(&text)?;
    Ok(())
}

/// A number as the text shows it: at most 6 decimals, trailing zeros dropped, no `-0`;
/// a tiny non-zero number in scientific notation, so that a root just behind the ray's
/// origin does not read as 0.
fn n(x: f64) -> String {
    if x.is_infinite() {
        return if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    if x != 0.0 && x.abs() < 1e-4 {
        let s = format!("{x:.6e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let s = format!("{:.6}", x + 0.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

fn v(p: Vec3) -> String {
    format!("({}, {}, {})", n(p.x), n(p.y), n(p.z))
}

fn c(c: Color) -> String {
    format!("({}, {}, {})", n(c.r), n(c.g), n(c.b))
}

fn texture(t: &Texture) -> String {
    t.constant()
        .map_or_else(|| "a texture (not explained in detail)".to_owned(), c)
}

/// The material's type and parameters.
fn material(m: &Material) -> String {
    match m {
        Material::Flat(f) => format!("flat, color {}", texture(&f.color)),
        Material::Matte(m) => format!(
            "matte, color cd = {}, ka = {}, kd = {}",
            texture(&m.color),
            n(m.ka),
            n(m.kd)
        ),
        Material::Phong(p) => format!(
            "phong, color cd = {}, ka = {}, kd = {}, ks = {}, exp = {}, cs = {}",
            texture(&p.color),
            n(p.ka),
            n(p.kd),
            n(p.ks),
            n(p.exp),
            texture(&p.cs)
        ),
        Material::Reflective(r) => format!(
            "reflective, color cd = {}, ka = {}, kd = {}, ks = {}, exp = {}, kr = {}, cr = {}",
            texture(&r.phong.color),
            n(r.phong.ka),
            n(r.phong.kd),
            n(r.phong.ks),
            n(r.phong.exp),
            n(r.kr),
            texture(&r.cr)
        ),
        other => format!("{} (parameters not explained in detail)", other.name()),
    }
}

fn describe(scene: &Scene, e: &Explanation) -> String {
    let (w, h) = scene.film_size();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "  image: {w}×{h} pixels of {}; one sample, at the pixel centre",
        n(scene.image.pixel_size)
    );
    match e.view_point {
        Some((x, y)) => {
            let _ = writeln!(
                out,
                "  view plane: (x, y) = ({}, {}) from the window's centre, +y up \
                 (x = s·(c − hres/2 + 0.5), y = s·(r − vres/2 + 0.5), r = {} counted from the bottom)",
                n(x),
                n(y),
                h - 1 - e.row
            );
        }
        None => {
            let _ = writeln!(out, "  view plane: not explained in detail (a stereo pair)");
        }
    }
    let camera = match (&e.frame, e.orthographic, e.view_distance) {
        (Some(f), true, _) => format!(
            "orthographic, view plane through {} facing {}: parallel rays",
            v(f.eye),
            v(-f.w)
        ),
        (Some(f), false, Some(d)) => format!(
            "pinhole at {} looking along {}, view plane at distance d = {}",
            v(f.eye),
            v(-f.w),
            n(d)
        ),
        _ => "not explained in detail (the ray is the camera's own)".to_owned(),
    };
    let _ = writeln!(out, "  camera: {camera}");
    let _ = writeln!(
        out,
        "  integrator: {} (max_depth {}), ε = {:e}",
        e.integrator, e.max_depth, e.epsilon
    );
    match &e.primary {
        None => {
            let _ = writeln!(out, "the camera sees nothing at this pixel: background");
        }
        Some(t) => trace(&mut out, scene, e, t, 0),
    }
    let _ = writeln!(
        out,
        "pixel radiance (the renderer's, this one sample): {}",
        c(e.rendered)
    );
    out
}

/// A ray, its tests, hit and shading, indented by `level`.
fn trace(out: &mut String, scene: &Scene, e: &Explanation, t: &Trace, level: usize) {
    let pad = "  ".repeat(level);
    let what = match t.kind {
        TraceKind::Primary => "primary ray".to_owned(),
        TraceKind::Reflected => format!("reflected ray (depth {})", t.depth),
        TraceKind::Transmitted => format!("transmitted ray (depth {})", t.depth),
    };
    let _ = writeln!(
        out,
        "{pad}{what}: origin {}, direction {}",
        v(t.ray.origin),
        v(t.ray.direction)
    );
    let _ = writeln!(
        out,
        "{pad}  objects tested (all of them; the smallest t ≥ ε wins):"
    );
    let nearest_t = t.nearest.as_ref().map(|h| h.t);
    for test in &t.tests {
        let _ = writeln!(out, "{pad}    {}", object_test(test, e.epsilon, nearest_t));
    }
    match &t.nearest {
        None => {
            let _ = writeln!(out, "{pad}  nearest hit: none, the ray misses every object");
            match t.radiance {
                Some(r) => {
                    let _ = writeln!(out, "{pad}  radiance: the background {}", c(r));
                }
                None => {
                    let _ = writeln!(
                        out,
                        "{pad}  radiance: the environment (not explained in detail)"
                    );
                }
            }
        }
        Some(h) => nearest(out, scene, e, h, t, level),
    }
}

fn object_test(test: &Test, eps: f64, nearest: Option<f64>) -> String {
    let head = format!("object {} ({})", test.object, test.shape);
    let root = |t: f64| {
        let why = match RootClass::of(t, eps) {
            RootClass::Behind => " (behind the ray: t < 0)",
            RootClass::BelowEpsilon => " (below ε: 0 ≤ t < ε)",
            RootClass::Valid => "",
        };
        format!("{}{why}", n(t))
    };
    let verdict = match (test.t, nearest) {
        (Some(t), Some(best)) if t == best => format!("hit at t = {} (the nearest)", n(t)),
        (Some(t), _) => format!("hit at t = {} (farther than the nearest)", n(t)),
        (None, _) => "miss".to_owned(),
    };
    match test.roots {
        Roots::Quadratic(None) => format!("{head}: no real root (discriminant < 0): miss"),
        Roots::Quadratic(Some((a, b))) if a == b => {
            format!("{head}: double root t = {} (tangent): {verdict}", root(a))
        }
        Roots::Quadratic(Some((a, b))) => {
            format!("{head}: roots t = {}, {}: {verdict}", root(a), root(b))
        }
        Roots::Linear(None) => format!("{head}: parallel to the ray (d·n = 0): miss"),
        Roots::Linear(Some(t)) => format!("{head}: root t = {}: {verdict}", root(t)),
        Roots::NotExplained => {
            format!("{head}: roots not explained in detail: {verdict}")
        }
    }
}

fn nearest(out: &mut String, scene: &Scene, e: &Explanation, h: &Nearest, t: &Trace, level: usize) {
    let pad = "  ".repeat(level);
    let _ = writeln!(
        out,
        "{pad}  nearest hit: object {} ({}) at t = {}",
        h.object,
        scene.world.objects()[h.object].geometry.name(),
        n(h.t)
    );
    let _ = writeln!(
        out,
        "{pad}    point {}, normal {}{}",
        v(h.point),
        v(h.normal),
        if h.facing == h.normal {
            String::new()
        } else {
            format!(" (turned towards the ray: {})", v(h.facing))
        }
    );
    let _ = writeln!(
        out,
        "{pad}    material {}: {}",
        h.material,
        material(&scene.world.materials[h.material])
    );
    match &h.shading {
        Shading::Flat { color } => {
            let _ = writeln!(
                out,
                "{pad}    flat: the colour itself, no light is consulted"
            );
            let _ = writeln!(out, "{pad}  radiance: {}", c(*color));
        }
        Shading::NotExplained { reason } => {
            let _ = writeln!(out, "{pad}    shading: {reason}");
        }
        Shading::Lit {
            cd,
            ka,
            la,
            ambient,
            lights,
            secondary,
        } => {
            let _ = writeln!(
                out,
                "{pad}    ambient: ka·cd·La = {}·{}·{} = {}",
                n(*ka),
                c(*cd),
                c(*la),
                c(*ambient)
            );
            if lights.is_empty() {
                let _ = writeln!(out, "{pad}    no lights besides ambient ones");
            }
            for l in lights {
                light(out, &pad, l.light, l.kind, &l.outcome);
            }
            for m in secondary {
                let what = match m.kind {
                    TraceKind::Transmitted => "transmitted",
                    _ => "reflected",
                };
                let attenuation = m.attenuation.map_or(String::new(), |a| {
                    format!(", Beer–Lambert attenuation {}", c(a))
                });
                let _ = writeln!(
                    out,
                    "{pad}    {what}: weight {}{attenuation}, times the radiance of the {what} ray",
                    c(m.weight)
                );
                match &m.trace {
                    Some(child) => trace(out, scene, e, child, level + 3),
                    None => {
                        let _ = writeln!(
                            out,
                            "{pad}      not traced: beyond max_depth = {} or the sample's \
                             budget of secondary rays (black)",
                            e.max_depth
                        );
                    }
                }
            }
            match t.radiance {
                Some(r) => {
                    let _ = writeln!(out, "{pad}  radiance: {}", c(r));
                }
                None => {
                    let _ = writeln!(out, "{pad}  radiance: not explained in detail");
                }
            }
        }
    }
}

fn light(out: &mut String, pad: &str, index: usize, kind: &str, o: &LightOutcome) {
    let head = format!("{pad}    light {index} ({kind})");
    match o {
        LightOutcome::NotExplained => {
            let _ = writeln!(out, "{head}: sampled, not explained in detail");
        }
        LightOutcome::NoSample => {
            let _ = writeln!(out, "{head}: gives no light here");
        }
        LightOutcome::Behind { cos } => {
            let _ = writeln!(
                out,
                "{head}: behind the surface (n·wi = {} ≤ 0): nothing, no shadow ray",
                n(*cos)
            );
        }
        LightOutcome::Shadowed {
            wi,
            distance,
            cos,
            shadow,
        } => {
            let _ = writeln!(
                out,
                "{head}: wi = {}, distance {}, cos θ = {}",
                v(*wi),
                n(*distance),
                n(*cos)
            );
            shadow_ray(out, pad, shadow);
            let _ = writeln!(out, "{pad}      in shadow: nothing");
        }
        LightOutcome::Lit {
            wi,
            distance,
            irradiance,
            cos,
            diffuse,
            specular,
            term,
            shadow,
        } => {
            let _ = writeln!(
                out,
                "{head}: wi = {}, distance {}, E = {}, cos θ = {}",
                v(*wi),
                n(*distance),
                c(*irradiance),
                n(*cos)
            );
            match shadow {
                Some(s) => shadow_ray(out, pad, s),
                None => {
                    let _ = writeln!(out, "{pad}      casts no shadows: no shadow ray");
                }
            }
            let _ = writeln!(out, "{pad}      diffuse: kd·cd/π·E·cos θ = {}", c(*diffuse));
            if let Some(s) = specular {
                let _ = writeln!(out, "{pad}      specular: {}", c(*s));
            }
            if specular.is_some() {
                let _ = writeln!(out, "{pad}      term: {}", c(*term));
            }
        }
    }
}

fn shadow_ray(out: &mut String, pad: &str, s: &Shadow) {
    let _ = writeln!(
        out,
        "{pad}      shadow ray: origin {}, direction {}, t in [ε, {}]",
        v(s.ray.origin),
        v(s.ray.direction),
        n(s.t_max)
    );
    if let Some(k) = s.skipped {
        let _ = writeln!(
            out,
            "{pad}        object {k} not tested: the ray starts on it and cannot meet it again"
        );
    }
    if s.blockers.is_empty() {
        let _ = writeln!(out, "{pad}        nothing blocks it");
    }
    for (k, t) in &s.blockers {
        let _ = writeln!(out, "{pad}        blocked by object {k} at t = {}", n(*t));
    }
    if s.blocked == s.blockers.is_empty() {
        let _ = writeln!(
            out,
            "{pad}        (the renderer's shadow test says {}: a rounding case)",
            if s.blocked { "blocked" } else { "clear" }
        );
    }
}

/// The SVG file, checked before the load and written whole through the staging file.
struct SvgTarget {
    path: PathBuf,
    dir: PathBuf,
    staging: Staging,
}

impl SvgTarget {
    fn new(path: &Path) -> Result<SvgTarget, Failure> {
        let fail = |what: String| Failure(format!("--svg {}: {what}", path.display()));
        if path.file_name().is_none() || path.as_os_str().to_string_lossy().ends_with('/') {
            return Err(fail("is not a file name".into()));
        }
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(fail(format!("directory {} does not exist", dir.display())));
        }
        if path.is_dir() {
            return Err(fail("is a directory".into()));
        }
        let staging = Staging::open(&dir)
            .map_err(|e| fail(format!("cannot create a file in {}: {e}", dir.display())))?;
        Ok(SvgTarget {
            path: path.to_path_buf(),
            dir,
            staging,
        })
    }

    /// Writes `bytes` through the staging file and puts them in place as the SVG:
    /// readers see the old file or the whole new one (staging.rs).
    fn write(self, bytes: &[u8]) -> Result<(), Stop> {
        crate::output::put_in_place(self.staging, &self.dir, &self.path, bytes)
    }
}

/// The cross-section plane: through the primary ray's origin, spanned by its unit
/// direction `a` (drawn to the right) and the camera's up vector made perpendicular to
/// it, `b` (drawn upwards); `m` is its normal.
struct Section {
    origin: Vec3,
    a: Vec3,
    b: Vec3,
    m: Vec3,
}

impl Section {
    fn new(e: &Explanation, ray: &raggio::ray::Ray) -> Section {
        let a = ray.direction.normalize();
        let up = e.frame.map_or(Vec3::Y, |f| f.v);
        let b = (up - a * up.dot(a))
            .try_normalize()
            .or_else(|| (Vec3::Z - a * Vec3::Z.dot(a)).try_normalize())
            .unwrap_or(Vec3::X);
        Section {
            origin: ray.origin,
            a,
            b,
            m: a.cross(b),
        }
    }

    /// The point's coordinates in the plane (its projection, for a point off it).
    fn xy(&self, p: Vec3) -> (f64, f64) {
        let q = p - self.origin;
        (q.dot(self.a), q.dot(self.b))
    }
}

/// The drawing's elements, in plane coordinates (y up); turned into SVG at the end.
#[derive(Default)]
struct Drawing {
    body: String,
    /// Points that must be in view.
    extent: Vec<(f64, f64)>,
}

fn draw(scene: &Scene, e: &Explanation) -> String {
    let Some(primary) = &e.primary else {
        return svg_document(
            (-1.0, -1.0, 2.0, 2.0),
            "<!-- the camera sees nothing at this pixel: no ray to cut along -->\n",
            1.0,
        );
    };
    let s = Section::new(e, &primary.ray);
    let mut d = Drawing::default();
    let mut notes = Vec::new();
    // The camera and the view plane.
    if let (Some(f), Some((top, bottom))) = (e.frame, e.view_plane_column) {
        let (mut p0, mut p1) = (s.xy(top), s.xy(bottom));
        // A pinhole's view plane is often far larger than the scene (its distance is in
        // pixel units): drawn nearer the eye by similar triangles, it cuts the same rays.
        if let (Some(dist), Some(h)) = (e.view_distance, primary.nearest.as_ref()) {
            let k = (0.25 * h.t / dist).min(1.0);
            if k < 1.0 {
                let (ex, ey) = s.xy(f.eye);
                let scale = |(x, y): (f64, f64)| (ex + (x - ex) * k, ey + (y - ey) * k);
                (p0, p1) = (scale(p0), scale(p1));
                notes.push(
                    "the view plane is drawn nearer the eye, scaled down by similar triangles",
                );
            }
        }
        d.extent.extend([p0, p1]);
        let _ = writeln!(
            d.body,
            "<line class=\"view-plane\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#0060c0\" stroke-width=\"{{S}}\"/>",
            p0.0, -p0.1, p1.0, -p1.1
        );
        if !e.orthographic {
            let (ex, ey) = s.xy(f.eye);
            d.extent.push((ex, ey));
            let _ = writeln!(
                d.body,
                "<circle class=\"eye\" cx=\"{ex}\" cy=\"{}\" r=\"{{R}}\" fill=\"#0060c0\"/>",
                -ey
            );
        } else {
            let (ex, ey) = s.xy(f.eye);
            let _ = writeln!(
                d.body,
                "<rect class=\"camera\" x=\"{ex}\" y=\"{}\" width=\"{{D}}\" height=\"{{D}}\" transform=\"translate({{H}} {{H}})\" fill=\"#0060c0\"/>",
                -ey
            );
            d.extent.push((ex, ey));
        }
    } else {
        notes.push("the camera is not drawn (only orthographic and pinhole cameras are)");
    }
    // The objects the plane cuts.
    for (i, o) in scene.world.objects().iter().enumerate() {
        match &o.geometry {
            Geometry::Sphere(sp) => {
                let dist = (sp.center - s.origin).dot(s.m);
                let r2 = sp.radius * sp.radius - dist * dist;
                if r2 > 0.0 {
                    let (cx, cy) = s.xy(sp.center);
                    let r = r2.sqrt();
                    d.extent.extend([(cx - r, cy - r), (cx + r, cy + r)]);
                    let _ = writeln!(
                        d.body,
                        "<circle class=\"object\" data-object=\"{i}\" cx=\"{cx}\" cy=\"{}\" r=\"{r}\" fill=\"none\" stroke=\"#c03000\" stroke-width=\"{{S}}\"/>",
                        -cy
                    );
                }
            }
            Geometry::Plane(p) => {
                // Points (x, y) of the section with (P − a)·n = 0:
                // x (a·n) + y (b·n) = (point − origin)·n.
                let (na, nb) = (s.a.dot(p.normal), s.b.dot(p.normal));
                let k = (p.point - s.origin).dot(p.normal);
                let len = (na * na + nb * nb).sqrt();
                if len < 1e-12 {
                    notes.push("a plane parallel to the section is not drawn");
                    continue;
                }
                // The line's foot nearest the origin and its direction; drawn long and
                // clipped by the view box.
                let (fx, fy) = (na * k / (len * len), nb * k / (len * len));
                let (dx, dy) = (-nb / len, na / len);
                let _ = writeln!(
                    d.body,
                    "<line class=\"object\" data-object=\"{i}\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#208020\" stroke-width=\"{{S}}\"/>",
                    fx - dx * 1e6, -(fy - dy * 1e6), fx + dx * 1e6, -(fy + dy * 1e6)
                );
                d.extent.push((fx, fy));
            }
            other => {
                let _ = writeln!(
                    d.body,
                    "<!-- object {i} ({}): not drawn; only spheres and planes are cut -->",
                    other.name()
                );
                notes.push("shapes other than spheres and planes are not drawn");
            }
        }
    }
    rays(&mut d, &s, primary, &mut notes);
    // The view box: everything drawn, with a margin; at least the origin's neighbourhood.
    let (mut x0, mut y0, mut x1, mut y1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for &(x, y) in &d.extent {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    let size = (x1 - x0).max(y1 - y0).max(1.0);
    let margin = 0.08 * size;
    let (x0, y0, x1, y1) = (x0 - margin, y0 - margin, x1 + margin, y1 + margin);
    // Sizes in scene units, as fractions of the drawing's size.
    let mut body = d
        .body
        .replace("{R}", &(0.008 * size).to_string())
        .replace("{D}", &(0.016 * size).to_string())
        .replace("{S}", &(0.003 * size).to_string())
        .replace("{H}", &(-0.008 * size).to_string());
    notes.sort_unstable();
    notes.dedup();
    // The notes, one line each, upwards from the bottom-left corner.
    for (i, note) in notes.iter().enumerate() {
        let _ = writeln!(body, "<!-- note: {note} -->");
        let _ = writeln!(
            body,
            "<text class=\"note\" x=\"{}\" y=\"{}\" font-size=\"{}\">{note}</text>",
            x0 + margin * 0.2,
            -y0 - margin * 0.3 - 0.03 * size * i as f64,
            0.025 * size
        );
    }
    svg_document((x0, -y1, x1 - x0, y1 - y0), &body, size)
}

/// The rays of the tree, their hit points and shadow rays (projected onto the plane).
fn rays(d: &mut Drawing, s: &Section, t: &Trace, notes: &mut Vec<&'static str>) {
    let (ox, oy) = s.xy(t.ray.origin);
    d.extent.push((ox, oy));
    let class = match t.kind {
        TraceKind::Primary => "ray primary",
        TraceKind::Reflected => "ray reflected",
        TraceKind::Transmitted => "ray transmitted",
    };
    match &t.nearest {
        Some(h) => {
            let (hx, hy) = s.xy(h.point);
            d.extent.push((hx, hy));
            let _ = writeln!(
                d.body,
                "<line class=\"{class}\" x1=\"{ox}\" y1=\"{}\" x2=\"{hx}\" y2=\"{}\" stroke=\"#000\" stroke-width=\"{{S}}\"/>",
                -oy, -hy
            );
            let _ = writeln!(
                d.body,
                "<circle class=\"hit\" data-object=\"{}\" cx=\"{hx}\" cy=\"{}\" r=\"{{R}}\" fill=\"#000\"/>",
                h.object, -hy
            );
            if let Shading::Lit {
                lights, secondary, ..
            } = &h.shading
            {
                for l in lights {
                    let shadow = match &l.outcome {
                        LightOutcome::Lit {
                            shadow: Some(sh), ..
                        }
                        | LightOutcome::Shadowed { shadow: sh, .. } => sh,
                        _ => continue,
                    };
                    let end = if shadow.t_max.is_finite() {
                        shadow.ray.at(shadow.t_max)
                    } else {
                        shadow.ray.at(1.0)
                    };
                    let (ex, ey) = s.xy(end);
                    if shadow.ray.direction.dot(s.m).abs() > 1e-9 {
                        notes.push("shadow rays off the section are drawn projected onto it");
                    }
                    let _ = writeln!(
                        d.body,
                        "<line class=\"ray shadow\" data-light=\"{}\" x1=\"{hx}\" y1=\"{}\" x2=\"{ex}\" y2=\"{}\" stroke=\"#a0a000\" stroke-width=\"{{S}}\" stroke-dasharray=\"{{D}} {{D}}\"/>",
                        l.light, -hy, -ey
                    );
                }
                for child in secondary.iter().filter_map(|m| m.trace.as_deref()) {
                    if child.ray.direction.dot(s.m).abs() > 1e-9 {
                        notes.push("secondary rays off the section are drawn projected onto it");
                    }
                    rays(d, s, child, notes);
                }
            }
        }
        None => {
            // A miss runs on, far beyond the view box, which clips it.
            let (a, b) = (t.ray.direction.dot(s.a), t.ray.direction.dot(s.b));
            let l = a.hypot(b).max(f64::MIN_POSITIVE);
            let (ex, ey) = (ox + a / l * 1e6, oy + b / l * 1e6);
            let _ = writeln!(
                d.body,
                "<line class=\"{class} miss\" x1=\"{ox}\" y1=\"{}\" x2=\"{ex}\" y2=\"{}\" stroke=\"#000\" stroke-width=\"{{S}}\" stroke-dasharray=\"{{D}} {{D}}\"/>",
                -oy, -ey
            );
        }
    }
}

fn svg_document(view: (f64, f64, f64, f64), body: &str, size: f64) -> String {
    let (x, y, w, h) = view;
    let scale = 800.0 / w.max(h).max(f64::MIN_POSITIVE);
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"{x} {y} {w} {h}\" width=\"{}\" height=\"{}\">\n\
         <!-- raggio explain: the scene's cross-section through the primary ray, in the plane \
         of the ray and the camera's up vector; the ray runs to the right, up is up -->\n\
         <g stroke-linecap=\"round\" data-unit=\"{size}\">\n\
         {body}</g>\n</svg>\n",
        (w * scale).round(),
        (h * scale).round()
    )
}
