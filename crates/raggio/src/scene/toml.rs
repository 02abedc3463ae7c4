//! TOML into the positioned document, through `toml-span` (which keeps every span).

use super::error::{Pos, SceneError};
use super::node::{LineIndex, Node, Value};
use super::reader::join;
use toml_span::ErrorKind;

/// Parses TOML text.
pub(crate) fn parse(text: &str, file: &str) -> Result<Node, SceneError> {
    let index = LineIndex::new(text);
    let mut root = toml_span::parse(text).map_err(|e| {
        // toml-span's own `line_info` counts columns in bytes; the span's offset through
        // `LineIndex` counts characters, like every other position in a message.
        let pos = index.pos(e.span.start);
        let (key, detail) = match &e.kind {
            ErrorKind::DuplicateKey { first, .. } | ErrorKind::DuplicateTable { first, .. } => (
                path_before(text, &index, e.span.start, first.start),
                format!(" (first defined on line {})", index.pos(first.start).line),
            ),
            _ => (None, String::new()),
        };
        SceneError::new(
            file,
            Some(pos),
            key.as_deref(),
            format!("invalid TOML: {e}{detail}"),
        )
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
    find(&convert(&mut prefix, index, text), index.pos(first), "")
}

/// The path of the key, or of the table header, at `pos` inside `node` at `path`. The
/// deepest match wins: `[materials.red]` also starts the implicit table `materials`.
fn find(node: &Node, pos: Pos, path: &str) -> Option<String> {
    match &node.value {
        Value::Table(entries) => entries.iter().find_map(|(k, key_pos, child)| {
            let p = join(path, k);
            find(child, pos, &p).or_else(|| (*key_pos == pos || child.pos == pos).then_some(p))
        }),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, item)| find(item, pos, &format!("{path}[{i}]"))),
        _ => None,
    }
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
