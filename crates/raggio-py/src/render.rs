//! `raggio.render`: the library's `render_passes` on a scoped thread with the GIL
//! released, while the calling thread watches it: every few tens of milliseconds it
//! takes the GIL back briefly to check for signals (Ctrl-C) and to call the progress
//! callback, and cancels the render through the library's progress callback when
//! either raises. Python code runs only on the calling thread.

use crate::Scene;
use numpy::ndarray::Array3;
use numpy::IntoPyArray;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use raggio::film::{Aov, Film};
use raggio::render::{
    render_passes, Ended, Flow, Passes, Progress, RenderError, RenderOptions, MAX_THREADS,
};
use std::borrow::Cow;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::Duration;

/// How often the calling thread looks at signals and progress: often enough that
/// Ctrl-C stops a render within a fraction of a second, rarely enough to cost nothing.
const WATCH: Duration = Duration::from_millis(20);

/// The scene with this render's overrides, as the command applies `--width`,
/// `--height` and `--samples`, and the AOVs asked for.
fn overridden<'a>(
    scene: &'a raggio::scene::Scene,
    spp: Option<u32>,
    width: Option<u32>,
    height: Option<u32>,
    aovs: Option<&[Aov]>,
) -> PyResult<Cow<'a, raggio::scene::Scene>> {
    let mut scene = Cow::Borrowed(scene);
    if width.is_some() || height.is_some() {
        let flags = match (width, height) {
            (Some(w), Some(h)) => format!("width={w}, height={h}"),
            (Some(w), None) => format!("width={w}"),
            (_, h) => format!("height={}", h.unwrap_or_default()),
        };
        let fail = |m: String| PyValueError::new_err(format!("{flags}: {m}"));
        if width == Some(0) || height == Some(0) {
            return Err(fail("width and height must be at least 1".to_owned()));
        }
        scene.to_mut().set_resolution(width, height).map_err(fail)?;
    }
    if let Some(n) = spp {
        scene
            .to_mut()
            .set_samples(n)
            .map_err(|m| PyValueError::new_err(format!("spp: {m}")))?;
    }
    if let Some(a) = aovs {
        if scene.image.aovs != a {
            scene.to_mut().image.aovs = a.to_vec();
        }
    }
    Ok(scene)
}

/// The AOVs named in `names`, refused as the scene key `[image] aovs` refuses them: an
/// unknown name, or one listed twice.
fn aovs_of(names: &[String]) -> PyResult<Vec<Aov>> {
    let mut out: Vec<Aov> = Vec::new();
    for n in names {
        let a = Aov::from_name(n).ok_or_else(|| {
            let all: Vec<&str> = Aov::ALL.iter().map(|a| a.name()).collect();
            PyValueError::new_err(format!(
                "aovs: unknown AOV {n:?}; expected any of: {}",
                all.join(", ")
            ))
        })?;
        if out.contains(&a) {
            return Err(PyValueError::new_err(format!(
                "aovs: {n:?} is listed twice"
            )));
        }
        out.push(a);
    }
    Ok(out)
}

/// The film's colour as a float32 (H, W, 3) array, row 0 at the top: the values the
/// PFM writer writes (it writes the same `Film::pixels`, bottom row first).
fn colour<'py>(py: Python<'py>, film: &Film) -> PyResult<Bound<'py, PyAny>> {
    let (w, h) = (film.width() as usize, film.height() as usize);
    let flat: Vec<f32> = film.pixels().as_flattened().to_vec();
    let a = Array3::from_shape_vec((h, w, 3), flat)
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// The film's AOV layers as float32 (H, W, C) arrays by name (C is 1 for depth and
/// object_id, 3 for the others, as the film keeps them).
fn layers<'py>(py: Python<'py>, film: &Film) -> PyResult<Bound<'py, PyDict>> {
    let (w, h) = (film.width() as usize, film.height() as usize);
    let out = PyDict::new(py);
    for layer in film.layers() {
        let c = layer.aov.channels();
        let a = Array3::from_shape_vec((h, w, c), layer.data.clone())
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        out.set_item(layer.aov.name(), a.into_pyarray(py))?;
    }
    Ok(out)
}

/// The core of `raggio.render` (which adds the progress bars): renders `scene` and
/// returns a float32 (H, W, 3) array, or `(array, {name: array})` with `aovs`.
/// `progress`, if given, is called as `progress(done, total)` from this thread.
#[pyfunction]
#[pyo3(signature = (scene, *, spp=None, seed=0, threads=0, width=None, height=None, progress=None, aovs=None, time_limit=None))]
#[allow(clippy::too_many_arguments)]
pub fn render<'py>(
    py: Python<'py>,
    scene: PyRef<'py, Scene>,
    spp: Option<u32>,
    seed: u64,
    threads: usize,
    width: Option<u32>,
    height: Option<u32>,
    progress: Option<Bound<'py, PyAny>>,
    aovs: Option<Vec<String>>,
    time_limit: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    if threads > MAX_THREADS {
        return Err(PyValueError::new_err(format!(
            "threads: must be at most {MAX_THREADS}, found {threads}"
        )));
    }
    let time_limit = time_limit
        .map(|t| {
            Passes::time_limit_of(t)
                .map_err(|e| PyValueError::new_err(format!("time_limit: {e}, found {t}")))
        })
        .transpose()?;
    let wanted = aovs.as_deref().map(aovs_of).transpose()?;
    let scene = overridden(&scene.scene, spp, width, height, wanted.as_deref())?;
    let options = RenderOptions {
        threads,
        seed,
        ..RenderOptions::default()
    };
    // One pass, or as many as fit in the time limit (the command's --time-limit).
    let passes = match time_limit {
        Some(_) => Passes {
            max: None,
            time_limit,
        },
        None => Passes::default(),
    };

    let cancel = AtomicBool::new(false);
    let done = AtomicU64::new(0);
    let total = AtomicU64::new(0);
    let on_progress = |p: Progress| {
        let per_pass = p.tiles_total as u64;
        let passes = u64::from(p.passes.unwrap_or(p.pass));
        done.store(
            u64::from(p.pass - 1) * per_pass + p.tiles_done as u64,
            Ordering::Relaxed,
        );
        total.store(per_pass * passes, Ordering::Relaxed);
        match cancel.load(Ordering::Relaxed) {
            true => Flow::Cancel,
            false => Flow::Continue,
        }
    };
    let scene_ref: &raggio::scene::Scene = &scene;
    let progress = progress.map(Bound::unbind);
    // Whatever Python raised while watching (KeyboardInterrupt, the callback's error).
    let mut raised: Option<PyErr> = None;
    let rendered = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = mpsc::channel();
            s.spawn(move || {
                let r = render_passes(scene_ref, &options, &passes, &on_progress, &mut |_| {
                    Flow::Continue
                });
                // The receiver waits for this; it cannot be gone.
                let _ = tx.send(r);
            });
            let mut shown = (u64::MAX, u64::MAX);
            loop {
                match rx.recv_timeout(WATCH) {
                    Ok(r) => {
                        if let (Some(cb), None) = (&progress, &raised) {
                            // The last call says the render is complete.
                            let t = total.load(Ordering::Relaxed);
                            if shown != (t, t) {
                                Python::attach(|py| {
                                    if let Err(e) = cb.bind(py).call1((t, t)) {
                                        raised = Some(e);
                                    }
                                });
                            }
                        }
                        return r;
                    }
                    Err(mpsc::RecvTimeoutError::Timeout) => {}
                    Err(mpsc::RecvTimeoutError::Disconnected) => {
                        return Err(RenderError::Threads("the render thread died".to_owned()))
                    }
                }
                if raised.is_some() {
                    continue;
                }
                Python::attach(|py| {
                    if let Err(e) = py.check_signals() {
                        raised = Some(e);
                        return;
                    }
                    if let Some(cb) = &progress {
                        let now = (done.load(Ordering::Relaxed), total.load(Ordering::Relaxed));
                        if now != shown && now.1 > 0 {
                            shown = now;
                            if let Err(e) = cb.bind(py).call1(now) {
                                raised = Some(e);
                            }
                        }
                    }
                });
                if raised.is_some() {
                    cancel.store(true, Ordering::Relaxed);
                }
            }
        })
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let rendered = rendered.map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    if rendered.ended == Ended::Cancelled {
        // Only this function cancels, and it raised above.
        return Err(PyRuntimeError::new_err("render cancelled"));
    }
    let image = colour(py, &rendered.film)?;
    match aovs {
        None => Ok(image),
        Some(_) => {
            let layers = layers(py, &rendered.film)?;
            Ok((image, layers).into_pyobject(py)?.into_any())
        }
    }
}
