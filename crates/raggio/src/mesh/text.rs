//! What the text mesh formats (ascii PLY, OBJ) share in their parallel readers: the
//! cutting of a file into line-aligned chunks and the decimal numbers of the grammar
//! the fast paths accept.

/// The chunks of `body`: each ends at the first `\n` at least `chunk` bytes after its
/// start (or at the end), so that they depend on the file alone.
pub(crate) fn cuts(body: &[u8], chunk: usize) -> Vec<&[u8]> {
    let chunk = chunk.max(1);
    let mut out = Vec::with_capacity(body.len() / chunk + 1);
    let mut start = 0;
    while start < body.len() {
        let from = (start + chunk).min(body.len());
        let end = match body[from - 1..].iter().position(|&b| b == b'\n') {
            Some(i) => from + i,
            None => body.len(),
        };
        out.push(&body[start..end]);
        start = end;
    }
    out
}

/// Whether `t` is `[+-]?d+(.d+)?([eE][+-]?d+)?`: the numbers the fast paths take (a
/// strict subset of what std's float `FromStr` accepts; anything else goes to the
/// sequential readers).
#[inline]
pub(crate) fn is_number(t: &[u8]) -> bool {
    let mut i = usize::from(matches!(t.first(), Some(b'+' | b'-')));
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < t.len() && t[*i].is_ascii_digit() {
            *i += 1;
        }
        *i > s
    };
    if !digits(&mut i) {
        return false;
    }
    if t.get(i) == Some(&b'.') {
        i += 1;
        if !digits(&mut i) {
            return false;
        }
    }
    if matches!(t.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(t.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        if !digits(&mut i) {
            return false;
        }
    }
    i == t.len()
}

/// A token of [`is_number`]'s grammar parsed by `fast-float2` (Lemire, "Number Parsing
/// at a Gigabyte per Second", 2021): correctly rounded, so the value std's `FromStr`
/// gives, which `ply/ascii.rs`'s property test checks bit for bit.
#[inline]
pub(crate) fn decimal<T: fast_float2::FastFloat>(tok: &[u8]) -> Option<T> {
    fast_float2::parse(tok).ok()
}
