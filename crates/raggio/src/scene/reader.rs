//! Typed access to a table of the document, with errors that name the file, line and
//! key, and a check that every key present is one the table knows.

use super::echo;
use super::error::{Pos, SceneError};
use super::node::{Node, Value};
use super::Source;
use crate::color::Color;
use crate::math::Vec3;

/// A table being read: which keys exist, where, and which the schema allows.
pub(crate) struct Fields<'a> {
    /// The scene file: its name for messages and its directory for relative file names.
    pub(crate) file: &'a Source,
    pub(crate) path: String,
    pub(crate) pos: Pos,
    entries: &'a [(String, Pos, Node)],
}

/// The path of `key` inside the table at `path`.
pub(crate) fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

impl<'a> Fields<'a> {
    /// Reads `node` as a table, failing if it is something else or has a key outside
    /// `allowed` (with a suggestion for a near miss).
    pub(crate) fn new(
        file: &'a Source,
        path: &str,
        node: &'a Node,
        allowed: &[&str],
    ) -> Result<Fields<'a>, SceneError> {
        let Value::Table(entries) = &node.value else {
            return Err(not_a_table(file, path, node));
        };
        for (k, pos, _) in entries {
            if !allowed.contains(&k.as_str()) {
                let hint = match suggest(k, allowed) {
                    Some(s) => format!(" (did you mean `{s}`?)"),
                    None => String::new(),
                };
                return Err(SceneError::new(
                    file,
                    Some(*pos),
                    Some(&join(path, k)),
                    format!("unknown key{hint}; expected one of: {}", allowed.join(", ")),
                ));
            }
        }
        Ok(Fields {
            file,
            path: path.to_owned(),
            pos: node.pos,
            entries,
        })
    }

    /// Reads `node` as a table of any keys, to look at one key (a `type`) before the
    /// keys allowed are known. Checking its keys against the list of all of them, as
    /// [`Fields::new`] would, is quadratic in a table of many keys.
    pub(crate) fn any(
        file: &'a Source,
        path: &str,
        node: &'a Node,
    ) -> Result<Fields<'a>, SceneError> {
        let Value::Table(entries) = &node.value else {
            return Err(not_a_table(file, path, node));
        };
        Ok(Fields {
            file,
            path: path.to_owned(),
            pos: node.pos,
            entries,
        })
    }

    pub(crate) fn get(&self, key: &str) -> Option<&'a Node> {
        self.entries
            .iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, _, n)| n)
    }

    /// An error about the value `node` of `key`.
    pub(crate) fn error(&self, key: &str, node: &Node, msg: impl Into<String>) -> SceneError {
        SceneError::new(self.file, Some(node.pos), Some(&join(&self.path, key)), msg)
    }

    /// An error about a key that is missing from this table.
    pub(crate) fn missing(&self, key: &str) -> SceneError {
        let what = if self.path.is_empty() {
            "the scene"
        } else {
            "this table"
        };
        SceneError::new(
            self.file,
            Some(self.pos),
            Some(&join(&self.path, key)),
            format!("missing key: {what} needs `{key}`"),
        )
    }

    pub(crate) fn required<T>(&self, key: &str, v: Option<T>) -> Result<T, SceneError> {
        v.ok_or_else(|| self.missing(key))
    }

    /// A finite number (an integer is accepted where a float is expected).
    pub(crate) fn f64(&self, key: &str) -> Result<Option<f64>, SceneError> {
        let Some(node) = self.get(key) else {
            return Ok(None);
        };
        number(node).map_err(|m| self.error(key, node, m)).map(Some)
    }

    /// A finite number `> 0`.
    pub(crate) fn positive(&self, key: &str) -> Result<Option<f64>, SceneError> {
        let v = self.f64(key)?;
        if let (Some(x), Some(node)) = (v, self.get(key)) {
            if !(x > 0.0) {
                return Err(self.error(key, node, format!("must be positive, found {x}")));
            }
        }
        Ok(v)
    }

    /// A finite number `≥ 0`.
    pub(crate) fn non_negative(&self, key: &str) -> Result<Option<f64>, SceneError> {
        let v = self.f64(key)?;
        if let (Some(x), Some(node)) = (v, self.get(key)) {
            if !(x >= 0.0) {
                return Err(self.error(key, node, format!("must not be negative, found {x}")));
            }
        }
        Ok(v)
    }

    /// An integer in `[lo, hi]`.
    pub(crate) fn int_in(&self, key: &str, lo: i64, hi: i64) -> Result<Option<i64>, SceneError> {
        let Some(node) = self.get(key) else {
            return Ok(None);
        };
        match node.value {
            Value::Integer(i) if (lo..=hi).contains(&i) => Ok(Some(i)),
            Value::Integer(i) => Err(self.error(
                key,
                node,
                format!("must be between {lo} and {hi}, found {i}"),
            )),
            // A JSON integer beyond `i64` is read as a float: out of range, not a
            // fraction.
            Value::Float(f) if f.fract() == 0.0 && f.abs() >= 2f64.powi(63) => Err(self.error(
                key,
                node,
                format!("must be between {lo} and {hi}, found {f}"),
            )),
            _ => Err(self.error(
                key,
                node,
                format!("expected an integer, found {}", node.value.type_name()),
            )),
        }
    }

    /// A string.
    pub(crate) fn str(&self, key: &str) -> Result<Option<&'a str>, SceneError> {
        let Some(node) = self.get(key) else {
            return Ok(None);
        };
        match &node.value {
            Value::Str(s) => Ok(Some(s)),
            v => Err(self.error(
                key,
                node,
                format!("expected a string, found {}", v.type_name()),
            )),
        }
    }

    /// One of the strings in `choices`.
    pub(crate) fn choice(
        &self,
        key: &str,
        choices: &[&str],
    ) -> Result<Option<&'a str>, SceneError> {
        let Some(s) = self.str(key)? else {
            return Ok(None);
        };
        if choices.contains(&s) {
            return Ok(Some(s));
        }
        let hint = match suggest(s, choices) {
            Some(c) => format!(" (did you mean \"{c}\"?)"),
            None => String::new(),
        };
        Err(self.error(
            key,
            self.get(key).unwrap_or(&NULL),
            format!(
                "unknown value {}{hint}; expected one of: {}",
                echo::quoted(s),
                choices.join(", ")
            ),
        ))
    }

    /// A boolean.
    pub(crate) fn bool(&self, key: &str) -> Result<Option<bool>, SceneError> {
        let Some(node) = self.get(key) else {
            return Ok(None);
        };
        match node.value {
            Value::Bool(b) => Ok(Some(b)),
            ref v => Err(self.error(
                key,
                node,
                format!("expected true or false, found {}", v.type_name()),
            )),
        }
    }

    /// An array of three finite numbers.
    pub(crate) fn vec3(&self, key: &str) -> Result<Option<Vec3>, SceneError> {
        let Some(node) = self.get(key) else {
            return Ok(None);
        };
        let Value::Array(items) = &node.value else {
            return Err(self.error(
                key,
                node,
                format!(
                    "expected an array of 3 numbers, found {}",
                    node.value.type_name()
                ),
            ));
        };
        if items.len() != 3 {
            return Err(self.error(
                key,
                node,
                format!(
                    "expected an array of 3 numbers, found {} element(s)",
                    items.len()
                ),
            ));
        }
        let mut v = [0.0; 3];
        for (slot, item) in v.iter_mut().zip(items) {
            *slot = number(item).map_err(|m| self.error(key, item, m))?;
        }
        Ok(Some(v.into()))
    }

    /// A non-zero vector of three finite numbers.
    pub(crate) fn direction(&self, key: &str) -> Result<Option<Vec3>, SceneError> {
        let v = self.vec3(key)?;
        if let (Some(d), Some(node)) = (v, self.get(key)) {
            if d.try_normalize().is_none() {
                return Err(self.error(key, node, "must be a non-zero vector"));
            }
        }
        Ok(v)
    }

    /// A colour: three finite, non-negative numbers.
    pub(crate) fn color(&self, key: &str) -> Result<Option<Color>, SceneError> {
        let v = self.vec3(key)?;
        if let (Some(c), Some(node)) = (v, self.get(key)) {
            if c.x < 0.0 || c.y < 0.0 || c.z < 0.0 {
                return Err(self.error(key, node, "colour channels must not be negative"));
            }
        }
        Ok(v.map(|c| Color::new(c.x, c.y, c.z)))
    }
}

fn not_a_table(file: &Source, path: &str, node: &Node) -> SceneError {
    SceneError::new(
        file,
        Some(node.pos),
        Some(path),
        format!("expected a table, found {}", node.value.type_name()),
    )
}

static NULL: Node = Node {
    value: Value::Null,
    pos: Pos { line: 0, column: 0 },
};

/// The largest magnitude of a number in a scene: 10³⁰ (the observable universe is
/// 10²⁷ m across). Any product of ten such numbers stays below f64's overflow at
/// 1.8·10³⁰⁸, so squared distances, quartic coefficients, colour × intensity × 1/η²
/// and the like stay finite (a vertex at 10³⁰⁰ overflowed the cross product, and was
/// reported as collinear).
pub const MAX_MAGNITUDE: f64 = 1e30;

/// The smallest magnitude of a non-zero number in a scene, `1/MAX_MAGNITUDE`: so that
/// quotients and squares stay normal floats too (a `pixel_size`, `zoom` or texture
/// `scale` of 5e-324 made rays and texture points NaN).
pub const MIN_MAGNITUDE: f64 = 1e-30;

fn number(node: &Node) -> Result<f64, String> {
    match node.value {
        Value::Float(f) if f.is_finite() && f.abs() > MAX_MAGNITUDE => Err(format!(
            "must be at most {MAX_MAGNITUDE:e} in magnitude (the range of scene numbers), found {f:e}"
        )),
        Value::Float(f) if f != 0.0 && f.abs() < MIN_MAGNITUDE => Err(format!(
            "must be 0 or at least {MIN_MAGNITUDE:e} in magnitude (the range of scene numbers), found {f:e}"
        )),
        Value::Float(f) if f.is_finite() => Ok(f),
        Value::Float(f) => Err(format!("must be a finite number, found {f}")),
        Value::Integer(i) => Ok(i as f64),
        ref v => Err(format!("expected a number, found {}", v.type_name())),
    }
}

/// The longest word for which a near miss is suggested: typos are of short names, and
/// the distance costs the product of the two lengths.
pub(crate) const MAX_SUGGEST_LEN: usize = 64;

/// The most choices a suggestion is searched among (a scene may name 10⁵ materials).
pub(crate) const MAX_SUGGEST_CHOICES: usize = 1000;

/// The largest edit distance that counts as a plausible typo.
const MAX_TYPO: usize = 2;

/// The allowed word closest to `word`, if it is a plausible typo (edit distance ≤ 2).
/// Only for a word of at most [`MAX_SUGGEST_LEN`] characters among at most
/// [`MAX_SUGGEST_CHOICES`] choices, so that the search stays bounded.
pub(crate) fn suggest<'c>(word: &str, choices: &[&'c str]) -> Option<&'c str> {
    if word.len() > 4 * MAX_SUGGEST_LEN || choices.len() > MAX_SUGGEST_CHOICES {
        return None;
    }
    let word: Vec<char> = word.chars().collect();
    if word.len() > MAX_SUGGEST_LEN {
        return None;
    }
    let mut rows = (Vec::new(), Vec::new());
    choices
        .iter()
        .filter_map(|c| edit_distance_within(&word, c, MAX_TYPO, &mut rows).map(|d| (d, *c)))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// The Levenshtein distance of `a` and `b` if it is at most `max`: the lengths differ
/// by at most `max`, `b` is no longer than [`MAX_SUGGEST_LEN`], and the search stops as
/// soon as a row's minimum exceeds `max` (no later row can be smaller). `rows` are
/// reused buffers.
fn edit_distance_within(
    a: &[char],
    b: &str,
    max: usize,
    (prev, cur): &mut (Vec<usize>, Vec<usize>),
) -> Option<usize> {
    if b.len() > 4 * MAX_SUGGEST_LEN {
        return None;
    }
    let b: Vec<char> = b.chars().collect();
    if a.len().abs_diff(b.len()) > max {
        return None;
    }
    prev.clear();
    prev.extend(0..=b.len());
    for (i, ca) in a.iter().enumerate() {
        cur.clear();
        cur.push(i + 1);
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        if cur.iter().min().is_some_and(|&m| m > max) {
            return None;
        }
        std::mem::swap(prev, cur);
    }
    Some(prev[b.len()]).filter(|&d| d <= max)
}

/// Levenshtein distance (unbounded; for tests of the bounded one).
#[cfg(test)]
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    edit_distance_within(&a, b, usize::MAX / 2, &mut (Vec::new(), Vec::new())).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        assert_eq!(suggest("raduis", &["center", "radius"]), Some("radius"));
        assert_eq!(suggest("zzz", &["center", "radius"]), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(suggest("mat", &["matte", "mate", "flat"]), Some("mate"));
        // Bounded: long words and long lists get no suggestion.
        let long = "r".repeat(MAX_SUGGEST_LEN + 1);
        assert_eq!(suggest(&long, &[long.as_str()]), None);
        let many: Vec<String> = (0..=MAX_SUGGEST_CHOICES).map(|i| format!("m{i}")).collect();
        let many: Vec<&str> = many.iter().map(String::as_str).collect();
        assert_eq!(suggest("m1x", &many), None);
        assert_eq!(suggest("m1x", &many[..10]), Some("m1"));
    }
}
