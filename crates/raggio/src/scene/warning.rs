//! Scene warnings: settings that load but do not do what they say, and scenes that
//! will render black. The loader collects them in [`Scene::warnings`](super::Scene);
//! the library never prints them (the `raggio` command does, to stderr).

use super::error::{write_located, Pos, SceneError};
use std::fmt;

/// Something in a scene that loads but is probably not what was meant, and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// The file (or the name given to a string being parsed).
    pub file: String,
    /// Where in the file, when the warning is about one key or table.
    pub pos: Option<Pos>,
    /// The key as a path (`lights[1].samples`), when there is one.
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl Warning {
    /// A warning about the whole scene `file`: no position, no key.
    pub(crate) fn scene(file: &str, message: impl Into<String>) -> Warning {
        Warning {
            file: file.to_owned(),
            pos: None,
            key: None,
            message: message.into(),
        }
    }
}

/// The loader builds warnings as it builds errors (`Fields::error`), with the key's
/// path and position.
impl From<SceneError> for Warning {
    fn from(e: SceneError) -> Warning {
        Warning {
            file: e.file,
            pos: e.pos,
            key: e.key,
            message: e.message,
        }
    }
}

/// The warnings as `raggio check` prints them after its summary (and a notebook's
/// summary shows them): a `warning: …` line each, whatever control characters the
/// scene's names hold escaped once more, as every line the command prints is.
pub fn warning_lines(warnings: &[Warning]) -> String {
    warnings
        .iter()
        .map(|w| format!("warning: {}\n", super::escape_controls(&w.to_string())))
        .collect()
}

/// One line, escaped as [`SceneError`]'s is.
impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_located(f, &self.file, self.pos, self.key.as_deref(), &self.message)
    }
}
