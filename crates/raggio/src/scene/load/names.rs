//! The names of `[materials.NAME]` and `[shapes.NAME]`: found by hashing, so that a
//! scene of n objects naming n materials loads in time linear in n, and an unknown
//! name reported in a message of bounded length.

use crate::scene::echo;
use crate::scene::reader::suggest;
use std::collections::HashMap;

/// Names in the order defined, each with its index.
#[derive(Default)]
pub(super) struct Names<'a> {
    order: Vec<&'a str>,
    index: HashMap<&'a str, usize>,
}

impl<'a> Names<'a> {
    /// Adds `name` as the next index (the documents have no duplicate keys, so the
    /// name is new).
    pub(super) fn push(&mut self, name: &'a str) {
        self.index.entry(name).or_insert(self.order.len());
        self.order.push(name);
    }

    /// The index of `name`.
    pub(super) fn get(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// What to say about the unknown `name` of a `what` (`material`): the name
    /// (escaped and cut short), a suggestion if it is a near miss, and the names
    /// defined (at most [`echo::MAX_LISTED`] of them). `table` is how one is defined
    /// (`[materials.NAME]`).
    pub(super) fn unknown(&self, what: &str, table: &str, name: &str) -> String {
        let hint = suggest(name, &self.order).map_or(String::new(), |s| {
            format!(" (did you mean {}?)", echo::quoted(s))
        });
        let defined = if self.order.is_empty() {
            format!("no named {what}s are defined (`{table}`)")
        } else {
            format!("defined: {}", echo::list(self.order.iter().copied()))
        };
        format!("unknown {what} {}{hint}; {defined}", echo::quoted(name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_and_messages() {
        let mut n = Names::default();
        for name in ["red", "green"] {
            n.push(name);
        }
        assert_eq!(n.get("green"), Some(1));
        assert_eq!(n.get("blue"), None);
        assert_eq!(
            n.unknown("material", "[materials.NAME]", "gren"),
            "unknown material \"gren\" (did you mean \"green\"?); defined: \"red\", \"green\""
        );
        let empty = Names::default();
        assert_eq!(
            empty.unknown("shape", "[shapes.NAME]", "x\n"),
            "unknown shape \"x\\n\"; no named shapes are defined (`[shapes.NAME]`)"
        );
    }
}
