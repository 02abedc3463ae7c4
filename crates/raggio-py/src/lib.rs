//! raggio for Python: the extension module `raggio._raggio`, which the package
//! `raggio` (python/raggio) wraps. Scenes load through the library's loader (files,
//! strings and dicts alike), render through its `render_passes` on a pool per render
//! with the GIL released, and images encode through its film writers, so that every
//! message, pixel and byte is the command's.

mod dict;
mod render;

use numpy::{PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::IntoPyObjectExt;
use raggio::film::{Encoding, Film, ImageFormat, Tonemap};
use raggio::scene::{Limits, Source, Syntax};
use std::path::{Path, PathBuf};
use std::sync::Arc;

create_exception!(
    _raggio,
    SceneError,
    PyValueError,
    "A scene that cannot be loaded: the message is `raggio check`'s (without its \
     `error: ` prefix); `key`, `file`, `line` and `column` say where, or are None."
);

/// The library's error as a `SceneError` with its attributes.
fn scene_error(py: Python<'_>, e: &raggio::scene::SceneError) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    let v = err.value(py);
    let set = |name: &str, value: PyResult<Py<PyAny>>| {
        // Setting an attribute of a fresh exception instance does not fail.
        let _ = v.setattr(name, value.unwrap_or_else(|_| py.None()));
    };
    set("key", e.key.clone().into_py_any(py));
    // A scene from a dict or a string has no file: its name in messages (`<dict>`,
    // `<string>`, Python's convention for code without one) is not a path.
    let file = Some(e.file.clone()).filter(|f| !(f.starts_with('<') && f.ends_with('>')));
    set("file", file.into_py_any(py));
    set("line", e.pos.map(|p| p.line).into_py_any(py));
    set("column", e.pos.map(|p| p.column).into_py_any(py));
    err
}

/// A loaded, validated scene. Load one with `load_file`, `load_string` or `load_dict`;
/// render it with `render`. Immutable: `render`'s overrides apply to that render only.
#[pyclass(module = "raggio", frozen)]
pub struct Scene {
    pub(crate) scene: Arc<raggio::scene::Scene>,
    /// The name in messages and the summary (the file, `<string>`, `<dict>`).
    name: String,
}

#[pymethods]
impl Scene {
    /// The image width in pixels (a stereo camera's film is wider: see `film_size`).
    #[getter]
    fn width(&self) -> u32 {
        self.scene.image.width
    }

    /// The image height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.scene.image.height
    }

    /// The rendered image's (width, height): the view plane's, or a stereo pair's.
    #[getter]
    fn film_size(&self) -> (u32, u32) {
        self.scene.film_size()
    }

    /// Samples per pixel.
    #[getter]
    fn samples(&self) -> u32 {
        self.scene.image.samples
    }

    /// The AOVs the scene asks for (`[image] aovs`), by name.
    #[getter]
    fn aovs(&self) -> Vec<&'static str> {
        self.scene.image.aovs.iter().map(|a| a.name()).collect()
    }

    /// The scene's warnings, as `raggio check` prints them (without `warning: `).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.scene.warnings.iter().map(|w| w.to_string()).collect()
    }

    /// Every file the load read, in the order first read.
    #[getter]
    fn inputs(&self) -> Vec<PathBuf> {
        self.scene.inputs.clone()
    }

    /// The name the scene is known by in messages.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The summary `raggio check` prints: image, camera, objects, materials, lights,
    /// integrator, then the warnings (`warning: …` lines).
    fn summary(&self) -> String {
        raggio::scene::summary(&self.name, &self.scene)
            + &raggio::scene::warning_lines(&self.scene.warnings)
    }

    fn __repr__(&self) -> String {
        let (w, h) = self.scene.film_size();
        format!(
            "<raggio.Scene {:?}: {w}×{h}, {} spp, {} objects>",
            self.name,
            self.scene.image.samples,
            self.scene.world.objects().len()
        )
    }

    /// The `check` summary as HTML, for notebooks.
    fn _repr_html_(&self) -> String {
        let text = self.summary();
        let escaped = text
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        format!("<pre class=\"raggio-scene\">{escaped}</pre>")
    }
}

impl Scene {
    fn new(scene: raggio::scene::Scene, name: String) -> Scene {
        Scene {
            scene: Arc::new(scene),
            name,
        }
    }
}

/// The budgets of a load: the library's defaults, raised (or lowered) as the command's
/// `--max-texels` and `--max-triangles` do.
fn limits(max_texels: Option<u64>, max_triangles: Option<u64>) -> Limits {
    let d = Limits::default();
    Limits {
        texels: max_texels.unwrap_or(d.texels),
        triangles: max_triangles.unwrap_or(d.triangles),
    }
}

/// Loads and validates a scene file (.toml, .json, or .nff), as `raggio render` does;
/// the files it names resolve against its directory. Raises SceneError. The GIL is
/// released while it loads.
#[pyfunction]
#[pyo3(signature = (path, *, max_texels=None, max_triangles=None))]
fn load_file(
    py: Python<'_>,
    path: PathBuf,
    max_texels: Option<u64>,
    max_triangles: Option<u64>,
) -> PyResult<Scene> {
    let limits = limits(max_texels, max_triangles);
    let loaded = py.detach(|| raggio::scene::Scene::load_with(&path, &limits));
    let scene = loaded.map_err(|e| scene_error(py, &e))?;
    Ok(Scene::new(scene, path.display().to_string()))
}

/// Parses and validates scene text in `format` ("toml", "json" or "nff"); `name` is
/// used in messages and files it names resolve against `directory`. Raises SceneError.
#[pyfunction]
#[pyo3(signature = (text, format="toml", *, name="<string>", directory=None, max_texels=None, max_triangles=None))]
fn load_string(
    py: Python<'_>,
    text: &str,
    format: &str,
    name: &str,
    directory: Option<PathBuf>,
    max_texels: Option<u64>,
    max_triangles: Option<u64>,
) -> PyResult<Scene> {
    let syntax = match format.to_ascii_lowercase().as_str() {
        "toml" => Syntax::Toml,
        "json" => Syntax::Json,
        "nff" => Syntax::Nff,
        _ => {
            return Err(PyValueError::new_err(format!(
                "format: expected \"toml\", \"json\" or \"nff\", found {format:?}"
            )))
        }
    };
    let source = Source::new(name, directory.unwrap_or_else(|| PathBuf::from(".")))
        .with_limits(limits(max_texels, max_triangles));
    let loaded = raggio::scene::Scene::parse_source(text, syntax, &source);
    let scene = loaded.map_err(|e| scene_error(py, &e))?;
    Ok(Scene::new(scene, name.to_owned()))
}

/// Validates a scene given as a dict: the same document as a TOML or JSON scene file,
/// with the same keys, defaults and messages (errors name the key, with no line). A
/// mesh object may give its triangles as numpy arrays: `vertices` (N, 3) and `faces`
/// (M, 3), optionally `normals` (N, 3) and `uv` (N, 2). Raises SceneError.
#[pyfunction]
#[pyo3(signature = (d, *, directory=None, max_texels=None, max_triangles=None))]
fn load_dict(
    py: Python<'_>,
    d: &Bound<'_, PyAny>,
    directory: Option<PathBuf>,
    max_texels: Option<u64>,
    max_triangles: Option<u64>,
) -> PyResult<Scene> {
    let doc = match dict::convert(d, "", 0) {
        Ok(doc) => doc,
        Err(dict::Failure::Scene(e)) => return Err(scene_error(py, &e)),
        Err(dict::Failure::Python(e)) => return Err(e),
    };
    let source = Source::new(
        dict::DICT_NAME,
        directory.unwrap_or_else(|| PathBuf::from(".")),
    )
    .with_limits(limits(max_texels, max_triangles));
    let loaded = raggio::scene::Scene::from_doc(doc, &source);
    let scene = loaded.map_err(|e| scene_error(py, &e))?;
    Ok(Scene::new(scene, dict::DICT_NAME.to_owned()))
}

/// A float (H, W, 3) array as a film, and the encoding to write it with.
fn film_of(
    array: &Bound<'_, PyAny>,
    scene: Option<&Scene>,
    exposure: Option<f64>,
    tonemap: Option<&str>,
) -> PyResult<(Film, Encoding)> {
    let py = array.py();
    let numpy = py.import("numpy")?;
    let shape_err = || {
        PyValueError::new_err(
            "expected an (H, W, 3) array of floats (linear RGB, as `render` returns)",
        )
    };
    let a = array.cast::<PyUntypedArray>().map_err(|_| shape_err())?;
    let [h, w, 3] = *a.shape() else {
        return Err(shape_err());
    };
    if a.dtype().getattr("kind")?.extract::<String>()? != "f" {
        return Err(shape_err());
    }
    // One copy, into the film, as f32 (a float32 C-contiguous array goes straight).
    let a = numpy.call_method1("ascontiguousarray", (array, "float32"))?;
    let a = a.cast::<numpy::PyArray3<f32>>()?;
    let ro = a.readonly();
    let flat = ro
        .as_slice()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let pixels: Vec<[f32; 3]> = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let (w, h) = (
        u32::try_from(w).map_err(|_| shape_err())?,
        u32::try_from(h).map_err(|_| shape_err())?,
    );
    let film = Film::from_pixels(w, h, pixels).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let mut encoding = scene.map(|s| s.scene.encoding).unwrap_or_default();
    if let Some(x) = exposure {
        if !x.is_finite() {
            return Err(PyValueError::new_err(format!(
                "exposure: must be finite, found {x}"
            )));
        }
        encoding.exposure = x;
    }
    if let Some(t) = tonemap {
        encoding.tonemap = Tonemap::from_name(t).ok_or_else(|| {
            PyValueError::new_err(format!(
                "tonemap: unknown value {t:?}; expected one of: {}",
                Tonemap::NAMES.join(", ")
            ))
        })?;
    }
    Ok((film, encoding))
}

/// Writes a linear (H, W, 3) float image, as `render` returns it, to `path`: .png
/// (8-bit sRGB, or 16-bit with the scene's `bit_depth = 16`), .jpg/.jpeg, .pfm or .exr,
/// with the command's encoders. PNG and JPEG go through the scene's exposure, tone
/// mapping and transfer curve (the defaults without `scene`); `exposure` (stops) and
/// `tonemap` ("clamp", "reinhard", "aces") override them. The file is written beside
/// `path` and then put in place, so it is never half-written.
#[pyfunction]
#[pyo3(signature = (path, array, *, scene=None, exposure=None, tonemap=None))]
fn write_image(
    py: Python<'_>,
    path: PathBuf,
    array: &Bound<'_, PyAny>,
    scene: Option<PyRef<'_, Scene>>,
    exposure: Option<f64>,
    tonemap: Option<&str>,
) -> PyResult<()> {
    let format = ImageFormat::from_path(&path).ok_or_else(|| {
        PyValueError::new_err(format!(
            "{}: unknown image format; use .png, .jpg, .pfm or .exr",
            path.display()
        ))
    })?;
    let (film, encoding) = film_of(array, scene.as_deref(), exposure, tonemap)?;
    py.detach(|| {
        let bytes = film
            .encode(format, &encoding)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        put_in_place(&path, &bytes)
            .map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))
    })
}

/// Writes `bytes` to a temporary file in `path`'s directory and renames it to `path`.
fn put_in_place(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// The bytes of the PNG `write_image` would write for `array` (used by `show`).
#[pyfunction]
#[pyo3(signature = (array, *, scene=None, exposure=None, tonemap=None))]
fn encode_png<'py>(
    py: Python<'py>,
    array: &Bound<'py, PyAny>,
    scene: Option<PyRef<'py, Scene>>,
    exposure: Option<f64>,
    tonemap: Option<&str>,
) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
    let (film, encoding) = film_of(array, scene.as_deref(), exposure, tonemap)?;
    let bytes = py
        .detach(|| film.encode(ImageFormat::Png, &encoding))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(pyo3::types::PyBytes::new(py, &bytes))
}

#[pymodule]
fn _raggio(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let scene_error = py.get_type::<SceneError>();
    for attr in ["key", "file", "line", "column"] {
        scene_error.setattr(attr, py.None())?;
    }
    scene_error.setattr("__module__", "raggio")?;
    m.add("SceneError", scene_error)?;
    m.add_class::<Scene>()?;
    m.add_function(wrap_pyfunction!(load_file, m)?)?;
    m.add_function(wrap_pyfunction!(load_string, m)?)?;
    m.add_function(wrap_pyfunction!(load_dict, m)?)?;
    m.add_function(wrap_pyfunction!(render::render, m)?)?;
    m.add_function(wrap_pyfunction!(write_image, m)?)?;
    m.add_function(wrap_pyfunction!(encode_png, m)?)?;
    m.add("AOVS", raggio::film::Aov::ALL.map(|a| a.name()).to_vec())?;
    Ok(())
}
