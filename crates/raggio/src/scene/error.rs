//! Scene errors that name the file, the line and the key.

use super::echo;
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

/// One line, whatever the parts hold: the file name, the key path and the message have
/// their control characters escaped (a key or a file name may hold a newline), and the
/// key path, which may hold a 10 MB key, is cut short (see [`escape_controls`](super::escape_controls)).
impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_located(f, &self.file, self.pos, self.key.as_deref(), &self.message)
    }
}

/// `file:line:column: key `k`: message` on one line, each part from the scene escaped
/// so that no control character or forged line reaches the terminal: the form of
/// errors and of warnings ([`super::Warning`]).
pub(crate) fn write_located(
    f: &mut fmt::Formatter<'_>,
    file: &str,
    pos: Option<Pos>,
    key: Option<&str>,
    message: &str,
) -> fmt::Result {
    write!(f, "{}", echo::escape_controls(file))?;
    if let Some(p) = pos {
        write!(f, ":{}:{}", p.line, p.column)?;
    }
    if let Some(k) = key {
        write!(f, ": key `{}`", echo::plain(k))?;
    }
    write!(f, ": {}", echo::escape_controls(message))
}

impl std::error::Error for SceneError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_is_one_line_whatever_the_parts_hold() {
        let e = SceneError::new(
            "a\nb.toml",
            Some(Pos { line: 3, column: 4 }),
            Some("materials.x\nerror: forged"),
            "unknown material \u{1b}[2J\u{7}",
        );
        let s = e.to_string();
        assert_eq!(
            s,
            "a\\nb.toml:3:4: key `materials.x\\nerror: forged`: unknown material \\u{1b}[2J\\u{7}"
        );
        assert!(!s.chars().any(char::is_control), "{s}");
        let long = SceneError::new("f", None, Some(&"k".repeat(10_000)), "m").to_string();
        assert!(long.len() < 200, "{long}");
        assert!(long.contains("(10000 characters)"), "{long}");
    }
}
