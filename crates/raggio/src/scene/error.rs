//! Scene errors that name the file, the line and the key.

use std::fmt;

/// A position in a scene file, 1-based.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Pos {
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub column: usize,
}

/// What is wrong with a scene, and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The file (or the name given to a string being parsed).
    pub file: String,
    /// Where in the file, when known (not for a file that cannot be read).
    pub pos: Option<Pos>,
    /// The key at fault as a path (`objects[1].radius`), when there is one.
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl SceneError {
    pub(crate) fn new(
        file: &str,
        pos: Option<Pos>,
        key: Option<&str>,
        message: impl Into<String>,
    ) -> SceneError {
        SceneError {
            file: file.to_owned(),
            pos,
            key: key.filter(|k| !k.is_empty()).map(str::to_owned),
            message: message.into(),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(p) = self.pos {
            write!(f, ":{}:{}", p.line, p.column)?;
        }
        if let Some(k) = &self.key {
            write!(f, ": key `{k}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for SceneError {}
