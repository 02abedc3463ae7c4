//! The body of a binary PLY file (either byte order), decoded in one pass over the
//! bytes: records of fixed size (vertices of scalar properties, elements raggio skips)
//! are sliced at once, the vertices in parallel on the current rayon pool; faces,
//! whose lists make their sizes vary, are walked in order.
//!
//! Values are those of the sequential reader: integers converted to `f32`, doubles
//! rounded, list counts of signed types refused when negative. A file that ends early,
//! a negative or floating-point polygon index, or a list count of a floating-point type
//! gives `None`, and the sequential reader then reads the file and words the error.

use super::layout::{Element, ElementKind, Layout, Role, Scalar, Ty};
use super::Decoded;
use crate::mesh::{fan, try_vec};
use rayon::prelude::*;

/// Vertices decoded per parallel task.
const VERTICES_PER_TASK: usize = 1 << 14;

/// A scalar of type `ty` at the start of `b` (which holds at least its size), in the
/// byte order `big`.
#[inline(always)]
fn read(ty: Scalar, b: &[u8], big: bool) -> f64 {
    macro_rules! get {
        ($t:ty, $n:expr) => {{
            let mut a = [0u8; $n];
            a.copy_from_slice(&b[..$n]);
            if big {
                <$t>::from_be_bytes(a)
            } else {
                <$t>::from_le_bytes(a)
            }
        }};
    }
    match ty {
        Scalar::I8 => f64::from(b[0] as i8),
        Scalar::U8 => f64::from(b[0]),
        Scalar::I16 => f64::from(get!(i16, 2)),
        Scalar::U16 => f64::from(get!(u16, 2)),
        Scalar::I32 => f64::from(get!(i32, 4)),
        Scalar::U32 => f64::from(get!(u32, 4)),
        Scalar::F32 => f64::from(get!(f32, 4)),
        Scalar::F64 => get!(f64, 8),
    }
}

/// A scalar as the `f32` a vertex stores: exactly the sequential reader's conversions
/// (`f32::from` for small integers, `as f32` for 32-bit ones and doubles). Widening to
/// `f64` first is exact for every type, and rounding the `f64` once to `f32` is what
/// `as f32` does from the integer itself.
#[inline(always)]
fn vertex_value(ty: Scalar, b: &[u8], big: bool) -> f32 {
    read(ty, b, big) as f32
}

/// A list count or polygon index as an unsigned integer: `None` when negative or of a
/// floating-point type.
#[inline(always)]
fn unsigned(ty: Scalar, b: &[u8], big: bool) -> Option<u32> {
    if ty.is_float() {
        return None;
    }
    let v = read(ty, b, big);
    // Integers of at most 32 bits are exact in f64.
    (v >= 0.0).then_some(v as u32)
}

/// Bytes of one record of `el`, when all its properties are scalars.
fn fixed_size(el: &Element) -> Option<usize> {
    el.props
        .iter()
        .map(|p| match p.ty {
            Ty::Scalar(s) => Some(s.size()),
            Ty::List(..) => None,
        })
        .sum()
}

/// Walks one record of `el` at `b[*at..]`, calling `polygon` with each polygon index.
#[inline]
fn walk(
    el: &Element,
    b: &[u8],
    at: &mut usize,
    big: bool,
    mut polygon: impl FnMut(u32),
) -> Option<()> {
    for p in &el.props {
        match p.ty {
            Ty::Scalar(s) => {
                *at = at.checked_add(s.size()).filter(|&e| e <= b.len())?;
            }
            Ty::List(c, item) => {
                let end = at.checked_add(c.size()).filter(|&e| e <= b.len())?;
                let n = unsigned(c, &b[*at..], big)? as usize;
                *at = end;
                let len = n.checked_mul(item.size())?;
                let end = at.checked_add(len).filter(|&e| e <= b.len())?;
                if p.role == Role::Polygon {
                    for k in 0..n {
                        polygon(unsigned(item, &b[*at + k * item.size()..], big)?);
                    }
                }
                *at = end;
            }
        }
    }
    Some(())
}

/// The vertices of `el` (fixed records of `size` bytes) from `b`.
fn vertices(
    el: &Element,
    size: usize,
    b: &[u8],
    big: bool,
    layout: &Layout,
    out: &mut Decoded,
) -> Option<()> {
    let slots: Vec<(usize, usize, Scalar)> = {
        let mut off = 0;
        let mut v = Vec::new();
        for p in &el.props {
            let Ty::Scalar(s) = p.ty else { return None };
            if let Role::Slot(i) = p.role {
                v.push((i, off, s));
            }
            off += s.size();
        }
        v
    };
    let record = |r: &[u8]| {
        let mut values = [0.0f32; 14];
        for &(i, off, s) in &slots {
            values[i] = vertex_value(s, &r[off..], big);
        }
        values
    };
    let n = el.count;
    out.positions = try_vec(n, "vertices").ok()?;
    if size == 0 {
        // Records of no bytes: every vertex is the origin (no property is read).
        out.positions.resize(n, [0.0; 3]);
        out.normals = vec![[0.0; 3]; if layout.normals { n } else { 0 }];
        out.uvs = vec![[0.0; 2]; if layout.uv.is_some() { n } else { 0 }];
        return Some(());
    }
    let records = b.par_chunks(size * VERTICES_PER_TASK);
    out.positions.par_extend(records.clone().flat_map_iter(|c| {
        c.chunks_exact(size).map(|r| {
            let v = record(r);
            [v[0], v[1], v[2]]
        })
    }));
    if layout.normals {
        out.normals = try_vec(n, "normals").ok()?;
        out.normals.par_extend(records.clone().flat_map_iter(|c| {
            c.chunks_exact(size).map(|r| {
                let v = record(r);
                [v[3], v[4], v[5]]
            })
        }));
    }
    if let Some(k) = layout.uv {
        out.uvs = try_vec(n, "uvs").ok()?;
        out.uvs.par_extend(records.flat_map_iter(|c| {
            c.chunks_exact(size).map(|r| {
                let v = record(r);
                [v[6 + 2 * k], v[7 + 2 * k]]
            })
        }));
    }
    Some(())
}

/// Decodes the binary `body` with `layout`, big-endian when `big`, or `None` when the
/// sequential reader must.
pub(super) fn decode(body: &[u8], layout: &Layout, big: bool) -> Option<Decoded> {
    let mut out = Decoded::default();
    let mut at = 0usize;
    let mut poly = Vec::new();
    for el in &layout.elements {
        match (el.kind, fixed_size(el)) {
            (ElementKind::Vertex, Some(size)) => {
                let end = at.checked_add(el.count.checked_mul(size)?)?;
                let records = body.get(at..end)?;
                vertices(el, size, records, big, layout, &mut out)?;
                at = end;
            }
            (ElementKind::Other, Some(size)) => {
                at = at.checked_add(el.count.checked_mul(size)?)?;
                if at > body.len() {
                    return None;
                }
            }
            (ElementKind::Face, _) => {
                // Each face takes at least a byte, so a header that claims more faces
                // than the file has bytes reserves no more than the file could hold.
                let room = el.count.min(body.len().saturating_sub(at));
                out.triangles = try_vec(room, "triangles").ok()?;
                for _ in 0..el.count {
                    poly.clear();
                    walk(el, body, &mut at, big, |i| poly.push(i))?;
                    if poly.len() < 3 {
                        out.short += 1;
                    }
                    fan(&poly, &mut out.triangles);
                }
            }
            (ElementKind::Vertex, None) => {
                // Lists on vertices are ignored, but make the records vary in size.
                let room = el.count.min(body.len().saturating_sub(at));
                out.positions = try_vec(room, "vertices").ok()?;
                for _ in 0..el.count {
                    let start = at;
                    walk(el, body, &mut at, big, |_| {})?;
                    let mut values = [0.0f32; 14];
                    let mut off = start;
                    for p in &el.props {
                        match p.ty {
                            Ty::Scalar(s) => {
                                if let Role::Slot(i) = p.role {
                                    values[i] = vertex_value(s, &body[off..], big);
                                }
                                off += s.size();
                            }
                            Ty::List(c, item) => {
                                let n = unsigned(c, &body[off..], big)? as usize;
                                off += c.size() + n * item.size();
                            }
                        }
                    }
                    out.positions.push([values[0], values[1], values[2]]);
                    if layout.normals {
                        out.normals.push([values[3], values[4], values[5]]);
                    }
                    if let Some(k) = layout.uv {
                        out.uvs.push([values[6 + 2 * k], values[7 + 2 * k]]);
                    }
                }
            }
            (ElementKind::Other, None) => {
                for _ in 0..el.count {
                    walk(el, body, &mut at, big, |_| {})?;
                }
            }
        }
    }
    Some(out)
}
