//! The schema: from the positioned document to a validated [`Scene`], one file per
//! family of keys (`image.rs` for `[image]`, `object.rs` for `[[objects]]`, …).

mod camera;
mod image;
mod integrator;
mod light;
mod material;
mod mesh;
mod names;
mod object;
mod texture;
mod transform;

use super::echo;
use super::error::SceneError;
use super::lint::{lint, LightSite};
use super::node::{Node, Value};
use super::reader::{join, suggest, Fields};
use super::Scene;
use crate::color::Color;
use crate::integrator::Integrator;
use crate::ray::EPSILON;
use crate::scene::Source;
use crate::world::World;

pub(super) type Result<T> = std::result::Result<T, SceneError>;

pub(super) fn scene(root: &Node, file: &Source) -> Result<Scene> {
    let top = Fields::new(
        file,
        "",
        root,
        &[
            "background",
            "epsilon",
            "image",
            "camera",
            "integrator",
            "lights",
            "objects",
            "materials",
            "shapes",
        ],
    )?;
    let image_node = top.get("image").ok_or_else(|| top.missing("image"))?;
    let (image, encoding) = image::image(file, image_node)?;
    let camera = match top.get("camera") {
        Some(n) => camera::camera(file, n, &image)?,
        None => camera::default_camera(),
    };
    let integrator = match top.get("integrator") {
        Some(n) => integrator::integrator(file, n)?,
        None => Integrator::RayCast,
    };

    let mut world = World::default();
    world.background = top.color("background")?.unwrap_or(Color::BLACK);
    world.epsilon = top.positive("epsilon")?.unwrap_or(EPSILON);

    // Named materials first, so objects can refer to them in any order.
    let mut names = names::Names::default();
    if let Some(n) = top.get("materials") {
        let Value::Table(entries) = &n.value else {
            return Err(top.error(
                "materials",
                n,
                format!(
                    "expected a table of named materials, found {}",
                    n.value.type_name()
                ),
            ));
        };
        for (name, _, m) in entries {
            world
                .materials
                .push(material::material(file, &join("materials", name), m)?);
            names.push(name);
        }
    }

    // Each light table with the light it became, for the warnings' keys.
    let mut sites = Vec::new();
    if let Some(n) = top.get("lights") {
        for (i, l) in array_of_tables(&top, "lights", n)?.iter().enumerate() {
            let path = format!("lights[{i}]");
            let before = world.lights.len();
            light::light(file, &path, l, &mut world)?;
            sites.push(LightSite {
                path,
                node: l,
                index: (world.lights.len() > before).then_some(before),
            });
        }
    }

    let shapes = match top.get("shapes") {
        Some(n) => object::shapes(file, &top, n)?,
        None => object::Shapes::default(),
    };
    let objects = top.get("objects").ok_or_else(|| top.missing("objects"))?;
    let mut ctx = object::Ctx {
        file,
        names: &names,
        shapes: &shapes,
        materials: &mut world.materials,
        out: &mut world.objects,
        lights: &mut world.lights,
    };
    for (i, o) in array_of_tables(&top, "objects", objects)?
        .iter()
        .enumerate()
    {
        object::object(&mut ctx, &format!("objects[{i}]"), o)?;
    }

    file.budget().report(crate::scene::LoadStep::Indexing {
        objects: world.objects.len(),
    });
    world.reindex();
    let mut scene = Scene {
        image,
        camera,
        world,
        encoding,
        integrator,
        inputs: Vec::new(),
        warnings: Vec::new(),
    };
    scene.warnings = lint(file, &scene, &sites);
    Ok(scene)
}

fn array_of_tables<'a>(top: &Fields<'a>, key: &str, n: &'a Node) -> Result<&'a [Node]> {
    match &n.value {
        Value::Array(items) => Ok(items),
        v => Err(top.error(
            key,
            n,
            format!(
                "expected an array of tables (`[[{key}]]`), found {}",
                v.type_name()
            ),
        )),
    }
}

pub(super) fn type_of(file: &Source, path: &str, node: &Node, kinds: &[&str]) -> Result<String> {
    let any = Fields::any(file, path, node)?;
    let t = any.required("type", any.str("type")?)?;
    if kinds.contains(&t) {
        return Ok(t.to_owned());
    }
    let hint = suggest(t, kinds).map_or(String::new(), |s| format!(" (did you mean \"{s}\"?)"));
    Err(any.error(
        "type",
        any.get("type").unwrap_or(node),
        format!(
            "unknown type {}{hint}; expected one of: {}",
            echo::quoted(t),
            kinds.join(", ")
        ),
    ))
}

/// Every key of a table, so its `type` can be read before the type's keys are known.
pub(super) fn allow_all(node: &Node) -> Vec<&str> {
    match &node.value {
        Value::Table(entries) => entries.iter().map(|(k, _, _)| k.as_str()).collect(),
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    //! The loader alone, on documents built in memory: the parsers' cost per value
    //! would hide a lookup that is linear per name, which these tests guard against.
    use super::*;
    use crate::scene::error::Pos;
    use std::path::PathBuf;
    use std::time::{Duration, Instant};

    fn node(value: Value) -> Node {
        Node {
            value,
            pos: Pos::default(),
        }
    }

    fn table(entries: Vec<(String, Node)>) -> Node {
        node(Value::Table(
            entries
                .into_iter()
                .map(|(k, n)| (k, Pos::default(), n))
                .collect(),
        ))
    }

    fn s(x: &str) -> Node {
        node(Value::Str(x.to_owned()))
    }

    fn vec3() -> Node {
        node(Value::Array(vec![node(Value::Float(0.5)); 3]))
    }

    /// A scene of `n` named materials (or shapes) and `n` objects, each naming one.
    fn scene_of(n: usize, shapes: bool) -> Node {
        let image = table(vec![
            ("width".into(), node(Value::Integer(4))),
            ("height".into(), node(Value::Integer(4))),
        ]);
        let flat = || table(vec![("type".into(), s("flat")), ("color".into(), vec3())]);
        let named = (0..n)
            .map(|i| {
                let m = if shapes {
                    table(vec![
                        ("type".into(), s("sphere")),
                        ("center".into(), vec3()),
                        ("radius".into(), node(Value::Float(1.0))),
                    ])
                } else {
                    flat()
                };
                (format!("n{i}"), m)
            })
            .collect();
        let objects = (0..n)
            .map(|i| {
                let name = format!("n{i}");
                table(if shapes {
                    vec![("shape".into(), s(&name)), ("material".into(), flat())]
                } else {
                    vec![
                        ("type".into(), s("sphere")),
                        ("center".into(), vec3()),
                        ("radius".into(), node(Value::Float(1.0))),
                        ("material".into(), s(&name)),
                    ]
                })
            })
            .collect();
        let kind = if shapes { "shapes" } else { "materials" };
        table(vec![
            ("image".into(), image),
            (kind.into(), table(named)),
            ("objects".into(), node(Value::Array(objects))),
        ])
    }

    /// Timings are taken one test at a time.
    static CLOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

    /// The CPU time of the calling thread, where Linux tells it.
    fn thread_cpu() -> Option<Duration> {
        let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
        Some(Duration::from_nanos(
            s.split_whitespace().next()?.parse().ok()?,
        ))
    }

    /// How long `root` takes to load, on a pool of one thread so that the parallel
    /// parts (the accelerator's build) run on the thread whose CPU time is taken: CPU
    /// time, which other processes' load disturbs far less than wall time, where the
    /// system tells it, else wall time.
    /// (The scene is made on that thread too: a `Node` cannot cross threads.)
    fn load_time(pool: &rayon::ThreadPool, n: usize, shapes: bool) -> Duration {
        pool.install(|| {
            let root = scene_of(n, shapes);
            let file = Source::new("t", PathBuf::from("."));
            let (cpu, wall) = (thread_cpu(), Instant::now());
            let loaded = scene(&root, &file);
            let d = match (cpu, thread_cpu()) {
                (Some(a), Some(b)) => b.saturating_sub(a),
                _ => wall.elapsed(),
            };
            assert!(loaded.is_ok(), "{:?}", loaded.err());
            d
        })
    }

    /// 4n names take under 8× as long as n (a lookup linear per name makes it 16×):
    /// the best of five runs of each, taken in turn.
    fn assert_linear(shapes: bool, n: usize) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("a thread");
        let _one_at_a_time = CLOCK.lock().unwrap_or_else(|e| e.into_inner());
        let floor = Duration::from_millis(2);
        let (mut t1, mut t4) = (Duration::MAX, Duration::MAX);
        for _ in 0..5 {
            t1 = t1.min(load_time(&pool, n, shapes).max(floor));
            t4 = t4.min(load_time(&pool, 4 * n, shapes).max(floor));
        }
        let ratio = t4.as_secs_f64() / t1.as_secs_f64();
        eprintln!("names (shapes: {shapes}): {t1:?} → {t4:?}, {ratio:.1}×");
        assert!(ratio < 8.0, "{n}: {t1:?}, {}: {t4:?}: {ratio:.1}×", 4 * n);
    }

    #[test]
    fn objects_naming_materials_load_in_linear_time() {
        assert_linear(false, 4000);
    }

    #[test]
    fn objects_naming_shapes_load_in_linear_time() {
        assert_linear(true, 4000);
    }
}
