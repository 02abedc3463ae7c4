//! TOML into the positioned document, through `toml-span` (which keeps every span).

use super::error::SceneError;
use super::node::{LineIndex, Node, Value};

/// Parses TOML text.
pub(crate) fn parse(text: &str, file: &str) -> Result<Node, SceneError> {
    let index = LineIndex::new(text);
    let mut root = toml_span::parse(text).map_err(|e| {
        let pos = match e.line_info {
            Some((line, column)) => super::error::Pos {
                line: line + 1,
                column: column + 1,
            },
            None => index.pos(e.span.start),
        };
        SceneError::new(file, Some(pos), None, format!("invalid TOML: {e}"))
    })?;
    Ok(convert(&mut root, &index))
}

fn convert(v: &mut toml_span::Value<'_>, index: &LineIndex<'_>) -> Node {
    use toml_span::value::ValueInner as V;
    let pos = index.pos(v.span.start);
    let value = match v.take() {
        V::String(s) => Value::Str(s.into_owned()),
        V::Integer(i) => Value::Integer(i),
        V::Float(f) => Value::Float(f),
        V::Boolean(b) => Value::Bool(b),
        V::Array(items) => Value::Array(
            items
                .into_iter()
                .map(|mut item| convert(&mut item, index))
                .collect(),
        ),
        V::Table(table) => Value::Table(
            table
                .into_iter()
                .map(|(k, mut item)| {
                    (
                        k.name.into_owned(),
                        index.pos(k.span.start),
                        convert(&mut item, index),
                    )
                })
                .collect(),
        ),
    };
    Node { value, pos }
}
