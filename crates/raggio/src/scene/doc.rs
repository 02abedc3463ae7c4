//! Scene documents built in memory rather than parsed from text: the Python package's
//! `load_dict`. A [`Doc`] is the same tree the TOML and JSON readers make, so the one
//! loader reads it and its errors name the same keys; it has no positions, and neither
//! have its errors and warnings.

use super::error::{Pos, SceneError};
use super::node::{Node, Shared, Value};
use super::{load, Scene, Source};
use std::sync::Arc;

/// A value of a scene document, as a TOML or JSON file would hold it.
#[derive(Clone)]
pub enum Doc {
    /// Key–value pairs, in order (a key given twice is an error, as in JSON).
    Table(Vec<(String, Doc)>),
    /// A list.
    Array(Vec<Doc>),
    /// An integer.
    Integer(i64),
    /// A float.
    Float(f64),
    /// A string.
    Str(String),
    /// A boolean.
    Bool(bool),
    /// No value (JSON's null).
    Null,
    /// A numeric array held elsewhere (a numpy array), which the loader reads only
    /// where the schema takes one: a mesh's `vertices`, `faces`, `normals` and `uv`
    /// (`docs/scene-format.md`, *Meshes from arrays*).
    Matrix(Arc<dyn Matrix>),
}

/// Whether an array holds floats or integers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NumKind {
    /// Floating point (float32, float64).
    Float,
    /// Integers, signed or not.
    Integer,
    /// Anything else (booleans, complex numbers, objects): accepted nowhere.
    Other,
}

/// A numeric array of any shape, read by the loader at most once and straight into the
/// mesh's own arrays, so a mesh from memory is copied once. The loader checks
/// [`Matrix::kind`] and [`Matrix::shape`] before it asks for the rows, which an
/// implementation may therefore assume.
pub trait Matrix: Send + Sync {
    /// The shape, outermost first (`[N, 3]` for N points).
    fn shape(&self) -> Vec<usize>;
    /// The element type's name, for messages (`float32`, `int64`, …).
    fn dtype(&self) -> String;
    /// Floats, integers or neither.
    fn kind(&self) -> NumKind;
    /// The rows of an (N, 3) float array, rounded to `f32` as mesh files' doubles are.
    fn rows3_f32(&self) -> Vec<[f32; 3]>;
    /// The rows of an (N, 2) float array, rounded to `f32`.
    fn rows2_f32(&self) -> Vec<[f32; 2]>;
    /// The rows of an (M, 3) integer array as vertex indices, or the first row with a
    /// value outside `u32` and that value.
    fn rows3_u32(&self) -> Result<Vec<[u32; 3]>, (usize, i128)>;
}

impl std::fmt::Debug for Doc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Doc::Table(t) => f
                .debug_map()
                .entries(t.iter().map(|(k, v)| (k, v)))
                .finish(),
            Doc::Array(a) => f.debug_list().entries(a).finish(),
            Doc::Integer(i) => write!(f, "{i}"),
            Doc::Float(x) => write!(f, "{x:?}"),
            Doc::Str(s) => write!(f, "{s:?}"),
            Doc::Bool(b) => write!(f, "{b}"),
            Doc::Null => f.write_str("null"),
            Doc::Matrix(m) => write!(f, "Matrix({:?} {})", m.shape(), m.dtype()),
        }
    }
}

/// Where every value of a document is: nowhere. Line 0 is no line of a file; the
/// positions are taken out of the errors before they leave [`Scene::from_doc`].
const NOWHERE: Pos = Pos { line: 0, column: 0 };

fn node(doc: Doc) -> Node {
    let value = match doc {
        Doc::Table(t) => Value::Table(t.into_iter().map(|(k, v)| (k, NOWHERE, node(v))).collect()),
        Doc::Array(a) => Value::Array(a.into_iter().map(node).collect()),
        Doc::Integer(i) => Value::Integer(i),
        Doc::Float(x) => Value::Float(x),
        Doc::Str(s) => Value::Str(s),
        Doc::Bool(b) => Value::Bool(b),
        Doc::Null => Value::Null,
        Doc::Matrix(m) => Value::Matrix(Shared(m)),
    };
    Node {
        value,
        pos: NOWHERE,
    }
}

/// The first key given twice in a table, with the table's path: a dict cannot have
/// one, but a [`Doc`] can, and the files' readers refuse them.
fn duplicate(doc: &Doc, path: &mut String) -> Option<String> {
    match doc {
        Doc::Table(t) => {
            let mut seen = std::collections::HashSet::new();
            for (k, v) in t {
                let outer = path.len();
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
                if !seen.insert(k.as_str()) {
                    return Some(path.clone());
                }
                if let Some(p) = duplicate(v, path) {
                    return Some(p);
                }
                path.truncate(outer);
            }
            None
        }
        Doc::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                let outer = path.len();
                path.push_str(&format!("[{i}]"));
                if let Some(p) = duplicate(v, path) {
                    return Some(p);
                }
                path.truncate(outer);
            }
            None
        }
        _ => None,
    }
}

impl Scene {
    /// Validates and builds a scene from a document in memory (the Python package's
    /// dict), with the schema and the messages of scene files; `source` names it in
    /// messages and resolves the files it names. Errors and warnings have no position.
    pub fn from_doc(doc: Doc, source: &Source) -> Result<Scene, SceneError> {
        if let Some(key) = duplicate(&doc, &mut String::new()) {
            return Err(SceneError::new(source, None, Some(&key), "duplicate key"));
        }
        let root = node(doc);
        let mut scene = load::scene(&root, source)
            .map_err(|e| SceneError { pos: None, ..e })?
            .with_usage(source);
        for w in &mut scene.warnings {
            w.pos = None;
        }
        Ok(scene)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row-major array in memory, as the Python package's numpy arrays are.
    struct Rows {
        shape: Vec<usize>,
        data: Vec<f64>,
        kind: NumKind,
    }

    impl Matrix for Rows {
        fn shape(&self) -> Vec<usize> {
            self.shape.clone()
        }
        fn dtype(&self) -> String {
            match self.kind {
                NumKind::Float => "float64".into(),
                _ => "int64".into(),
            }
        }
        fn kind(&self) -> NumKind {
            self.kind
        }
        fn rows3_f32(&self) -> Vec<[f32; 3]> {
            self.data
                .chunks_exact(3)
                .map(|c| [c[0] as f32, c[1] as f32, c[2] as f32])
                .collect()
        }
        fn rows2_f32(&self) -> Vec<[f32; 2]> {
            self.data
                .chunks_exact(2)
                .map(|c| [c[0] as f32, c[1] as f32])
                .collect()
        }
        fn rows3_u32(&self) -> Result<Vec<[u32; 3]>, (usize, i128)> {
            let mut out = Vec::new();
            for (i, c) in self.data.chunks_exact(3).enumerate() {
                let mut t = [0; 3];
                for (o, &v) in t.iter_mut().zip(c) {
                    *o = u32::try_from(v as i64).map_err(|_| (i, v as i128))?;
                }
                out.push(t);
            }
            Ok(out)
        }
    }

    fn m(shape: &[usize], data: &[f64], kind: NumKind) -> Doc {
        Doc::Matrix(Arc::new(Rows {
            shape: shape.to_vec(),
            data: data.to_vec(),
            kind,
        }))
    }

    fn t(entries: Vec<(&str, Doc)>) -> Doc {
        Doc::Table(
            entries
                .into_iter()
                .map(|(k, v)| (k.to_owned(), v))
                .collect(),
        )
    }

    fn scene_with(object: Doc) -> Doc {
        let image = t(vec![
            ("width", Doc::Integer(4)),
            ("height", Doc::Integer(4)),
        ]);
        let flat = t(vec![
            ("type", Doc::Str("flat".into())),
            ("color", Doc::Array(vec![Doc::Float(1.0); 3])),
        ]);
        t(vec![
            ("image", image),
            ("materials", t(vec![("m", flat)])),
            ("objects", Doc::Array(vec![object])),
        ])
    }

    fn load(doc: Doc) -> Result<Scene, SceneError> {
        Scene::from_doc(doc, &Source::new("<dict>", "."))
    }

    fn triangle(faces: &[f64]) -> Doc {
        t(vec![
            ("type", Doc::Str("mesh".into())),
            ("material", Doc::Str("m".into())),
            (
                "vertices",
                m(
                    &[3, 3],
                    &[0., 0., 0., 1., 0., 0., 0., 1., 0.],
                    NumKind::Float,
                ),
            ),
            ("faces", m(&[faces.len() / 3, 3], faces, NumKind::Integer)),
        ])
    }

    #[test]
    fn a_mesh_from_arrays_loads_with_its_triangles() {
        let s = load(scene_with(triangle(&[0., 1., 2.]))).unwrap();
        assert_eq!(s.world.objects().len(), 1);
    }

    #[test]
    fn errors_name_the_key_and_have_no_position() {
        let e = load(scene_with(triangle(&[0., 1., 3.]))).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("objects[0].faces"));
        assert_eq!(e.pos, None);
        assert_eq!(
            e.to_string(),
            "<dict>: key `objects[0].faces`: triangle 0: vertex index 3 out of range (there are 3 vertices)"
        );
        let e = load(scene_with(triangle(&[0., 1., -1.]))).unwrap_err();
        assert!(e.message.contains("vertex index -1 out of range"), "{e}");
        let e = load(t(vec![("image", t(vec![("width", Doc::Integer(0))]))])).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("image.width"));
        assert_eq!(e.pos, None);
    }

    #[test]
    fn a_key_given_twice_is_refused() {
        let doc = t(vec![
            ("image", t(vec![("width", Doc::Integer(4))])),
            ("image", Doc::Null),
        ]);
        let e = load(doc).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("image"));
        assert_eq!(e.message, "duplicate key");
    }

    #[test]
    fn arrays_outside_meshes_are_refused_by_type() {
        let sphere = t(vec![
            ("type", Doc::Str("sphere".into())),
            ("center", m(&[1, 3], &[0., 0., 0.], NumKind::Float)),
            ("radius", Doc::Float(1.0)),
            ("material", Doc::Str("m".into())),
        ]);
        let e = load(scene_with(sphere)).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("objects[0].center"));
        assert!(e.message.contains("a numeric array"), "{e}");
    }
}
