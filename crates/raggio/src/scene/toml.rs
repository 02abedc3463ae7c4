//! TOML into the positioned document, through `toml-span` (which keeps every span).

use super::echo;
use super::error::{Pos, SceneError};
use super::node::{LineIndex, Node, Value};
use std::fmt::Write;
use toml_span::ErrorKind;

/// Parses TOML text.
pub(crate) fn parse(text: &str, file: &str) -> Result<Node, SceneError> {
    let index = LineIndex::new(text);
    let mut root = toml_span::parse(text).map_err(|e| {
        // toml-span's own `line_info` counts columns in bytes; the span's offset through
        // `LineIndex` counts characters, like every other position in a message.
        let mut pos = index.pos(e.span.start);
        let (key, message) = match &e.kind {
            ErrorKind::DuplicateKey { first, .. } | ErrorKind::DuplicateTable { first, .. } => (
                path_before(text, &index, e.span.start, first.start),
                format!(
                    "invalid TOML: {e} (first defined on line {})",
                    index.pos(first.start).line
                ),
            ),
            ErrorKind::InvalidNumber => {
                let bad = bad_number(text, e.span.start);
                pos = index.pos(bad.start);
                (
                    path_of_value(text, &index, &bad),
                    format!("invalid TOML: {}", bad.what),
                )
            }
            _ => (None, format!("invalid TOML: {e}")),
        };
        SceneError::new(file, Some(pos), key.as_deref(), message)
    })?;
    Ok(convert(&mut root, &index, text))
}

/// The key path of what starts at byte `first`, for a duplicate found at byte `dup`:
/// toml-span names only the last part of the key (`radius`, not `objects[0].radius`),
/// so the text before the duplicate's line, which holds the first definition and is
/// usually valid on its own, is parsed again and searched. `None` when it is not valid.
fn path_before(text: &str, index: &LineIndex<'_>, dup: usize, first: usize) -> Option<String> {
    let line_start = text.get(..dup)?.rfind('\n').map_or(0, |i| i + 1);
    let mut prefix = toml_span::parse(text.get(..line_start)?).ok()?;
    find(&convert(&mut prefix, index, text), index.pos(first))
}

/// A value toml-span refused as a number: the bytes of its token and what is wrong.
struct BadNumber {
    start: usize,
    end: usize,
    what: String,
}

/// The characters a TOML number or date-time token is made of (toml-span reports the
/// error at a byte inside it, not always at its start).
fn in_token(b: u8) -> bool {
    b.is_ascii_alphanumeric() || matches!(b, b'_' | b'+' | b'-' | b'.' | b':')
}

/// What is wrong with the number token around byte `at`: toml-span says only "invalid
/// number" for a float that overflows (`1e309`), an integer beyond `i64` and a
/// date-time (which it does not support), and a message should say which.
fn bad_number(text: &str, at: usize) -> BadNumber {
    let b = text.as_bytes();
    let at = at.min(b.len());
    let start = b[..at]
        .iter()
        .rposition(|&c| !in_token(c))
        .map_or(0, |i| i + 1);
    let mut end = b[at..]
        .iter()
        .position(|&c| !in_token(c))
        .map_or(b.len(), |i| at + i);
    let token = &text[start..end];
    let date = is_date(token);
    // TOML allows a space between a date and its time (RFC 3339 §5.6, TOML 1.0
    // "Offset Date-Time"): `1979-05-27 07:32:00` is one value.
    if date && b.get(end) == Some(&b' ') && b.get(end + 1..end + 4).is_some_and(is_time) {
        end += 1 + b[end + 1..]
            .iter()
            .position(|&c| !in_token(c))
            .map_or(b.len() - end - 1, |i| i);
    }
    let token = &text[start..end];
    let shown = echo::plain(token);
    let digits: String = token.chars().filter(|&c| c != '_').collect();
    let what = if date || b.get(start..start + 3).is_some_and(is_time) {
        format!("a date-time, expected a number: `{shown}` (scene files have no dates)")
    } else if !underscores_ok(token) {
        format!("invalid number `{shown}`")
    } else if overflows_i64(&digits) {
        format!("integer beyond the 64-bit range (±9223372036854775807): `{shown}`")
    } else if digits.parse::<f64>().is_ok_and(f64::is_infinite) && !digits.contains(['i', 'n']) {
        format!("number out of range for a 64-bit float (at most about 1.8e308): `{shown}`")
    } else {
        format!("invalid number `{shown}`")
    };
    BadNumber { start, end, what }
}

/// `1979-05-27…`: four digits, a dash, two digits, a dash.
fn is_date(t: &str) -> bool {
    let b = t.as_bytes();
    b.len() >= 10
        && b[..4].iter().all(u8::is_ascii_digit)
        && b[4] == b'-'
        && b[5..7].iter().all(u8::is_ascii_digit)
        && b[7] == b'-'
}

/// `07:…`: two digits and a colon.
fn is_time(b: &[u8]) -> bool {
    b.len() >= 3 && b[0].is_ascii_digit() && b[1].is_ascii_digit() && b[2] == b':'
}

/// Whether every `_` of a number stands between two digits, as TOML requires.
fn underscores_ok(t: &str) -> bool {
    let b = t.as_bytes();
    b.iter().enumerate().all(|(i, &c)| {
        c != b'_'
            || (i > 0
                && b[i - 1].is_ascii_hexdigit()
                && b.get(i + 1).is_some_and(u8::is_ascii_hexdigit))
    })
}

/// Whether `t` (underscores removed) is a well-formed integer literal — decimal with an
/// optional sign and no leading zero, or `0x`, `0o`, `0b` — too large for an `i64`.
fn overflows_i64(t: &str) -> bool {
    use std::num::IntErrorKind::{NegOverflow, PosOverflow};
    let (digits, radix) = match t.get(..2) {
        Some("0x") => (&t[2..], 16),
        Some("0o") => (&t[2..], 8),
        Some("0b") => (&t[2..], 2),
        _ => (t, 10),
    };
    let unsigned = digits.strip_prefix(['+', '-']).unwrap_or(digits);
    if radix == 10 && unsigned.len() > 1 && unsigned.starts_with('0') {
        return false;
    }
    if radix != 10 && unsigned.len() != digits.len() {
        return false;
    }
    matches!(
        i64::from_str_radix(digits, radix).map_err(|e| *e.kind()),
        Err(PosOverflow | NegOverflow)
    )
}

/// The key path of the refused value `bad`: the text is parsed again with the token
/// replaced by a `0` of the same length (so every position stays), and the value at
/// its position searched. When something later in the file is wrong too, the text up
/// to the end of the value's line is tried. `None` when neither parses.
fn path_of_value(text: &str, index: &LineIndex<'_>, bad: &BadNumber) -> Option<String> {
    let mut patched = String::with_capacity(text.len());
    patched.push_str(&text[..bad.start]);
    patched.push('0');
    patched.extend(std::iter::repeat_n(' ', bad.end - bad.start - 1));
    patched.push_str(&text[bad.end..]);
    let line_end = patched[bad.end..]
        .find('\n')
        .map_or(patched.len(), |i| bad.end + i);
    let mut root = toml_span::parse(&patched)
        .or_else(|_| toml_span::parse(&patched[..line_end]))
        .ok()?;
    find(&convert(&mut root, index, &patched), index.pos(bad.start))
}

/// One step of a key path.
enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

/// The path of the key, the table header or the value at `pos` inside `root`. The
/// deepest match wins: `[materials.red]` also starts the implicit table `materials`.
/// The path is built once, from the steps to the match, so a search is linear in the
/// document whatever the length of its keys.
fn find(root: &Node, pos: Pos) -> Option<String> {
    fn walk<'a>(node: &'a Node, pos: Pos, steps: &mut Vec<Step<'a>>) -> bool {
        match &node.value {
            Value::Table(entries) => entries.iter().any(|(k, key_pos, child)| {
                steps.push(Step::Key(k));
                let hit = walk(child, pos, steps) || *key_pos == pos || child.pos == pos;
                if !hit {
                    steps.pop();
                }
                hit
            }),
            Value::Array(items) => items.iter().enumerate().any(|(i, item)| {
                steps.push(Step::Index(i));
                let hit = walk(item, pos, steps) || item.pos == pos;
                if !hit {
                    steps.pop();
                }
                hit
            }),
            _ => false,
        }
    }
    let mut steps = Vec::new();
    if !walk(root, pos, &mut steps) {
        return None;
    }
    let mut path = String::new();
    for step in steps {
        match step {
            Step::Key(k) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            Step::Index(i) => {
                let _ = write!(path, "[{i}]");
            }
        }
    }
    Some(path)
}

/// Where the string whose contents start at byte `start` opens: toml-span's spans of
/// strings leave out the quotes (and the newline that may follow `"""`), but a message
/// should point at the opening quote, as it does for every other value and in JSON.
fn string_start(text: &str, start: usize) -> usize {
    let b = text.as_bytes();
    let quotes = |end: usize| {
        let q = end.checked_sub(1).map(|i| b[i]);
        match q {
            Some(q @ (b'"' | b'\'')) => b[..end].iter().rev().take_while(|&&c| c == q).count(),
            _ => 0,
        }
    };
    let s = start.min(b.len());
    // A multi-line string whose first newline was dropped.
    let after_newline = match b[..s] {
        [.., b'\r', b'\n'] => s - 2,
        [.., b'\n'] => s - 1,
        _ => s,
    };
    if after_newline < s && quotes(after_newline) >= 3 {
        return after_newline - 3;
    }
    match quotes(s) {
        // `"""x`: three or more (a multi-line string may begin with quotes).
        n if n >= 3 => s - 3,
        1 | 2 => s - 1,
        // An empty string: its span already starts at the quote.
        _ => s,
    }
}

fn convert(v: &mut toml_span::Value<'_>, index: &LineIndex<'_>, text: &str) -> Node {
    use toml_span::value::ValueInner as V;
    let mut pos = index.pos(v.span.start);
    let value = match v.take() {
        V::String(s) => {
            pos = index.pos(string_start(text, v.span.start));
            Value::Str(s.into_owned())
        }
        V::Integer(i) => Value::Integer(i),
        V::Float(f) => Value::Float(f),
        V::Boolean(b) => Value::Bool(b),
        V::Array(items) => Value::Array(
            items
                .into_iter()
                .map(|mut item| convert(&mut item, index, text))
                .collect(),
        ),
        V::Table(table) => Value::Table(
            table
                .into_iter()
                .map(|(k, mut item)| {
                    (
                        k.name.into_owned(),
                        index.pos(k.span.start),
                        convert(&mut item, index, text),
                    )
                })
                .collect(),
        ),
    };
    Node { value, pos }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column_of(text: &str, key: &str) -> usize {
        let Value::Table(t) = parse(text, "t.toml").unwrap().value else {
            panic!("not a table")
        };
        let (_, _, node) = t.iter().find(|(k, _, _)| k == key).unwrap();
        node.pos.column
    }

    #[test]
    fn strings_are_placed_at_their_opening_quote() {
        for text in [
            "a = \"x\"",
            "a = ''",
            "a = \"\"",
            "a = '''x'''",
            "a = \"\"\"\nx\"\"\"",
            "a = \"\"\"\r\nx\"\"\"",
            "a = '''\n'''",
            "a = \"\"\"\"x\"\"\"",
        ] {
            assert_eq!(column_of(text, "a"), 5, "{text:?}");
        }
        let Value::Table(t) = parse("a = [\"\", 'y']", "t.toml").unwrap().value else {
            panic!("not a table")
        };
        let Value::Array(items) = &t[0].2.value else {
            panic!("not an array")
        };
        assert_eq!(items[0].pos.column, 6);
        assert_eq!(items[1].pos.column, 10);
    }

    #[test]
    fn duplicates_name_the_whole_key_path() {
        let e = parse("[[o]]\nx = 1\n[[o]]\nx = 1\nx = 2\n", "t.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("o[1].x"));
        assert_eq!(e.pos, Some(Pos { line: 5, column: 1 }));
        assert!(e.message.contains("first defined on line 4"), "{e}");
        let e = parse("[m.a]\nx = 1\n[m.b]\n[m.a]\n", "t.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("m.a"));
        // Inside an inline table the text before the line is not valid on its own.
        let e = parse("a = { x = 1, x = 2 }\n", "t.toml").unwrap_err();
        assert_eq!(e.key, None);
    }
}
