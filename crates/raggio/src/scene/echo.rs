//! User text repeated in messages, made safe to print: control characters escaped (a
//! newline in a material name must not start a second `error:` line, an ESC must not
//! reach the terminal) and long values cut short, so that a 10 MB key gives a short
//! message. Every message of the scene loader that repeats what the file says goes
//! through here.

use std::borrow::Cow;
use std::fmt::Write;

/// The most characters of a value repeated in a message; longer values are cut with an
/// ellipsis and their length is given.
pub(crate) const MAX_ECHO: usize = 100;

/// The most names listed in a message (`defined: a, b, …`).
pub(crate) const MAX_LISTED: usize = 20;

/// `s` as Rust's `{:?}` writes it (in double quotes, control characters and other
/// unprintable ones escaped), cut after [`MAX_ECHO`] characters: `"aaaa…" (1000
/// characters)`.
pub(crate) fn quoted(s: &str) -> String {
    match cut(s) {
        None => format!("{s:?}"),
        Some(head) => {
            let q = format!("{head:?}");
            // `q` ends with the closing quote; the ellipsis goes inside it.
            format!(
                "{}…\" ({} characters)",
                &q[..q.len() - 1],
                s.chars().count()
            )
        }
    }
}

/// `s` without quotes, with only the characters that could forge output escaped (see
/// [`escape_controls`]) and cut after [`MAX_ECHO`] characters: `aaaa… (1000
/// characters)`. For key paths and tokens, which are shown between backticks.
pub(crate) fn plain(s: &str) -> String {
    match cut(s) {
        None => escape_controls(s).into_owned(),
        Some(head) => format!(
            "{}… ({} characters)",
            escape_controls(head),
            s.chars().count()
        ),
    }
}

/// The first [`MAX_ECHO`] characters of `s`, if it is longer.
fn cut(s: &str) -> Option<&str> {
    // Bytes bound characters from above: no count for short strings.
    if s.len() <= MAX_ECHO {
        return None;
    }
    let (end, _) = s.char_indices().nth(MAX_ECHO)?;
    Some(&s[..end])
}

/// Whether `c` must not be printed raw: the C0 and C1 controls and DEL (newline,
/// carriage return, ESC, BEL, CSI …), the line and paragraph separators, and the
/// bidirectional formatting characters, which reorder what a terminal shows
/// (Unicode UAX #9; CVE-2021-42574, "Trojan Source").
fn is_unsafe(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{061C}'
                | '\u{200E}'
                | '\u{200F}'
                | '\u{2028}'
                | '\u{2029}'
                | '\u{202A}'..='\u{202E}'
                | '\u{2066}'..='\u{2069}'
        )
}

/// `s` with the control characters (C0, DEL, C1), the line and paragraph separators and
/// the bidirectional formatting characters escaped as `{:?}` escapes them (`\n`,
/// `\u{1b}`), and nothing else changed: backslashes and quotes stay as they are, so
/// text already quoted by the loader is not escaped twice. This is what makes a
/// whole [`SceneError`](super::SceneError) safe to print, whatever its parts hold.
pub fn escape_controls(s: &str) -> Cow<'_, str> {
    if !s.chars().any(is_unsafe) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if is_unsafe(c) {
            // `escape_debug` writes `\n`, `\t`, `\r` and `\u{…}` for these.
            let _ = write!(out, "{}", c.escape_debug());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// Names for a message, each quoted, at most [`MAX_LISTED`] of them: `"a", "b", … (5000
/// in all)`.
pub(crate) fn list<'a>(names: impl ExactSizeIterator<Item = &'a str>) -> String {
    let n = names.len();
    let mut out = String::new();
    for (i, name) in names.take(MAX_LISTED).enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        out.push_str(&quoted(name));
    }
    if n > MAX_LISTED {
        let _ = write!(out, ", … ({n} in all)");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_escapes_like_debug_and_caps() {
        assert_eq!(quoted("red"), "\"red\"");
        assert_eq!(quoted("a\nerror: b"), "\"a\\nerror: b\"");
        assert_eq!(quoted("\u{1b}[31m\u{7}"), "\"\\u{1b}[31m\\u{7}\"");
        let long = "a".repeat(1000);
        let q = quoted(&long);
        assert_eq!(
            q,
            format!("\"{}…\" (1000 characters)", "a".repeat(MAX_ECHO))
        );
        // Characters, not bytes.
        let e = "è".repeat(MAX_ECHO);
        assert_eq!(quoted(&e), format!("\"{e}\""));
        assert!(quoted(&"è".repeat(MAX_ECHO + 1)).ends_with("(101 characters)"));
    }

    #[test]
    fn controls_are_escaped_and_nothing_else() {
        assert_eq!(escape_controls("a\\\"b'"), "a\\\"b'");
        assert_eq!(escape_controls("x\ny\rz\u{9b}"), "x\\ny\\rz\\u{9b}");
        assert_eq!(escape_controls("\u{202e}abc"), "\\u{202e}abc");
        assert_eq!(escape_controls("e\u{301}"), "e\u{301}");
        assert_eq!(
            plain(&"k".repeat(150)),
            format!("{}… (150 characters)", "k".repeat(100))
        );
    }

    #[test]
    fn lists_are_capped() {
        let names: Vec<String> = (0..5000).map(|i| format!("m{i}")).collect();
        let l = list(names.iter().map(String::as_str));
        assert!(l.starts_with("\"m0\", \"m1\""), "{l}");
        assert!(l.ends_with(", … (5000 in all)"), "{l}");
        assert_eq!(l.matches('"').count(), 2 * MAX_LISTED);
        assert_eq!(list(["a", "b"].into_iter()), "\"a\", \"b\"");
    }
}
