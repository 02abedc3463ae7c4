//! `type = "mesh"` objects: triangle meshes from PLY or OBJ (+MTL) files, or generated
//! (`icosphere`, `grid`). Every mesh is built once per scene and shared by all the
//! objects (and instances) that name the same source.

use super::Result;
use crate::color::Color;
use crate::geometry::Mesh;
use crate::mesh::grid::grid;
use crate::mesh::icosphere::icosphere;
use crate::mesh::obj::load_obj_within;
use crate::mesh::ply::load_ply_within;
use crate::mesh::{MeshArray, MeshError, TriangleMesh};
use crate::scene::doc::{Matrix, NumKind};
use crate::scene::limits::Budget;
use crate::scene::node::{Node, Shared, Value};
use crate::scene::reader::Fields;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

/// The keys of a mesh object (besides `name`, `material` and `transform`).
pub(super) const KEYS: &[&str] = &[
    "type",
    "file",
    "icosphere",
    "grid",
    "vertices",
    "faces",
    "normals",
    "uv",
    "smooth",
];

/// The keys of a mesh given by its arrays, besides `vertices`.
const ARRAY_KEYS: [&str; 3] = ["faces", "normals", "uv"];

/// The deepest icosphere a scene may ask for: level 10 has 20 971 520 triangles
/// (≈ 1.3 GB with its hierarchy). Levels 9 and 10 are above the default triangle
/// budget, so they need a raised budget; deeper levels would not fit this machine's
/// memory.
pub(super) const MAX_ICOSPHERE: i64 = 10;

/// The most grid cells a scene may ask for (2²¹, 4 194 304 triangles: the default
/// triangle budget).
const MAX_GRID_CELLS: i64 = 1 << 21;

/// Where a mesh comes from, the key of the per-scene cache.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Key {
    File(PathBuf),
    Icosphere(u32),
    Grid(u32, u32),
    /// The n-th mesh given by its arrays: each is a mesh of its own, never shared.
    Arrays(usize),
}

/// One part of a loaded mesh: an OBJ material group, or the whole of any other mesh.
#[derive(Clone, Debug)]
pub(super) struct Part {
    /// The shape (smooth), shared by every object using it.
    pub(super) mesh: Arc<Mesh>,
    /// The group's MTL diffuse colour `Kd`, when it has one.
    pub(super) diffuse: Option<Color>,
    /// The group's MTL material name, for messages.
    pub(super) material: Option<String>,
}

/// The meshes a scene has loaded, by source.
#[derive(Default, Debug)]
pub(super) struct MeshCache {
    loaded: HashMap<Key, Vec<Part>>,
    /// The flat (`smooth = false`) variants, sharing the smooth ones' hierarchies.
    flat: HashMap<(Key, usize), Arc<Mesh>>,
    /// The meshes given by their arrays so far.
    arrays: usize,
}

/// Reads the source keys of a mesh object and returns its parts, loading (or reusing)
/// the mesh. `smooth = false` gives parts that shade with the geometric normal.
pub(super) fn parts(f: &Fields, node: &Node, cache: &mut MeshCache) -> Result<Vec<Part>> {
    let at = |key: &str| f.get(key).unwrap_or(node);
    let given: Vec<&str> = ["file", "icosphere", "grid", "vertices"]
        .into_iter()
        .filter(|k| f.get(k).is_some())
        .collect();
    let source = match given.as_slice() {
        [one] => *one,
        [] => {
            return Err(f.error(
                "file",
                node,
                "missing key: a mesh needs one of `file`, `icosphere`, `grid` or `vertices`",
            ))
        }
        [_, second, ..] => {
            return Err(f.error(
                second,
                at(second),
                format!(
                    "give exactly one of `file`, `icosphere`, `grid` or `vertices`, not {}",
                    given
                        .iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(" and ")
                ),
            ))
        }
    };
    if source != "vertices" {
        if let Some(k) = ARRAY_KEYS.into_iter().find(|k| f.get(k).is_some()) {
            return Err(f.error(
                k,
                at(k),
                format!("`{k}` goes with `vertices`, not with `{source}`"),
            ));
        }
    }
    let smooth = f.bool("smooth")?.unwrap_or(true);
    let mut written = "";
    let key = match source {
        "vertices" => {
            cache.arrays += 1;
            Key::Arrays(cache.arrays)
        }
        "file" => {
            written = f.required("file", f.str("file")?)?;
            // Canonical, so that `a.ply` and `./a.ply` are one source (a file that
            // cannot be resolved keeps its path, and fails to open below).
            let path = f.file.resolve(written);
            Key::File(std::fs::canonicalize(&path).unwrap_or(path))
        }
        "icosphere" => {
            let level = f.required("icosphere", f.int_in("icosphere", 0, MAX_ICOSPHERE)?)?;
            Key::Icosphere(level as u32)
        }
        _ => grid_size(f, at("grid"))?,
    };
    let budget = f.file.budget();
    if source == "file" {
        budget.read(f.file.resolve(written));
    }
    if let Key::Arrays(_) = key {
        let loaded = arrays(f, node, budget)?;
        budget.use_triangles(loaded.mesh.triangles().triangle_count() as u64);
        cache.loaded.insert(key.clone(), vec![loaded]);
    }
    if !cache.loaded.contains_key(&key) {
        let (loaded, warning) = load(&key, written, budget).map_err(|m| {
            // The readers say when a mesh is over the budget; the advice is the scene's.
            let m = match m.contains("triangle budget") {
                true => format!("{m}; {}", budget.triangle_advice()),
                false => m,
            };
            f.error(source, at(source), m)
        })?;
        let triangles: usize = loaded
            .iter()
            .map(|p| p.mesh.triangles().triangle_count())
            .sum();
        budget.use_triangles(triangles as u64);
        if let Some(w) = warning {
            budget.warn(f.error(source, at(source), w).into());
        }
        cache.loaded.insert(key.clone(), loaded);
    }
    let parts = &cache.loaded[&key];
    if smooth {
        return Ok(parts.clone());
    }
    Ok(parts
        .iter()
        .enumerate()
        .map(|(i, p)| Part {
            mesh: cache
                .flat
                .entry((key.clone(), i))
                .or_insert_with(|| Arc::new(p.mesh.with_smooth(false)))
                .clone(),
            ..p.clone()
        })
        .collect())
}

/// The array of `key`, checked to be of floats or integers (`kind`) with `columns`
/// columns; its rows are read by the caller.
fn matrix<'a>(
    f: &Fields<'a>,
    key: &str,
    kind: NumKind,
    columns: usize,
) -> Result<Option<&'a Arc<dyn Matrix>>> {
    let Some(node) = f.get(key) else {
        return Ok(None);
    };
    let (what, dtypes) = match kind {
        NumKind::Float => ("N", "float32 or float64"),
        _ => ("M", "integers"),
    };
    let expected = format!("expected an ({what}, {columns}) array of {dtypes}");
    let Value::Matrix(Shared(m)) = &node.value else {
        return Err(f.error(
            key,
            node,
            format!(
                "{expected} (a numpy array), found {}",
                node.value.type_name()
            ),
        ));
    };
    if m.kind() != kind {
        return Err(f.error(key, node, format!("{expected}, found {}", m.dtype())));
    }
    let shape = m.shape();
    if shape.len() != 2 || shape[1] != columns {
        let shown: Vec<String> = shape.iter().map(usize::to_string).collect();
        let shown = match shown.len() {
            1 => format!("({},)", shown[0]),
            _ => format!("({})", shown.join(", ")),
        };
        return Err(f.error(key, node, format!("{expected}, found shape {shown}")));
    }
    Ok(Some(m))
}

/// A mesh given by its arrays (`vertices`, `faces`, and optionally `normals` and `uv`):
/// each read once into the mesh's own arrays, validated by [`TriangleMesh::new`] as a
/// mesh file's are, and the fault named by its key.
fn arrays(f: &Fields, node: &Node, budget: &Budget) -> Result<Part> {
    let vertices = matrix(f, "vertices", NumKind::Float, 3)?;
    let faces = matrix(f, "faces", NumKind::Integer, 3)?;
    let normals = matrix(f, "normals", NumKind::Float, 3)?;
    let uv = matrix(f, "uv", NumKind::Float, 2)?;
    let (Some(vertices), Some(faces)) = (vertices, faces) else {
        return Err(f.error(
            "faces",
            node,
            "missing key: a mesh with `vertices` needs `faces`",
        ));
    };
    let at = |key: &str| f.get(key).unwrap_or(node);
    let triangles = faces.shape()[0] as u64;
    let left = budget.triangles_left();
    if triangles > left {
        return Err(f.error(
            "faces",
            at("faces"),
            format!(
                "{triangles} triangles, over the triangle budget ({left}); {}",
                budget.triangle_advice()
            ),
        ));
    }
    let n = vertices.shape()[0];
    let indices = faces.rows3_u32().map_err(|(row, v)| {
        f.error(
            "faces",
            at("faces"),
            format!("triangle {row}: vertex index {v} out of range (there are {n} vertices)"),
        )
    })?;
    let mesh = TriangleMesh::new(
        vertices.rows3_f32(),
        normals.map(|m| m.rows3_f32()),
        uv.map(|m| m.rows2_f32()),
        indices,
    );
    let (mesh, _) = mesh.map_err(|e| {
        let key = match e.array {
            Some(MeshArray::Normals) => "normals",
            Some(MeshArray::Uvs) => "uv",
            Some(MeshArray::Indices) => "faces",
            _ => "vertices",
        };
        f.error(key, at(key), e.to_string())
    })?;
    if mesh.triangle_count() == 0 {
        return Err(f.error(
            "faces",
            at("faces"),
            "the mesh has no triangles (every one is degenerate)",
        ));
    }
    part(mesh, None, None).map_err(|m| f.error("vertices", at("vertices"), m))
}

/// `grid = [nx, ny]`: two positive integers.
fn grid_size(f: &Fields, node: &Node) -> Result<Key> {
    let bad = || {
        f.error(
            "grid",
            node,
            format!("expected an array of 2 positive integers `[nx, ny]` with nx·ny at most {MAX_GRID_CELLS}"),
        )
    };
    let Value::Array(items) = &node.value else {
        return Err(bad());
    };
    let [a, b] = items.as_slice() else {
        return Err(bad());
    };
    match (&a.value, &b.value) {
        (Value::Integer(nx), Value::Integer(ny))
            if *nx >= 1 && *ny >= 1 && nx.saturating_mul(*ny) <= MAX_GRID_CELLS =>
        {
            Ok(Key::Grid(*nx as u32, *ny as u32))
        }
        _ => Err(bad()),
    }
}

/// Refuses a generated mesh of `n` triangles over what is left of the budget.
fn generated(what: &str, n: u64, left: u64) -> std::result::Result<(), String> {
    if n > left {
        return Err(format!(
            "{what} has {n} triangles, over the triangle budget ({left})"
        ));
    }
    Ok(())
}

/// Loads or generates the mesh `key` names, as parts with their hierarchies built;
/// `written` is the file name as the scene gives it, for messages. Sizes are checked
/// against what is left of `budget` before anything is allocated for them. With the
/// parts comes a warning, when the mesh loads without something it names (an OBJ's
/// missing MTL library).
fn load(
    key: &Key,
    written: &str,
    budget: &Budget,
) -> std::result::Result<(Vec<Part>, Option<String>), String> {
    let whole = |m: std::result::Result<TriangleMesh, MeshError>| -> std::result::Result<(Vec<Part>, Option<String>), String> {
        let m = m.map_err(|e| e.to_string())?;
        Ok((vec![part(m, None, None)?], None))
    };
    let left = budget.triangles_left();
    match key {
        Key::Icosphere(level) => {
            let n = 20 * 4u64.pow(*level);
            generated(&format!("an icosphere of level {level}"), n, left)?;
            whole(icosphere(*level))
        }
        Key::Grid(nx, ny) => {
            let n = 2 * u64::from(*nx) * u64::from(*ny);
            generated(&format!("a grid of {nx}×{ny} cells"), n, left)?;
            whole(grid(*nx, *ny))
        }
        // Built by `arrays` before any lookup.
        Key::Arrays(_) => Err("a mesh given by its arrays is not loaded".to_owned()),
        Key::File(path) => {
            let shown = written;
            // The readers' messages (ply-rs's span several lines) on one line, with the
            // file named once (as the scene writes it; "cannot open" names the path
            // it tried).
            let with_file = |e: MeshError| {
                let msg = e.to_string();
                let msg = msg.split_whitespace().collect::<Vec<_>>().join(" ");
                if msg.starts_with("cannot open") {
                    msg
                } else {
                    format!("{shown}: {msg}")
                }
            };
            // The format is the name's the scene gives, not the canonical path's: a
            // `bunny.ply` may be a link to a file named otherwise (a content store).
            let ext = std::path::Path::new(written)
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase);
            let mut warning = None;
            let parts = match ext.as_deref() {
                Some("ply") => {
                    let (m, _) = load_ply_within(path, left).map_err(with_file)?;
                    vec![part(m, None, None).map_err(|e| format!("{shown}: {e}"))?]
                }
                Some("obj") => {
                    let s = load_obj_within(path, left).map_err(with_file)?;
                    for m in &s.mtl_files {
                        budget.read(m.clone());
                    }
                    // tobj reads on without the library (its groups keep their names
                    // but get no `Kd`): the scene loads, and is told.
                    if let Some(e) = &s.mtl_error {
                        let missing: Vec<String> = s
                            .mtl_files
                            .iter()
                            .filter(|m| !m.is_file())
                            .map(|m| m.display().to_string())
                            .collect();
                        warning = Some(if missing.is_empty() {
                            format!("{shown}: {e}; its groups get no MTL colours")
                        } else {
                            format!(
                                "{shown}: no MTL library {}; its groups get no MTL colours",
                                missing.join(", ")
                            )
                        });
                    }
                    s.groups
                        .into_iter()
                        .filter(|g| g.mesh.triangle_count() > 0)
                        .map(|g| {
                            part(
                                g.mesh,
                                g.diffuse.map(|d| Color::new(d[0], d[1], d[2])),
                                g.material,
                            )
                            .map_err(|e| format!("{shown}: {e}"))
                        })
                        .collect::<std::result::Result<_, _>>()?
                }
                _ => {
                    return Err(format!(
                        "{shown}: unknown mesh format: expected a .ply or .obj file"
                    ))
                }
            };
            if parts
                .iter()
                .all(|p| p.mesh.triangles().triangle_count() == 0)
            {
                return Err(format!("{shown}: the mesh has no triangles"));
            }
            Ok((parts, warning))
        }
    }
}

/// The most memory building a mesh's hierarchy takes at its peak, per triangle: the
/// accelerator, its builder's working arrays and the mesh itself (measured on
/// icospheres of levels 6–8 as the growth of the peak resident size per triangle; see
/// `docs/scene-format.md`, *Limits*), with a margin.
const BUILD_PEAK_BYTES_PER_TRIANGLE: u64 = 192;

/// Builds the hierarchy of `m`. The builder allocates as it goes, infallibly, so the
/// memory of its peak is reserved first, fallibly, and given back: when the process
/// may not have that much (a `ulimit`, a container), the load fails with a message
/// instead of aborting halfway through the build.
fn part(
    m: TriangleMesh,
    diffuse: Option<Color>,
    material: Option<String>,
) -> std::result::Result<Part, String> {
    let triangles = m.triangle_count() as u64;
    let bytes = triangles.saturating_mul(BUILD_PEAK_BYTES_PER_TRIANGLE);
    let mut probe: Vec<u8> = Vec::new();
    if usize::try_from(bytes).map_or(true, |b| probe.try_reserve_exact(b).is_err()) {
        return Err(format!(
            "out of memory: building the hierarchy of {triangles} triangles needs about {} MiB, which could not be allocated",
            bytes.div_ceil(1 << 20)
        ));
    }
    drop(probe);
    Ok(Part {
        mesh: Arc::new(Mesh::new(Arc::new(m), true)),
        diffuse,
        material,
    })
}
