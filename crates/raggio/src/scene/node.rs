//! The parsed document, format-independent: every value with its position, so that the
//! loader can say which line a wrong value is on, whether it came from TOML or JSON.

use super::doc::Matrix;
use super::error::Pos;
use std::sync::Arc;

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
    /// A numeric array given in memory (a numpy array from the Python package): only a
    /// document built by [`Scene::from_doc`](super::Scene::from_doc) has them.
    Matrix(Shared),
}

/// A [`Matrix`] in a [`Value`]: equal only to itself, as the loader never compares
/// values (the document is `PartialEq` for the readers' tests).
#[derive(Clone)]
pub(crate) struct Shared(pub(crate) Arc<dyn Matrix>);

impl PartialEq for Shared {
    fn eq(&self, other: &Shared) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

impl std::fmt::Debug for Shared {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Matrix({:?} {})", self.0.shape(), self.0.dtype())
    }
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
            Value::Matrix(_) => "a numeric array",
        }
    }
}

/// A value and where it starts.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Node {
    pub(crate) value: Value,
    pub(crate) pos: Pos,
}

/// Turns byte offsets into line and column, in time independent of the line's length:
/// a column is the number of characters from the line's start, and counting them from
/// the line's start for every value would make a one-line array of n values cost n²
/// (issue 12). The characters before every [`BLOCK`]-th byte are counted once, up
/// front; a lookup counts at most `BLOCK` bytes on top.
pub(crate) struct LineIndex<'a> {
    text: &'a [u8],
    /// The byte offset of each line's start.
    starts: Vec<usize>,
    /// `chars[k]`: the characters in the first `k * BLOCK` bytes.
    chars: Vec<usize>,
}

/// Bytes per checkpoint of [`LineIndex::chars`].
const BLOCK: usize = 256;

/// Whether `b` starts a character (is not a UTF-8 continuation byte).
fn starts_char(b: u8) -> bool {
    b & 0xC0 != 0x80
}

impl<'a> LineIndex<'a> {
    pub(crate) fn new(text: &'a str) -> LineIndex<'a> {
        let bytes = text.as_bytes();
        let mut starts = vec![0];
        starts.extend(
            bytes
                .iter()
                .enumerate()
                .filter(|&(_, &b)| b == b'\n')
                .map(|(i, _)| i + 1),
        );
        let mut chars = Vec::with_capacity(bytes.len() / BLOCK + 1);
        let mut n = 0;
        chars.push(0);
        for block in bytes.chunks(BLOCK) {
            n += block.iter().filter(|&&b| starts_char(b)).count();
            chars.push(n);
        }
        LineIndex {
            text: bytes,
            starts,
            chars,
        }
    }

    /// The characters in the first `offset` bytes.
    fn chars_before(&self, offset: usize) -> usize {
        let k = offset / BLOCK;
        let from = k * BLOCK;
        let within = if self.chars.get(k + 1) == Some(&(self.chars[k] + BLOCK)) {
            // A block of ASCII: one character per byte.
            offset - from
        } else {
            self.text[from..offset]
                .iter()
                .filter(|&&b| starts_char(b))
                .count()
        };
        self.chars[k] + within
    }

    pub(crate) fn pos(&self, offset: usize) -> Pos {
        let offset = offset.min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts[line - 1];
        let column = self.chars_before(offset) - self.chars_before(start) + 1;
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
        assert_eq!(idx.pos(99), Pos { line: 4, column: 4 });
    }

    #[test]
    fn columns_across_checkpoints_count_characters() {
        // Lines longer than a block, with multi-byte characters on both sides of the
        // block boundaries, against a direct count.
        let line: String = (0..3 * BLOCK)
            .map(|i| if i % 7 == 0 { 'è' } else { 'a' })
            .collect();
        let text = format!("x\n{line}\n{line}€z");
        let idx = LineIndex::new(&text);
        for (offset, _) in text.char_indices() {
            let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
            let want = text[start..offset].chars().count() + 1;
            assert_eq!(idx.pos(offset).column, want, "at {offset}");
        }
    }
}
