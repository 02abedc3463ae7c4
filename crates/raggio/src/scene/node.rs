//! The parsed document, format-independent: every value with its position, so that the
//! loader can say which line a wrong value is on, whether it came from TOML or JSON.

use super::error::Pos;

/// A value of the document.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Value {
    /// Key–value pairs, in file order (TOML's are sorted by key), with each key's position.
    Table(Vec<(String, Pos, Node)>),
    /// A list.
    Array(Vec<Node>),
    /// An integer.
    Integer(i64),
    /// A float (possibly NaN or infinite: the loader rejects those).
    Float(f64),
    /// A string.
    Str(String),
    /// A boolean.
    Bool(bool),
    /// JSON's null.
    Null,
}

impl Value {
    /// The name of the value's type, for error messages.
    pub(crate) fn type_name(&self) -> &'static str {
        match self {
            Value::Table(_) => "a table",
            Value::Array(_) => "an array",
            Value::Integer(_) => "an integer",
            Value::Float(_) => "a float",
            Value::Str(_) => "a string",
            Value::Bool(_) => "a boolean",
            Value::Null => "null",
        }
    }
}

/// A value and where it starts.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Node {
    pub(crate) value: Value,
    pub(crate) pos: Pos,
}

/// Turns byte offsets into line and column.
pub(crate) struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    pub(crate) fn new(text: &'a str) -> LineIndex<'a> {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { text, starts }
    }

    pub(crate) fn pos(&self, offset: usize) -> Pos {
        let offset = offset.min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts[line - 1];
        let column = self
            .text
            .get(start..offset)
            .map_or(offset - start, |s| s.chars().count())
            + 1;
        Pos { line, column }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions() {
        let idx = LineIndex::new("ab\ncd\n\nè=1");
        assert_eq!(idx.pos(0), Pos { line: 1, column: 1 });
        assert_eq!(idx.pos(4), Pos { line: 2, column: 2 });
        assert_eq!(idx.pos(6), Pos { line: 3, column: 1 });
        assert_eq!(idx.pos(9), Pos { line: 4, column: 2 });
    }
}
