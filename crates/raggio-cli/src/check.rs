//! `raggio check`: validate a scene and summarise it (the summary is the library's,
//! `raggio::scene::summary`, which the Python package shows too).

use crate::stream;
use crate::{Failure, Stop};
use raggio::scene::{Limits, Scene, Warning};
use std::path::Path;

pub fn run(path: &Path, limits: &Limits) -> Result<(), Stop> {
    // `-` is standard input, named `<stdin>` as `render` names it.
    let (scene, shown) = if path.as_os_str() == "-" {
        let name = "<stdin>";
        let scene = Scene::read_reporting(std::io::stdin().lock(), name, limits, None);
        (scene, Path::new(name))
    } else {
        (Scene::load_with(path, limits), path)
    };
    let scene = scene.map_err(|e| Failure(e.to_string()))?;
    stream::out(&raggio::scene::summary(
        &shown.display().to_string(),
        &scene,
    ))?;
    warn(&scene.warnings)?;
    Ok(())
}

/// Writes the scene's warnings to standard error, one `warning: …` line each. `check`
/// writes them after its summary, `render` before it renders (with `--quiet` too: like
/// an error, a warning is about the scene, not the progress).
pub fn warn(warnings: &[Warning]) -> Result<(), Stop> {
    let text = raggio::scene::warning_lines(warnings);
    if !text.is_empty() {
        stream::err(&text)?;
    }
    Ok(())
}
