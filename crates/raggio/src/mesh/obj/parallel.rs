//! The fast path of the OBJ reader: the lines parsed in parallel, in line-aligned chunks
//! on the current rayon pool, then the models, materials and vertices settled in one
//! pass in file order, giving what tobj 4.0.5's `load_obj_buf` gives with `triangulate`
//! and `single_index` (its `parse_obj_line`, `export_faces` and `add_vertex`), model for
//! model and bit for bit, so the reader's results do not depend on which path read the
//! file, nor on the number of threads.
//!
//! What tobj does, restated (the test `the_fast_path_is_tobj` compares them):
//! - A line is split on whitespace; its first word decides. `v` takes three floats
//!   (`f32`'s `FromStr`), `vt` two and `vn` three, ignoring any words after them. `f`
//!   and `l` take corners `v`, `v/vt`, `v//vn` or `v/vt/vn` of `isize`s, 1-based, or
//!   negative for "counted back from the last one so far". `o` and `g` end the current
//!   model if it has faces; `usemtl` does too when it changes the material; `mtllib`
//!   loads a library (the loader is the reader's). Other lines are ignored. The last
//!   model always ends at the end of the file, even without faces.
//! - A model's faces become triangles: a point `a` is `(a, a, a)`, a line `(a, b, b)`,
//!   a quad `(a, b, c), (a, c, d)`, a larger polygon a fan from its first corner.
//! - Its corners become vertices in order of first appearance, one per distinct
//!   `(v, vt, vn)` triple, checked against the vertices, uvs and normals read by the
//!   end of the model; a uv (normal) is stored only for corners that name one, and
//!   only when the file has some by then.
//!
//! The fast path takes a subset: ASCII text, numbers of the grammar of
//! [`crate::mesh::text::is_number`], `v` lines of exactly three numbers, no index 0,
//! none beyond 2³² − 2. On anything else, and on everything tobj reports as an error,
//! it returns `None` before the first library is loaded or after (the reader then
//! forgets what the loads did), and tobj reads the file, so every error keeps tobj's
//! message and the line it is found at.

use crate::mesh::text::{cuts, decimal, is_number};
use rayon::prelude::*;
use std::collections::HashMap;
use std::ops::Range;
use std::path::Path;

/// Bytes per chunk (as the ascii PLY reader's).
pub(super) const CHUNK: usize = 1 << 18;

/// An index a corner does not have.
const MISSING: u32 = u32::MAX;

/// The fast path cannot read this file; tobj will.
struct Refused;

type Parsed<T> = Result<T, Refused>;

/// A line that ends a model or names materials, with where it is among the chunk's
/// faces, vertices, uvs and normals.
struct Event {
    kind: EventKind,
    /// The chunk's faces, `v`, `vt` and `vn` lines before it.
    before: [usize; 4],
}

enum EventKind {
    /// `o` or `g`.
    Group,
    /// `usemtl`, with its line (in the chunk, without its line break).
    UseMtl(Range<usize>),
    /// `mtllib`, with its line.
    MtlLib(Range<usize>),
}

/// What one chunk's lines hold.
#[derive(Default)]
struct Piece {
    positions: Vec<f32>,
    texcoords: Vec<f32>,
    normals: Vec<f32>,
    /// The corners of the faces, `(v, vt, vn)` 0-based or [`MISSING`]; a negative index
    /// is filled in when the chunks are joined, from `relative`.
    corners: Vec<[u32; 3]>,
    /// Corners per face.
    arity: Vec<u32>,
    /// The negative indices: corner, slot (0 v, 1 vt, 2 vn), and the index relative to
    /// the chunk's first line (`count so far in the chunk + index`, maybe negative).
    relative: Vec<(usize, usize, i64)>,
    events: Vec<Event>,
}

/// Whether `b` separates words (what `str::split_whitespace` splits ASCII text on).
#[inline]
fn blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n' | 0x0b | 0x0c)
}

/// The words of one line.
struct Words<'a> {
    line: &'a [u8],
    at: usize,
}

impl<'a> Iterator for Words<'a> {
    type Item = &'a [u8];

    #[inline]
    fn next(&mut self) -> Option<&'a [u8]> {
        let l = self.line;
        let mut i = self.at;
        while i < l.len() && blank(l[i]) {
            i += 1;
        }
        if i == l.len() {
            self.at = i;
            return None;
        }
        let start = i;
        while i < l.len() && !blank(l[i]) {
            i += 1;
        }
        self.at = i;
        Some(&l[start..i])
    }
}

/// The next `n` words as floats, all of which must be there (tobj's `parse_floatn`).
#[inline]
fn floats(words: &mut Words, n: usize, out: &mut Vec<f32>) -> Parsed<()> {
    for _ in 0..n {
        let w = words.next().ok_or(Refused)?;
        if !is_number(w) {
            return Err(Refused);
        }
        out.push(decimal::<f32>(w).ok_or(Refused)?);
    }
    Ok(())
}

/// An index word `[+-]?d+` as tobj's `isize::from_str` reads it, at most 18 digits.
#[inline]
fn integer(w: &[u8]) -> Parsed<i64> {
    let (neg, digits) = match w.first() {
        Some(b'-') => (true, &w[1..]),
        Some(b'+') => (false, &w[1..]),
        _ => (false, w),
    };
    if digits.is_empty() || digits.len() > 18 || !digits.iter().all(u8::is_ascii_digit) {
        return Err(Refused);
    }
    let v = digits
        .iter()
        .fold(0i64, |v, &d| v * 10 + i64::from(d - b'0'));
    Ok(if neg { -v } else { v })
}

impl Piece {
    /// One corner word (`VertexIndices::parse`), with the chunk's counts so far.
    #[inline]
    fn corner(&mut self, w: &[u8], counts: [usize; 3]) -> Parsed<()> {
        let mut c = [MISSING; 3];
        let at = self.corners.len();
        for (slot, part) in w.split(|&b| b == b'/').enumerate() {
            if slot > 2 {
                return Err(Refused);
            }
            if part.is_empty() {
                // `v//vn`'s missing uv; a missing `v` is tobj's error.
                if slot == 0 {
                    return Err(Refused);
                }
                continue;
            }
            let x = integer(part)?;
            if x > 0 {
                c[slot] = u32::try_from(x - 1)
                    .ok()
                    .filter(|&i| i != MISSING)
                    .ok_or(Refused)?;
            } else if x < 0 {
                self.relative.push((at, slot, counts[slot] as i64 + x));
            } else {
                return Err(Refused);
            }
        }
        self.corners.push(c);
        Ok(())
    }

    /// The lines of `text` (a chunk), parsed.
    fn parse(text: &[u8]) -> Parsed<Piece> {
        if !text.is_ascii() {
            return Err(Refused);
        }
        let mut p = Piece::default();
        let mut start = 0;
        while start < text.len() {
            let end = text[start..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(text.len(), |i| start + i);
            p.line(text, start..end)?;
            start = end + 1;
        }
        Ok(p)
    }

    /// One line, `text[range]` without its `\n`.
    #[inline]
    fn line(&mut self, text: &[u8], range: Range<usize>) -> Parsed<()> {
        let mut words = Words {
            line: &text[range.clone()],
            at: 0,
        };
        let counts = [
            self.positions.len() / 3,
            self.texcoords.len() / 2,
            self.normals.len() / 3,
        ];
        let event = |kind| Event {
            kind,
            before: [self.arity.len(), counts[0], counts[1], counts[2]],
        };
        match words.next() {
            None | Some(b"#") => {}
            Some(b"v") => {
                floats(&mut words, 3, &mut self.positions)?;
                // A `w` or a colour: tobj's other cases.
                if words.next().is_some() {
                    return Err(Refused);
                }
            }
            Some(b"vt") => floats(&mut words, 2, &mut self.texcoords)?,
            Some(b"vn") => floats(&mut words, 3, &mut self.normals)?,
            Some(b"f" | b"l") => {
                let first = self.corners.len();
                for w in words {
                    self.corner(w, counts)?;
                }
                let n = self.corners.len() - first;
                if n == 0 {
                    return Err(Refused);
                }
                self.arity.push(u32::try_from(n).map_err(|_| Refused)?);
            }
            Some(b"o" | b"g") => self.events.push(event(EventKind::Group)),
            Some(b"usemtl") => self.events.push(event(EventKind::UseMtl(range))),
            Some(b"mtllib") => self.events.push(event(EventKind::MtlLib(range))),
            Some(_) => {}
        }
        Ok(())
    }
}

/// tobj's material list as it grows (`TmpMaterials`): libraries appended in order, a
/// name's index the last one given to it, and the last library's error kept for when
/// none loads.
#[derive(Default)]
struct Materials {
    list: Vec<tobj::Material>,
    names: HashMap<String, usize>,
    error: Option<tobj::LoadError>,
}

impl Materials {
    fn merge(&mut self, loaded: tobj::MTLLoadResult) {
        match loaded {
            Ok((mut mats, map)) => {
                let offset = self.list.len();
                self.list.append(&mut mats);
                for (name, i) in map {
                    self.names.insert(name, i + offset);
                }
            }
            Err(e) => self.error = Some(e),
        }
    }

    fn finish(self) -> Result<Vec<tobj::Material>, tobj::LoadError> {
        match self.error {
            Some(e) if self.list.is_empty() => Err(e),
            _ => Ok(self.list),
        }
    }
}

/// The argument of a `usemtl` or `mtllib` line as tobj takes it: the line (without its
/// `\r\n` or `\n`) after its first space, trimmed.
fn argument(line: &[u8]) -> &str {
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    // ASCII (checked by `Piece::parse`).
    let line = std::str::from_utf8(line).unwrap_or_default();
    line.split_once(' ').unwrap_or_default().1.trim()
}

/// The vertices of one model as `add_vertex` makes them: a vertex per distinct corner
/// triple in order of first appearance. Kept from model to model: `first[v]` is the
/// newest entry of the triples with position `v` (a list through `next`), reset after
/// each model for the positions it used.
#[derive(Default)]
struct Unify {
    first: Vec<u32>,
    /// `(vt, vn, vertex, next entry)`.
    entries: Vec<(u32, u32, u32, u32)>,
    used: Vec<u32>,
}

/// The whole file after the chunks are joined.
struct Joined {
    positions: Vec<f32>,
    texcoords: Vec<f32>,
    normals: Vec<f32>,
    corners: Vec<[u32; 3]>,
    arity: Vec<u32>,
}

impl Joined {
    /// The mesh of the faces `faces` (whose corners start at `corner`) with the
    /// material `material`, checked against the first `counts` vertices, uvs and
    /// normals (what the file has given when the model ends): `export_faces`; and the
    /// corner after the last face's.
    fn export(
        &self,
        u: &mut Unify,
        faces: Range<usize>,
        corner: usize,
        counts: [usize; 3],
        material: Option<usize>,
    ) -> Parsed<(tobj::Mesh, usize)> {
        let mut mesh = tobj::Mesh {
            material_id: material,
            ..Default::default()
        };
        let mut at = corner;
        let mut add = |c: [u32; 3], mesh: &mut tobj::Mesh| -> Parsed<()> {
            let [v, vt, vn] = c;
            let vi = v as usize;
            if vi >= counts[0] {
                return Err(Refused);
            }
            let mut e = u.first[vi];
            while e != MISSING {
                let (t, n, vertex, next) = u.entries[e as usize];
                if t == vt && n == vn {
                    mesh.indices.push(vertex);
                    return Ok(());
                }
                e = next;
            }
            if u.first[vi] == MISSING {
                u.used.push(v);
            }
            mesh.positions
                .extend_from_slice(&self.positions[3 * vi..3 * vi + 3]);
            attribute(&mut mesh.texcoords, &self.texcoords, vt, counts[1], 2)?;
            attribute(&mut mesh.normals, &self.normals, vn, counts[2], 3)?;
            let vertex = u32::try_from(u.entries.len()).map_err(|_| Refused)?;
            u.entries.push((vt, vn, vertex, u.first[vi]));
            u.first[vi] = vertex;
            mesh.indices.push(vertex);
            Ok(())
        };
        for f in faces {
            let n = self.arity[f] as usize;
            let c = &self.corners[at..at + n];
            at += n;
            match n {
                1 => {
                    for _ in 0..3 {
                        add(c[0], &mut mesh)?;
                    }
                }
                2 => {
                    for k in [0, 1, 1] {
                        add(c[k], &mut mesh)?;
                    }
                }
                3 => {
                    for &k in c {
                        add(k, &mut mesh)?;
                    }
                }
                4 => {
                    for k in [0, 1, 2, 0, 2, 3] {
                        add(c[k], &mut mesh)?;
                    }
                }
                _ => {
                    for k in 2..n {
                        for j in [0, k - 1, k] {
                            add(c[j], &mut mesh)?;
                        }
                    }
                }
            }
        }
        for &v in &u.used {
            u.first[v as usize] = MISSING;
        }
        u.used.clear();
        u.entries.clear();
        Ok((mesh, at))
    }
}

/// Appends item `i` (`width` floats) of `all` to `out` for a corner that names one (`i`
/// not [`MISSING`]), when the file has given some by the model's end (`count` > 0):
/// `add_vertex`'s uv and normal; beyond the `count` given is its error.
#[inline(always)]
fn attribute(out: &mut Vec<f32>, all: &[f32], i: u32, count: usize, width: usize) -> Parsed<()> {
    if count == 0 || i == MISSING {
        return Ok(());
    }
    let i = i as usize;
    if i >= count {
        return Err(Refused);
    }
    out.extend_from_slice(&all[width * i..width * (i + 1)]);
    Ok(())
}

/// The models made so far, and where the current one starts.
struct Models<'a> {
    joined: &'a Joined,
    unify: Unify,
    models: Vec<tobj::Model>,
    /// The current model's material.
    material: Option<usize>,
    /// Its first face and corner.
    face: usize,
    corner: usize,
}

impl Models<'_> {
    /// Ends the current model before face `to` (`pop_model`), where the file has given
    /// `counts` vertices, uvs and normals.
    fn end(&mut self, to: usize, counts: [usize; 3]) -> Option<()> {
        let faces = self.face..to;
        let (mesh, corner) = self
            .joined
            .export(&mut self.unify, faces, self.corner, counts, self.material)
            .ok()?;
        self.models.push(tobj::Model::new(mesh, String::new()));
        (self.face, self.corner) = (to, corner);
        Some(())
    }
}

/// The file `body`, in chunks of about `chunk` bytes, as tobj reads it: its models and
/// its materials, the libraries loaded by `load` in file order; or `None` when tobj
/// must read it (then `load` may have been called).
pub(super) fn read(
    body: &[u8],
    chunk: usize,
    load: &dyn Fn(&Path) -> tobj::MTLLoadResult,
) -> Option<tobj::LoadResult> {
    let pieces = cuts(body, chunk);
    let parsed: Vec<Parsed<Piece>> = pieces.par_iter().map(|t| Piece::parse(t)).collect();
    let parts = parsed.into_iter().collect::<Parsed<Vec<Piece>>>().ok()?;
    // The chunks' first faces, vertices, uvs, normals and corners.
    let mut bases = Vec::with_capacity(parts.len());
    let mut total = [0usize; 5];
    for p in &parts {
        bases.push(total);
        total[0] += p.arity.len();
        total[1] += p.positions.len() / 3;
        total[2] += p.texcoords.len() / 2;
        total[3] += p.normals.len() / 3;
        total[4] += p.corners.len();
    }
    let mut joined = Joined {
        positions: Vec::with_capacity(3 * total[1]),
        texcoords: Vec::with_capacity(2 * total[2]),
        normals: Vec::with_capacity(3 * total[3]),
        corners: Vec::with_capacity(total[4]),
        arity: Vec::with_capacity(total[0]),
    };
    for (p, base) in parts.iter().zip(&bases) {
        joined.positions.extend_from_slice(&p.positions);
        joined.texcoords.extend_from_slice(&p.texcoords);
        joined.normals.extend_from_slice(&p.normals);
        let first = joined.corners.len();
        joined.corners.extend_from_slice(&p.corners);
        joined.arity.extend_from_slice(&p.arity);
        for &(corner, slot, rel) in &p.relative {
            // The count before the line plus the (negative) index; below 0 is tobj's
            // out-of-bounds error.
            let i = u32::try_from(base[1 + slot] as i64 + rel)
                .ok()
                .filter(|&i| i != MISSING)?;
            joined.corners[first + corner][slot] = i;
        }
    }
    // The models, in file order.
    let mut out = Models {
        joined: &joined,
        unify: Unify {
            first: vec![MISSING; total[1]],
            ..Unify::default()
        },
        models: Vec::new(),
        material: None,
        face: 0,
        corner: 0,
    };
    let mut materials = Materials::default();
    for ((p, base), text) in parts.iter().zip(&bases).zip(&pieces) {
        for e in &p.events {
            let face = base[0] + e.before[0];
            let counts = [
                base[1] + e.before[1],
                base[2] + e.before[2],
                base[3] + e.before[3],
            ];
            let has_faces = face > out.face;
            match &e.kind {
                EventKind::Group => {
                    if has_faces {
                        out.end(face, counts)?;
                    }
                }
                EventKind::UseMtl(range) => {
                    let name = argument(&text[range.clone()]);
                    if name.is_empty() {
                        return None;
                    }
                    let new = materials.names.get(name).copied();
                    if new != out.material && has_faces {
                        out.end(face, counts)?;
                    }
                    out.material = new;
                }
                EventKind::MtlLib(range) => {
                    let name = argument(&text[range.clone()]);
                    materials.merge(load(Path::new(name)));
                }
            }
        }
    }
    out.end(total[0], [total[1], total[2], total[3]])?;
    let models = out.models;
    Some(Ok((models, materials.finish())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Two libraries, in memory: `a.mtl` defines `red` and `blue`, `b.mtl` redefines
    /// `blue` and adds `green`; any other name is missing.
    fn library(p: &Path) -> tobj::MTLLoadResult {
        let text: &[u8] = match p.to_str() {
            Some("a.mtl") => b"newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n",
            Some("b.mtl") => b"newmtl blue\nKd 0 0 0.5\nnewmtl green\nKd 0 1 0\n",
            _ => return Err(tobj::LoadError::OpenFileFailed),
        };
        tobj::load_mtl_buf(&mut &text[..])
    }

    /// What a load gives, in comparable form: per model its material, the positions',
    /// uvs' and normals' bits and the indices; the materials' names; or the error.
    type Summary = Result<
        (
            Vec<(Option<usize>, Vec<Vec<u32>>)>,
            Result<Vec<String>, String>,
        ),
        String,
    >;

    fn summary(r: tobj::LoadResult) -> Summary {
        let (models, mats) = r.map_err(|e| format!("{e:?}"))?;
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<u32>>();
        let models = models
            .into_iter()
            .map(|m| {
                let m = m.mesh;
                let arrays = vec![
                    bits(&m.positions),
                    bits(&m.texcoords),
                    bits(&m.normals),
                    m.indices.clone(),
                ];
                (m.material_id, arrays)
            })
            .collect();
        let mats = mats
            .map(|v| v.into_iter().map(|m| m.name).collect())
            .map_err(|e| format!("{e:?}"));
        Ok((models, mats))
    }

    fn tobj_reads(body: &[u8]) -> Summary {
        let options = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        };
        summary(tobj::load_obj_buf(&mut &body[..], &options, library))
    }

    /// A corner word: an index of each kind, from the usual to the wrong.
    fn corner() -> impl Strategy<Value = String> {
        // Every file starts with 8 positions, 4 uvs and 4 normals (`prefix`).
        let index = prop_oneof![
            300 => (1i64..5).prop_map(|i| i.to_string()),
            100 => (-4i64..0).prop_map(|i| i.to_string()),
            1 => Just("+2".to_string()),
            1 => Just("0".to_string()),
            1 => Just("40".to_string()),
        ];
        let part = prop_oneof![3 => index.clone().prop_map(Some), 1 => Just(None)];
        (index, part.clone(), part, 0..4u8).prop_map(|(v, t, n, form)| {
            let s = |o: Option<String>| o.unwrap_or_default();
            match form {
                0 => v,
                1 => format!("{v}/{}", s(t)),
                2 => format!("{v}//{}", s(n)),
                _ => format!("{v}/{}/{}", s(t), s(n)),
            }
        })
    }

    fn number() -> impl Strategy<Value = String> {
        prop_oneof![
            300 => (-1000i32..1000, 0u32..3).prop_map(|(m, e)| format!("{}", f64::from(m) / 10f64.powi(e as i32))),
            50 => (-50i32..50).prop_map(|e| format!("1.5e{e}")),
            1 => Just(".5".to_string()),
            1 => Just("nan".to_string()),
        ]
    }

    /// One line of an OBJ file, mostly ones the fast path takes.
    fn line() -> impl Strategy<Value = String> {
        prop_oneof![
            40 => proptest::collection::vec(number(), 3).prop_map(|v| format!("v {}", v.join(" "))),
            1 => proptest::collection::vec(number(), 3..7).prop_map(|v| format!("v {}", v.join(" "))),
            15 => proptest::collection::vec(number(), 2..4).prop_map(|v| format!("vt {}", v.join(" "))),
            15 => proptest::collection::vec(number(), 3..5).prop_map(|v| format!("vn\t{}", v.join(" "))),
            40 => (proptest::collection::vec(corner(), 1..7), any::<bool>())
                .prop_map(|(c, l)| format!("{} {}", if l { "l" } else { "f" }, c.join(" "))),
            1 => Just("f".to_string()),
            10 => prop_oneof![Just("o a"), Just("g"), Just("g b c"), Just(" o x")].prop_map(String::from),
            10 => prop_oneof![Just("usemtl red"), Just("usemtl blue"), Just("usemtl green"),
                Just("usemtl none"), Just("usemtl  red  ")].prop_map(String::from),
            1 => Just("usemtl".to_string()),
            5 => prop_oneof![Just("mtllib a.mtl"), Just("mtllib b.mtl"), Just("mtllib c.mtl"),
                Just("mtllib\ta.mtl")].prop_map(String::from),
            5 => prop_oneof![Just("# c"), Just(""), Just("s 1"), Just("#v 1 2 3"), Just("  ")]
                .prop_map(String::from),
        ]
    }

    /// Whenever the fast path reads a file, at any chunk size, it gives tobj's models
    /// and materials, bit for bit; when it declines, tobj reads it. Line endings `\n`
    /// and `\r\n`, with or without a last one. Not vacuous: at least a quarter of the
    /// files, with three faces or more, must take the fast path.
    #[test]
    fn the_fast_path_is_tobj() {
        let files = (
            proptest::collection::vec(line(), 0..40),
            any::<bool>(),
            any::<bool>(),
            1usize..80,
        );
        let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(2000));
        let fast = std::cell::Cell::new(0);
        runner
            .run(&files, |(lines, crlf, last, chunk)| {
                let prefix = (0..8)
                    .map(|i| format!("v {i} {} 0.5", i % 3))
                    .chain((0..4).map(|i| format!("vt {i} 0.25")))
                    .chain((0..4).map(|i| format!("vn 0 {i} 1")));
                let faces = lines.iter().filter(|l| l.starts_with(['f', 'l'])).count();
                let lines: Vec<String> = prefix.chain(lines).collect();
                let mut body = lines.join(if crlf { "\r\n" } else { "\n" });
                if last {
                    body.push('\n');
                }
                // tobj only on what the fast path reads: on some out-of-range negative
                // uv indices its `vt * 2 + 1` overflows, a panic in a debug build.
                if let Some(got) = read(body.as_bytes(), chunk, &library) {
                    fast.set(fast.get() + usize::from(faces >= 3));
                    prop_assert_eq!(summary(got), tobj_reads(body.as_bytes()));
                }
                Ok(())
            })
            .unwrap();
        assert!(
            fast.get() >= 500,
            "{} files with faces took the fast path",
            fast.get()
        );
    }

    /// Files of the kinds real exporters write go the fast path, and give tobj's result:
    /// the test above is not vacuous.
    #[test]
    fn clean_files_take_the_fast_path() {
        let files = [
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            "mtllib a.mtl\no q\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n\
             usemtl red\nf 1/1/1 2/1/1 3/1/1 4/1/1\ng two\nusemtl blue\nf -4//1 -3//1 -2//1\n",
            "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nv 0 0 1\r\nf 1 2 3 4\r\nl 1 2\r\nf 3\r\nf 1 2 3 4 1 2",
        ];
        for f in files {
            for chunk in [1, 7, CHUNK] {
                let got = read(f.as_bytes(), chunk, &library).expect("the fast path");
                assert_eq!(
                    summary(got),
                    tobj_reads(f.as_bytes()),
                    "{f:?} chunk {chunk}"
                );
            }
        }
    }
}
