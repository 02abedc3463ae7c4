//! A Python dict as the scene document the TOML and JSON readers make
//! ([`raggio::scene::Doc`]), so that the library's one loader validates it and its errors
//! name the same keys. Numpy arrays of two or more dimensions stay numpy arrays
//! ([`NpMatrix`]), read by the loader once, straight into the mesh.

use numpy::{PyArray2, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use raggio::scene::{Doc, Matrix, NumKind, SceneError};
use std::sync::Arc;

/// Deeper nesting than this is refused, as the JSON reader refuses it: a dict that holds
/// itself would otherwise recurse until the stack overflows.
const MAX_DEPTH: usize = 128;

/// The name of a dict document in messages.
pub const DICT_NAME: &str = "<dict>";

/// An error about the value at `path` of the dict (no position: a dict has no lines).
fn error(path: &str, message: impl Into<String>) -> SceneError {
    SceneError {
        file: DICT_NAME.to_owned(),
        pos: None,
        key: (!path.is_empty()).then(|| path.to_owned()),
        message: message.into(),
    }
}

fn join(path: &str, key: &str) -> String {
    match path.is_empty() {
        true => key.to_owned(),
        false => format!("{path}.{key}"),
    }
}

/// The type's name of `v` for messages (`set`, `complex`, `numpy.ndarray`).
fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .qualname()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".to_owned())
}

/// Converts the dict (or any value of it) at `path`. Python errors other than the
/// document's own (a `__float__` that raises) come back as they are.
pub fn convert(v: &Bound<'_, PyAny>, path: &str, depth: usize) -> Result<Doc, Failure> {
    if depth > MAX_DEPTH {
        return Err(error("", format!("nested deeper than {MAX_DEPTH} levels")).into());
    }
    let py = v.py();
    if v.is_none() {
        return Ok(Doc::Null);
    }
    // A bool is an int in Python: asked first.
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(Doc::Bool(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        return match v.extract::<i64>() {
            Ok(i) => Ok(Doc::Integer(i)),
            Err(_) => Err(error(
                path,
                format!(
                    "integer beyond the 64-bit range (±9223372036854775807): `{}`",
                    v.str().map(|s| s.to_string()).unwrap_or_default()
                ),
            )
            .into()),
        };
    }
    if let Ok(f) = v.cast::<PyFloat>() {
        return Ok(Doc::Float(f.value()));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Doc::Str(s.extract::<String>()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut entries = Vec::with_capacity(d.len());
        for (k, item) in d.iter() {
            let Ok(key) = k.cast::<PyString>() else {
                return Err(error(
                    path,
                    format!(
                        "keys must be strings, found {} `{}`",
                        type_name(&k),
                        k.repr().map(|s| s.to_string()).unwrap_or_default()
                    ),
                )
                .into());
            };
            let key = key.extract::<String>()?;
            let value = convert(&item, &join(path, &key), depth + 1)?;
            entries.push((key, value));
        }
        return Ok(Doc::Table(entries));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            items.push(convert(&item?, &format!("{path}[{i}]"), depth + 1)?);
        }
        return Ok(Doc::Array(items));
    }
    if let Ok(a) = v.cast::<PyUntypedArray>() {
        // A vector (`center = np.array([0, 1, 0])`) or a scalar is what a list or a
        // number would be; only meshes take arrays of more dimensions.
        if a.ndim() < 2 {
            return convert(&v.call_method0("tolist")?, path, depth + 1);
        }
        return Ok(Doc::Matrix(Arc::new(NpMatrix::new(a)?)));
    }
    let numpy = py.import("numpy")?;
    if v.is_instance(&numpy.getattr("generic")?)? {
        // A numpy scalar (`np.float32(0.5)`, `np.int64(3)`): its Python value.
        return convert(&v.call_method0("item")?, path, depth + 1);
    }
    let os = py.import("os")?;
    if v.is_instance(&os.getattr("PathLike")?)? {
        return convert(&os.call_method1("fspath", (v,))?, path, depth + 1);
    }
    Err(error(
        path,
        format!(
            "unsupported value of type {}: expected a dict, list, tuple, str, int, float, bool, None or numpy array",
            type_name(v)
        ),
    )
    .into())
}

/// Why a dict could not be converted: the document is wrong, or Python raised.
pub enum Failure {
    Scene(SceneError),
    Python(PyErr),
}

impl From<SceneError> for Failure {
    fn from(e: SceneError) -> Failure {
        Failure::Scene(e)
    }
}

impl From<PyErr> for Failure {
    fn from(e: PyErr) -> Failure {
        Failure::Python(e)
    }
}

/// A mesh's triangles, or the first with an index outside `u32` and that index.
type Indices = Result<Vec<[u32; 3]>, (usize, i128)>;

/// A numpy array of two or more dimensions in a scene dict: held, not copied, until the
/// loader reads its rows into the mesh's arrays (the one copy).
pub struct NpMatrix {
    array: Py<PyUntypedArray>,
    shape: Vec<usize>,
    dtype: String,
    kind: NumKind,
}

impl NpMatrix {
    fn new(a: &Bound<'_, PyUntypedArray>) -> PyResult<NpMatrix> {
        let dtype = a.getattr("dtype")?;
        let name: String = dtype.getattr("name")?.extract()?;
        let kind = match name.as_str() {
            "float32" | "float64" => NumKind::Float,
            "int8" | "int16" | "int32" | "int64" | "uint8" | "uint16" | "uint32" | "uint64" => {
                NumKind::Integer
            }
            _ => NumKind::Other,
        };
        let mut array = a.clone();
        if kind != NumKind::Other && !dtype.getattr("isnative")?.extract::<bool>()? {
            // Rust reads native byte order only: a big-endian array is converted first
            // (the one case of two copies; numpy makes native arrays by default).
            let native = dtype.call_method1("newbyteorder", ("=",))?;
            array = a.call_method1("astype", (native,))?.cast_into()?;
        }
        Ok(NpMatrix {
            array: array.unbind(),
            shape: a.shape().to_vec(),
            dtype: name,
            kind,
        })
    }

    /// The rows of the (N, K) array as `[T; K]`, each element converted by `f` (or the
    /// first row with an element `f` refuses); `None` if the array's elements are not
    /// `E`. The strides are followed, so a view or a Fortran-ordered array is read in
    /// place, not copied first.
    #[allow(clippy::type_complexity)]
    fn rows<E, T, const K: usize>(
        &self,
        f: impl Fn(E) -> Option<T>,
    ) -> Option<Result<Vec<[T; K]>, (usize, E)>>
    where
        E: numpy::Element + Copy,
        T: Copy + Default,
    {
        Python::attach(|py| {
            let a = self.array.bind(py).cast::<PyArray2<E>>().ok()?;
            let view = a.readonly();
            let view = view.as_array();
            let mut out = Vec::with_capacity(view.nrows());
            for (i, r) in view.rows().into_iter().enumerate() {
                let mut row = [T::default(); K];
                for (o, &e) in row.iter_mut().zip(r.iter()) {
                    match f(e) {
                        Some(v) => *o = v,
                        None => return Some(Err((i, e))),
                    }
                }
                out.push(row);
            }
            Some(Ok(out))
        })
    }

    fn floats<const K: usize>(&self) -> Vec<[f32; K]> {
        // f64 rounds to the nearest f32, as a PLY file's doubles do. The loader asks
        // only after `kind` said float32 or float64, which `new` made native.
        if let Some(Ok(r)) = self.rows::<f32, f32, K>(Some) {
            return r;
        }
        match self.rows::<f64, f32, K>(|x| Some(x as f32)) {
            Some(Ok(r)) => r,
            _ => Vec::new(),
        }
    }

    fn indices<E>(&self) -> Option<Indices>
    where
        E: numpy::Element + Copy + Into<i128>,
    {
        let rows = self.rows::<E, u32, 3>(|e| u32::try_from(e.into()).ok())?;
        Some(rows.map_err(|(i, e)| (i, e.into())))
    }
}

impl Matrix for NpMatrix {
    fn shape(&self) -> Vec<usize> {
        self.shape.clone()
    }

    fn dtype(&self) -> String {
        self.dtype.clone()
    }

    fn kind(&self) -> NumKind {
        self.kind
    }

    fn rows3_f32(&self) -> Vec<[f32; 3]> {
        self.floats::<3>()
    }

    fn rows2_f32(&self) -> Vec<[f32; 2]> {
        self.floats::<2>()
    }

    fn rows3_u32(&self) -> Indices {
        // Checked as they are copied: a negative index is out of range as one past
        // the end is.
        None.or_else(|| self.indices::<i64>())
            .or_else(|| self.indices::<i32>())
            .or_else(|| self.indices::<u32>())
            .or_else(|| self.indices::<u64>())
            .or_else(|| self.indices::<i16>())
            .or_else(|| self.indices::<u16>())
            .or_else(|| self.indices::<i8>())
            .or_else(|| self.indices::<u8>())
            .unwrap_or(Ok(Vec::new()))
    }
}
