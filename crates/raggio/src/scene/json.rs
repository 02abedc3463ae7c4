//! JSON into the positioned document: a small recursive-descent parser of RFC 8259,
//! written here because the JSON crates do not report where each value is.

use super::echo;
use super::error::{Pos, SceneError};
use super::node::{Node, Value};
use super::reader::join;
use std::collections::hash_map::RandomState;
use std::collections::HashMap;
use std::fmt::Write;
use std::hash::BuildHasher;

/// Deeper nesting than this is refused, so hostile input cannot exhaust the stack.
const MAX_DEPTH: usize = 128;

/// Parses JSON text.
pub(crate) fn parse(text: &str, file: &str) -> Result<Node, SceneError> {
    let mut p = Parser {
        s: text.as_bytes(),
        i: 0,
        line: 1,
        col: 1,
        file,
        path: String::new(),
        hasher: RandomState::new(),
    };
    p.ws();
    let node = p.value(0)?;
    p.ws();
    if p.i < p.s.len() {
        return Err(p.err("unexpected text after the JSON value"));
    }
    Ok(node)
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
    line: usize,
    col: usize,
    file: &'a str,
    /// The key path of the value being parsed (`objects[0].center`), for messages.
    path: String,
    /// Hashes the keys of objects, for the duplicate check.
    hasher: RandomState,
}

impl Parser<'_> {
    fn pos(&self) -> Pos {
        Pos {
            line: self.line,
            column: self.col,
        }
    }

    fn err(&self, msg: &str) -> SceneError {
        SceneError::new(
            self.file,
            Some(self.pos()),
            Some(&self.path),
            format!("invalid JSON: {msg}"),
        )
    }

    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    fn bump(&mut self) -> Option<u8> {
        let c = self.peek()?;
        self.i += 1;
        if c == b'\n' {
            self.line += 1;
            self.col = 1;
        } else if c & 0xC0 != 0x80 {
            // Count characters, not UTF-8 continuation bytes.
            self.col += 1;
        }
        Some(c)
    }

    fn ws(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            self.bump();
        }
    }

    fn expect(&mut self, c: u8) -> Result<(), SceneError> {
        if self.peek() == Some(c) {
            self.bump();
            Ok(())
        } else {
            Err(self.err(&format!("expected `{}`", c as char)))
        }
    }

    fn literal(&mut self, word: &str, v: Value, pos: Pos) -> Result<Node, SceneError> {
        if self.s[self.i..].starts_with(word.as_bytes()) {
            for _ in 0..word.len() {
                self.bump();
            }
            Ok(Node { value: v, pos })
        } else {
            Err(self.err("expected a value"))
        }
    }

    fn value(&mut self, depth: usize) -> Result<Node, SceneError> {
        if depth > MAX_DEPTH {
            // Without the key path, which would be as long as the nesting is deep.
            let mut e = self.err(&format!("nested deeper than {MAX_DEPTH} levels"));
            e.key = None;
            return Err(e);
        }
        let pos = self.pos();
        match self.peek() {
            Some(b'{') => self.object(depth, pos),
            Some(b'[') => self.array(depth, pos),
            Some(b'"') => Ok(Node {
                value: Value::Str(self.string()?),
                pos,
            }),
            Some(b't') => self.literal("true", Value::Bool(true), pos),
            Some(b'f') => self.literal("false", Value::Bool(false), pos),
            Some(b'n') => self.literal("null", Value::Null, pos),
            Some(b'-' | b'0'..=b'9') => self.number(pos),
            Some(_) => Err(self.err("expected a value")),
            None => Err(self.err("unexpected end of input")),
        }
    }

    fn object(&mut self, depth: usize, pos: Pos) -> Result<Node, SceneError> {
        self.bump();
        let mut entries: Vec<(String, Pos, Node)> = Vec::new();
        // Hashed, so that an object of n keys is checked in time linear in n: each
        // key's hash and the first entry with it (the keys themselves are not copied).
        let mut seen: HashMap<u64, usize> = HashMap::new();
        self.ws();
        if self.peek() == Some(b'}') {
            self.bump();
            return Ok(Node {
                value: Value::Table(entries),
                pos,
            });
        }
        loop {
            self.ws();
            let key_pos = self.pos();
            if self.peek() != Some(b'"') {
                return Err(self.err("expected a string key"));
            }
            let key = self.string()?;
            let hash = self.hasher.hash_one(&key);
            let duplicate = match seen.get(&hash) {
                // Two keys of one hash are almost always equal; when not, a scan.
                Some(&i) => entries[i].0 == key || entries.iter().any(|(k, _, _)| *k == key),
                None => {
                    seen.insert(hash, entries.len());
                    false
                }
            };
            if duplicate {
                return Err(SceneError::new(
                    self.file,
                    Some(key_pos),
                    Some(&join(&self.path, &key)),
                    "duplicate key",
                ));
            }
            self.ws();
            self.expect(b':')?;
            self.ws();
            // Extended and cut back in place: a copy per key would be quadratic under
            // a long key.
            let outer = self.path.len();
            if outer > 0 {
                self.path.push('.');
            }
            self.path.push_str(&key);
            let v = self.value(depth + 1)?;
            self.path.truncate(outer);
            entries.push((key, key_pos, v));
            self.ws();
            match self.bump() {
                Some(b',') => continue,
                Some(b'}') => break,
                _ => return Err(self.err("expected `,` or `}`")),
            }
        }
        Ok(Node {
            value: Value::Table(entries),
            pos,
        })
    }

    fn array(&mut self, depth: usize, pos: Pos) -> Result<Node, SceneError> {
        self.bump();
        let mut items = Vec::new();
        self.ws();
        if self.peek() == Some(b']') {
            self.bump();
            return Ok(Node {
                value: Value::Array(items),
                pos,
            });
        }
        loop {
            self.ws();
            let outer = self.path.len();
            let _ = write!(self.path, "[{}]", items.len());
            items.push(self.value(depth + 1)?);
            self.path.truncate(outer);
            self.ws();
            match self.bump() {
                Some(b',') => continue,
                Some(b']') => break,
                _ => return Err(self.err("expected `,` or `]`")),
            }
        }
        Ok(Node {
            value: Value::Array(items),
            pos,
        })
    }

    fn hex4(&mut self) -> Result<u32, SceneError> {
        let mut v = 0;
        for _ in 0..4 {
            let d = self
                .bump()
                .and_then(|c| (c as char).to_digit(16))
                .ok_or_else(|| self.err("bad \\u escape"))?;
            v = v * 16 + d;
        }
        Ok(v)
    }

    fn string(&mut self) -> Result<String, SceneError> {
        self.bump(); // the opening quote
        let mut out = Vec::new();
        loop {
            match self.bump() {
                None => return Err(self.err("unterminated string")),
                Some(b'"') => break,
                Some(b'\\') => {
                    let c = match self.bump() {
                        Some(b'"') => '"',
                        Some(b'\\') => '\\',
                        Some(b'/') => '/',
                        Some(b'b') => '\u{8}',
                        Some(b'f') => '\u{c}',
                        Some(b'n') => '\n',
                        Some(b'r') => '\r',
                        Some(b't') => '\t',
                        Some(b'u') => {
                            let hi = self.hex4()?;
                            let code = if (0xD800..0xDC00).contains(&hi) {
                                if self.bump() != Some(b'\\') || self.bump() != Some(b'u') {
                                    return Err(self.err("lone surrogate in \\u escape"));
                                }
                                let lo = self.hex4()?;
                                if !(0xDC00..0xE000).contains(&lo) {
                                    return Err(self.err("lone surrogate in \\u escape"));
                                }
                                0x10000 + ((hi - 0xD800) << 10) + (lo - 0xDC00)
                            } else {
                                hi
                            };
                            char::from_u32(code)
                                .ok_or_else(|| self.err("lone surrogate in \\u escape"))?
                        }
                        _ => return Err(self.err("bad escape")),
                    };
                    let mut buf = [0; 4];
                    out.extend_from_slice(c.encode_utf8(&mut buf).as_bytes());
                }
                Some(c) if c < 0x20 => return Err(self.err("control character in string")),
                Some(c) => out.push(c),
            }
        }
        // The input is a &str, so bytes copied between quotes are valid UTF-8.
        String::from_utf8(out).map_err(|_| self.err("invalid UTF-8 in string"))
    }

    fn number(&mut self, pos: Pos) -> Result<Node, SceneError> {
        let start = self.i;
        let mut is_float = false;
        if self.peek() == Some(b'-') {
            self.bump();
        }
        let digits = |p: &mut Self| {
            let s = p.i;
            while matches!(p.peek(), Some(b'0'..=b'9')) {
                p.bump();
            }
            p.i - s
        };
        let int_start = self.i;
        let n = digits(self);
        if n == 0 || (n > 1 && self.s[int_start] == b'0') {
            return Err(self.err("malformed number"));
        }
        if self.peek() == Some(b'.') {
            is_float = true;
            self.bump();
            if digits(self) == 0 {
                return Err(self.err("malformed number"));
            }
        }
        if matches!(self.peek(), Some(b'e' | b'E')) {
            is_float = true;
            self.bump();
            if matches!(self.peek(), Some(b'+' | b'-')) {
                self.bump();
            }
            if digits(self) == 0 {
                return Err(self.err("malformed number"));
            }
        }
        // Only ASCII digits, signs, '.' and 'e' were consumed.
        let text = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
        // An integer beyond `i64` is kept as a float, as JSON does not tell the two
        // apart (RFC 8259 §6); one beyond `f64` is an error here, as JSON has no
        // infinity.
        let value = match (is_float, text.parse::<i64>()) {
            (false, Ok(i)) => Value::Integer(i),
            _ => match text.parse::<f64>() {
                Ok(f) if f.is_finite() => Value::Float(f),
                Ok(_) => {
                    let mut e = self.err(&format!(
                        "number out of range for a 64-bit float (at most about 1.8e308): `{}`",
                        echo::plain(text)
                    ));
                    e.pos = Some(pos);
                    return Err(e);
                }
                Err(_) => return Err(self.err("malformed number")),
            },
        };
        Ok(Node { value, pos })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Result<Node, SceneError> {
        parse(s, "t.json")
    }

    #[test]
    fn values_and_positions() {
        let n = p("{\n  \"a\": [1, 2.5, -3e2],\n  \"b\": \"x\\u00e8\\ud83d\\ude00\", \"c\": null}")
            .unwrap();
        let Value::Table(t) = n.value else { panic!() };
        assert_eq!(t[0].0, "a");
        assert_eq!(t[0].1, Pos { line: 2, column: 3 });
        assert_eq!(
            t[0].2.value,
            Value::Array(vec![
                Node {
                    value: Value::Integer(1),
                    pos: Pos { line: 2, column: 9 }
                },
                Node {
                    value: Value::Float(2.5),
                    pos: Pos {
                        line: 2,
                        column: 12
                    }
                },
                Node {
                    value: Value::Float(-300.0),
                    pos: Pos {
                        line: 2,
                        column: 17
                    }
                },
            ])
        );
        assert_eq!(t[1].2.value, Value::Str("xè😀".into()));
        assert_eq!(t[2].2.value, Value::Null);
    }

    #[test]
    fn errors_have_positions() {
        for bad in [
            "{",
            "[1,]",
            "{\"a\" 1}",
            "01",
            "1.",
            "-",
            "\"abc",
            "{\"a\":1,\"a\":2}",
            "[1] 2",
            "\"\\ud800\"",
            "tru",
            "",
        ] {
            let e = p(bad).unwrap_err();
            assert!(e.pos.is_some(), "{bad}: {e}");
        }
        let deep = "[".repeat(10_000);
        assert!(p(&deep).unwrap_err().message.contains("nested deeper"));
    }

    #[test]
    fn errors_name_the_key_path() {
        let key = |s: &str| p(s).unwrap_err().key;
        assert_eq!(key("{\"a\": [1, {\"b\": tru}]}").as_deref(), Some("a[1].b"));
        assert_eq!(key("{\"a\": {\"b\": 1, \"b\": 2}}").as_deref(), Some("a.b"));
        assert_eq!(key("{\"a\": [1, 2,]}").as_deref(), Some("a[2]"));
        assert_eq!(key("{\"a\": 1} x"), None);
    }
}
