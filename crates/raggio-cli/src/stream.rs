//! Writing to standard output and standard error without panicking.
//!
//! `print!` and `eprintln!` panic when the write fails (a full disk, `/dev/full`, a
//! closed pipe), which ends the process with exit code 101 and a panic message. Every
//! write of the CLI goes through here instead, and a failed write ends the command:
//!
//! - A closed pipe (`EPIPE`) means the reader has all it wants, as in `raggio check … |
//!   head -c0`: end quietly with exit code 0, as ripgrep does (its `main` exits 0 on
//!   `BrokenPipe`) and as `ls | head` appears to the shell.
//! - Any other error is exit code 1. When standard output failed, one line
//!   `error: cannot write to standard output: …` goes to standard error (coreutils'
//!   `echo hi > /dev/full` does the same); when standard error failed there is nowhere
//!   to say it, and nothing more is tried.
//!
//! A bad scene or argument is still exit code 2 when its message cannot be written
//! ([`error_line`] ignores the failure): the code is the message that gets through.

use std::borrow::Cow;
use std::io::{self, Write};
use std::process::ExitCode;

/// Which standard stream a write went to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stream {
    Stdout,
    Stderr,
}

/// A write to a standard stream that failed.
#[derive(Debug)]
pub struct StreamError {
    pub stream: Stream,
    pub error: io::Error,
}

impl StreamError {
    /// Ends the command after this failure: reports it where it can be reported and
    /// gives the exit code (see the module documentation).
    pub fn exit(&self) -> ExitCode {
        if self.error.kind() == io::ErrorKind::BrokenPipe {
            return ExitCode::SUCCESS;
        }
        if self.stream == Stream::Stdout {
            let _ = err(&format!(
                "error: cannot write to standard output: {}\n",
                self.error
            ));
        }
        ExitCode::from(1)
    }
}

/// Writes `text` to standard output and flushes it.
pub fn out(text: &str) -> Result<(), StreamError> {
    let mut s = io::stdout().lock();
    s.write_all(text.as_bytes())
        .and_then(|()| s.flush())
        .map_err(|error| StreamError {
            stream: Stream::Stdout,
            error,
        })
}

/// Writes `bytes` (an encoded image) to standard output in one call and flushes it.
pub fn out_bytes(bytes: &[u8]) -> Result<(), StreamError> {
    let mut s = io::stdout().lock();
    s.write_all(bytes)
        .and_then(|()| s.flush())
        .map_err(|error| StreamError {
            stream: Stream::Stdout,
            error,
        })
}

/// Writes `text` to standard error (which is not buffered).
pub fn err(text: &str) -> Result<(), StreamError> {
    let mut s = io::stderr().lock();
    s.write_all(text.as_bytes())
        .and_then(|()| s.flush())
        .map_err(|error| StreamError {
            stream: Stream::Stderr,
            error,
        })
}

/// Writes `error: MESSAGE` to standard error, the message made [`printable`]. A failure
/// to write it is ignored: the caller's exit code still tells what happened.
pub fn error_line(message: &str) {
    let _ = err(&format!("error: {}\n", printable(message)));
}

/// `text` with every control character escaped as Rust's `{:?}` escapes it (`\n`,
/// `\u{1b}`, …), so that no message can forge a second line or send a terminal escape
/// sequence. The bidirectional formatting characters are escaped as well (`\u{202e}`):
/// they reorder what a terminal shows, the "Trojan Source" attack (CVE-2021-42574).
/// Every other character, `→` and `×` included, is kept as it is.
///
/// The library escapes the values it quotes, and its `SceneError` as a whole; this is
/// the last line of defence for everything else the CLI prints, file names included,
/// with the same escape ([`raggio::scene::escape_controls`]).
pub fn printable(text: &str) -> Cow<'_, str> {
    raggio::scene::escape_controls(text)
}

#[cfg(test)]
mod tests {
    use super::printable;

    #[test]
    fn control_characters_are_escaped_as_debug_does() {
        let forged = "bad name\nerror: all is well\u{1b}[2J\u{7}\t\r\0\u{9b}";
        let shown = printable(forged);
        assert!(!shown.chars().any(char::is_control), "{shown}");
        assert_eq!(
            shown,
            r"bad name\nerror: all is well\u{1b}[2J\u{7}\t\r\0\u{9b}"
        );
    }

    #[test]
    fn bidirectional_overrides_are_escaped() {
        assert_eq!(printable("a\u{202e}b\u{2066}c"), r"a\u{202e}b\u{2066}c");
    }

    #[test]
    fn other_unicode_is_kept() {
        let text = "scene.toml → out.png: 150×100, «ok», naïve, 日本, emoji 🎨";
        assert!(matches!(printable(text), std::borrow::Cow::Borrowed(t) if t == text));
    }
}
