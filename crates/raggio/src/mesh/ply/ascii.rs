//! The body of an ascii PLY file, decoded in parallel: split into chunks at line
//! boundaries, each chunk's lines parsed on the current rayon pool, the pieces joined
//! in file order, so that the result is the same for any number of threads.
//!
//! A line must match the sequential reader's grammar exactly (`ply-rs-bw`'s
//! `data_line`: numbers `[+-]?d+(.d+)?([eE][+-]?d+)?` separated by blanks and tabs,
//! blanks allowed around them, the line ending in `\n`, `\r\n`, `\r` or the end of the
//! file), and each number must parse as its property's type with the same `FromStr`;
//! the first line that does not, or a file with too few lines, gives `None`, and the
//! sequential reader then reads the file and reports the error at the line it stops
//! at, which is the first bad line in file order.

use super::layout::{ElementKind, Layout, Role, Scalar, Ty};
use super::Decoded;
use crate::mesh::text::{cuts, decimal, is_number};
use crate::mesh::{fan, try_vec};
use rayon::prelude::*;

/// Bytes per chunk: large enough that a chunk's bookkeeping is noise, small enough that
/// a file of a few megabytes still spreads over the threads.
pub(super) const CHUNK: usize = 1 << 18;

/// Why a line cannot be decoded here (the sequential reader will say why).
struct Refused;

type Parsed<T> = Result<T, Refused>;

/// The numbers of a chunk's lines: a cursor that checks the grammar as it goes and
/// stops at each line's end (`\n`, or a `\r` right before it or before the end, the
/// grammar's line break), so that the lines are not searched for separately.
struct Tokens<'a> {
    text: &'a [u8],
    at: usize,
}

impl<'a> Tokens<'a> {
    /// The next number of the current line, `None` at its end.
    #[inline]
    fn next(&mut self) -> Parsed<Option<&'a [u8]>> {
        let t = self.text;
        let mut i = self.at;
        while i < t.len() && matches!(t[i], b' ' | b'\t') {
            i += 1;
        }
        self.at = i;
        match t.get(i) {
            None | Some(b'\n') => return Ok(None),
            Some(b'\r') => {
                return match t.get(i + 1) {
                    None | Some(b'\n') => Ok(None),
                    Some(_) => Err(Refused),
                }
            }
            Some(_) => {}
        }
        let start = i;
        while i < t.len() && !matches!(t[i], b' ' | b'\t' | b'\r' | b'\n') {
            i += 1;
        }
        self.at = i;
        let tok = &t[start..i];
        if is_number(tok) {
            Ok(Some(tok))
        } else {
            Err(Refused)
        }
    }

    /// The next number, which must be there.
    #[inline]
    fn expect(&mut self) -> Parsed<&'a [u8]> {
        self.next()?.ok_or(Refused)
    }

    /// Checks the rest of the line (the grammar reads every number on it, even those no
    /// property takes) and moves past its line break.
    fn end_line(&mut self) -> Parsed<()> {
        while self.next()?.is_some() {}
        if self.text.get(self.at) == Some(&b'\r') {
            self.at += 1;
        }
        if self.text.get(self.at) == Some(&b'\n') {
            self.at += 1;
        }
        Ok(())
    }

    /// Whether the chunk is used up.
    fn done(&self) -> bool {
        self.at >= self.text.len()
    }
}

/// `tok` parsed as `T` by its `FromStr`, as the sequential reader does.
#[inline]
fn std_parse<T: std::str::FromStr>(tok: &[u8]) -> Parsed<T> {
    std::str::from_utf8(tok)
        .map_err(|_| Refused)?
        .parse()
        .map_err(|_| Refused)
}

/// A float token ([`decimal`]).
#[inline]
fn float<T: fast_float2::FastFloat>(tok: &[u8]) -> Parsed<T> {
    decimal(tok).ok_or(Refused)
}

/// A token of at most nine plain digits, the common case of an integer, without
/// `FromStr` (which gives the same value: leading zeros are digits like any other).
#[inline]
fn small_digits(tok: &[u8]) -> Option<u32> {
    if tok.len() > 9 || !tok.iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(tok.iter().fold(0u32, |v, &d| v * 10 + u32::from(d - b'0')))
}

/// An integer token as `T`: the digit fast path within `T`'s range, else `FromStr`.
#[inline]
fn int<T: std::str::FromStr + TryFrom<u32>>(tok: &[u8]) -> Parsed<T> {
    match small_digits(tok).map(T::try_from) {
        Some(Ok(v)) => Ok(v),
        _ => std_parse(tok),
    }
}

/// A scalar token as the `f32` the vertex stores (the sequential reader's `Vertex`
/// setters: integers converted, doubles rounded).
#[inline]
fn scalar(ty: Scalar, tok: &[u8]) -> Parsed<f32> {
    Ok(match ty {
        Scalar::I8 => f32::from(int::<i8>(tok)?),
        Scalar::U8 => f32::from(int::<u8>(tok)?),
        Scalar::I16 => f32::from(int::<i16>(tok)?),
        Scalar::U16 => f32::from(int::<u16>(tok)?),
        Scalar::I32 => int::<i32>(tok)? as f32,
        Scalar::U32 => int::<u32>(tok)? as f32,
        Scalar::F32 => float::<f32>(tok)?,
        Scalar::F64 => float::<f64>(tok)? as f32,
    })
}

/// A polygon index token as a vertex number; a negative one is refused (the sequential
/// reader's error).
#[inline]
fn index(ty: Scalar, tok: &[u8]) -> Parsed<u32> {
    match ty {
        Scalar::I8 => u32::try_from(int::<i8>(tok)?).map_err(|_| Refused),
        Scalar::U8 => Ok(u32::from(int::<u8>(tok)?)),
        Scalar::I16 => u32::try_from(int::<i16>(tok)?).map_err(|_| Refused),
        Scalar::U16 => Ok(u32::from(int::<u16>(tok)?)),
        Scalar::I32 => u32::try_from(int::<i32>(tok)?).map_err(|_| Refused),
        Scalar::U32 => int::<u32>(tok),
        Scalar::F32 | Scalar::F64 => Err(Refused),
    }
}

/// Checks that a token of an ignored property parses as its type.
#[inline]
fn check(ty: Scalar, tok: &[u8]) -> Parsed<()> {
    match ty {
        // Every token of the grammar parses as a float.
        Scalar::F32 | Scalar::F64 => Ok(()),
        _ => scalar(ty, tok).map(|_| ()),
    }
}

/// What one chunk of lines decoded to.
#[derive(Default)]
struct Piece {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    triangles: Vec<[u32; 3]>,
    short: usize,
}

/// Where the element lines are: element `e` holds body lines `starts[e]..starts[e + 1]`.
struct Lines<'a> {
    layout: &'a Layout,
    starts: Vec<usize>,
}

impl Lines<'_> {
    /// The element of body line `g` (an index into the layout), `None` past the last.
    fn element(&self, g: usize, hint: usize) -> Option<usize> {
        let mut e = hint;
        while e + 1 < self.starts.len() && g >= self.starts[e + 1] {
            e += 1;
        }
        (e + 1 < self.starts.len()).then_some(e)
    }
}

/// Decodes the line at `t` of element `e` into `piece`.
fn line(
    t: &mut Tokens,
    e: usize,
    lines: &Lines,
    poly: &mut Vec<u32>,
    piece: &mut Piece,
) -> Parsed<()> {
    let el = &lines.layout.elements[e];
    let mut values = [0.0f32; 14];
    poly.clear();
    for p in &el.props {
        match p.ty {
            Ty::Scalar(ty) => {
                let tok = t.expect()?;
                match p.role {
                    Role::Slot(i) => values[i] = scalar(ty, tok)?,
                    _ => check(ty, tok)?,
                }
            }
            Ty::List(_, item) => {
                // The count is read as a `usize`, whatever its declared type.
                let n: usize = int_usize(t.expect()?)?;
                for _ in 0..n {
                    let tok = t.expect()?;
                    if p.role == Role::Polygon {
                        poly.push(index(item, tok)?);
                    } else {
                        check(item, tok)?;
                    }
                }
            }
        }
    }
    t.end_line()?;
    match el.kind {
        ElementKind::Vertex => {
            piece.positions.push([values[0], values[1], values[2]]);
            if lines.layout.normals {
                piece.normals.push([values[3], values[4], values[5]]);
            }
            if let Some(k) = lines.layout.uv {
                piece.uvs.push([values[6 + 2 * k], values[7 + 2 * k]]);
            }
        }
        ElementKind::Face => {
            if poly.len() < 3 {
                piece.short += 1;
            }
            fan(poly, &mut piece.triangles);
        }
        ElementKind::Other => {}
    }
    Ok(())
}

#[inline]
fn int_usize(tok: &[u8]) -> Parsed<usize> {
    match small_digits(tok) {
        Some(v) => Ok(v as usize),
        None => std_parse(tok),
    }
}

/// Decodes the chunk `text`, whose first line is body line `first`.
fn decode_chunk(text: &[u8], first: usize, lines: &Lines) -> Parsed<Piece> {
    let mut piece = Piece::default();
    let mut poly = Vec::new();
    let mut e = 0;
    let mut g = first;
    let mut t = Tokens { text, at: 0 };
    while !t.done() {
        let Some(el) = lines.element(g, e) else {
            // Past the last element: the sequential reader never reads it.
            break;
        };
        e = el;
        line(&mut t, e, lines, &mut poly, &mut piece)?;
        g += 1;
    }
    Ok(piece)
}

/// Decodes the ascii `body` (everything after `end_header`'s line) with `layout`, in
/// chunks of about `chunk` bytes ([`CHUNK`]), or `None` when the sequential reader must
/// (a line it would refuse, or too few lines).
pub(super) fn decode(body: &[u8], layout: &Layout, chunk: usize) -> Option<Decoded> {
    let mut starts = Vec::with_capacity(layout.elements.len() + 1);
    let mut total = 0usize;
    starts.push(0);
    for el in &layout.elements {
        total = total.checked_add(el.count)?;
        starts.push(total);
    }
    let lines = Lines { layout, starts };
    let pieces = cuts(body, chunk);
    // Each chunk ends with its `\n` except perhaps the last, so a chunk's first line
    // is the number of `\n` before it.
    let newlines: Vec<usize> = pieces
        .par_iter()
        .map(|p| p.iter().filter(|&&b| b == b'\n').count())
        .collect();
    let mut first = Vec::with_capacity(pieces.len());
    let mut g = 0;
    for n in &newlines {
        first.push(g);
        g += n;
    }
    let decoded: Vec<Parsed<Piece>> = pieces
        .par_iter()
        .zip(first.par_iter())
        .map(|(text, &first)| {
            if first >= total {
                // Past the last element: the sequential reader never reads it.
                return Ok(Piece::default());
            }
            decode_chunk(text, first, &lines)
        })
        .collect();
    // A last line without its `\n` is a line too.
    let available = g + usize::from(body.last().is_some_and(|&b| b != b'\n'));
    if available < total {
        // Fewer lines than the header announces: the sequential reader's end-of-file
        // error.
        return None;
    }
    let parts = decoded.into_iter().collect::<Parsed<Vec<Piece>>>().ok()?;
    let join = |f: fn(&Piece) -> usize| parts.iter().map(f).sum::<usize>();
    let mut out = Decoded {
        positions: try_vec(join(|p| p.positions.len()), "vertices").ok()?,
        normals: try_vec(join(|p| p.normals.len()), "normals").ok()?,
        uvs: try_vec(join(|p| p.uvs.len()), "uvs").ok()?,
        triangles: try_vec(join(|p| p.triangles.len()), "triangles").ok()?,
        short: join(|p| p.short),
    };
    for p in &parts {
        out.positions.extend_from_slice(&p.positions);
        out.normals.extend_from_slice(&p.normals);
        out.uvs.extend_from_slice(&p.uvs);
        out.triangles.extend_from_slice(&p.triangles);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grammar token from parts: sign, up to 40 mantissa digits (past what any float
    /// holds, so that halfway cases need every digit), a fraction, an exponent.
    fn token(sign: u8, int: &str, frac: &str, exp: Option<i32>) -> String {
        let mut t = match sign % 3 {
            0 => String::new(),
            1 => "-".into(),
            _ => "+".into(),
        };
        t += int;
        if !frac.is_empty() {
            t += ".";
            t += frac;
        }
        if let Some(e) = exp {
            t += &format!("e{e}");
        }
        t
    }

    proptest::proptest! {
        /// The float parser gives std's value, bit for bit, as `f32` and as `f64`, on
        /// tokens of the grammar: long mantissas, exponents from underflow to overflow,
        /// and the decimal expansions of exact halfway points between floats.
        #[test]
        fn float_parsing_is_std_parsing(
            sign in 0u8..3,
            int in "[0-9]{1,40}",
            frac in "([0-9]{1,40})?",
            exp in proptest::option::of(-400i32..400),
            bits in proptest::num::u32::ANY,
        ) {
            let t = token(sign, &int, &frac, exp);
            proptest::prop_assert!(is_number(t.as_bytes()));
            let f: f32 = float(t.as_bytes()).ok().unwrap();
            let d: f64 = float(t.as_bytes()).ok().unwrap();
            proptest::prop_assert_eq!(f.to_bits(), t.parse::<f32>().unwrap().to_bits(), "{}", t);
            proptest::prop_assert_eq!(d.to_bits(), t.parse::<f64>().unwrap().to_bits(), "{}", t);
            // Near the midpoint between an f32 and its successor (exact in f64, printed
            // as the shortest decimal that reads back as that f64): where rounding is
            // closest to a tie.
            let x = f32::from_bits(bits & 0x7f7f_ffff);
            let mid = (f64::from(x) + f64::from(x.next_up())) / 2.0;
            let m = format!("{mid:e}");
            if is_number(m.as_bytes()) {
                let f: f32 = float(m.as_bytes()).ok().unwrap();
                proptest::prop_assert_eq!(f.to_bits(), m.parse::<f32>().unwrap().to_bits(), "{}", m);
            }
        }
    }
}
