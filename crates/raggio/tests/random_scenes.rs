//! Random valid scenes (issue 12): every shape, material, texture, light, camera,
//! sampler, filter, integrator and transform the scene format has, with values drawn
//! across their documented ranges — extremes included — written as TOML so that the
//! loader's own validation decides what is valid. Each scene must load, render tiny
//! without a panic (debug builds also assert, where the film accumulates, that every
//! sample is finite and non-negative), and give finite pixels, non-negative unless the
//! Mitchell filter's negative lobes are in use.

use proptest::prelude::*;
use raggio::render::{render, Flow, RenderOptions};
use raggio::scene::Scene;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The files scenes may refer to, written once: textures and meshes.
fn assets() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let p = dir.path();
        image::RgbImage::from_fn(4, 3, |x, y| image::Rgb([(x * 60) as u8, (y * 120) as u8, 255]))
            .save(p.join("t.png"))
            .expect("write t.png");
        // Bright texels: EXR is linear and unclamped.
        exr::prelude::write_rgb_file(p.join("t.exr"), 4, 2, |x, y| {
            (x as f32 * 1e6, y as f32, 1e30f32)
        })
        .expect("write t.exr");
        std::fs::write(
            p.join("m.obj"),
            "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nvn 0 1 0\n\
             usemtl a\nf 1//1 2//2 3//3\nusemtl b\nf 1//1 3//3 4//4\n",
        )
        .expect("write m.obj");
        std::fs::write(p.join("m.mtl"), "newmtl a\nKd 0.5 1e30 0\nnewmtl b\nKd 0 0 0\n")
            .expect("write m.mtl");
        std::fs::write(
            p.join("m.ply"),
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
             property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n\
             0 0 0\n3e38 0 0\n0 1e-30 0\n0 0 1\n3 0 1 2\n3 0 2 3\n",
        )
        .expect("write m.ply");
        dir
    })
    .path()
}

/// A float as TOML writes it (`{:e}` is valid TOML: `1e30`, `-2.5e-3`).
fn t(x: f64) -> String {
    format!("{:e}", flush(x))
}

/// A derived value (a sum, a product) below the smallest scene number is written as 0.
fn flush(x: f64) -> f64 {
    if x.abs() < SMALL {
        0.0
    } else {
        x
    }
}

fn v3(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", t(v[0]), t(v[1]), t(v[2]))
}

/// The documented magnitude limits of (non-zero) scene numbers.
const BIG: f64 = 1e30;
const SMALL: f64 = 1e-30;

/// A positive number, mostly of ordinary size, sometimes at the extremes.
fn positive() -> BoxedStrategy<f64> {
    prop_oneof![
        6 => (-2.0..2.0f64).prop_map(|e| 10f64.powf(e)),
        1 => (-30.0..30.0f64).prop_map(|e| 10f64.powf(e)),
        1 => prop::sample::select(vec![SMALL, BIG, 1.0]),
    ]
    .boxed()
}

/// A `lacunarity` or `gain`: within [1e-3, 1e3].
fn octave_ratio() -> BoxedStrategy<f64> {
    prop_oneof![3 => 0.1..4.0f64, 1 => (-3.0..=3.0f64).prop_map(|e| 10f64.powf(e)), 1 => prop::sample::select(vec![1e-3, 1e3])].boxed()
}

/// A non-negative number (a coefficient, an intensity, an exponent).
fn non_negative() -> BoxedStrategy<f64> {
    prop_oneof![4 => 0.0..2.0f64, 1 => Just(0.0), 1 => positive()].boxed()
}

/// A coordinate: mostly near the origin, sometimes anywhere within the limit.
fn coord() -> BoxedStrategy<f64> {
    prop_oneof![
        6 => -3.0..3.0f64,
        1 => Just(0.0),
        1 => (-30.0..30.0f64, any::<bool>()).prop_map(|(e, neg)| if neg { -10f64.powf(e) } else { 10f64.powf(e) }),
        1 => prop::sample::select(vec![BIG, -BIG, SMALL, -SMALL]),
    ]
    .boxed()
}

fn point() -> BoxedStrategy<[f64; 3]> {
    [coord(), coord(), coord()].boxed()
}

/// A non-zero direction.
fn direction() -> BoxedStrategy<[f64; 3]> {
    point()
        .prop_filter("non-zero", |d| d.iter().any(|c| *c != 0.0))
        .boxed()
}

fn colour() -> BoxedStrategy<String> {
    let channel =
        prop_oneof![4 => 0.0..1.0f64, 1 => Just(0.0), 1 => non_negative(), 1 => Just(BIG)];
    [channel.clone(), channel.clone(), channel]
        .prop_map(v3)
        .boxed()
}

/// A colour key's value: a colour or any texture.
fn texture() -> BoxedStrategy<String> {
    let space = (prop::option::of(point()), prop::option::of(positive())).prop_map(|(c, s)| {
        let mut out = String::new();
        if let Some(c) = c {
            out += &format!(", center = {}", v3(c));
        }
        if let Some(s) = s {
            out += &format!(", scale = {}", t(s));
        }
        out
    });
    let colours = (colour(), colour()).prop_map(|(a, b)| format!(", color1 = {a}, color2 = {b}"));
    let octaves = (
        1..=16i64,
        octave_ratio(),
        prop_oneof![Just(0.0), octave_ratio()],
        any::<bool>(),
    )
        .prop_map(|(o, l, g, value)| {
            let noise = if value { "value" } else { "perlin" };
            format!(
                ", noise = \"{noise}\", octaves = {o}, lacunarity = {}, gain = {}",
                t(l),
                t(g)
            )
        });
    let mapping = prop::sample::select(vec!["uv", "spherical", "cylindrical", "planar"]);
    let kinds = prop::sample::select(vec!["fbm", "turbulence", "marble", "wood", "noise"]);
    prop_oneof![
        4 => colour(),
        1 => colour().prop_map(|c| format!("{{ type = \"constant\", color = {c} }}")),
        1 => (positive(), colours.clone(), space.clone(), any::<bool>()).prop_map(|(s, c, sp, alias)| {
            let kind = if alias { "checker" } else { "checker3d" };
            format!("{{ type = \"{kind}\", size = {}{c}{sp} }}", t(s))
        }),
        1 => (positive(), non_negative(), colour(), colours.clone(), space.clone()).prop_map(|(s, w, lc, c, sp)| {
            format!("{{ type = \"checker_plane\", size = {}, line_width = {}, line_color = {lc}{c}{sp} }}", t(s), t(w))
        }),
        1 => (any::<bool>(), mapping, space.clone()).prop_map(|(png, m, sp)| {
            let file = assets().join(if png { "t.png" } else { "t.exr" });
            format!("{{ type = \"image\", file = {:?}, mapping = \"{m}\"{sp} }}", file.display().to_string())
        }),
        2 => (kinds, octaves, non_negative(), positive(), colours, space).prop_map(|(k, o, a, r, c, sp)| {
            let extra = match k {
                "marble" => format!(", amplitude = {}", t(a)),
                "wood" => format!(", amplitude = {}, rings = {}", t(a), t(r)),
                _ => String::new(),
            };
            // `noise` takes no octaves.
            let o = if k == "noise" { o.split(", octaves").next().unwrap_or("").to_owned() } else { o };
            format!("{{ type = \"{k}\"{o}{extra}{c}{sp} }}")
        }),
    ]
    .boxed()
}

/// An index of refraction within its documented range [1e-3, 1e3], bounds included.
fn ior() -> BoxedStrategy<f64> {
    prop_oneof![
        3 => 1.0..2.5f64,
        1 => (-3.0..3.0f64).prop_map(|e| 10f64.powf(e)),
        1 => prop::sample::select(vec![1e-3, 1e3, 1.0]),
    ]
    .boxed()
}

fn phong_keys() -> BoxedStrategy<String> {
    (
        texture(),
        non_negative(),
        non_negative(),
        non_negative(),
        non_negative(),
        texture(),
    )
        .prop_map(|(c, ka, kd, ks, e, cs)| {
            format!(
                "color = {c}, ka = {}, kd = {}, ks = {}, exp = {}, cs = {cs}",
                t(ka),
                t(kd),
                t(ks),
                t(e)
            )
        })
        .boxed()
}

fn filter_colour() -> BoxedStrategy<String> {
    let c = prop_oneof![3 => 0.0..=1.0f64, 1 => prop::sample::select(vec![0.0, 1.0, SMALL])];
    [c.clone(), c.clone(), c].prop_map(v3).boxed()
}

fn material() -> BoxedStrategy<String> {
    prop_oneof![
        texture().prop_map(|c| format!("{{ type = \"flat\", color = {c} }}")),
        (texture(), non_negative(), non_negative())
            .prop_map(|(c, ka, kd)| format!("{{ type = \"matte\", color = {c}, ka = {}, kd = {} }}", t(ka), t(kd))),
        phong_keys().prop_map(|p| format!("{{ type = \"phong\", {p} }}")),
        (phong_keys(), non_negative(), texture())
            .prop_map(|(p, kr, cr)| format!("{{ type = \"reflective\", {p}, kr = {}, cr = {cr} }}", t(kr))),
        (phong_keys(), non_negative(), texture(), non_negative()).prop_map(|(p, kr, cr, e)| {
            format!("{{ type = \"glossy_reflector\", {p}, kr = {}, cr = {cr}, exp_r = {} }}", t(kr), t(e))
        }),
        (phong_keys(), non_negative(), texture(), non_negative(), ior()).prop_map(|(p, kr, cr, kt, n)| {
            format!("{{ type = \"transparent\", {p}, kr = {}, cr = {cr}, kt = {}, ior = {} }}", t(kr), t(kt), t(n))
        }),
        (phong_keys(), ior(), ior(), filter_colour(), filter_colour()).prop_map(|(p, n, m, a, b)| {
            format!("{{ type = \"dielectric\", {p}, ior = {}, ior_out = {}, cf_in = {a}, cf_out = {b} }}", t(n), t(m))
        }),
        (colour(), non_negative())
            .prop_map(|(c, i)| format!("{{ type = \"emissive\", color = {c}, intensity = {} }}", t(i))),
        // Mitsuba 3's materials (issue 14).
        (colour(), colour(), colour())
            .prop_map(|(e, k, s)| format!("{{ type = \"conductor\", eta = {e}, k = {k}, specular_reflectance = {s} }}")),
        (non_negative(), non_negative(), colour()).prop_map(|(u, v, s)| {
            format!("{{ type = \"roughconductor\", material = \"Au\", alpha_u = {}, alpha_v = {}, specular_reflectance = {s} }}", t(u), t(v))
        }),
        (ior(), ior(), non_negative(), colour()).prop_map(|(n, m, a, s)| {
            format!("{{ type = \"roughdielectric\", int_ior = {}, ext_ior = {}, alpha = {}, specular_transmittance = {s} }}", t(n), t(m), t(a))
        }),
        (texture(), ior(), any::<bool>()).prop_map(|(d, n, nl)| {
            format!("{{ type = \"plastic\", diffuse_reflectance = {d}, int_ior = {}, nonlinear = {nl} }}", t(n))
        }),
    ]
    .boxed()
}

/// A transform of up to three operations, each non-singular.
fn transform() -> BoxedStrategy<String> {
    let factor = prop_oneof![
        3 => (-1.0..1.0f64).prop_map(|e| 10f64.powf(e)),
        1 => (-10.0..10.0f64).prop_map(|e| 10f64.powf(e)),
    ];
    let signed = (factor.clone(), any::<bool>()).prop_map(|(f, neg)| if neg { -f } else { f });
    // Per-axis factors within a decade of each other: the composite's |det| must not be
    // negligible against Hadamard's bound (a rotated `scale = [1, 1e7, 1]` is refused
    // as singular), so strongly anisotropic scales are not all valid.
    let axis =
        (-0.5..0.5f64, any::<bool>())
            .prop_map(|(e, neg)| if neg { -10f64.powf(e) } else { 10f64.powf(e) });
    let angle = prop_oneof![-360.0..360.0f64, Just(90.0), Just(1e30)];
    let op = prop_oneof![
        point().prop_map(|p| format!("{{ translate = {} }}", v3(p))),
        [axis.clone(), axis.clone(), axis].prop_map(|s| format!("{{ scale = {} }}", v3(s))),
        signed.prop_map(|s| format!("{{ scale = {} }}", t(s))),
        (
            prop::sample::select(vec!["rotate_x", "rotate_y", "rotate_z"]),
            angle.clone()
        )
            .prop_map(|(k, a)| format!("{{ {k} = {} }}", t(a))),
        (direction(), angle).prop_map(|(d, a)| format!(
            "{{ rotate = {{ axis = {}, angle = {} }} }}",
            v3(d),
            t(a)
        )),
        (
            prop::sample::select(vec!["xy", "xz", "yx", "yz", "zx", "zy"]),
            -3.0..3.0f64
        )
            .prop_map(|(k, h)| format!("{{ shear = {{ {k} = {} }} }}", t(h))),
    ];
    prop::collection::vec(op, 1..=3)
        .prop_map(|ops| format!("transform = [{}]", ops.join(", ")))
        .boxed()
}

/// A shape's keys (without `material`), valid by construction.
fn shape() -> BoxedStrategy<String> {
    let fraction = 0.01..0.99f64;
    prop_oneof![
        (point(), positive()).prop_map(|(c, r)| format!("type = \"sphere\", center = {}, radius = {}", v3(c), t(r))),
        (point(), direction()).prop_map(|(p, n)| format!("type = \"plane\", point = {}, normal = {}", v3(p), v3(n))),
        (point(), direction(), direction())
            .prop_filter("a × b non-zero", |(_, a, b)| cross_ok(*a, *b))
            .prop_map(|(p, a, b)| format!("type = \"rectangle\", p0 = {}, a = {}, b = {}", v3(p), v3(a), v3(b))),
        (point(), direction(), positive())
            .prop_map(|(c, n, r)| format!("type = \"disk\", center = {}, normal = {}, radius = {}", v3(c), v3(n), t(r))),
        (point(), direction(), direction())
            .prop_filter_map("a triangle", |(p, a, b)| {
                let at = |d: [f64; 3]| [p[0] + d[0], p[1] + d[1], p[2] + d[2]].map(flush);
                let (v1, v2) = (at(a), at(b));
                let e = |v: [f64; 3]| [v[0] - p[0], v[1] - p[1], v[2] - p[2]];
                let inside = v1.iter().chain(&v2).all(|c| c.abs() <= BIG);
                (inside && cross_ok(e(v1), e(v2))).then(|| {
                    format!("type = \"triangle\", v0 = {}, v1 = {}, v2 = {}", v3(p), v3(v1), v3(v2))
                })
            }),
        (point(), [positive(), positive(), positive()]).prop_filter_map("a box", |(p, s)| {
            let [x, y, z] = [span(p[0], s[0])?, span(p[1], s[1])?, span(p[2], s[2])?];
            Some(format!("type = \"box\", min = {}, max = {}", v3([x.0, y.0, z.0]), v3([x.1, y.1, z.1])))
        }),
        (point(), direction(), positive(), fraction.clone(), any::<bool>()).prop_map(|(c, n, r, f, hole)| {
            let inner = if hole && flush(r * f) < r { r * f } else { 0.0 };
            format!("type = \"annulus\", center = {}, normal = {}, inner_radius = {}, outer_radius = {}", v3(c), v3(n), t(inner), t(r))
        }),
        (coord(), positive(), positive(), any::<bool>()).prop_filter_map("a cylinder", |(y, h, r, closed)| {
            let (y0, y1) = span(y, h)?;
            Some(format!("type = \"cylinder\", y0 = {}, y1 = {}, radius = {}, closed = {closed}", t(y0), t(y1), t(r)))
        }),
        (positive(), fraction.clone())
            .prop_filter("0 < b < a", |(a, f)| flush(a * f) > 0.0 && a * f < *a)
            .prop_map(|(a, f)| format!("type = \"torus\", swept_radius = {}, tube_radius = {}", t(a), t(a * f))),
        (coord(), positive(), non_negative(), positive(), any::<bool>()).prop_filter_map("a cone", |(y, h, r0, r1, top)| {
            let (y0, y1) = span(y, h)?;
            let (r0, r1) = if top { (r0, r1) } else { (r1, r0) };
            Some(format!("type = \"cone\", y0 = {}, y1 = {}, bottom_radius = {}, top_radius = {}", t(y0), t(y1), t(r0), t(r1)))
        }),
        (0..=2i64, any::<bool>()).prop_map(|(l, s)| format!("type = \"mesh\", icosphere = {l}, smooth = {s}")),
        (1..=3i64, 1..=3i64).prop_map(|(x, y)| format!("type = \"mesh\", grid = [{x}, {y}]")),
        any::<bool>().prop_map(|s| format!("type = \"mesh\", file = {:?}, smooth = {s}", assets().join("m.ply").display().to_string())),
    ]
    .boxed()
}

/// `[lo, hi]` from `p` and a positive extent `s`, within the magnitude limit and with
/// `lo < hi` in f64 (`1e30 + 1` is `1e30`).
fn span(p: f64, s: f64) -> Option<(f64, f64)> {
    let (lo, hi) = if (p + s).abs() <= BIG {
        (p, p + s)
    } else {
        (p - s, p)
    };
    let (lo, hi) = (flush(lo), flush(hi));
    (lo < hi && lo.abs() <= BIG && hi.abs() <= BIG).then_some((lo, hi))
}

/// Whether `a × b` is a usable normal (neither zero nor overflowing).
fn cross_ok(a: [f64; 3], b: [f64; 3]) -> bool {
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let l2: f64 = c.iter().map(|x| x * x).sum();
    l2 > 0.0 && l2.is_finite()
}

/// One `[[objects]]` table, inline, or a compound, or the OBJ file with its MTL colours.
fn object() -> BoxedStrategy<String> {
    let placed = (shape(), material(), prop::option::of(transform())).prop_map(|(s, m, tr)| {
        let tr = tr.map_or(String::new(), |t| format!(", {t}"));
        format!("{{ {s}, material = {m}{tr} }}")
    });
    prop_oneof![
        6 => placed.clone(),
        1 => (prop::collection::vec(placed, 1..=2), material(), prop::option::of(transform())).prop_map(|(members, m, tr)| {
            let tr = tr.map_or(String::new(), |t| format!(", {t}"));
            format!("{{ type = \"compound\", material = {m}{tr}, objects = [{}] }}", members.join(", "))
        }),
        1 => prop::option::of(transform()).prop_map(|tr| {
            let tr = tr.map_or(String::new(), |t| format!(", {t}"));
            format!("{{ type = \"mesh\", file = {:?}{tr} }}", assets().join("m.obj").display().to_string())
        }),
        1 => (material(), prop::option::of(transform())).prop_map(|(m, tr)| {
            let tr = tr.map_or(String::new(), |t| format!(", {t}"));
            format!("{{ shape = \"named\", material = {m}{tr} }}")
        }),
    ]
    .boxed()
}

fn light() -> BoxedStrategy<String> {
    let common =
        (colour(), non_negative()).prop_map(|(c, i)| format!("color = {c}, intensity = {}", t(i)));
    let samples = prop_oneof![4 => 1..=4i64, 1 => Just(16i64)];
    let emitter = prop_oneof![
        (point(), direction(), direction())
            .prop_filter("a × b non-zero", |(_, a, b)| cross_ok(*a, *b))
            .prop_map(|(p, a, b)| format!(
                "{{ type = \"rectangle\", p0 = {}, a = {}, b = {} }}",
                v3(p),
                v3(a),
                v3(b)
            )),
        (point(), direction(), positive()).prop_map(|(c, n, r)| format!(
            "{{ type = \"disk\", center = {}, normal = {}, radius = {} }}",
            v3(c),
            v3(n),
            t(r)
        )),
        (point(), positive()).prop_map(|(c, r)| format!(
            "{{ type = \"sphere\", center = {}, radius = {} }}",
            v3(c),
            t(r)
        )),
    ];
    prop_oneof![
        common.clone().prop_map(|c| format!("{{ type = \"ambient\", {c} }}")),
        (common.clone(), point(), any::<bool>(), any::<bool>()).prop_map(|(c, p, none, sh)| {
            let falloff = if none { "none" } else { "inverse_square" };
            format!("{{ type = \"point\", {c}, position = {}, falloff = \"{falloff}\", shadows = {sh} }}", v3(p))
        }),
        (common.clone(), direction(), any::<bool>())
            .prop_map(|(c, d, sh)| format!("{{ type = \"directional\", {c}, direction = {}, shadows = {sh} }}", v3(d))),
        (common, emitter, samples)
            .prop_map(|(c, e, n)| format!("{{ type = \"area\", {c}, shape = {e}, samples = {n} }}")),
    ]
    .boxed()
}

/// The lights that may appear once each: an environment and an ambient occluder.
fn singular_lights() -> BoxedStrategy<String> {
    let env = (
        colour(),
        non_negative(),
        prop::option::of(any::<bool>()),
        1..=4i64,
    )
        .prop_map(|(c, i, img, n)| {
            let img = match img {
                Some(png) => format!(
                    ", image = {:?}",
                    assets()
                        .join(if png { "t.png" } else { "t.exr" })
                        .display()
                        .to_string()
                ),
                None => String::new(),
            };
            format!(
                "{{ type = \"environment\", color = {c}, intensity = {}{img}, samples = {n} }}",
                t(i)
            )
        });
    let ao = (colour(), non_negative(), 0.0..=1.0f64, 1..=4i64, prop::option::of(positive())).prop_map(|(c, i, m, n, d)| {
        let d = d.map_or(String::new(), |d| format!(", distance = {}", t(d)));
        format!("{{ type = \"ambient_occlusion\", color = {c}, intensity = {}, min_amount = {}, samples = {n}{d} }}", t(i), t(m))
    });
    (prop::option::of(env), prop::option::of(ao))
        .prop_map(|(e, a)| [e, a].into_iter().flatten().collect::<Vec<_>>().join(", "))
        .boxed()
}

fn camera() -> BoxedStrategy<String> {
    // The frame: mostly looking at the origin from +z; `up` never along the view.
    let frame = prop_oneof![
        3 => Just("eye = [0, 0, 10], look_at = [0, 0, 0], up = [0, 1, 0]".to_owned()),
        1 => (point(), point()).prop_filter("a frame", |(e, l)| {
            let d = [l[0] - e[0], l[1] - e[1], l[2] - e[2]];
            let len2: f64 = d.iter().map(|x| x * x).sum();
            // Non-zero, finite, and not along `up` = +y.
            len2.is_finite() && len2 > 0.0 && (d[0] * d[0] + d[2] * d[2]) > 1e-6 * len2
        }).prop_map(|(e, l)| format!("eye = {}, look_at = {}, up = [0, 1, 0]", v3(e), v3(l))),
    ];
    let pinhole = prop_oneof![
        (positive(), positive()).prop_map(|(d, z)| format!("distance = {}, zoom = {}", t(d), t(z))),
        prop_oneof![0.001..179.999f64, Just(1e-10), Just(179.9999999)]
            .prop_map(|f| format!("fov = {}", t(f))),
    ];
    let lens = (non_negative(), positive())
        .prop_map(|(r, f)| format!("lens_radius = {}, focal_distance = {}", t(r), t(f)));
    let angle360 = prop_oneof![0.001..=360.0f64, Just(360.0), Just(1e-10)];
    let angle180 = prop_oneof![0.001..=180.0f64, Just(180.0)];
    prop_oneof![
        frame.clone().prop_map(|f| format!("type = \"orthographic\", {f}")),
        (frame.clone(), pinhole.clone()).prop_map(|(f, p)| format!("type = \"pinhole\", {f}, {p}")),
        (frame.clone(), pinhole.clone(), lens.clone()).prop_map(|(f, p, l)| format!("type = \"thin_lens\", {f}, {p}, {l}")),
        (frame.clone(), angle360.clone()).prop_map(|(f, a)| format!("type = \"fisheye\", {f}, psi_max = {}", t(a))),
        (frame.clone(), angle360, angle180).prop_map(|(f, l, p)| format!("type = \"spherical\", {f}, lambda_max = {}, psi_max = {}", t(l), t(p))),
        (frame, pinhole, prop::option::of(lens), 0.0..179.9f64, any::<bool>(), 0..=3i64).prop_map(|(f, p, l, a, tr, gap)| {
            let base = match l {
                Some(l) => format!("{{ type = \"thin_lens\", {f}, {p}, {l} }}"),
                None => format!("{{ type = \"pinhole\", {f}, {p} }}"),
            };
            let viewing = if tr { "transverse" } else { "parallel" };
            format!("type = \"stereo\", base = {base}, stereo_angle = {}, viewing = \"{viewing}\", pixel_gap = {gap}", t(a))
        }),
    ]
    .boxed()
}

fn image() -> BoxedStrategy<(String, bool)> {
    let sampler = prop::sample::select(vec![
        "jittered",
        "regular",
        "random",
        "n_rooks",
        "multi_jittered",
        "hammersley",
    ]);
    let filter = prop_oneof![
        Just(String::new()),
        (prop::sample::select(vec!["box", "tent"]), 0.001..=64.0f64)
            .prop_map(|(f, r)| format!(", filter = \"{f}\", filter_radius = {}", t(r))),
        (0.001..=8.0f64, 0.001..=64.0f64).prop_map(|(r, s)| format!(
            ", filter = \"gaussian\", filter_radius = {}, filter_sigma = {}",
            t(r),
            t(s)
        )),
        (0.001..=8.0f64, 0.0..=1.0f64, 0.0..=1.0f64).prop_map(|(r, b, c)| format!(
            ", filter = \"mitchell\", filter_radius = {}, filter_b = {}, filter_c = {}",
            t(r),
            t(b),
            t(c)
        )),
    ];
    (4..=8u32, 3..=6u32, 1..=4u32, prop_oneof![3 => 0.01..2.0f64, 1 => positive()], sampler, filter).prop_map(
        |(w, h, spp, ps, s, f)| {
            let mitchell = f.contains("mitchell");
            (format!("width = {w}, height = {h}, samples = {spp}, pixel_size = {}, sampler = \"{s}\"{f}", t(ps)), mitchell)
        },
    )
    .boxed()
}

fn integrator() -> BoxedStrategy<String> {
    (
        prop::sample::select(vec!["raycast", "whitted", "area_lighting"]),
        0..=4i64,
    )
        .prop_map(|(k, d)| match k {
            "raycast" => "type = \"raycast\"".to_owned(),
            _ => format!("type = \"{k}\", max_depth = {d}"),
        })
        .boxed()
}

/// A whole scene as TOML, and whether its filter may give negative pixels.
fn scene() -> BoxedStrategy<(String, bool)> {
    (
        image(),
        camera(),
        integrator(),
        colour(),
        prop::collection::vec(light(), 0..=2),
        singular_lights(),
        shape(),
        prop::collection::vec(object(), 1..=3),
        prop_oneof![3 => Just(1e-6), 1 => positive()],
    )
        .prop_map(
            |((img, mitchell), cam, int, bg, lights, single, named, objects, eps)| {
                let mut lights = lights;
                if !single.is_empty() {
                    lights.push(single);
                }
                let text = format!(
                    "background = {bg}\nepsilon = {}\nimage = {{ {img} }}\ncamera = {{ {cam} }}\n\
                 integrator = {{ {int} }}\nshapes = {{ named = {{ {named} }} }}\n\
                 lights = [\n  {}\n]\nobjects = [\n  {}\n]\n",
                    t(eps),
                    lights.join(",\n  "),
                    objects.join(",\n  "),
                );
                (text, mitchell)
            },
        )
        .boxed()
}

/// Loads `text` as a scene file in the assets' directory (so the loader reads it as a
/// user's file) and renders it on one thread.
fn load_and_render(text: &str) -> Result<Vec<[f32; 3]>, String> {
    let file: PathBuf = tempfile::Builder::new()
        .suffix(".toml")
        .tempfile_in(assets())
        .map_err(|e| e.to_string())?
        .into_temp_path()
        .keep()
        .map_err(|e| e.to_string())?;
    std::fs::write(&file, text).map_err(|e| e.to_string())?;
    let loaded = Scene::load(&file);
    let _ = std::fs::remove_file(&file);
    let scene = loaded.map_err(|e| format!("a valid scene was rejected: {e}"))?;
    let options = RenderOptions {
        threads: 1,
        ..RenderOptions::default()
    };
    let out = render(&scene, &options, &|_| Flow::Continue).map_err(|e| e.to_string())?;
    Ok(out.film.pixels().to_vec())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("RANDOM_SCENES_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(512),
        max_shrink_iters: 2000,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_valid_scenes_render_finite_non_negative_pixels((text, mitchell) in scene()) {
        let pixels = load_and_render(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        for (i, p) in pixels.iter().enumerate() {
            prop_assert!(p.iter().all(|c| c.is_finite()), "pixel {i} is {p:?}\n{text}");
            prop_assert!(mitchell || p.iter().all(|&c| c >= 0.0), "pixel {i} is {p:?}\n{text}");
        }
    }
}

/// A small scene around one object, for the regression tests below.
fn one_object(camera: &str, image: &str, lights: &str, object: &str) -> String {
    format!(
        "image = {{ width = 4, height = 3, {image} }}\ncamera = {{ {camera} }}\n\
         integrator = {{ type = \"whitted\", max_depth = 4 }}\nlights = [{lights}]\nobjects = [{object}]\n"
    )
}

const ORTHO: &str = "type = \"orthographic\", eye = [0, 0, 10]";
const SPHERE: &str = "type = \"sphere\", center = [0, 0, 0], radius = 1";

/// The scenes the proptest found (or the issue reported), with their values: each is
/// now refused with a message naming the range, or renders finite pixels.
#[test]
fn scenes_that_gave_nan_pixels_are_refused_or_render_finite() {
    let env = format!(
        "{{ type = \"environment\", image = {:?} }}",
        assets().join("t.exr").display().to_string()
    );
    let refused = [
        // Issue 12: a dielectric of ior 1e300 rendered NaN.
        (one_object(ORTHO, "samples = 1", "", &format!("{{ {SPHERE}, material = {{ type = \"dielectric\", ior = 1e300 }} }}")), "must be at most 1e30 in magnitude"),
        (one_object(ORTHO, "samples = 1", "", &format!("{{ {SPHERE}, material = {{ type = \"dielectric\", ior_out = 1e5 }} }}")), "an index of refraction must be between 0.001 and 1000"),
        (one_object(ORTHO, "samples = 1", "", &format!("{{ {SPHERE}, material = {{ type = \"transparent\", ior = 1e-4 }} }}")), "an index of refraction must be between"),
        // Issue 12: vertices at 1e300 were "collinear".
        (one_object(ORTHO, "samples = 1", "", "{ type = \"triangle\", v0 = [0, 0, 0], v1 = [1e300, 0, 0], v2 = [0, 1e300, 0], material = { type = \"flat\", color = [1, 1, 1] } }"), "must be at most 1e30 in magnitude"),
        // Found: thin lens focal_distance 1e-300 (d/f overflowed: NaN rays).
        (one_object("type = \"thin_lens\", eye = [0, 0, 10], distance = 1, lens_radius = 1.5, focal_distance = 1e-300", "samples = 1", &env, &format!("{{ {SPHERE}, material = {{ type = \"flat\", color = [0, 0, 0] }} }}")), "must be 0 or at least 1e-30 in magnitude"),
        // Found: pinhole zoom 5e-324 (x/zoom overflowed).
        (one_object("type = \"pinhole\", eye = [0, 0, 10], distance = 1, zoom = 5e-324", "samples = 1", &env, &format!("{{ {SPHERE}, material = {{ type = \"flat\", color = [0, 0, 0] }} }}")), "must be 0 or at least 1e-30"),
        // Found: pixel_size 5e-324 with a wide fov (view-plane points rounded to 0).
        (one_object("type = \"thin_lens\", eye = [0, 0, 10], fov = 179.9999999, lens_radius = 0, focal_distance = 1", "samples = 1, pixel_size = 5e-324", &env, &format!("{{ {SPHERE}, material = {{ type = \"flat\", color = [0, 0, 0] }} }}")), "must be 0 or at least 1e-30"),
        // Found: image texture scale 5e-324 (texture-space point infinite).
        (one_object(ORTHO, "samples = 1, pixel_size = 0.01", "", &format!("{{ type = \"cylinder\", material = {{ type = \"matte\", ka = 1.5, kd = 0, color = {{ type = \"image\", file = {:?}, mapping = \"spherical\", scale = 5e-324 }} }} }}", assets().join("t.exr").display().to_string())), "must be 0 or at least 1e-30"),
        // The fractal's 15th powers: gain 1e30 made Σ gainⁱ infinite.
        (one_object(ORTHO, "samples = 1", "", &format!("{{ {SPHERE}, material = {{ type = \"flat\", color = {{ type = \"fbm\", gain = 1e30 }} }} }}")), "must be between 0e0 and 1e3"),
    ];
    for (text, want) in refused {
        match load_and_render(&text) {
            Err(e) => assert!(e.contains(want), "{e}\nwanted {want:?} for\n{text}"),
            Ok(_) => panic!("accepted, wanted {want:?}:\n{text}"),
        }
    }
    // The extremes of those ranges render finite, non-negative pixels.
    let accepted = [
        one_object("type = \"pinhole\", eye = [0, 0, 0.5], distance = 1e-30, zoom = 1e-30", "samples = 4", &env, &format!("{{ {SPHERE}, material = {{ type = \"dielectric\", ior = 1e3, ior_out = 1e-3, cf_in = [1e-30, 1, 0] }} }}")),
        one_object("type = \"thin_lens\", eye = [0, 0, 10], distance = 1e30, lens_radius = 1e30, focal_distance = 1e-30", "samples = 4", &env, &format!("{{ {SPHERE}, material = {{ type = \"transparent\", ior = 1e-3, kt = 1e30, kr = 1e30 }} }}")),
        one_object(ORTHO, "samples = 2, pixel_size = 1e-30", "{ type = \"point\", position = [0, 0, 1], intensity = 1e30, color = [1e30, 1e30, 1e30] }", "{ type = \"triangle\", v0 = [-1e30, -1e30, 0], v1 = [1e30, -1e30, 0], v2 = [0, 1e30, 0], material = { type = \"phong\", color = [1e30, 0, 1], kd = 1e30, ks = 1e30, exp = 1e30 } }"),
        one_object(ORTHO, "samples = 1", "", &format!("{{ {SPHERE}, material = {{ type = \"flat\", color = {{ type = \"wood\", gain = 1e3, lacunarity = 1e3, octaves = 16, scale = 1e-30, rings = 1e30, amplitude = 1e30 }} }} }}")),
    ];
    for text in accepted {
        let pixels = load_and_render(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert!(
            pixels.iter().flatten().all(|c| c.is_finite() && *c >= 0.0),
            "{pixels:?}\n{text}"
        );
    }
}
